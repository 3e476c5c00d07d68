// The page keeps no authoritative state: a reload mid-run shows the same generation,
// candidates and ratings; a second tab follows the first (long poll); and after the
// server restarts on the same project the run is where it was. With the system's
// reduced motion (emulated here), the eight start paused at their apexes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  startStudio, stopStudio, launchBrowser, getState, api, startRunFromPage, waitGeneration,
  rateWithKeyboard, ratingShown, candidateIds, TEST_TIMEOUT_MS,
} from './harness.mjs';

const RATED = new Map([[0, 4], [3, 7], [5, 9]]);

async function assertSame(page, generation, ids, ratings, what) {
  await waitGeneration(page, generation);
  assert.deepEqual(await candidateIds(page), ids, `${what}: the same candidates in the same order`);
  for (let i = 0; i < 8; i++) {
    const want = ratings.has(i) ? String(ratings.get(i)) : '–';
    assert.equal(await ratingShown(page, i), want, `${what}: rating of candidate ${i + 1}`);
  }
}

test('reload mid-run, second tab, server restart', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  let studio = await startStudio();
  const dir = studio.dir;
  t.after(() => studio.stop());
  const browser = await launchBrowser({ reducedMotion: 'reduce' });   // not about the animations
  t.after(() => browser.close());
  const page = await browser.newPage(studio.url);

  await startRunFromPage(page, 'anger');
  await waitGeneration(page, 1);
  const ids = await candidateIds(page);

  // motion reduced (the system setting): the eight start paused, each at its apex (the
  // frame whose weights sum highest), and stay there until Space plays them
  const shownAndApex = () => page.evaluate(() => [...document.querySelectorAll('#generation .candidate')].map((el, i) => {
    const frames = window.mienState.run.candidates[i].frames;
    const sums = frames.map((f) => f.reduce((a, w) => a + Math.abs(w), 0));
    return [el.querySelector('.view').dataset.frame, String(sums.indexOf(Math.max(...sums)))];
  }));
  assert.equal(await page.getAttribute('#generation', 'data-playing'), '0', 'motion reduced: the generation starts paused');
  const still = await shownAndApex();
  for (const [i, [shown, apex]] of still.entries()) {
    assert.notEqual(apex, '0', `candidate ${i + 1}'s apex is not its neutral first frame`);
    assert.equal(shown, apex, `candidate ${i + 1} shows its apex`);
  }
  await page.waitForTimeout(600);   // ~14 frames at 24 fps
  assert.deepEqual(await shownAndApex(), still, 'paused faces stay at their apex');
  await page.keyboard.press(' ');
  await page.waitForSelector('#generation[data-playing="1"]');
  await page.waitForFunction((was) => [...document.querySelectorAll('#generation .candidate .view')]
    .some((v, i) => v.dataset.frame !== was[i][0]), still);
  await page.keyboard.press(' ');
  await page.waitForSelector('#generation[data-playing="0"]');
  for (const [i, r] of RATED) await rateWithKeyboard(page, i, r);

  // reload: everything comes back from the server
  await page.reload();
  await assertSame(page, 1, ids, RATED, 'after a reload');
  assert.ok(await page.locator('#generation').isVisible(), 'an active run opens on the generation view');

  // a second tab follows a rating made in the first
  const tab2 = await browser.newPage(studio.url);
  await assertSame(tab2, 1, ids, RATED, 'second tab');
  await rateWithKeyboard(page, 7, 2);
  await tab2.waitForFunction(() => document.querySelector('.candidate[data-index="7"] .rating').textContent.trim() === '2');
  const ratings = new Map([...RATED, [7, 2]]);
  // and the first follows the second
  await tab2.bringToFront();
  await rateWithKeyboard(tab2, 1, 6);
  await page.waitForFunction(() => document.querySelector('.candidate[data-index="1"] .rating').textContent.trim() === '6');
  ratings.set(1, 6);
  await page.bringToFront();
  await tab2.close();

  const before = await getState(studio);
  assert.equal(before.run.generation, 1);

  // restart the server on the same project: the run resumes as it was
  await stopStudio(studio);
  studio = await startStudio({ dir });
  // the studio answers at once and resumes the run on its worker: wait until it is on show
  let resumed = await getState(studio);
  while (resumed.busy) resumed = (await api(studio, 'GET', `/api/state?since=${resumed.version}`)).json;
  assert.ok(resumed.run, 'the run is active again after the restart');
  assert.equal(resumed.run.id, before.run.id);
  assert.equal(resumed.run.generation, 1);
  assert.deepEqual(resumed.run.candidates.map((c) => c.id), ids);
  assert.deepEqual(resumed.run.candidates.map((c) => c.rating), before.run.candidates.map((c) => c.rating));
  await page.goto(studio.url);
  await assertSame(page, 1, ids, ratings, 'after a server restart');

  // and it goes on: rating the rest and Enter breeds generation 2
  for (let i = 0; i < 8; i++) if (!ratings.has(i)) await rateWithKeyboard(page, i, 5);
  await page.keyboard.press('Enter');
  await waitGeneration(page, 2);

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
