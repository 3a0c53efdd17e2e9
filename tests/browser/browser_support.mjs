// What the browser tests share: headless Chromium (Debian's, through playwright-core) on a page that imports
// three.js, three-vrm and three-vrm-animation from web/node_modules, served with the files under test by a
// tiny local HTTP server. Tests skip (exit 0 with a message) where Chromium or web/node_modules is missing.
import { existsSync, readFileSync, statSync } from 'node:fs';
import { createServer } from 'node:http';
import { dirname, extname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
export const sourceDir = resolve(here, '..', '..');
const nodeModules = join(sourceDir, 'web', 'node_modules');
const chromiumPath = '/usr/bin/chromium';

// Exits with 77, which ctest (SKIP_RETURN_CODE 77) reports as skipped, printing what is missing.
export function skipUnlessBrowserAvailable() {
  const missing = [];
  if (!existsSync(chromiumPath)) missing.push(`${chromiumPath} (apt-get install chromium)`);
  if (!existsSync(join(nodeModules, 'playwright-core')) || !existsSync(join(nodeModules, '@pixiv', 'three-vrm')))
    missing.push('web/node_modules (run npm ci in web/)');
  if (missing.length) {
    console.log(`SKIP: ${missing.join(' and ')} not found`);
    process.exit(77);
  }
}

const mimeTypes = { '.js': 'text/javascript', '.mjs': 'text/javascript', '.html': 'text/html', '.json': 'application/json' };

const page = `<!doctype html><html><head><meta charset="utf-8"><script type="importmap">
{"imports": {
  "three": "/node_modules/three/build/three.module.js",
  "three/addons/": "/node_modules/three/examples/jsm/",
  "@pixiv/three-vrm": "/node_modules/@pixiv/three-vrm/lib/three-vrm.module.js",
  "@pixiv/three-vrm-animation": "/node_modules/@pixiv/three-vrm-animation/lib/three-vrm-animation.module.js"
}}</script></head><body style="margin:0"></body></html>`;

// Serves the page at /, web/node_modules at /node_modules/, and each files[name] (an absolute path) at
// /files/<name>. Resolves to { url, close }.
function serve(files) {
  const server = createServer((request, response) => {
    const path = decodeURIComponent(new URL(request.url, 'http://localhost').pathname);
    let file = null;
    if (path === '/favicon.ico') {
      response.writeHead(204);
      response.end();
      return;
    }
    if (path === '/') {
      response.writeHead(200, { 'content-type': 'text/html' });
      response.end(page);
      return;
    }
    if (path.startsWith('/node_modules/')) {
      const candidate = resolve(nodeModules, path.slice('/node_modules/'.length));
      if (candidate.startsWith(nodeModules)) file = candidate;
    } else if (path.startsWith('/files/')) {
      file = files[path.slice('/files/'.length)] ?? null;
    }
    if (!file || !existsSync(file) || !statSync(file).isFile()) {
      response.writeHead(404);
      response.end('not found');
      return;
    }
    response.writeHead(200, { 'content-type': mimeTypes[extname(file)] ?? 'application/octet-stream' });
    response.end(readFileSync(file));
  });
  return new Promise((done) => server.listen(0, '127.0.0.1', () =>
    done({ url: `http://127.0.0.1:${server.address().port}/`, close: () => server.close() })));
}

// Runs body(page) on the page with the files served; the page's console errors and uncaught exceptions are
// collected in page.problems. Closes the browser and server whatever happens.
export async function withPage(files, body) {
  const { chromium } = await import(join(nodeModules, 'playwright-core', 'index.mjs'));
  const server = await serve(files);
  const browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    const page = await browser.newPage();
    page.problems = [];
    page.on('pageerror', (error) => page.problems.push(`page error: ${error.message}`));
    page.on('console', (message) => {
      if (message.type() === 'error' || message.type() === 'warning') page.problems.push(`console ${message.type()}: ${message.text()}`);
    });
    await page.goto(server.url);
    return await body(page);
  } finally {
    await browser.close();
    server.close();
  }
}

// A tiny assertion library: failures are collected, printed, and set the exit code.
let failures = 0;
export function check(condition, message) {
  if (!condition) {
    failures++;
    console.log(`FAIL: ${message}`);
  }
}
export function finish(name) {
  if (failures) {
    console.log(`${name}: ${failures} failure(s)`);
    process.exit(1);
  }
  console.log(`${name}: passed`);
}
