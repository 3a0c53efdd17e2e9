// End-to-end test of the web viewer: `vocalip view` on the bundled example (hello.wav + hello.txt) serves the
// page, headless Chromium (Debian's, through playwright-core) opens the URL it prints, plays and seeks.
// At a vowel frame and at a pause it checks what the model shows (morph influences, VRM expression values)
// against the JSON weights served to it, interpolated here independently, and measures the dark mouth area
// in screenshots of the face: open at the vowel, closed at the pause. The same checks run on the project's
// VRM head (examples/vocalip-head.vrm, its expressions) and on the .vrma of the same animation without audio.
//   node viewer_e2e.mjs VOCALIP_BINARY BUILD_DIR      (exit 77 = skipped: no Chromium or web/node_modules)
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const sourceDir = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const nodeModules = join(sourceDir, 'web', 'node_modules');
const chromiumPath = '/usr/bin/chromium';
const [vocalip, buildDir] = process.argv.slice(2);
const VOWELS = ['a', 'i', 'u', 'e', 'o'];

if (!existsSync(chromiumPath) || !existsSync(join(nodeModules, 'playwright-core'))) {
  console.log(`SKIP: ${existsSync(chromiumPath) ? 'web/node_modules (npm ci in web/)' : chromiumPath} not found`);
  process.exit(77);
}
const { chromium } = await import(join(nodeModules, 'playwright-core', 'index.mjs'));

let failures = 0;
function check(condition, message) {
  if (!condition) {
    failures++;
    console.log(`FAIL: ${message}`);
  }
}

