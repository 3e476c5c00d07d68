// Faces big enough to judge (issue 22 item 2) and what stands next to them (item 7):
//  - at 1440×900 the face (brows to chin, the rig's face box projected with the cell's
//    camera) fills most of its cell's height; at 1024×768 it stays >= 150 px tall;
//  - the focus view opens by keyboard (F) and by mouse (the cell's ⤢ button), shows the
//    candidate large (face >= 2 × its grid height) with one cell per keyframe, follows
//    ←/→, rates with q..p, and closes with Escape and with its ✕ button;
//  - each `mien` candidate is labelled with the designer model's predicted rating (1–10),
//    and the state carries the surrogate's rank of each in the population;
//  - the stats of this one-generation run draw its figures as dots on two labelled axes.
//  - on Face Cap (../shared/assets, skipped when absent), whose mesh is modelled z-up and
//    turned upright by its nodes, the face box is found in world space: it reaches well
//    above the eyes, where the brows are (in the mesh's own axes it ended just above the
//    eyes and the grid cut the brows off).
// MIEN_WRITE_DOCS=1 writes docs/studio_focus.png (the focus view) and
// docs/studio_generation_1024.png (the grid at 1024×768).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {
  REPO_ROOT, startStudio, stopStudio, launchBrowser, startRunApi, waitGeneration, api, tmpDir, TEST_TIMEOUT_MS,
} from './harness.mjs';

// Height in CSS pixels of the face box (brows to chin) as drawn in the cell of `sel`.
function faceHeight(page, sel) {
  return page.evaluate(async (s) => {
    const THREE = await import('/vendor/three/three.module.js');
    const el = document.querySelector(s);
    const cell = [...window.mienViewer.cells].find((c) => c.el === el);
    const r = el.getBoundingClientRect();
    cell.placeCamera(r.width / r.height);
    const fb = window.mienViewer.rig.faceBox;
    const c = fb.getCenter(new THREE.Vector3());
    const top = new THREE.Vector3(c.x, fb.max.y, fb.max.z).project(cell.camera);
    const bot = new THREE.Vector3(c.x, fb.userData.chinY, fb.max.z).project(cell.camera);
    return { face: ((top.y - bot.y) / 2) * r.height, cell: r.height, width: r.width };
  }, sel);
}

const shot = (name) => (process.env.MIEN_WRITE_DOCS === '1' ? path.join(REPO_ROOT, 'docs', name) : path.join(tmpDir('shot'), name));

