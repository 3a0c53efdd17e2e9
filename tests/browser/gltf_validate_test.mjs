// The glTF files vocalip makes, checked by the Khronos glTF Validator (npm gltf-validator): the VRM test head,
// a .vrma, and --apply-to outputs of the head and of a plain glTF, all with no validation errors and no
// warnings other than the validator not knowing the VRM extensions.
//
// node gltf_validate_test.mjs VOCALIP HEAD.vrm AUDIO TEXT_FILE
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { check, finish, sourceDir } from './browser_support.mjs';

const validatorDir = join(sourceDir, 'web', 'node_modules', 'gltf-validator');
if (!existsSync(validatorDir)) {
  console.log('SKIP: web/node_modules/gltf-validator not found (run npm ci in web/)');
  process.exit(77);
}
const validator = createRequire(import.meta.url)(validatorDir);
const [vocalip, head, audio, textFile] = process.argv.slice(2);
const work = mkdtempSync(join(tmpdir(), 'vocalip-validate-'));
// The validator does not know VRM's extensions; everything else must be clean.
const allowed = new Set(['UNSUPPORTED_EXTENSION']);
try {
  const animate = (...args) => execFileSync(vocalip, ['animate', audio, '--text-file', textFile, '--quiet', ...args]);
  animate('-o', join(work, 'line.vrma'));
  animate('--apply-to', head, '-o', join(work, 'animated.vrm'));
  animate('--fps', '60', '--apply-to', head, '-o', join(work, 'animated60.glb'));
  for (const [label, path] of [['VRM test head', head], ['.vrma', join(work, 'line.vrma')],
    ['--apply-to head', join(work, 'animated.vrm')], ['--apply-to head at 60 fps', join(work, 'animated60.glb')]]) {
    const report = await validator.validateBytes(new Uint8Array(readFileSync(path)), { maxIssues: 100 });
    const issues = report.issues.messages.filter((m) => m.severity <= 1 && !allowed.has(m.code));  // 0 error, 1 warning
    check(report.issues.numErrors === 0 && issues.length === 0,
      `${label}: no validation errors or warnings (${issues.map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`).join(' | ')})`);
    console.log(`${label}: ${readFileSync(path).length} bytes, ${report.issues.numErrors} errors, ${report.issues.numWarnings} warnings, ` +
      `${report.issues.numInfos} infos, ${report.info?.animationCount ?? 0} animations`);
  }
} finally {
  rmSync(work, { recursive: true, force: true });
}
finish('gltf_validate_test');
