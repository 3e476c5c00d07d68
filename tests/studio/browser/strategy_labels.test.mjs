// The start screen's Strategy select (mien preselected, a description line that follows
// the selection, the population following the strategy's default) and the controls
// named as FACS names them (from the server's state.facs_names) on the start screen and
// in the manual editor, with no label box overlapping another element at 1280, 1440 and
// 1920 px. Screenshots of the start screen and the editor go to the test's temp dir
// (kept with MIEN_KEEP_TMP=1).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { startStudio, stopStudio, launchBrowser, getState, readPngInfo, tmpDir, TEST_TIMEOUT_MS } from './harness.mjs';

const WIDTHS = [1280, 1440, 1920];

// Every pair (label, other element) under `root` whose boxes intersect: a label box is
// the element's box and the boxes of its text (which may overflow the element); an
// other element is any visible element that is not the label, inside it or around it,
// with the boxes of its own text for outputs (a value's "0.00" spilling over).
function overlapsIn(page, root, labelSel, otherSel) {
  return page.evaluate(([root, labelSel, otherSel]) => {
    const rootEl = document.querySelector(root);
    const textBoxes = (el) => {
      const r = document.createRange();
      r.selectNodeContents(el);
      return [...r.getClientRects()].filter((b) => b.width > 0 && b.height > 0);
    };
    const visible = (el) => {
      const b = el.getBoundingClientRect();
      return b.width > 0 && b.height > 0 && getComputedStyle(el).visibility !== 'hidden';
    };
    const boxesOf = (el, withText) => {
      const own = el.getBoundingClientRect();
      return withText ? [own, ...textBoxes(el)] : [own];
    };
    const hit = (a, b) => Math.min(a.right, b.right) - Math.max(a.left, b.left) > 0.5 &&
      Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 0.5;
    const describe = (el) => `${el.tagName.toLowerCase()}${el.className ? `.${String(el.className).replace(/ /g, '.')}` : ''}` +
      `${el.closest('[data-control]') ? `[${el.closest('[data-control]').dataset.control}]` : ''} "${(el.textContent || el.value || '').trim().slice(0, 30)}"`;
    const labels = [...rootEl.querySelectorAll(labelSel)].filter(visible);
    const others = [...rootEl.querySelectorAll(otherSel)].filter(visible);
    const bad = [];
    const clipped = [];
    for (const l of labels) {
      if (l.scrollWidth > l.clientWidth + 1 && getComputedStyle(l).display !== 'inline') clipped.push(describe(l));
      const lb = boxesOf(l, true);
      for (const o of others) {
        if (o === l || l.contains(o) || o.contains(l)) continue;
        const ob = boxesOf(o, o.matches('output, .val, .name'));
        if (lb.some((a) => ob.some((b) => hit(a, b)))) bad.push(`${describe(l)} × ${describe(o)}`);
      }
    }
    return { labels: labels.length, others: others.length, bad, clipped };
  }, [root, labelSel, otherSel]);
}