// Starts `vocalip view` and resolves to { url, stop } once it prints its URL.
function startViewer(args) {
  const child = spawn(vocalip, ['view', ...args, '--port', '0', '--no-open', '-q'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let stderr = '';
  child.stderr.on('data', (d) => { stderr += d; });
  const exited = new Promise((done) => child.on('exit', (code, signal) => done({ code, signal })));
  const url = new Promise((done, fail) => {
    let stdout = '';
    child.stdout.on('data', (d) => {
      stdout += d;
      if (stdout.includes('\n')) done(stdout.split('\n')[0]);
    });
    exited.then(({ code }) => fail(new Error(`vocalip view exited (${code}) before printing a URL: ${stderr}`)));
    setTimeout(() => fail(new Error('vocalip view printed no URL within 60 s')), 60000);
  });
  return url.then((u) => ({ url: u, stop: () => { child.kill('SIGTERM'); return exited; } }));
}

// The JSON weights at time t, as the exporters define them: frame k at k / fps, linear between, ends held.
function jsonWeightsAt(json, t) {
  const frames = json.weights.a.length;
  const x = Math.min(Math.max(t * json.fps, 0), frames - 1);
  const k = Math.floor(x);
  const f = x - k;
  return Object.fromEntries(VOWELS.map((v) => {
    const row = json.weights[v];
    return [v, k + 1 < frames ? row[k] * (1 - f) + row[k + 1] * f : row[k]];
  }));
}

// A vowel frame (the most open a) and a pause frame (inside a pause after the first speech, all weights ~0).
function chooseFrames(json) {
  const frames = json.weights.a.length;
  let vowel = 0;
  for (let k = 1; k < frames; k++) if (json.weights.a[k] > json.weights.a[vowel]) vowel = k;
  let pause = -1;
  let quietest = Infinity;
  for (const p of json.phonemes.filter((p) => p.group === 'sil' && p.start > 0))
    for (let k = Math.ceil(p.start * json.fps); k <= p.end * json.fps && k < frames; k++) {
      const loudest = Math.max(...VOWELS.map((v) => json.weights[v][k]));
      if (loudest < quietest) [pause, quietest] = [k, loudest];
    }
  return { vowel: vowel / json.fps, pause: pause / json.fps, vowelWeight: json.weights.a[vowel], pauseWeight: quietest };
}

// Pixels of the inside of an open mouth where a face has its mouth (the middle of the lower half of the
// picture, above the neck): dark (luminance < 80) and red (r > 1.4 g), which skin, lit lips, hair, eyes,
// shadows on the skin and the background are not.
async function darkMouthArea(page, png) {
  return page.evaluate(async (base64) => {
    const image = new Image();
    image.src = `data:image/png;base64,${base64}`;
    await image.decode();
    const canvas = document.createElement('canvas');
    canvas.width = image.width;
    canvas.height = image.height;
    const g = canvas.getContext('2d');
    g.drawImage(image, 0, 0);
    const x0 = Math.round(image.width * 0.3), y0 = Math.round(image.height * 0.55);
    const { data } = g.getImageData(x0, y0, Math.round(image.width * 0.4), Math.round(image.height * 0.25));
    let dark = 0;
    for (let i = 0; i < data.length; i += 4)
      if (0.299 * data[i] + 0.587 * data[i + 1] + 0.114 * data[i + 2] < 80 && data[i] > 1.4 * data[i + 1]) dark++;
    return dark;
  }, png.toString('base64'));
}

function near(a, b, tolerance, what) {
  for (const v of VOWELS)
    check(Math.abs(a[v] - b[v]) <= tolerance, `${what}: ${v} shows ${a[v]}, the JSON says ${b[v]}`);
}

// Playing: the frames shown follow the clock (the audio element's time, or the page's own clock without
// audio), and what the model shows is the JSON at the time of the frame.
async function checkPlaying(page, json, label, tolerance) {
  await page.evaluate(() => window.vocalipViewer.play());
  const started = await page.evaluate(() => window.vocalipViewer.shown());
  await page.waitForTimeout(1200);
  const { later, clock } = await page.evaluate(() => ({
    later: window.vocalipViewer.shown(),
    clock: document.getElementById('audio').src ? document.getElementById('audio').currentTime : window.vocalipViewer.state().time,
  }));
  await page.evaluate(() => window.vocalipViewer.pause());
  check(later.time - started.time > 0.5 && later.time - started.time < 2.5,
    `${label}: playing advanced the clock by ${later.time - started.time} s in 1.2 s`);
  // The last frame shown is at most a few (slow, on a loaded machine) frame intervals behind the clock.
  check(clock - later.time >= 0 && clock - later.time < 0.5,
    `${label}: the shown frame (${later.time} s) follows the clock (${clock} s)`);
  near(later.applied, jsonWeightsAt(json, later.time), tolerance, `${label} playing at ${later.time.toFixed(3)} s`);
}

// Files given in the page's file picker replace what it shows: the VRM head and the JSON (and the audio).
async function checkFilePicker(page, json, frames) {
  const jsonFile = join(shotsDir, 'hello.json');
  writeFileSync(jsonFile, JSON.stringify(json));
  const files = [jsonFile, wav];
  if (existsSync(vrm)) files.push(vrm);
  await page.locator('#files').setInputFiles(files);
  await page.waitForFunction(() => /^Loaded|error/.test(document.getElementById('status').textContent + document.getElementById('status').className));
  const status = await page.evaluate(() => document.getElementById('status').textContent);
  check(status.startsWith('Loaded hello.json, hello.wav'), `file picker: ${status}`);
  const state = await page.evaluate(() => window.vocalipViewer.state());
  check(state.hasAudio && state.model === (existsSync(vrm) ? 'vrm' : 'builtin'), `file picker: ${JSON.stringify(state)}`);
  const shown = await page.evaluate((t) => window.vocalipViewer.seek(t), frames.vowel);
  near(shown.applied, jsonWeightsAt(json, shown.time), 1e-3, `file picker: vowel frame at ${frames.vowel.toFixed(3)} s`);
}

// The page at url shows the JSON's weights (within tolerance) on the model of kind expectedModel, playing
// and at the two frames; then more(page), if given.
async function checkViewer(browser, url, json, frames, { label, expectedModel, tolerance, hasAudio, more }) {
  const page = await browser.newPage({ viewport: { width: 700, height: 800 } });
  const problems = [];
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  await page.goto(url);
  await page.evaluate(() => window.vocalipViewer.ready);
  const state = await page.evaluate(() => window.vocalipViewer.state());
  check(state.model === expectedModel, `${label}: the page shows model ${state.model}`);
  check(state.hasAudio === hasAudio && Math.abs(state.duration - json.duration) < 1e-3, `${label}: audio and animation loaded (${JSON.stringify(state)})`);
  check(await page.evaluate(() => document.getElementById('plot').getContext('2d').getImageData(0, 0, 640, 200).data.some((x, i) => i % 4 === 0 && x > 200)),
    `${label}: the weight plot is drawn`);
  await checkPlaying(page, json, label, tolerance);

  const face = page.locator('#face');
  const result = {};
  for (const [name, t] of [['vowel', frames.vowel], ['pause', frames.pause]]) {
    const shown = await page.evaluate((t) => window.vocalipViewer.seek(t), t);
    check(Math.abs(shown.time - t) < 1e-3, `${label}: seeking to ${t} showed ${shown.time}`);
    near(shown.applied, jsonWeightsAt(json, shown.time), tolerance, `${label} ${name} frame at ${t.toFixed(3)} s`);
    const png = await face.screenshot({ path: join(shotsDir, `${label}-${name}.png`) });
    result[name] = { applied: shown.applied, dark: await darkMouthArea(page, png) };
  }
  check(result.vowel.applied.a > 0.3, `${label}: the vowel frame shows a = ${result.vowel.applied.a}`);
  check(Math.max(...VOWELS.map((v) => result.pause.applied[v])) < 0.02, `${label}: the pause frame shows ${JSON.stringify(result.pause.applied)}`);
  check(result.vowel.dark > 4 * result.pause.dark + 300,
    `${label}: dark mouth area ${result.vowel.dark} px at the vowel vs ${result.pause.dark} px at the pause`);
  if (more) await more(page);
  check(problems.length === 0, `${label}: page problems: ${problems.join('; ')}`);
  console.log(`${label}: vowel at ${frames.vowel.toFixed(3)} s (a ${result.vowel.applied.a.toFixed(3)}): ` +
    `${result.vowel.dark} dark px; pause at ${frames.pause.toFixed(3)} s: ${result.pause.dark} dark px`);
  await page.close();
}

const shotsDir = join(buildDir, 'viewer_e2e');  // the screenshots, kept for a look when a check fails
mkdirSync(shotsDir, { recursive: true });
const wav = join(buildDir, 'examples', 'hello.wav');
const vrm = join(buildDir, 'examples', 'vocalip-head.vrm');
const args = [wav, '--text-file', join(sourceDir, 'examples', 'hello.txt')];
if (existsSync(vrm)) args.push('--model-vrm', vrm);
const viewer = await startViewer(args);
const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--autoplay-policy=no-user-gesture-required'],
});
try {
  const url = new URL(viewer.url);
  check(url.hostname === '127.0.0.1', `vocalip view serves on ${url.hostname}`);
  const json = await (await fetch(new URL(url.searchParams.get('animation'), url))).json();
  const served = Buffer.from(await (await fetch(new URL(url.searchParams.get('audio'), url))).arrayBuffer());
  check(served.equals(readFileSync(wav)), 'the served audio is the given file');
  const frames = chooseFrames(json);
  check(frames.vowelWeight > 0.3 && frames.pause > 0 && frames.pauseWeight < 0.01,
    `the example has an open vowel and a closed pause (${JSON.stringify(frames)})`);

  const builtIn = new URL(url);
  builtIn.searchParams.delete('model');
  await checkViewer(browser, builtIn.href, json, frames, { label: 'builtin', expectedModel: 'builtin', tolerance: 1e-3, hasAudio: true });
  if (url.searchParams.has('model'))
    await checkViewer(browser, url.href, json, frames, { label: 'vrm', expectedModel: 'vrm', tolerance: 1e-3, hasAudio: true });
  else console.log(`no ${vrm}: the VRM head was not checked`);

  // The same animation as a VRM Animation from vocalip animate, given to vocalip view without the audio (the
  // page runs on its own clock): within the keyframe reduction's tolerance (0.01) of the JSON.
  const vrma = join(shotsDir, 'hello.vrma');
  const animate = spawnSync(vocalip, ['animate', ...args.slice(0, 3), '-q', '-o', vrma], { encoding: 'utf8' });
  check(animate.status === 0, `vocalip animate -o hello.vrma: ${animate.stderr}`);
  const vrmaViewer = await startViewer(['--animation', vrma]);
  try {
    check(new URL(vrmaViewer.url).searchParams.get('animation') === 'animation.vrma', `the .vrma is served: ${vrmaViewer.url}`);
    await checkViewer(browser, vrmaViewer.url, json, frames, { label: 'vrma', expectedModel: 'builtin', tolerance: 0.011, hasAudio: false,
      more: (page) => checkFilePicker(page, json, frames) });
  } finally {
    await vrmaViewer.stop();
  }
} finally {
  await browser.close();
  const { code, signal } = await viewer.stop();
  check(code === 0, `vocalip view exits 0 on SIGTERM (code ${code}, signal ${signal})`);
}
if (failures) {
  console.log(`viewer_e2e: ${failures} failure(s)`);
  process.exit(1);
}
console.log('viewer_e2e: passed');
