// The manual editor: sliders on two keys, Save, still listed after a reload, Load
// restores the sliders, Export to bank → the bank view lists it with provenance manual.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, stopStudio, launchBrowser, api, getState, emotionName, TEST_TIMEOUT_MS } from './harness.mjs';

const slider = (control) => `#editor input[type=range][data-control="${control}"]`;

test('manual editor: save, reload, load, export to bank', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const studio = await startStudio();
  t.after(() => studio.stop());
  const state = await getState(studio);
  const controls = state.controls;
  const happiness = emotionName(state, 'happiness');
  const browser = await launchBrowser({ reducedMotion: 'reduce' });   // not about the animations
  t.after(() => browser.close());
  const page = await browser.newPage(studio.url);

  await page.click('#tab-editor');
  await page.waitForSelector('#editor:not([hidden])');
  await page.waitForSelector('#editor-preview[data-ready="1"]');
  assert.equal(await page.inputValue('#editor-keys'), '5', 'five keys by default');
  assert.equal(await page.locator('.key-tab[data-key]').count(), 5);
  assert.equal(await page.locator('#editor input[type=range][data-control]').count(), controls.length, 'one slider per control');

  await page.selectOption('#editor-emotion', happiness);
  await page.fill('#editor-name', 'broad smile');
  // key 1: AU12 0.8, AU6 0.4
  await page.click('.key-tab[data-key="0"]');
  await page.fill(slider('AU12'), '0.8');
  await page.fill(slider('AU6'), '0.4');
  // key 3: AU12 0.5, AU25 0.3
  await page.click('.key-tab[data-key="2"]');
  await page.waitForSelector('.key-tab[data-key="2"].selected');
  assert.equal(await page.inputValue(slider('AU12')), '0', 'another key starts at neutral');
  await page.fill(slider('AU12'), '0.5');
  await page.fill(slider('AU25'), '0.3');
  // the preview is re-sampled by the server and shows the new frames
  await page.waitForSelector('#editor-preview[data-ready="1"]');
  // motion reduced (the system setting): the preview holds the selected key until asked to play
  assert.equal(await page.isChecked('#editor-hold-key'), true, 'motion reduced: the preview starts holding the selected key');
  const previewFrame = () => page.getAttribute('#editor-preview .view', 'data-frame');
  assert.equal(await previewFrame(), 'pose', 'the preview shows the held key');
  await page.uncheck('#editor-hold-key');
  await page.waitForFunction(() => /^\d+$/.test(document.querySelector('#editor-preview .view').dataset.frame || ''));
  const first = await previewFrame();
  await page.waitForFunction((f) => document.querySelector('#editor-preview .view').dataset.frame !== f, first);
  await page.check('#editor-hold-key');
  await page.waitForFunction(() => document.querySelector('#editor-preview .view').dataset.frame === 'pose');

  await page.click('#editor-save');
  await page.waitForSelector('#editor-list .animation[data-id]');
  const id = await page.getAttribute('#editor-list .animation', 'data-id');
  assert.ok(id, 'the saved animation is listed with its id');
  const listed = await api(studio, 'GET', '/api/manual');
  assert.equal(listed.status, 200);
  const saved = listed.json.animations.find((a) => String(a.id) === id);
  assert.ok(saved, `GET /api/manual has ${id}`);
  assert.equal(saved.name, 'broad smile');
  assert.equal(saved.emotion, happiness);
  assert.equal(saved.keyframes.length, 5);
  const at = (k, c) => saved.keyframes[k][controls.indexOf(c)];
  assert.ok(Math.abs(at(0, 'AU12') - 0.8) < 1e-3 && Math.abs(at(0, 'AU6') - 0.4) < 1e-3, 'key 1 as set');
  assert.ok(Math.abs(at(2, 'AU12') - 0.5) < 1e-3 && Math.abs(at(2, 'AU25') - 0.3) < 1e-3, 'key 3 as set');
  assert.equal(at(1, 'AU12'), 0, 'key 2 untouched');

  // a second Save updates the same animation (the page keeps the returned id)
  await page.fill('#editor-name', 'broad smile 2');
  await page.click('#editor-save');
  await page.waitForFunction(() => document.querySelector('#editor-list .animation .name')?.textContent === 'broad smile 2');
  assert.equal(await page.locator('#editor-list .animation').count(), 1, 'saved again, not saved twice');

  // reload: still listed; Load brings the keys back
  await page.reload();
  await page.click('#tab-editor');
  await page.waitForSelector(`#editor-list .animation[data-id="${id}"]`);
  await page.click(`#editor-list .animation[data-id="${id}"] .load`);
  assert.equal(await page.inputValue('#editor-name'), 'broad smile 2');
  await page.click('.key-tab[data-key="0"]');
  assert.equal(Number(await page.inputValue(slider('AU12'))), 0.8);
  await page.click('.key-tab[data-key="2"]');
  assert.equal(Number(await page.inputValue(slider('AU25'))), 0.3);

  // Export to bank → the bank view, provenance manual
  await page.click(`#editor-list .animation[data-id="${id}"] .export`);
  await page.waitForSelector(`#editor-list .animation[data-id="${id}"][data-exported]:not([data-exported=""])`);
  const bankId = await page.getAttribute(`#editor-list .animation[data-id="${id}"]`, 'data-exported');
  await page.click('#tab-bank');
  await page.waitForSelector(`#bank .variant[data-id="${bankId}"]`);
  assert.equal(await page.getAttribute(`#bank .variant[data-id="${bankId}"]`, 'data-manual'), '1');
  assert.match(await page.textContent(`#bank .variant[data-id="${bankId}"] .provenance`), /manual/);
  const bank = await api(studio, 'GET', '/api/bank');
  const variant = Object.values(bank.json.emotions).flat().find((v) => v.id === bankId);
  assert.ok(variant, `GET /api/bank has ${bankId}`);
  assert.equal(variant.provenance.manual, true);
  assert.equal(variant.provenance.strategy, 'manual');
  assert.ok(bank.json.emotions[happiness].some((v) => v.id === bankId), 'filed under its emotion');

  // deleting from the bank (confirm() is accepted)
  await page.click(`#bank .variant[data-id="${bankId}"] .delete`);
  await page.waitForSelector(`#bank .variant[data-id="${bankId}"]`, { state: 'detached' });

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
