// validate_gltf.mjs — runs the Khronos glTF validator (npm gltf-validator, installed by
// `npm ci` at the repo root) on one .gltf/.glb and prints a one-line summary plus the
// errors. Exit 0: no errors; 1: the asset has errors; 2: usage or setup problem.
// Usage: node tools/rig/validate_gltf.mjs FILE
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const file = process.argv[2];
if (!file) {
  console.error('usage: node validate_gltf.mjs FILE.glb');
  process.exit(2);
}
const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
let validator;
try {
  validator = createRequire(path.join(root, 'package.json'))('gltf-validator');
} catch (e) {
  console.error(`gltf-validator is not installed: run "npm ci" in ${root} (${e.code ?? e.message})`);
  process.exit(2);
}
const data = await readFile(file);
const dir = path.dirname(path.resolve(file));
const report = await validator.validateBytes(new Uint8Array(data), {
  uri: path.basename(file),
  maxIssues: 200,
  externalResourceFunction: (uri) =>
    readFile(path.resolve(dir, decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
});
const i = report.issues;
console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
for (const m of i.messages) {
  if (m.severity <= 1) console.log(`  [${m.severity === 0 ? 'error' : 'warning'}] ${m.code} ${m.pointer ?? ''}: ${m.message}`);
}
process.exit(i.numErrors === 0 ? 0 : 1);
