// The page at 1024×700, as a new user meets it (issue 24, "Rough edges"), in one studio
// and one browser:
//   - the start screen says what to do (pick an emotion, press Start run) and shows the
//     emotion and Start run without scrolling;
//   - an error or a notice overlays the page: nothing under it moves;
//   - the editor's preview stays in view however far the page scrolls, the saved
//     animations scroll in their own box;
//   - exporting an unchanged manual animation twice adds one bank variant, the second
//     export says so; the bank shows a manual variant as manual, with no rating or
//     surrogate score; deleted from the bank, the editor no longer says "in the bank as";
//   - after the studio restarts (a new token), the open tab says the studio was
//     restarted, once, and its forms are disabled; a wrong token says so once and
//     leaves no form enabled.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { startStudio, stopStudio, launchBrowser, api, getState, emotionName, tmpDir, readPngInfo, TEST_TIMEOUT_MS } from './harness.mjs';

const VIEWPORT = { width: 1024, height: 700 };
const SAVED = 14;  // saved animations: more than the editor's right column can list

const box = (page, sel) => page.$eval(sel, (e) => { const r = e.getBoundingClientRect(); return { x: r.x, y: r.y, width: r.width, height: r.height }; });

function assertInViewport(b, what) {
  assert.ok(b.width > 0 && b.height > 0, `${what} is shown: ${JSON.stringify(b)}`);
  assert.ok(b.x >= 0 && b.y >= 0 && b.x + b.width <= VIEWPORT.width && b.y + b.height <= VIEWPORT.height,
    `${what} lies inside the ${VIEWPORT.width}×${VIEWPORT.height} viewport: ${JSON.stringify(b)}`);
}

// Every enabled control of the page's main part (the views' forms).
const enabledControls = (page) => page.$$eval('main button, main input, main select, main textarea',
  (els) => els.filter((e) => !e.disabled).map((e) => e.id || e.className || e.tagName));

// The times `phrase` occurs in the page's visible text.
const occurrences = (page, phrase) => page.evaluate((p) => document.body.innerText.split(p).length - 1, phrase);

