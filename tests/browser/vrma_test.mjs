// The .vrma that `vocalip animate` writes, read by an independent reader: three.js's GLTFLoader with
// @pixiv/three-vrm-animation's VRMAnimationLoaderPlugin in headless Chromium, applied to the project's VRM head
// (loaded with three-vrm's VRMLoaderPlugin) through createVRMAnimationClip and an AnimationMixer. At every
// frame (and between frames) the expressions aa ih ou ee oh must equal the weights of the JSON that the same
// run writes, within the key-reduction tolerance; a vowel frame must open the mouth and a pause close it.
//
// node vrma_test.mjs VOCALIP HEAD.vrm AUDIO TEXT_FILE
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { check, finish, skipUnlessBrowserAvailable, withPage } from './browser_support.mjs';
import { jsonWeightAt, pauseTime, vowelTimes, presetOf } from './weights.mjs';

skipUnlessBrowserAvailable();
const [vocalip, head, audio, textFile] = process.argv.slice(2);
const work = mkdtempSync(join(tmpdir(), 'vocalip-vrma-'));
// Key reduction tolerance of the exporters (ExportOptions::keyframe_tolerance), plus the JSON's 4-decimal
// rounding and float32.
const tolerance = 0.01 + 0.0001 + 1e-5;
try {
  const run = (output) => execFileSync(vocalip, ['animate', audio, '--text-file', textFile, '--quiet', '-o', output]);
  run(join(work, 'line.json'));
  run(join(work, '台詞.vrma'));  // a Japanese file name
  const animation = JSON.parse(readFileSync(join(work, 'line.json'), 'utf8'));
  const frameTimes = animation.weights.a.map((_, k) => k / animation.fps);
  const times = [...frameTimes, ...frameTimes.slice(0, -1).map((t) => t + 0.5 / animation.fps), animation.duration];

  await withPage({ 'line.vrma': join(work, '台詞.vrma'), 'head.vrm': head }, async (page) => {
    const result = await page.evaluate(async (times) => {
      const THREE = await import('three');
      const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
      const { VRMLoaderPlugin } = await import('@pixiv/three-vrm');
      const { VRMAnimationLoaderPlugin, createVRMAnimationClip } = await import('@pixiv/three-vrm-animation');
      const loader = new GLTFLoader();
      loader.register((parser) => new VRMLoaderPlugin(parser));
      loader.register((parser) => new VRMAnimationLoaderPlugin(parser));
      const vrm = (await loader.loadAsync('/files/head.vrm')).userData.vrm;
      const animations = (await loader.loadAsync('/files/line.vrma')).userData.vrmAnimations;
      const clip = createVRMAnimationClip(animations[0], vrm);
      const mixer = new THREE.AnimationMixer(vrm.scene);
      const action = mixer.clipAction(clip);
      action.setLoop(THREE.LoopOnce);
      action.clampWhenFinished = true;
      action.play();
      const mouth = [];
      vrm.scene.traverse((object) => { if (object.isMesh && object.morphTargetInfluences && object.morphTargetInfluences.length) mouth.push(object); });
      const presets = ['aa', 'ih', 'ou', 'ee', 'oh'];
      const samples = times.map((t) => {
        mixer.setTime(t);
        vrm.update(0);  // expressions -> morph target influences
        return {
          t,
          expressions: Object.fromEntries(presets.map((p) => [p, vrm.expressionManager.getValue(p)])),
          // the head binds expression k to morph k of the Mouth mesh at weight 1
          morphs: mouth.map((mesh) => presets.map((p) => mesh.morphTargetInfluences[mesh.morphTargetDictionary[p]])),
        };
      });
      return {
        count: animations.length,
        duration: clip.duration,
        tracks: clip.tracks.map((track) => track.name),
        presetTracks: [...animations[0].expressionTracks.preset.keys()],
        keyCounts: [...animations[0].expressionTracks.preset.values()].map((track) => track.times.length),
        mouthMeshes: mouth.length,
        samples,
      };
    }, times);

    check(result.count === 1, `one VRM animation in the .vrma (got ${result.count})`);
    check(Math.abs(result.duration - animation.duration) < 1e-4, `clip duration ${result.duration} = audio duration ${animation.duration}`);
    check(JSON.stringify(result.presetTracks.sort()) === JSON.stringify(['aa', 'ee', 'ih', 'oh', 'ou']),
      `expression tracks for aa ih ou ee oh (got ${result.presetTracks})`);
    check(result.tracks.length === 5, `the clip drives five expressions of the head (got ${result.tracks})`);
    check(result.mouthMeshes === 2, `the head's mouth has two primitives with morphs (got ${result.mouthMeshes})`);
    const frames = animation.weights.a.length;
    check(result.keyCounts.every((n) => n >= 2 && n < frames), `keys reduced, each track 2..${frames - 1} keys (got ${result.keyCounts})`);
    let worst = 0;
    for (const sample of result.samples) {
      for (const target of ['a', 'i', 'u', 'e', 'o']) {
        const expected = jsonWeightAt(animation, target, sample.t);
        const got = sample.expressions[presetOf[target]];
        worst = Math.max(worst, Math.abs(got - expected));
        const morph = sample.morphs.map((m) => m[Object.keys(presetOf).indexOf(target)]);
        check(morph.every((v) => Math.abs(v - got) < 1e-6), `at ${sample.t}s the mouth's ${target} morph ${morph} follows its expression ${got}`);
      }
    }
    check(worst <= tolerance, `expressions within ${tolerance} of the JSON weights at ${result.samples.length} times (worst ${worst})`);
    const at = (t) => result.samples.find((s) => Math.abs(s.t - t) < 1e-9);
    const vowel = vowelTimes(animation)[0];
    check(vowel !== undefined && Math.max(...Object.values(at(vowel).expressions)) > 0.5,
      `a vowel frame (${vowel}s) opens the mouth: ${vowel !== undefined && JSON.stringify(at(vowel).expressions)}`);
    const pause = pauseTime(animation);
    check(pause !== undefined, 'the line has a pause between its words');
    if (pause !== undefined)
      check(Math.max(...Object.values(at(pause).expressions)) < 0.05,
        `the pause at ${pause}s closes the mouth: ${JSON.stringify(at(pause).expressions)}`);
    check(page.problems.length === 0, `no errors or warnings in the page: ${page.problems.join(' | ')}`);
    console.log(`vrma: ${readFileSync(join(work, '台詞.vrma')).length} bytes, keys per track ${result.keyCounts} of ${frames} frames, worst difference ${worst.toFixed(5)}`);
  });
} finally {
  rmSync(work, { recursive: true, force: true });
}
finish('vrma_test');
