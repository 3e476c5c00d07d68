// A screenshot of the generation view (all eight playing, some rated, one selected) at
// 1400×900: docs/studio_generation.png when MIEN_WRITE_DOCS=1, else the test's temp dir.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import {
  REPO_ROOT, startStudio, stopStudio, launchBrowser, startRunFromPage, waitGeneration,
  rateWithKeyboard, cellCoverage, readPngInfo, tmpDir, TEST_TIMEOUT_MS,
} from './harness.mjs';

test('screenshot of the generation view', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const studio = await startStudio();
  t.after(() => studio.stop());
  const browser = await launchBrowser();
  t.after(() => browser.close());
  const page = await browser.newPage();
  await page.setViewportSize({ width: 1400, height: 900 });
  await page.goto(studio.url);

  await startRunFromPage(page, 'anger');
  await waitGeneration(page, 1);
  for (const [i, r] of [[0, 6], [1, 8], [3, 4], [6, 7]]) await rateWithKeyboard(page, i, r);
  await page.keyboard.press('2');
  await page.waitForSelector('.candidate[data-index="1"].selected');
  await page.mouse.move(0, 899);

  // every cell visible in the viewport and drawn with a head
  const boxes = await page.$$eval('#generation .candidate', (els) => els.map((e) => e.getBoundingClientRect().toJSON()));
  assert.equal(boxes.length, 8);
  for (const b of boxes) assert.ok(b.top >= 0 && b.bottom <= 900 && b.right <= 1400, `the cell fits the 1400×900 viewport: ${JSON.stringify(b)}`);
  await page.waitForFunction(() => document.querySelector('#generation').dataset.ready === '1');
  const coverage = await cellCoverage(page);
  assert.ok(coverage.every((c) => c > 0.02), `every cell shows a head: ${coverage.map((c) => c.toFixed(3))}`);

  const out = process.env.MIEN_WRITE_DOCS === '1'
    ? path.join(REPO_ROOT, 'docs', 'studio_generation.png')
    : path.join(tmpDir('shot'), 'studio_generation.png');
  await page.screenshot({ path: out });
  const png = readPngInfo(out);
  assert.equal(png.width, 1400);
  assert.equal(png.height, 900);
  assert.ok(png.bytes > 40_000, `a non-trivial picture (${png.bytes} bytes; an empty dark page is a few KB)`);
  t.diagnostic(`screenshot: ${out} (${png.bytes} bytes)`);

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
