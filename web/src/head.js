// The models the viewer animates, behind one small interface:
//   { object, frame: {center, height}, setWeights({a,i,u,e,o}), applied() -> {a,i,u,e,o}, update(dt) }
// builtInHead() draws a stylised head in three.js whose mouth has one morph target per vowel; vrmModel()
// drives a VRM's expressions aa ih ou ee oh. applied() reads back what the model shows (morph influences,
// expression values), so that a test checks the model and not only the numbers given to it.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { VRMLoaderPlugin, VRMUtils } from '@pixiv/three-vrm';
import { VOWELS, PRESETS } from './animation.js';

// The head is the ellipsoid x²/HX² + y²/HY² + z²/HZ² = 1; the mouth lies on its front at height MOUTH_Y.
const HX = 0.8, HY = 1.0, HZ = 0.82;
const MOUTH_Y = -0.46;
const SEGMENTS = 48;
const RINGS = 6;
const LIP = 0.045;  // lip thickness around the opening
// Mouth openings (half width, half height, forward protrusion): closed at rest, then one per vowel.
const CLOSED = { w: 0.26, h: 0.008, p: 0 };
const SHAPES = {
  a: { w: 0.27, h: 0.2, p: 0 },
  i: { w: 0.34, h: 0.06, p: 0 },
  u: { w: 0.13, h: 0.08, p: 0.06 },
  e: { w: 0.31, h: 0.12, p: 0 },
  o: { w: 0.18, h: 0.16, p: 0.04 },
};

function surfaceZ(x, y) {
  return HZ * Math.sqrt(Math.max(0, 1 - (x * x) / (HX * HX) - (y * y) / (HY * HY)));
}

// Positions of the mouth for one opening: a dark inner disc (a centre and RINGS rings, each on the curved
// face, so that no skin shows through it) and the lip ring around it.
function mouthPositions({ w, h, p }) {
  const out = [];
  const push = (x, y, lift) => out.push(x, MOUTH_Y + y, surfaceZ(x, MOUTH_Y + y) + lift);
  const centreLift = 0.004 - 0.05 * p;  // the inside of the mouth sits back, more so when the lips push forward
  push(0, 0, centreLift);
  for (let r = 1; r <= RINGS; r++)
    for (let s = 0; s < SEGMENTS; s++) {
      const a = (2 * Math.PI * s) / SEGMENTS, f = r / RINGS;
      push(f * w * Math.cos(a), f * h * Math.sin(a), centreLift + f * (0.006 + p - centreLift));
    }
  for (let s = 0; s < SEGMENTS; s++) {
    const a = (2 * Math.PI * s) / SEGMENTS;
    push(w * Math.cos(a), h * Math.sin(a), 0.012 + p);                        // lip, inner edge
    push((w + LIP) * Math.cos(a), (h + LIP) * Math.sin(a), 0.008 + p * 0.6);  // lip, outer edge
  }
  return new THREE.Float32BufferAttribute(out, 3);
}

function mouthGeometry() {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', mouthPositions(CLOSED));
  const index = [];
  const next = (s) => (s + 1) % SEGMENTS;
  for (let s = 0; s < SEGMENTS; s++) index.push(0, 1 + s, 1 + next(s));
  for (let r = 1; r < RINGS; r++) {
    const inner = 1 + (r - 1) * SEGMENTS, outer = inner + SEGMENTS;
    for (let s = 0; s < SEGMENTS; s++)
      index.push(inner + s, outer + s, outer + next(s), inner + s, outer + next(s), inner + next(s));
  }
  const disc = index.length;
  const lips = 1 + RINGS * SEGMENTS;
  for (let s = 0; s < SEGMENTS; s++) {
    const i0 = lips + 2 * s, o0 = i0 + 1;
    const i1 = lips + 2 * next(s), o1 = i1 + 1;
    index.push(i0, o0, o1, i0, o1, i1);
  }
  geometry.setIndex(index);
  geometry.addGroup(0, disc, 0);
  geometry.addGroup(disc, index.length - disc, 1);
  geometry.morphAttributes.position = VOWELS.map((v) => mouthPositions(SHAPES[v]));
  geometry.computeVertexNormals();
  return geometry;
}

function part(geometry, color, position, scale = [1, 1, 1]) {
  const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color, roughness: 0.7 }));
  mesh.position.set(...position);
  mesh.scale.set(...scale);
  return mesh;
}

