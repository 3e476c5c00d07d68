// hostile.test.mjs — blobs that are not good banks are refused by the WASM build with
// the native C API's status and one-line message, and never crash the module.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { Mien } from '../mien.mjs';
import { bankBytes, native } from './helpers.mjs';

// Each hostile blob made from the good bank: name -> bytes.
function hostile(good) {
  const g = new Uint8Array(good);
  const flip = (at) => { const b = g.slice(); b[at] ^= 0x10; return b; };
  const u32 = (b, at, v) => new DataView(b.buffer).setUint32(at, v, true);
  const grown = g.slice(); u32(grown, 0, 0x7fffffff);
  const lying = new Uint8Array(g.length + 64); lying.set(g);
  const foreign = g.slice(); foreign.set([0x4e, 0x4f, 0x50, 0x45], 4);
  return {
    'empty.bin': new Uint8Array(0),
    'four-bytes.bin': g.slice(0, 4),
    'truncated.bin': g.slice(0, g.length >> 1),
    'foreign.bin': foreign,
    'flipped-middle.bin': flip(g.length >> 1),
    'flipped-late.bin': flip(g.length - 9),
    'root-offset.bin': grown,
    'trailing-bytes.bin': lying,
    'png.bin': new Uint8Array([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13]),
    'good.bin': g,
  };
}

test('hostile blobs: the same refusals, word for word, as the native C API', async () => {
  const mien = await Mien.load();
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mien-hostile-'));
  try {
    const blobs = hostile(bankBytes());
    const files = Object.entries(blobs).map(([name, bytes]) => {
      const f = path.join(dir, name);
      fs.writeFileSync(f, bytes);
      return f;
    });
    const want = native(['--open', ...files]);
    const got = Object.entries(blobs).map(([name, bytes]) => {
      try {
        mien.Bank.open(bytes).close();
        return `${name}: ok\n`;
      } catch (e) {
        assert.ok(e instanceof Error);
        assert.doesNotMatch(e.message, /\n/, 'one line');
        return `${name}: refused: ${e.code}: ${e.message}\n`;
      }
    }).join('');
    assert.equal(got, want);
    const refused = want.split('\n').filter((l) => l.includes(': refused: '));
    // All but the good bank and the good bank with bytes after its declared end.
    assert.equal(refused.length, Object.keys(blobs).length - 2, want);
    assert.match(want, /^good\.bin: ok$/m);
    // Several kinds of fault, each named.
    assert.ok(new Set(refused.map((l) => l.split(': ')[2])).size >= 3, want);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
