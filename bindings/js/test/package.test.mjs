// package.test.mjs — `npm pack` in bindings/js makes a tarball that installs into an
// empty project and works from there (mien.wasm found next to mien.mjs, types shipped).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { JS_DIR, reference } from './helpers.mjs';

test('npm pack, npm install the tarball, import it', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mien-npm-'));
  try {
    const npm = (args, cwd) => execFileSync('npm', [...args, '--no-audit', '--no-fund', '--loglevel=error'],
      { cwd, encoding: 'utf8' });
    const packed = JSON.parse(npm(['pack', '--json', '--pack-destination', dir], JS_DIR));
    const files = packed[0].files.map((f) => f.path).sort();
    assert.deepEqual(files, ['README.md', 'index.d.ts', 'mien.mjs', 'mien.wasm', 'mien_core.mjs', 'package.json']);
    const app = path.join(dir, 'app');
    fs.mkdirSync(app);
    fs.writeFileSync(path.join(app, 'package.json'), JSON.stringify({ name: 'app', private: true, type: 'module' }));
    npm(['install', '--offline', path.join(dir, packed[0].filename)], app);
    fs.writeFileSync(path.join(app, 'main.mjs'), `
      import fs from 'node:fs';
      import Mien from 'mien';
      const mien = await Mien.load();
      const bank = mien.Bank.open(fs.readFileSync(process.argv[2]));
      const face = bank.expresser({ seed: 7 });
      const r = face.express('anger', 0.7);
      for (let i = 0; i < 30; ++i) face.update(1 / 60);
      console.log(mien.version, r.status, r.emotion, Math.max(...face.weights) > 0);
    `);
    const out = execFileSync('node', ['main.mjs', reference().bank], { cwd: app, encoding: 'utf8' });
    assert.equal(out.trim(), `${JSON.parse(fs.readFileSync(path.join(JS_DIR, 'package.json'))).version} ok anger true`);
    assert.ok(fs.existsSync(path.join(app, 'node_modules/mien/index.d.ts')));
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