test('start screen: strategy select and description; FACS names; editor labels never overlap', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const studio = await startStudio();
  t.after(() => studio.stop());
  const state = await getState(studio);
  assert.equal(state.facs_names.AU12, 'lip corner puller', 'the server sends the FACS names');
  const browser = await launchBrowser({ reducedMotion: 'reduce' });   // not about the animations
  t.after(() => browser.close());
  const page = await browser.newPage();
  await page.setViewportSize({ width: 1440, height: 900 });
  await page.goto(studio.url);
  const shots = tmpDir('shot');

  // --- the start screen
  await page.click('#tab-start');
  await page.waitForSelector('#start-strategy');
  await page.waitForFunction(() => document.querySelector('#start-population').value !== '');
  assert.deepEqual(await page.$$eval('#start-strategy option', (os) => os.map((o) => o.value)), ['mien', 'seed']);
  assert.equal(await page.inputValue('#start-strategy'), 'mien', 'mien is preselected');
  assert.equal(await page.textContent('label[for="start-strategy"] > span'), 'Strategy');
  const desc = () => page.textContent('#start-strategy-desc');
  const mienText = await desc();
  assert.match(mienText, /credible FACS faces/);
  assert.match(mienText, /never shows contradictory AUs/);
  assert.match(mienText, /eight distinct faces/);
  assert.equal(await page.inputValue('#start-population'), String(state.strategies.mien.population), 'the mien population');
  await page.selectOption('#start-strategy', 'seed');
  await page.waitForFunction((before) => document.querySelector('#start-strategy-desc').textContent !== before, mienText);
  const seedText = await desc();
  assert.match(seedText, /dissertation's IGA/);
  assert.match(seedText, /Table 29/);
  assert.equal(await page.inputValue('#start-population'), String(state.strategies.seed.population), 'the seed population');
  await page.selectOption('#start-strategy', 'mien');
  assert.equal(await desc(), mienText, 'the line follows the selection back');
  // a population the designer typed stays when the strategy changes
  await page.fill('#start-population', '321');
  await page.selectOption('#start-strategy', 'seed');
  assert.equal(await page.inputValue('#start-population'), '321');
  await page.selectOption('#start-strategy', 'mien');

  // the evolve/lock table names the controls as FACS does
  assert.equal((await page.textContent('#start td.name[data-control="AU12"]')).trim(), 'AU12 lip corner puller');
  assert.equal((await page.textContent('#start td.name[data-control="Happiness"]')).trim(), 'Happiness composite');
  await page.mouse.move(0, 899);
  const startShot = path.join(shots, 'studio_start.png');
  await page.screenshot({ path: startShot, fullPage: true });
  readPngInfo(startShot);
  t.diagnostic(`start screen: ${startShot}`);

  // --- the manual editor
  await page.click('#tab-editor');
  await page.waitForSelector('#editor:not([hidden])');
  await page.waitForSelector('#editor .slider[data-control="AU12"] .name .facs');
  assert.equal((await page.textContent('#editor .slider[data-control="AU12"] .name')).trim(), 'AU12 lip corner puller');
  assert.match(await page.getAttribute('#editor input[type=range][data-control="AU12"]', 'aria-label'), /lip corner puller/);
  const names = await page.$$eval('#editor .slider .name', (els) => els.map((e) => e.textContent.trim()));
  assert.equal(names.length, state.controls.length);
  for (const [i, code] of state.controls.entries()) {
    assert.ok(names[i].startsWith(`${code} `) && names[i].length > code.length + 1, `the slider of ${code} has its FACS name: "${names[i]}"`);
  }
  await page.waitForSelector('#editor-preview[data-ready="1"]');

  for (const width of WIDTHS) {
    await page.setViewportSize({ width, height: 900 });
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    // longest values: every slider at 1.00, then back (the layout must hold either way)
    await page.$$eval('#editor .slider .val', (els) => els.forEach((e) => { e.textContent = '1.00'; }));
    const editor = await overlapsIn(page, '#editor', '.slider .name, .field > span:first-child',
      '.slider .name, .slider .val, .slider input, .field, .field > *, button, .editor-right, #editor-preview, .hint');
    assert.equal(editor.labels, state.controls.length + 4, `${width}px: every label checked`);
    assert.deepEqual(editor.bad, [], `${width}px: no editor label overlaps another element`);
    assert.deepEqual(editor.clipped, [], `${width}px: no editor label is clipped`);
    // the sliders' columns: each value inside its own slider, right of its name
    const cols = await page.$$eval('#editor .slider', (els) => els.map((e) => {
      const s = e.getBoundingClientRect();
      const v = e.querySelector('.val');
      const r = document.createRange();
      r.selectNodeContents(v);
      const t = r.getBoundingClientRect();
      return { control: e.dataset.control, inside: t.left >= s.left - 0.5 && t.right <= s.right + 0.5 };
    }));
    assert.deepEqual(cols.filter((c) => !c.inside).map((c) => c.control), [], `${width}px: every value stays in its slider`);
    const start = await (async () => {
      await page.click('#tab-start');
      await page.waitForSelector('#start:not([hidden])');
      const r = await overlapsIn(page, '#start', 'td.name, .field > span:first-child, #start-strategy-desc',
        'td, select, input, button, .field, #start-strategy-desc');
      await page.click('#tab-editor');
      await page.waitForSelector('#editor:not([hidden])');
      return r;
    })();
    assert.deepEqual(start.bad, [], `${width}px: no start-screen label overlaps another element`);
    await page.$$eval('#editor .slider .val', (els) => els.forEach((e) => { e.textContent = '0.00'; }));
    await page.fill('#editor input[type=range][data-control="AU12"]', '0.8');
    await page.mouse.move(0, 899);
    const shot = path.join(shots, `studio_editor_${width}.png`);
    await page.screenshot({ path: shot });
    assert.equal(readPngInfo(shot).width, width);
    t.diagnostic(`editor at ${width}px: ${shot}`);
  }

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
