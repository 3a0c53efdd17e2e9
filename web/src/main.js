// The viewer page: a model (built-in head or a VRM), an audio file and a vocalip animation, played in sync.
// The mouth follows the audio's currentTime (not a timer), so what is seen is what is heard at that moment.
// Inputs: ?model=URL&audio=URL&animation=URL (what `vocalip view` opens), a file picker, or drop.
// window.vocalipViewer is the hook for automation and tests (see the bottom of this file).
import * as THREE from 'three';
import { loadAnimation, VOWELS } from './animation.js';
import { builtInHead, vrmModel } from './head.js';
import { WeightPlot } from './plot.js';

const faceCanvas = document.getElementById('face');
const audio = document.getElementById('audio');
const playButton = document.getElementById('play');
const statusLine = document.getElementById('status');
const timeLabel = document.getElementById('time');

const renderer = new THREE.WebGLRenderer({ canvas: faceCanvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x2b2f38);
scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.6));
const light = new THREE.DirectionalLight(0xffffff, 1.8);
light.position.set(1, 2, 4);
scene.add(light);
const camera = new THREE.PerspectiveCamera(30, faceCanvas.width / faceCanvas.height, 0.01, 100);
const plot = new WeightPlot(document.getElementById('plot'));

let model = null;
let animation = null;
let hasAudio = false;
let dirty = true;  // something was loaded since the last frame
// Without audio the animation runs on a clock of its own.
const silentClock = { start: 0, offset: 0, running: false };

function currentTime() {
  if (hasAudio) return audio.currentTime;
  if (!silentClock.running) return silentClock.offset;
  return silentClock.offset + (performance.now() - silentClock.start) / 1000;
}

// The VRM expressions the animation needs and the model lacks: those mouth shapes cannot show.
function modelNote() {
  return model?.missing?.length ? ` (the model has no expression ${model.missing.join(', ')})` : '';
}

function showStatus(text, isError = false) {
  statusLine.textContent = text;
  statusLine.classList.toggle('error', isError);
}

function setModel(next) {
  if (model) scene.remove(model.object);
  model = next;
  scene.add(model.object);
  const { center, height } = model.frame;
  camera.position.set(center.x, center.y, center.z + height / 2 / Math.tan(THREE.MathUtils.degToRad(15)));
  camera.lookAt(center);
  dirty = true;
}

function setAnimation(next) {
  animation = next;
  plot.setAnimation(animation);
  playButton.disabled = false;
  dirty = true;
}

const ZERO = Object.fromEntries(VOWELS.map((v) => [v, 0]));
let lastFrame = performance.now();
let shown = { time: 0, weights: ZERO, applied: ZERO };  // what the last rendered frame showed

function renderFrame() {
  const now = performance.now();
  const t = currentTime();
  const weights = animation ? animation.weightsAt(t) : ZERO;
  model.setWeights(weights);
  model.update((now - lastFrame) / 1000);
  shown = { time: t, weights, applied: model.applied() };
  lastFrame = now;
  renderer.render(scene, camera);
  plot.draw(t);
  timeLabel.textContent = `${t.toFixed(2)} s`;
  if (!hasAudio && silentClock.running && animation && t >= animation.duration) pause();
}

// Draws a frame when the time moved or something was loaded: a paused viewer costs nothing.
function loop() {
  if (dirty || currentTime() !== shown.time) renderFrame();
  dirty = false;
  requestAnimationFrame(loop);
}

async function play() {
  if (hasAudio) await audio.play();
  else if (!silentClock.running) {
    if (animation && silentClock.offset >= animation.duration) silentClock.offset = 0;
    silentClock.start = performance.now();
    silentClock.running = true;
  }
  playButton.textContent = 'Pause';
}

function pause() {
  if (hasAudio) audio.pause();
  else if (silentClock.running) {
    silentClock.offset = currentTime();
    silentClock.running = false;
  }
  playButton.textContent = 'Play';
}

async function seek(t) {
  if (hasAudio) {
    const seeked = new Promise((resolve) => audio.addEventListener('seeked', resolve, { once: true }));
    audio.currentTime = t;
    await seeked;
  } else {
    silentClock.offset = t;
    silentClock.start = performance.now();
  }
  renderFrame();
  return shown;
}

async function loadAudio(url) {
  hasAudio = true;
  const ready = new Promise((resolve, reject) => {
    audio.addEventListener('loadedmetadata', resolve, { once: true });
    audio.addEventListener('error', () => reject(new Error(`cannot play the audio ${url}`)), { once: true });
  });
  audio.src = url;
  await ready;
}

// A file or URL, by its name: a model (.vrm .glb), an animation (.json .vrma) or audio (anything else).
function kindOf(name) {
  const ext = name.toLowerCase().split(/[?#]/)[0].split('.').pop();
  if (ext === 'vrm' || ext === 'glb') return 'model';
  if (ext === 'json' || ext === 'vrma') return 'animation';
  return 'audio';
}

async function load(kind, name, bytes, url) {
  if (kind === 'model') setModel(await vrmModel(await bytes(), name));
  else if (kind === 'animation') setAnimation(await loadAnimation(await bytes(), name));
  else await loadAudio(url);
}

async function fetchBytes(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`cannot load ${url}: HTTP ${response.status}`);
  return response.arrayBuffer();
}

async function loadFiles(files) {
  try {
    pause();
    for (const file of files) await load(kindOf(file.name), file.name, () => file.arrayBuffer(), URL.createObjectURL(file));
    renderFrame();
    showStatus(`Loaded ${[...files].map((f) => f.name).join(', ')}${modelNote()}`);
  } catch (e) {
    showStatus(e.message, true);
  }
}

async function loadFromUrl() {
  const params = new URLSearchParams(location.search);
  setModel(builtInHead());
  for (const kind of ['model', 'animation', 'audio']) {
    const url = params.get(kind);
    if (url) await load(kind, url, () => fetchBytes(url), url);
  }
  requestAnimationFrame(loop);
  showStatus(`${animation ? `${animation.duration.toFixed(2)} s; press Play or click the curves to seek` : statusLine.textContent}${modelNote()}`);
}

playButton.addEventListener('click', () => ((hasAudio ? audio.paused : !silentClock.running) ? play() : pause()));
audio.addEventListener('ended', () => { playButton.textContent = 'Play'; });
document.getElementById('files').addEventListener('change', (e) => loadFiles(e.target.files));
document.addEventListener('dragover', (e) => e.preventDefault());
document.addEventListener('drop', (e) => {
  e.preventDefault();
  loadFiles(e.dataTransfer.files);
});
plot.canvas.addEventListener('click', (e) => {
  if (animation) seek(Math.max(0, plot.time(e.offsetX)));
});

const ready = loadFromUrl().catch((e) => {
  showStatus(e.message, true);
  throw e;
});

// For automation: await ready, then seek(t) -> the frame shown at t; shown() is the last rendered frame,
// {time, weights, applied}: the clock's time, the animation's weights at it and what the model shows
// (morph influences or VRM expression values), each {a,i,u,e,o}. weightsAt(t): the animation's weights.
window.vocalipViewer = {
  ready,
  seek,
  play,
  pause,
  weightsAt: (t) => (animation ? animation.weightsAt(t) : ZERO),
  shown: () => shown,
  state: () => ({ time: currentTime(), paused: hasAudio ? audio.paused : !silentClock.running,
    model: model?.kind, duration: animation?.duration ?? 0, hasAudio }),
};