test('faces fill their cells; the focus view opens and closes by keyboard and mouse', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const studio = await startStudio();
  t.after(() => studio.stop());
  const started = await startRunApi(studio, 'anger', { population: 60, max_generations: 4, seed: 5 });
  assert.equal(started.run.strategy, 'mien', 'the default strategy');
  const browser = await launchBrowser();
  t.after(() => browser.close());
  const page = await browser.newPage();
  await page.setViewportSize({ width: 1440, height: 900 });
  await page.goto(studio.url);
  await waitGeneration(page, 1);

  const big = await faceHeight(page, '.candidate[data-index="0"] .view');
  t.diagnostic(`1440×900: face ${big.face.toFixed(0)} px tall in a ${big.width.toFixed(0)}×${big.cell.toFixed(0)} cell`);
  assert.ok(big.face >= 0.7 * big.cell, `at 1440×900 the face fills most of its cell: ${big.face.toFixed(0)} of ${big.cell.toFixed(0)} px`);

  // what predicts the rating, labelled, for every candidate (generation 1: the model's prior)
  const labels = await page.$$eval('#generation .candidate', (els) => els.map((e) => [e.dataset.figure, e.querySelector('.figure').textContent.trim()]));
  for (const [kind, text] of labels) {
    assert.equal(kind, 'predicted', `a mien candidate shows the designer model's prediction: ${text}`);
    const m = /^predicted (\d+(\.\d)?)$/.exec(text);
    assert.ok(m && Number(m[1]) >= 0 && Number(m[1]) <= 11, `labelled "predicted <rating>": ${text}`);
  }

  // the server's figures behind the labels: the prediction and the surrogate's rank among
  // the 60 scored members
  const cands = await page.evaluate(() => window.mienState.run.candidates);
  for (const c of cands) {
    assert.ok(Number.isFinite(c.predicted) && Number.isFinite(c.predicted_sd) && c.predicted_sd >= 0, `a prediction with its s.d.: ${c.predicted} ± ${c.predicted_sd}`);
    assert.equal(c.population, 60, 'ranked among the whole population');
    assert.ok(Number.isInteger(c.surrogate_rank) && c.surrogate_rank >= 1 && c.surrogate_rank <= 60, `a rank in 1..60: ${c.surrogate_rank}`);
  }
  const ranked = [...cands].sort((a, b) => a.surrogate_rank - b.surrogate_rank);
  for (let i = 1; i < ranked.length; ++i)
    assert.ok(ranked[i].surrogate <= ranked[i - 1].surrogate, 'a better rank is a higher surrogate score');

  // keyboard: select 3, F opens, → moves, a rating key rates the focused one, Escape closes
  await page.keyboard.press('3');
  await page.keyboard.press('f');
  await page.waitForSelector('#focus:not([hidden])');
  assert.equal(await page.getAttribute('#focus', 'data-index'), '2');
  assert.equal(await page.isHidden('#candidates'), true, 'the grid gives way to the focus view');
  const keys = (await page.evaluate(() => window.mienState.run.candidates[2].keys.length));
  assert.equal(await page.locator('#focus .focus-key').count(), keys, 'one cell per keyframe');
  await page.waitForFunction(() => {
    const el = document.querySelector('#focus .focus-view');
    const cell = [...window.mienViewer.cells].find((c) => c.el === el);
    return cell && cell.model && cell.drawnToken === cell.token;
  });
  const focused = await faceHeight(page, '#focus .focus-view');
  t.diagnostic(`focus view: face ${focused.face.toFixed(0)} px tall in a ${focused.width.toFixed(0)}×${focused.cell.toFixed(0)} cell`);
  assert.ok(focused.face >= 2 * big.face * 0.95, `the focus view shows the face large: ${focused.face.toFixed(0)} px vs ${big.face.toFixed(0)} in the grid`);
  await page.mouse.move(0, 899);
  await page.screenshot({ path: shot('studio_focus.png') });
  await page.keyboard.press('ArrowRight');
  await page.waitForSelector('#focus[data-index="3"]');
  await page.keyboard.press('u');   // rate 7
  await page.waitForFunction(() => window.mienState.run.candidates[3].rating === 7);
  await page.waitForFunction(() => document.querySelector('#focus .rating').textContent.trim() === '7');
  await page.keyboard.press('Escape');
  await page.waitForSelector('#focus', { state: 'hidden' });
  assert.equal(await page.isVisible('#candidates'), true, 'Escape brings the eight back');
  assert.equal(await page.getAttribute('#generation', 'data-generation'), '1', 'Escape did not breed (Enter is next generation outside the focus view)');

  // mouse: the ⤢ button of cell 5 opens, the ✕ button closes
  await page.click('.candidate[data-index="4"] .focus-open');
  await page.waitForSelector('#focus[data-index="4"]:not([hidden])');
  await page.click('#focus-close');
  await page.waitForSelector('#focus', { state: 'hidden' });
  await waitGeneration(page, 1);

  // 1024×768: faces stay >= 150 px tall
  await page.setViewportSize({ width: 1024, height: 768 });
  await page.waitForFunction(() => document.querySelector('.candidate .view').getBoundingClientRect().width < 260);
  const small = await faceHeight(page, '.candidate[data-index="0"] .view');
  t.diagnostic(`1024×768: face ${small.face.toFixed(0)} px tall in a ${small.width.toFixed(0)}×${small.cell.toFixed(0)} cell`);
  assert.ok(small.face >= 150, `at 1024 px wide the face is >= 150 px tall: ${small.face.toFixed(0)}`);
  await page.waitForFunction(() => document.querySelector('#generation').dataset.ready === '1');
  await page.screenshot({ path: shot('studio_generation_1024.png'), fullPage: false });

  // the stats of this one-generation run: ratings and surrogate on their own labelled
  // axes, the generation drawn as dots
  // (rate the eight and end it satisfied: a run of one generation)
  for (const c of await page.evaluate(() => window.mienState.run.candidates)) {
    const r = await api(studio, 'POST', '/api/rate', { body: { id: c.id, rating: c.rating || 5 } });
    assert.equal(r.status, 200, r.text);
  }
  const done = await api(studio, 'POST', '/api/satisfied', { body: {} });
  assert.equal(done.status, 200, done.text);
  await page.setViewportSize({ width: 1440, height: 900 });
  await page.click('#tab-stats');
  await page.waitForSelector('#stats svg.run-plot');
  const plot = await page.$eval('#stats svg.run-plot', (svg) => ({
    labels: [...svg.querySelectorAll('.axis-label')].map((e) => e.textContent),
    dots: [...svg.querySelectorAll('circle.dot')].map((c) => c.getAttribute('class')),
  }));
  assert.ok(plot.labels.includes('rating (1–10)') && plot.labels.some((l) => /^surrogate \(0–\d+\)$/.test(l)), `labelled axes: ${plot.labels}`);
  assert.ok(plot.dots.some((c) => c.includes('best-subj')), `the generation's best rating is a dot: ${plot.dots}`);
  assert.ok(plot.dots.some((c) => c.includes('best-surr')), `the generation's best surrogate is a dot: ${plot.dots}`);

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});

// The studio on a rig of ../shared, with one 300 × 300 px cell added to the page once the
// rig has loaded (window.rigCell, its model's world matrices up to date). Returns the page.
async function pageWithRigCell(t, rig) {
  const studio = await startStudio({ args: ['--rig', rig] });
  t.after(() => studio.stop());
  const browser = await launchBrowser();
  t.after(() => browser.close());
  const page = await browser.newPage();
  await page.goto(studio.url);
  await page.waitForFunction(() => window.mienViewer && window.mienViewer.rigReady);
  await page.evaluate(async () => {
    const el = document.createElement('div');
    el.style.cssText = 'width:300px;height:300px';
    document.body.append(el);
    const cell = window.mienViewer.add(el);
    await new Promise((resolve) => { const check = () => (cell.model ? resolve() : requestAnimationFrame(check)); check(); });
    cell.model.updateMatrixWorld(true);
    window.rigCell = cell;
  });
  return page;
}

