// `vocalip animate --apply-to MODEL -o OUT`, read by independent readers: the GLB container by a reader written
// from the glTF specification (everything of the model is still there, unchanged; only an animation and its
// data are added), and the animation by three.js's GLTFLoader in headless Chromium: the clip "vocalip" has
// morphTargetInfluences tracks for the mouth mesh only, and an AnimationMixer gives the mouth's morph
// influences equal to the JSON weights of the same run at every frame. Two models: the project's VRM head
// (morphs found through its VRM 1.0 expressions, still a VRM afterwards for three-vrm) and a plain glTF variant
// of it without VRM, whose morphs are named あ い う え お (found by name), both written to Japanese file names.
//
// node gltf_apply_test.mjs VOCALIP HEAD.vrm AUDIO TEXT_FILE
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { check, finish, skipUnlessBrowserAvailable, withPage } from './browser_support.mjs';
import { readGlb, writeGlb } from './glb.mjs';
import { jsonWeightAt, pauseTime, vowelTimes } from './weights.mjs';

skipUnlessBrowserAvailable();
const [vocalip, head, audio, textFile] = process.argv.slice(2);
const work = mkdtempSync(join(tmpdir(), 'vocalip-apply-'));
const tolerance = 0.01 + 0.0001 + 1e-5;  // key reduction, the JSON's rounding, float32
const targets = ['a', 'i', 'u', 'e', 'o'];

// The head without VRM and with Japanese morph names: a model only the morph name table can animate.
function plainJapaneseVariant(path) {
  const { json, bin } = readGlb(readFileSync(head));
  delete json.extensions;
  json.extensionsUsed = (json.extensionsUsed ?? []).filter((name) => name !== 'VRMC_vrm');
  for (const mesh of json.meshes)
    if (mesh.extras?.targetNames) mesh.extras.targetNames = mesh.extras.targetNames.map((name) => ({ aa: 'あ', ih: 'い', ou: 'う', ee: 'え', oh: 'お' })[name]);
  writeFileSync(path, writeGlb(json, bin));
}

// The animated file holds the model unchanged: every property but the appended ones deep-equal, the old
// bufferViews and accessors first and unchanged, the old binary data a prefix of the new.
function checkModelKept(modelPath, animatedPath, label) {
  const before = readGlb(readFileSync(modelPath)), after = readGlb(readFileSync(animatedPath));
  for (const key of Object.keys(before.json)) {
    if (['buffers', 'bufferViews', 'accessors', 'animations'].includes(key)) continue;
    check(JSON.stringify(before.json[key]) === JSON.stringify(after.json[key]), `${label}: '${key}' is kept as it was`);
  }
  const added = Object.keys(after.json).filter((key) => !(key in before.json));
  check(JSON.stringify(added) === JSON.stringify(['animations']), `${label}: only 'animations' is added (added: ${added})`);
  for (const key of ['bufferViews', 'accessors'])
    check(JSON.stringify(after.json[key].slice(0, before.json[key].length)) === JSON.stringify(before.json[key]),
      `${label}: the model's ${key} are kept, new ones appended`);
  check(after.json.buffers.length === before.json.buffers.length && after.json.buffers[0].byteLength <= after.bin.length &&
    after.json.buffers[0].byteLength > before.json.buffers[0].byteLength, `${label}: the same buffers, the GLB's own one grown`);
  check(Buffer.from(after.bin.subarray(0, before.bin.length)).equals(Buffer.from(before.bin)), `${label}: the model's binary data is unchanged`);
  return after.json;
}