test('rough edges at 1024×700: start screen, no layout shift, editor, manual export, restarted token', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const t0 = Date.now();
  const lap = (what) => t.diagnostic(`${what} at ${((Date.now() - t0) / 1000).toFixed(1)} s`);  // where the time goes
  let studio = await startStudio();
  lap('studio');
  const dir = studio.dir;
  t.after(() => studio.stop());
  const state = await getState(studio);
  const happiness = emotionName(state, 'happiness');
  const n = state.controls.length;
  for (let i = 0; i < SAVED; i++) {
    const keyframes = [0, 1].map((k) => Array.from({ length: n }, (_, c) => (c === (i + k) % n ? 0.5 : 0)));
    const r = await api(studio, 'POST', '/api/manual', { body: { emotion: happiness, name: `smile ${i + 1}`, keyframes } });
    assert.equal(r.status, 200, r.text);
  }
  // Screenshots for a person to look at, with MIEN_KEEP_TMP=1 only (they cost seconds).
  const shots = process.env.MIEN_KEEP_TMP === '1' ? tmpDir('rough-edges') : null;
  const shot = async (p, name) => {
    if (!shots) return;
    await p.screenshot({ path: path.join(shots, name) });
    assert.equal(readPngInfo(path.join(shots, name)).width, VIEWPORT.width);
    t.diagnostic(`${name}: ${path.join(shots, name)}`);
  };
  const browser = await launchBrowser({ reducedMotion: 'reduce' });   // not about the animations
  t.after(() => browser.close());
  const page = await browser.newPage();
  await page.setViewportSize(VIEWPORT);
  await page.goto(studio.url);

  lap('page loaded');
  // --- the start screen
  await page.waitForSelector('#start:not([hidden]) #start-emotion option', { state: 'attached' });
  await page.waitForFunction(() => document.querySelector('#conn').dataset.conn === 'ok');
  assert.equal((await page.textContent('#start-run')).trim(), 'Start run', 'the button says what the README says');
  assert.ok(await page.isEnabled('#start-run'));
  const hint = await page.textContent('#start-hint');
  assert.match(hint, /pick an emotion/i, `the start screen says what to do: ${hint}`);
  assert.match(hint, /press Start run/);
  assertInViewport(await box(page, '#start-hint'), 'the hint');
  assertInViewport(await box(page, '#start-emotion'), 'the emotion select');
  assertInViewport(await box(page, '#start-run'), 'Start run');
  await shot(page, 'start_1024x700.png');

  lap('start screen');
  // an error (population 1 is refused by the server) overlays the page: Start run stays put
  const runBefore = await box(page, '#start-run');
  const hintBefore = await box(page, '#start-hint');
  await page.fill('#start-population', '1');
  await page.click('#start-run');
  await page.waitForSelector('#message:not([hidden])');
  assert.match(await page.textContent('#message'), /population/);
  assert.deepEqual(await box(page, '#start-run'), runBefore, 'the error bar moves nothing (Start run)');
  assert.deepEqual(await box(page, '#start-hint'), hintBefore, 'the error bar moves nothing (the hint)');
  assertInViewport(await box(page, '#message'), 'the error');
  await page.click('#message .close');
  await page.click('#start-defaults');

  lap('error bar');
  // --- the editor: the preview stays in view, the list scrolls in its own box
  await page.click('#tab-editor');
  await page.waitForSelector(`#editor-list .animation >> nth=${SAVED - 1}`);
  const listBox = await page.$eval('#editor-list', (e) => ({ scroll: e.scrollHeight, client: e.clientHeight }));
  assert.ok(listBox.scroll > listBox.client, `the saved animations scroll in their own box: ${JSON.stringify(listBox)}`);
  assert.equal(await page.textContent('#editor-list-title'), `Saved animations (${SAVED})`, 'the title counts them');
  assertInViewport(await box(page, '#editor-preview'), 'the preview');
  assertInViewport(await box(page, '#editor-list'), 'the list of saved animations');
  await page.evaluate(() => window.scrollTo(0, document.documentElement.scrollHeight));
  assert.ok(await page.evaluate(() => window.scrollY) > 0, 'the editor page scrolls at 700 px');
  assertInViewport(await box(page, '#editor-preview'), 'the preview, scrolled to the bottom');
  assertInViewport(await box(page, '#editor-list'), 'the list, scrolled to the bottom');
  const header = await box(page, 'header#top');
  assert.equal(header.y, 0, 'the sticky header stays on top, scrolled to the bottom');
  assert.ok((await box(page, '#editor-preview')).y >= header.height - 0.5, 'the preview is not under the header');
  await shot(page, 'editor_scrolled_1024x700.png');
  await page.evaluate(() => window.scrollTo(0, 0));

  lap('editor');
  // --- export twice: one variant; the notice overlays the page
  const first = page.locator('#editor-list .animation').first();
  const id = await first.getAttribute('data-id');
  const row = `#editor-list .animation[data-id="${id}"]`;
  const previewBefore = await box(page, '#editor-preview');
  await page.click(`${row} .export`);
  // the boxes in the frame the notice shows (it fades by itself after a while)
  const shown = await (await page.waitForFunction(() => {
    const n = document.getElementById('notice');
    if (n.hidden) return false;
    const b = (e) => { const r = e.getBoundingClientRect(); return { x: r.x, y: r.y, width: r.width, height: r.height }; };
    return { notice: b(n), preview: b(document.getElementById('editor-preview')), text: n.textContent };
  })).jsonValue();
  await page.waitForSelector(`${row}:not([data-exported=""])`);
  const bankId = await page.getAttribute(row, 'data-exported');
  assert.match(shown.text, new RegExp(`Exported to the bank as ${bankId}`));
  assert.deepEqual(shown.preview, previewBefore, 'the notice moves nothing (the preview)');
  assertInViewport(shown.notice, 'the notice');
  await page.click(`${row} .export`);
  await page.waitForFunction(() => /nothing was added/.test(document.querySelector('#notice').textContent));
  assert.match(await page.textContent('#notice'), new RegExp(`already as ${bankId}`));
  const bank = await api(studio, 'GET', '/api/bank');
  assert.deepEqual(bank.json.emotions[happiness].map((v) => v.id), [bankId], 'the second export added no variant');
  assert.equal(await page.locator(row).getAttribute('data-exported'), bankId);

  lap('export');
  // --- the bank shows the manual variant as what it is
  await page.click('#tab-bank');
  const variant = `#bank .variant[data-id="${bankId}"]`;
  await page.waitForSelector(variant);
  const figures = await page.textContent(`${variant} .figures`);
  assert.doesNotMatch(figures, /rating|surrogate/, `no invented rating or surrogate score: ${figures}`);
  assert.match(figures, /natural intensity \d/);
  assert.match(await page.textContent(`${variant} .provenance`), /manual "smile 1"/);
  await shot(page, 'bank_1024x700.png');
  await page.click(`${variant} .delete`);
  await page.waitForSelector(variant, { state: 'detached' });

  lap('bank');
  // deleted from the bank: the editor no longer says it is there
  await page.click('#tab-editor');
  await page.waitForSelector(`${row}[data-exported=""]`);
  assert.equal(await occurrences(page, 'in the bank as'), 0);

  lap('editor after delete');
  // --- the studio restarts (same project, same port, a new token): the open tab says so
  const port = studio.port;
  const oldToken = studio.token;
  await stopStudio(studio);
  studio = await startStudio({ dir, args: ['--port', String(port)] });
  assert.notEqual(studio.token, oldToken, 'a restart makes a new token');
  await page.waitForFunction(() => /restarted/.test(document.querySelector('#message').textContent));
  const restarted = await page.textContent('#message .text');
  assert.match(restarted, /open the new address/);
  assert.doesNotMatch(restarted, /missing or wrong/, 'the token is not called wrong: the studio was restarted');
  assert.equal(await occurrences(page, 'restarted'), 1, 'said once');
  assert.equal(await page.getAttribute('#conn', 'data-conn'), 'denied');
  assert.deepEqual(await enabledControls(page), [], 'no form is left enabled');
  await page.click('#tab-start');
  assert.ok(await page.isDisabled('#start-run'), 'Start run is disabled');
  await shot(page, 'restarted_1024x700.png');

  lap('restarted');
  // --- a wrong token: its message once, the Start form disabled
  const wrong = page;
  await wrong.goto(`${studio.base}/?token=wrong`);
  await wrong.waitForSelector('#message:not([hidden])');
  await wrong.waitForSelector('body[data-denied="1"]', { state: 'attached' });
  assert.equal(await occurrences(wrong, 'token is missing or wrong'), 1, 'the message is shown once');
  assert.equal(await occurrences(wrong, 'session token'), 1, 'and not explained twice');
  assert.equal(await wrong.locator('[role=alert]:visible').count(), 1);
  assert.ok(await wrong.isDisabled('#start-run'), 'Start run is disabled');
  assert.ok(await wrong.locator('#start-run').isHidden(), 'and the empty form is not shown');
  assert.deepEqual(await enabledControls(wrong), [], 'no form is left enabled');
  await shot(wrong, 'wrong_token_1024x700.png');
  lap('end');
  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