const FACECAP = path.join(REPO_ROOT, '..', 'shared', 'assets', 'facecap', 'facecap_decoded.glb');
test('Face Cap (a z-up mesh turned by its nodes): the face box holds brows to chin', {
  timeout: TEST_TIMEOUT_MS,
  skip: fs.existsSync(FACECAP) ? false : `no ${FACECAP} (../shared absent)`,
}, async (t) => {
  const page = await pageWithRigCell(t, FACECAP);
  const r = await page.evaluate(async () => {
    const THREE = await import('/vendor/three/three.module.js');
    const cell = window.rigCell;
    // Face Cap's eyeballs: the nodes eyeLeft and eyeRight
    const eyeY = ['eyeLeft', 'eyeRight'].map((n) => new THREE.Box3().setFromObject(cell.model.getObjectByName(n)).getCenter(new THREE.Vector3()).y);
    const fb = window.mienViewer.rig.faceBox;
    return { eyeY: (eyeY[0] + eyeY[1]) / 2, min: fb.min.y, max: fb.max.y, chin: fb.userData.chinY };
  });
  t.diagnostic(JSON.stringify(r));
  assert.ok(r.eyeY > r.chin && r.eyeY < r.max, `the eyes (y ${r.eyeY.toFixed(3)}) lie between the chin (${r.chin.toFixed(3)}) and the box's top (${r.max.toFixed(3)})`);
  // measured 0.39 (0.50 with each target's box at 0.3 of its peak); in the mesh's own
  // axes 0.15 (the box ended just above the eyes, and its chin, 1.85, lay outside it)
  const above = (r.max - r.eyeY) / (r.eyeY - r.chin);
  assert.ok(above >= 0.3, `the box reaches above the eyes by ${above.toFixed(2)} of the eyes' height over the chin (the brows and their raise)`);
});

// ICT-FaceKit's own 68 facial landmarks (vertex_indices.json, the iBUG 300-W scheme: 8 the
// chin, 17–26 the brows) say where its face is, independently of the studio's face box.
const ICT = path.join(REPO_ROOT, '..', 'shared', 'assets', 'ict-facekit');
test('ICT-FaceKit (brow targets that drag the scalp): the face box holds brows to chin, no more', {
  timeout: TEST_TIMEOUT_MS,
  skip: fs.existsSync(ICT) ? false : `no ${ICT} (../shared absent)`,
}, async (t) => {
  const landmarks = JSON.parse(fs.readFileSync(path.join(ICT, 'vertex_indices.json'), 'utf8')).idx_to_landmark_verts;
  const page = await pageWithRigCell(t, path.join(ICT, 'ict_facekit_expressions.glb'));
  const r = await page.evaluate(async ({ chin, brows }) => {
    const THREE = await import('/vendor/three/three.module.js');
    const cell = window.rigCell;
    let mesh = null;  // ICT's one mesh: the one with morph targets (not a drawn eyeball)
    cell.model.traverse((o) => { if (o.isMesh && !mesh && o.geometry.morphAttributes.position) mesh = o; });
    const at = (i) => new THREE.Vector3().fromBufferAttribute(mesh.geometry.getAttribute('position'), i).applyMatrix4(mesh.matrixWorld);
    const chinY = at(chin).y, browY = Math.max(...brows.map((i) => at(i).y));
    const fb = window.mienViewer.rig.faceBox;
    cell.placeCamera(1);
    const px = (y) => ((new THREE.Vector3(0, y, fb.max.z).project(cell.camera).y + 1) / 2) * 300;
    return { chinY, browY, min: fb.min.y, max: fb.max.y, facePx: px(browY) - px(chinY) };
  }, { chin: landmarks[8], brows: landmarks.slice(17, 27) });
  t.diagnostic(JSON.stringify(r));
  const face = r.browY - r.chinY;
  assert.ok(r.min <= r.chinY && r.max >= r.browY, `the box (${r.min.toFixed(3)}..${r.max.toFixed(3)}) holds the chin (${r.chinY.toFixed(3)}) and the brows (${r.browY.toFixed(3)})`);
  // measured 1.31 (the brows' raise and the jaw's drop to spare; the face 203 px of a 300 px
  // cell); with each target's box at 0.3 of its peak, 1.87 (the scalp to the crown and
  // the neck; 145 px)
  const ratio = (r.max - r.min) / face;
  assert.ok(ratio <= 1.35, `the box is ${ratio.toFixed(2)} × the brows-to-chin height (the face, not the head)`);
  t.diagnostic(`brows to chin: ${r.facePx.toFixed(0)} px of a 300 px cell`);
});
