// equality.test.mjs — the same bank, seed and calls give the same weights to the last bit
// in WASM (Node) as in the native C API (bindings/tests/replay.c on the release build).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { Mien } from '../mien.mjs';
import { replay } from './replay.mjs';
import { SEQUENCE, bankBytes, native, reference } from './helpers.mjs';

test('WASM in Node plays sequence.txt bit for bit as the native C API', async () => {
  const mien = await Mien.load();
  const want = native([reference().bank, SEQUENCE]);
  const got = replay(mien, bankBytes(), fs.readFileSync(SEQUENCE, 'utf8'));
  assert.ok(want.split('\n').filter((l) => l.startsWith('weights')).length === 9, 'the reference printed weights');
  assert.ok(/weights .*3[0-9a-f]{7}/.test(want), 'some weight is not zero');
  assert.equal(got, want);
});
