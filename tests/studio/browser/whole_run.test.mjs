// A whole run through the page: Start screen → rate eight with the keyboard → Enter →
// a sample with + → retrain → rate eight → "keep too" on one → Satisfied → the bank
// view shows the new variants and the bank file is a FlatBuffers blob ("MIEN").
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  startStudio, stopStudio, launchBrowser, api, getState, startRunFromPage, waitGeneration,
  rateWithKeyboard, ratingShown, candidateIds, cellCoverage, pageState, TEST_TIMEOUT_MS,
} from './harness.mjs';

test('whole run: start, rate, next, sample, retrain, satisfied, bank', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const studio = await startStudio();
  t.after(() => studio.stop());
  const browser = await launchBrowser();
  t.after(() => browser.close());
  const page = await browser.newPage(studio.url);

  // 1. the Start screen: anger, small numbers, Start
  await startRunFromPage(page, 'anger');
  await waitGeneration(page, 1);
  assert.equal(await page.getAttribute('#generation', 'data-playing'), '1', 'the eight play from the start');
  assert.match(await page.textContent('#gen-counter'), /^\s*1\s*\/\s*5\s*$/);
  const ids1 = await candidateIds(page);
  assert.equal(ids1.length, 8);
  assert.ok(ids1.every((id) => id && id.length > 0), `every cell names its candidate: ${ids1}`);
  assert.equal(new Set(ids1).size, 8, 'eight distinct candidate ids');
  const coverage = await cellCoverage(page);
  assert.ok(coverage.every((c) => c > 0.02), `every cell shows a head on the canvas: ${coverage.map((c) => c.toFixed(3))}`);

  // 2. rate all eight with the keyboard: 1..8 select, q..p rate
  const ratings1 = [3, 5, 7, 2, 9, 4, 6, 8];
  for (let i = 0; i < 8; i++) await rateWithKeyboard(page, i, ratings1[i]);
  const s1 = await getState(studio);
  assert.deepEqual(s1.run.candidates.map((c) => c.rating), ratings1, 'the server holds the ratings given');
  assert.deepEqual(s1.run.candidates.map((c) => c.id), ids1);
  // ↑/↓ change the selected one's rating by one
  await page.keyboard.press('2');
  await page.keyboard.press('ArrowUp');
  await page.waitForFunction(() => document.querySelector('.candidate[data-index="1"] .rating').textContent.trim() === '6');
  await page.keyboard.press('ArrowDown');
  await page.waitForFunction(() => document.querySelector('.candidate[data-index="1"] .rating').textContent.trim() === '5');
  await page.keyboard.press('ArrowRight');
  await page.waitForSelector('.candidate[data-index="2"].selected');
  assert.equal(await page.locator('.candidate.selected').count(), 1, 'one cell is selected');

  // 3. Enter → generation 2
  await page.keyboard.press('Enter');
  await waitGeneration(page, 2);
  assert.match(await page.textContent('#gen-counter'), /^\s*2\s*\/\s*5\s*$/);

  // 4. samples: pause (Space), step to a keyframe (.), + adds it as positive; the next
  //    keyframe (.) with − as negative
  assert.equal(await page.locator('#samples-list li').count(), 0);
  await page.keyboard.press('4');
  await page.keyboard.press(' ');
  await page.waitForSelector('#generation[data-playing="0"]');
  await page.keyboard.press('.');
  const keyText = async () => {
    const m = (await page.textContent('#key-indicator')).match(/key (\d+)\/(\d+)/);
    assert.ok(m, 'the key indicator reads "key k/n" while stepping');
    assert.equal(Number(m[2]), 3, 'three keys (genes)');
    return Number(m[1]) - 1;
  };
  const k0 = await keyText();
  await page.keyboard.press('+');
  await page.waitForSelector('#samples-list li');
  assert.equal(await page.locator('#samples-list li').count(), 1);
  await page.keyboard.press('.');
  const k1 = await keyText();
  assert.equal(k1, (k0 + 1) % 3, '. steps to the next keyframe');
  await page.keyboard.press('-');
  await page.waitForFunction(() => document.querySelectorAll('#samples-list li').length === 2);
  const s2 = await getState(studio);
  const cand = s2.run.candidates[3].id;
  assert.deepEqual(s2.run.samples.map((x) => [x.id, x.key, x.positive]).sort(),
    [[cand, k0, true], [cand, k1, false]].sort(), 'the samples the page added');
  await page.keyboard.press(',');
  assert.equal(await keyText(), k0, ', steps back');
  await page.keyboard.press(' ');
  await page.waitForSelector('#generation[data-playing="1"]');

  // 5. retrain: busy while training, then the surrogate's new figures
  await page.click('#btn-retrain');
  await page.waitForFunction(() => {
    const s = window.mienState;
    return s && !s.busy && s.run && s.run.surrogate && s.run.surrogate.retrained === true;
  });
  await page.waitForSelector('#busy[data-busy=""]', { state: 'attached' });
  assert.ok(await page.locator('#busy').isHidden(), 'the busy indicator is gone after training');
  const stats = await page.textContent('#surrogate-stats');
  assert.match(stats, /TPR\s*\d+(\.\d+)?/);
  assert.match(stats, /FPR\s*\d+(\.\d+)?/);
  assert.match(stats, /AUC\s*\d+(\.\d+)?/);

  // 6. rate eight, tick "keep too" on one that is not the best, Satisfied
  const ratings2 = [10, 4, 6, 3, 8, 2, 5, 7];
  for (let i = 0; i < 8; i++) await rateWithKeyboard(page, i, ratings2[i]);
  for (let i = 0; i < 8; i++) assert.equal(await ratingShown(page, i), String(ratings2[i]));
  const st = await pageState(page);
  const keptId = st.run.candidates[4].id;
  const bestId = st.run.candidates[0].id;
  await page.check('.candidate[data-index="4"] .keep');
  await page.click('#btn-satisfied');
  await page.waitForSelector('#last-result:not([hidden])');
  const s3 = await getState(studio);
  assert.equal(s3.run, null, 'the run has ended');
  assert.equal(s3.last_result.status, 'converged');
  const added = s3.last_result.added;
  assert.ok(Array.isArray(added) && added.length >= 1 && added.length <= 2, `bank ids added: ${JSON.stringify(added)}`);
  assert.ok(added.some((id) => id.endsWith(`-${bestId}`)), `the best rated (${bestId}) is in ${added}`);
  if (keptId !== bestId && added.length === 2) assert.ok(added.some((id) => id.endsWith(`-${keptId}`)), `the kept one (${keptId}) is in ${added}`);
  for (const id of added) assert.ok((await page.textContent('#last-result')).includes(id), `the page lists ${id}`);

  // 7. the Bank view shows them
  await page.click('#tab-bank');
  for (const id of added) await page.waitForSelector(`#bank .variant[data-id="${id}"]`);
  assert.equal(await page.locator('#bank .variant').count(), added.length);
  await page.waitForFunction(() => document.querySelectorAll('#bank .variant .delete').length > 0);
  // the bank's variants play; a click on one pauses it and another plays it again
  const variant = `#bank .variant[data-id="${added[0]}"]`;
  assert.equal(await page.getAttribute(variant, 'data-playing'), '1', 'a bank variant plays');
  await page.click(`${variant} .view`);
  await page.waitForSelector(`${variant}[data-playing="0"]`);
  await page.click(`${variant} .view`);
  await page.waitForSelector(`${variant}[data-playing="1"]`);

  // 8. the bank file, as the page links it and with the token as a query parameter
  const href = await page.getAttribute('#bank-download', 'href');
  assert.ok(href.includes('/api/bank/file'), `the download link: ${href}`);
  const blob = await api(studio, 'GET', `/api/bank/file?token=${encodeURIComponent(studio.token)}`, { token: null });
  assert.equal(blob.status, 200, blob.text.slice(0, 200));
  assert.ok(blob.bytes.length > 8);
  assert.equal(blob.bytes.toString('latin1', 4, 8), 'MIEN', 'FlatBuffers file identifier at bytes 4..7');
  const viaLink = await api(studio, 'GET', new URL(href, studio.base).pathname + new URL(href, studio.base).search, { token: null });
  assert.equal(viaLink.status, 200);
  assert.ok(viaLink.bytes.equals(blob.bytes), 'the page\'s download link gives the same file');

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
