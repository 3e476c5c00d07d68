// Bad input: every malformed or invalid request is a 4xx with a readable `error`, the
// server goes on answering, nothing is stored; the page shows a server error in
// #message without breaking.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  startStudio, stopStudio, launchBrowser, api, getState, startRunApi, waitGeneration,
  rateWithKeyboard, TEST_TIMEOUT_MS,
} from './harness.mjs';

function assertError(r, status, what) {
  assert.equal(r.status, status, `${what}: expected ${status}, got ${r.status} ${r.text.slice(0, 300)}`);
  assert.ok(r.json && typeof r.json.error === 'string' && r.json.error.trim().length > 0,
    `${what}: answers {"error": "..."} (got ${r.text.slice(0, 300)})`);
}

test('bad input: 4xx with an error each, server still answers, page shows the error', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const studio = await startStudio();
  t.after(() => studio.stop());
  const started = await startRunApi(studio);
  const id = started.run.candidates[0].id;

  const rate = (body) => api(studio, 'POST', '/api/rate', { body });
  assertError(await rate({ id, rating: 0 }), 400, 'rating 0');
  assertError(await rate({ id, rating: 11 }), 400, 'rating 11');
  assertError(await rate({ id, rating: 3.5 }), 400, 'rating 3.5');
  assertError(await rate({ id, rating: 'x' }), 400, 'rating "x"');
  assertError(await rate({ id, rating: null }), 400, 'rating null');
  assertError(await rate({ id }), 400, 'no rating');
  assertError(await rate({ rating: 5 }), 400, 'no id');
  assertError(await rate({ id: 'c-no-such-candidate', rating: 5 }), 404, 'unknown id');
  assertError(await rate([id, 5]), 400, 'an array body');
  assertError(await api(studio, 'POST', '/api/rate', { raw: '{"id": "c1", "rating": ' }), 400, 'malformed JSON');
  assertError(await api(studio, 'POST', '/api/rate', { raw: 'not json at all' }), 400, 'not JSON');
  const big = JSON.stringify({ id, rating: 5, pad: 'x'.repeat(2 * 1024 * 1024) });
  let huge;
  try {
    huge = await api(studio, 'POST', '/api/rate', { raw: big });
  } catch (e) {
    assert.fail(`a 2 MiB body should be answered with 413, not a dropped connection (${e.code || e.message})`);
  }
  assertError(huge, 413, 'a 2 MiB body');

  // the other endpoints refuse nonsense too
  assertError(await api(studio, 'POST', '/api/sample', { body: { id, key: 99, positive: true } }), 400, 'sample key out of range');
  assertError(await api(studio, 'POST', '/api/sample', { body: { id, key: 0, positive: 'yes' } }), 400, 'sample positive not a boolean');
  assertError(await api(studio, 'POST', '/api/next', { body: {} }), 400, 'next before all eight are rated');
  assertError(await api(studio, 'POST', '/api/satisfied', { body: { also: [] } }), 400, 'satisfied before all eight are rated');
  assertError(await api(studio, 'POST', '/api/run', { body: { emotion: started.emotions[0] } }), 409, 'a second run while one is active');
  assertError(await api(studio, 'POST', '/api/manual', { body: { emotion: started.emotions[0], name: 'x', keyframes: [] } }), 400, 'manual with no keys');
  assertError(await api(studio, 'POST', '/api/manual', { body: { emotion: started.emotions[0], name: 'x', keyframes: [new Array(started.controls.length).fill(2)] } }), 400, 'manual weight above 1');
  assertError(await api(studio, 'POST', '/api/preview', { body: { keyframes: [[0.5]] } }), 400, 'preview with a short key');
  assertError(await api(studio, 'POST', '/api/bank/delete', { body: { id: 'no-such-variant' } }), 404, 'delete an unknown variant');
  assertError(await api(studio, 'GET', '/api/no-such-endpoint'), 404, 'unknown API path');
  assertError(await api(studio, 'GET', '/api/state?since=abc'), 400, 'since not a number');

  // still answering, nothing stored
  const after = await getState(studio);
  assert.ok(after.run, 'the run is still active');
  assert.equal(after.run.generation, started.run.generation);
  assert.ok(after.run.candidates.every((c) => c.rating === null), 'no rating was stored');
  assert.deepEqual(after.run.samples, [], 'no sample was stored');

  // the page: Enter before all eight are rated shows the server's error
  const browser = await launchBrowser({ reducedMotion: 'reduce' });   // not about the animations
  t.after(() => browser.close());
  const page = await browser.newPage(studio.url);
  await waitGeneration(page, started.run.generation);
  assert.ok(await page.locator('#message').isHidden(), 'no message at first');
  await rateWithKeyboard(page, 0, 6);
  await page.keyboard.press('Enter');
  await page.waitForSelector('#message:not([hidden])');
  const text = (await page.textContent('#message .text')).trim();
  assert.ok(text.length > 0, 'the message area shows the error');
  const direct = await api(studio, 'POST', '/api/next', { body: {} });
  assert.equal(direct.status, 400);
  assert.equal(text, direct.json.error, 'the page shows the server\'s own words');
  assert.equal(await page.getAttribute('#message', 'role'), 'alert');
  // the page still works: the next rating goes through and clears the message
  await rateWithKeyboard(page, 1, 3);
  await page.waitForSelector('#message', { state: 'hidden' });
  const s = await getState(studio);
  assert.equal(s.run.candidates[0].rating, 6);
  assert.equal(s.run.candidates[1].rating, 3);
  assert.equal(s.run.generation, started.run.generation, 'Enter with unrated candidates did not breed');

  // Abort (confirm() accepted): the run ends, the page says how
  await page.click('#btn-abort');
  await page.waitForSelector('#last-result:not([hidden])');
  assert.match(await page.textContent('#last-result'), /aborted/);
  const ended = await getState(studio);
  assert.equal(ended.run, null);
  assert.equal(ended.last_result.status, 'aborted');
  assert.ok(await page.locator('#generation .no-run').isVisible(), 'the generation view says no run is active');
  assertError(await api(studio, 'POST', '/api/rate', { body: { id, rating: 5 } }), 409, 'rating after the run ended');

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
