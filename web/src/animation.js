// A vocalip animation as the viewer uses it: the five vowel weights at any time, its duration and its phones.
// Read from the JSON of `vocalip animate` (frame k at k / fps, linear between frames, ends held, as the
// exporters sample it) or from a VRM Animation (.vrma: expression tracks aa ih ou ee oh).
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { VRMAnimationLoaderPlugin } from '@pixiv/three-vrm-animation';

export const VOWELS = ['a', 'i', 'u', 'e', 'o'];
export const PRESETS = { a: 'aa', i: 'ih', u: 'ou', e: 'ee', o: 'oh' };

function fail(what, name) {
  throw new Error(`${name}: ${what}; give the .json that vocalip animate writes, or a .vrma`);
}

export function animationFromJson(json, name = 'animation') {
  if (typeof json !== 'object' || json === null) fail('not a JSON object', name);
  const { fps, duration, weights } = json;
  if (!(fps > 0)) fail('no positive "fps"', name);
  if (!(duration > 0)) fail('no positive "duration"', name);
  if (typeof weights !== 'object' || weights === null) fail('no "weights" object', name);
  const frames = weights.a?.length;
  for (const v of VOWELS)
    if (!Array.isArray(weights[v]) || weights[v].length !== frames || frames === 0)
      fail(`"weights.${v}" is missing or not as long as the others`, name);
  const phonemes = Array.isArray(json.phonemes) ? json.phonemes : [];
  return {
    duration,
    phonemes,
    weightsAt(t) {
      const x = Math.min(Math.max(t * fps, 0), frames - 1);
      const k = Math.floor(x);
      const f = x - k;
      const out = {};
      for (const v of VOWELS) {
        const row = weights[v];
        out[v] = k + 1 < frames ? row[k] + (row[k + 1] - row[k]) * f : row[k];
      }
      return out;
    },
  };
}

export async function animationFromVrma(buffer, name = 'animation.vrma') {
  const loader = new GLTFLoader();
  loader.register((parser) => new VRMAnimationLoaderPlugin(parser));
  let gltf;
  try {
    gltf = await loader.parseAsync(buffer, '');
  } catch (e) {
    fail(`not a readable glTF (${e.message})`, name);
  }
  const vrma = gltf.userData.vrmAnimations?.[0];
  if (!vrma) fail('no VRMC_vrm_animation in the file', name);
  const interpolants = {};
  for (const v of VOWELS) {
    const track = vrma.expressionTracks.preset.get(PRESETS[v]);
    if (track) interpolants[v] = track.createInterpolant();
  }
  if (Object.keys(interpolants).length === 0) fail('no expression tracks aa ih ou ee oh', name);
  return {
    duration: vrma.duration,
    phonemes: [],
    weightsAt(t) {
      const out = {};
      for (const v of VOWELS) out[v] = interpolants[v] ? interpolants[v].evaluate(t)[0] : 0;
      return out;
    },
  };
}

// The animation in a file or a fetched response: .vrma (glTF binary, magic "glTF") or JSON.
export async function loadAnimation(buffer, name) {
  const magic = new TextDecoder().decode(new Uint8Array(buffer, 0, Math.min(4, buffer.byteLength)));
  if (magic === 'glTF') return animationFromVrma(buffer, name);
  let json;
  try {
    json = JSON.parse(new TextDecoder().decode(buffer));
  } catch (e) {
    fail('not JSON', name);
  }
  return animationFromJson(json, name);
}