export function builtInHead() {
  const head = new THREE.Group();
  const sphere = new THREE.SphereGeometry(1, 48, 32);
  head.add(part(sphere, 0xf1c7a5, [0, 0, 0], [HX, HY, HZ]));                    // face
  const hair = part(new THREE.SphereGeometry(1, 48, 32, 0, 2 * Math.PI, 0, Math.PI * 0.42), 0x8a5a3c,
    [0, 0.06, -0.03], [HX * 1.06, HY * 1.02, HZ * 1.06]);
  hair.rotation.x = -0.35;
  head.add(hair);
  for (const side of [-1, 1]) {
    const x = 0.3 * side, y = 0.12;
    head.add(part(sphere, 0xffffff, [x, y, surfaceZ(x, y) - 0.03], [0.13, 0.09, 0.06]));   // eye white
    head.add(part(sphere, 0x2b2118, [x, y - 0.01, surfaceZ(x, y) + 0.02], [0.06, 0.065, 0.03]));  // iris
    head.add(part(new THREE.BoxGeometry(1, 1, 1), 0x6b4430, [x, 0.3, surfaceZ(x, 0.3) + 0.01], [0.22, 0.035, 0.03]));
    head.add(part(sphere, 0xe8b896, [HX * side, 0.02, 0], [0.1, 0.2, 0.1]));      // ear
  }
  head.add(part(sphere, 0xe8b28e, [0, -0.14, surfaceZ(0, -0.14)], [0.08, 0.12, 0.1]));  // nose
  head.add(part(new THREE.CylinderGeometry(0.32, 0.36, 0.8, 32), 0xf1c7a5, [0, -1.1, -0.1]));  // neck

  const mouth = new THREE.Mesh(mouthGeometry(), [
    new THREE.MeshBasicMaterial({ color: 0x2a080e }),  // unlit: the inside of the mouth is dark
    new THREE.MeshStandardMaterial({ color: 0xc4586a, roughness: 0.5 }),
  ]);
  head.add(mouth);
  return {
    kind: 'builtin',
    object: head,
    frame: { center: new THREE.Vector3(0, -0.1, 0), height: 2.5 },
    setWeights(weights) {
      VOWELS.forEach((v, n) => { mouth.morphTargetInfluences[n] = weights[v]; });
    },
    applied() {
      return Object.fromEntries(VOWELS.map((v, n) => [v, mouth.morphTargetInfluences[n]]));
    },
    update() {},
  };
}

// What the camera shows of a VRM: a model that is only a head whole, else the head above its head bone.
function headFrame(vrm) {
  vrm.scene.updateMatrixWorld(true);
  const box = new THREE.Box3().setFromObject(vrm.scene);
  const size = box.getSize(new THREE.Vector3());
  if (size.y < 0.5) return { center: box.getCenter(new THREE.Vector3()), height: size.y * 1.3 };
  const headBone = vrm.humanoid?.getNormalizedBoneNode('head');
  const center = headBone ? headBone.getWorldPosition(new THREE.Vector3()) : new THREE.Vector3(0, box.max.y - 0.15, 0);
  center.y += 0.08;  // a head bone sits at the neck; the face is above it
  return { center, height: 0.4 };
}

export async function vrmModel(buffer, name = 'model.vrm') {
  const loader = new GLTFLoader();
  loader.register((parser) => new VRMLoaderPlugin(parser));
  let gltf;
  try {
    gltf = await loader.parseAsync(buffer, '');
  } catch (e) {
    throw new Error(`${name}: not a readable VRM or glTF (${e.message})`);
  }
  const vrm = gltf.userData.vrm;
  if (!vrm) throw new Error(`${name}: not a VRM (no VRMC_vrm or VRM extension); give a VRM 0.x or 1.0 model`);
  if (!vrm.expressionManager) throw new Error(`${name}: the model has no expressions, so its mouth cannot move`);
  const missing = VOWELS.map((v) => PRESETS[v]).filter((p) => !vrm.expressionManager.getExpression(p));
  if (missing.length === VOWELS.length)
    throw new Error(`${name}: the model has none of the expressions aa ih ou ee oh`);
  VRMUtils.rotateVRM0(vrm);
  return {
    kind: 'vrm',
    object: vrm.scene,
    frame: headFrame(vrm),
    missing,
    setWeights(weights) {
      for (const v of VOWELS) if (!missing.includes(PRESETS[v])) vrm.expressionManager.setValue(PRESETS[v], weights[v]);
    },
    applied() {
      return Object.fromEntries(VOWELS.map((v) => [v, vrm.expressionManager.getValue(PRESETS[v]) ?? 0]));
    },
    update(dt) {
      vrm.update(dt);
    },
  };
}