try {
  const animate = (...args) => execFileSync(vocalip, ['animate', audio, '--text-file', textFile, '--quiet', ...args]);
  animate('-o', join(work, 'line.json'));
  const plain = join(work, '頭.glb');
  plainJapaneseVariant(plain);
  animate('--apply-to', head, '-o', join(work, '話す頭.vrm'));
  animate('--apply-to', plain, '-o', join(work, '話す頭.glb'));
  const animation = JSON.parse(readFileSync(join(work, 'line.json'), 'utf8'));
  const times = animation.weights.a.map((_, k) => k / animation.fps);
  const vowel = vowelTimes(animation)[0], pause = pauseTime(animation);

  const models = [
    { label: 'VRM head', model: head, file: '話す頭.vrm', names: ['aa', 'ih', 'ou', 'ee', 'oh'] },
    { label: 'plain glTF', model: plain, file: '話す頭.glb', names: ['あ', 'い', 'う', 'え', 'お'] },
  ];
  for (const entry of models) {
    const json = checkModelKept(entry.model, join(work, entry.file), entry.label);
    const clip = json.animations.at(-1);
    check(clip.name === 'vocalip' && clip.channels.every((c) => c.target.path === 'weights'), `${entry.label}: a weights animation "vocalip"`);
    const mouthNode = json.nodes.findIndex((n) => n.name === 'Mouth');
    check(JSON.stringify(clip.channels.map((c) => c.target.node)) === JSON.stringify([mouthNode]),
      `${entry.label}: one channel, on the Mouth node ${mouthNode} (got ${clip.channels.map((c) => c.target.node)})`);
  }

  await withPage(Object.fromEntries(models.map((m) => [m.file, join(work, m.file)])), async (page) => {
    for (const entry of models) {
      const result = await page.evaluate(async ({ file, times, names, isVrm }) => {
        const THREE = await import('three');
        const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
        const plainGltf = await new GLTFLoader().loadAsync(`/files/${file}`);
        const clip = plainGltf.animations.find((a) => a.name === 'vocalip');
        const meshes = [];
        plainGltf.scene.traverse((o) => { if (o.isMesh && o.morphTargetInfluences?.length) meshes.push(o); });
        const mixer = new THREE.AnimationMixer(plainGltf.scene);
        const action = mixer.clipAction(clip);
        action.setLoop(THREE.LoopOnce);
        action.clampWhenFinished = true;
        action.play();
        const samples = times.map((t) => {
          mixer.setTime(t);
          return meshes.map((mesh) => names.map((name) => mesh.morphTargetInfluences[mesh.morphTargetDictionary[name]]));
        });
        let vrmExpressions = null;
        if (isVrm) {  // still a VRM: three-vrm finds its expressions
          const { VRMLoaderPlugin } = await import('@pixiv/three-vrm');
          const loader = new GLTFLoader();
          loader.register((parser) => new VRMLoaderPlugin(parser));
          vrmExpressions = Object.keys((await loader.loadAsync(`/files/${file}`)).userData.vrm.expressionManager.expressionMap);
        }
        return {
          clips: plainGltf.animations.map((a) => a.name),
          duration: clip?.duration,
          tracks: clip?.tracks.map((t) => t.name),
          meshNames: meshes.map((m) => m.parent?.name ?? m.name),
          samples,
          vrmExpressions,
        };
      }, { file: entry.file, times, names: entry.names, isVrm: entry.file.endsWith('.vrm') });

      const label = entry.label;
      check(result.clips.includes('vocalip'), `${label}: three.js finds the animation (clips: ${result.clips})`);
      check(Math.abs(result.duration - animation.duration) < 1e-4, `${label}: the clip lasts the audio's ${animation.duration}s (${result.duration})`);
      check(result.tracks.length === 2 && result.tracks.every((t) => t.endsWith('.morphTargetInfluences')),
        `${label}: morph tracks for the mouth's two primitives only (got ${result.tracks})`);
      check(result.meshNames.every((n) => n === 'Mouth'), `${label}: only the mouth has morphs (${result.meshNames})`);
      let worst = 0;
      result.samples.forEach((meshes, k) => {
        for (const influences of meshes)
          targets.forEach((target, n) => { worst = Math.max(worst, Math.abs(influences[n] - jsonWeightAt(animation, target, times[k]))); });
      });
      check(worst <= tolerance, `${label}: morph influences within ${tolerance} of the JSON weights at ${times.length} frames (worst ${worst})`);
      const frame = (t) => Math.round(t * animation.fps);
      check(Math.max(...result.samples[frame(vowel)][0]) > 0.5, `${label}: the vowel frame at ${vowel}s opens the mouth`);
      check(Math.max(...result.samples[frame(pause)][0]) < 0.05, `${label}: the pause at ${pause}s closes the mouth`);
      if (result.vrmExpressions)
        check(JSON.stringify(result.vrmExpressions) === JSON.stringify(['aa', 'ih', 'ou', 'ee', 'oh']), `${label}: still a VRM with its expressions (${result.vrmExpressions})`);
      console.log(`${label}: ${readFileSync(join(work, entry.file)).length} bytes (model ${readFileSync(entry.model).length}), worst difference ${worst.toFixed(5)}`);
    }
    check(page.problems.length === 0, `no errors or warnings in the page: ${page.problems.join(' | ')}`);
  });
} finally {
  rmSync(work, { recursive: true, force: true });
}
finish('gltf_apply_test');
