// chromium.test.mjs — the package in Debian's Chromium (playwright-core, as the studio's
// browser tests drive it): mien.mjs fetches mien.wasm itself, plays sequence.txt
// bit for bit as the native C API, and refuses a damaged bank with the native message.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { launchBrowser } from '../../../tests/studio/browser/harness.mjs';
import { SEQUENCE, native, reference, serve } from './helpers.mjs';

test('WASM in Chromium plays sequence.txt bit for bit as the native C API', { timeout: 600_000 }, async () => {
  const server = await serve(undefined, { '/reference/': fs.realpathSync(`${reference().bank}/..`) });
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage(`${server.base}/bindings/js/test/blank.html`);
    const got = await page.evaluate(async () => {
      const { Mien } = await import('/bindings/js/mien.mjs');
      const { replay } = await import('/bindings/js/test/replay.mjs');
      const mien = await Mien.load();
      const bank = await (await fetch('/reference/eca_demo.mienbank')).arrayBuffer();
      const script = await (await fetch('/bindings/tests/sequence.txt')).text();
      const damaged = new Uint8Array(bank.slice(0));
      damaged[damaged.length >> 1] ^= 0x10;
      let refusal = '';
      try { mien.Bank.open(damaged); } catch (e) { refusal = `${e.constructor.name}: ${e.code}: ${e.message}`; }
      return { text: replay(mien, bank, script), refusal, agent: navigator.userAgent };
    });
    assert.match(got.agent, /Chrome/);
    assert.equal(got.text, native([reference().bank, SEQUENCE]));
    const dir = fs.mkdtempSync('/tmp/mien-chromium-');
    const bytes = fs.readFileSync(reference().bank);
    bytes[bytes.length >> 1] ^= 0x10;
    fs.writeFileSync(`${dir}/damaged.bin`, bytes);
    const want = native(['--open', `${dir}/damaged.bin`]).trim().replace('damaged.bin: refused: ', 'Error: ');
    fs.rmSync(dir, { recursive: true, force: true });
    assert.equal(got.refusal, want);
    assert.deepEqual(browser.errors, []);
  } finally {
    await browser.close();
    await server.close();
  }
});
