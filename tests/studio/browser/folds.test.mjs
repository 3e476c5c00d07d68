// The folds' darkening on a real rig keeps skin colours: with the ICT-FaceKit head
// (../shared/assets, skipped when absent), the first eight of an anger run, each shown at
// its apex (reduced motion), have no face pixel bluer than red. Each of a pose's targets
// darkens its folds by up to SHADING.creaseMax of the base colour, and over several
// targets that added up past the whole colour, to negative albedo, drawn as blue-black
// streaks down the nasolabial folds of a snarl (face_shading.js now keeps at least
// 1 - creaseMax of it). Skin, painted brows, lash lines, teeth and the mouth are all
// redder than blue; the background is left out, and so are the eyes (blue-grey sclera
// shading).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {
  REPO_ROOT, startStudio, launchBrowser, startRunFromPage, waitGeneration, getState, TEST_TIMEOUT_MS,
} from './harness.mjs';

const ICT = path.join(REPO_ROOT, '..', 'shared', 'assets', 'ict-facekit', 'ict_facekit_expressions.glb');
const haveIct = fs.existsSync(ICT);

test('ICT-FaceKit: an anger generation\'s folds stay skin-coloured', {
  timeout: TEST_TIMEOUT_MS,
  skip: haveIct ? false : `no ${ICT} (../shared absent)`,
}, async (t) => {
  const studio = await startStudio({ args: ['--rig', ICT] });
  t.after(() => studio.stop());
  const browser = await launchBrowser({ reducedMotion: 'reduce' });
  t.after(() => browser.close());
  const page = await browser.newPage(studio.url);
  await page.setViewportSize({ width: 1440, height: 900 });
  await startRunFromPage(page, 'anger');
  await waitGeneration(page, 1);
  const eyes = (await getState(studio)).eyes.eyes;
  // every cell drawn at its apex (paused: data-frame is the apex frame, not 'none')
  await page.waitForFunction(() => {
    const views = [...document.querySelectorAll('#generation .candidate .view')];
    return views.length === 8 && views.every((v) => /^\d+$/.test(v.dataset.frame || ''));
  });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

  const cells = await page.evaluate(async (eyes) => {
    const THREE = await import('/vendor/three/three.module.js');
    const gl = document.getElementById('gl');
    const c = document.createElement('canvas');
    c.width = gl.width; c.height = gl.height;
    const ctx = c.getContext('2d', { willReadFrequently: true });
    ctx.drawImage(gl, 0, 0);
    const bg = [0x2b, 0x2f, 0x36];   // the cells' background (viewer.js CELL_BG)
    const views = [...document.querySelectorAll('#generation .candidate .view')];
    return views.map((view) => {
      const cell = [...window.mienViewer.cells].find((x) => x.el === view);
      const b = view.getBoundingClientRect();
      const [x0, y0, w, h] = [Math.round(b.left), Math.round(b.top), Math.round(b.width), Math.round(b.height)];
      const d = ctx.getImageData(x0, y0, w, h).data;
      // the eyes: a disc of twice the eyeball's radius round each centre, on the canvas
      const px = (v) => { const p = new THREE.Vector3(...v).project(cell.camera); return [(p.x + 1) / 2 * w, (1 - p.y) / 2 * h]; };
      const discs = eyes.map((e) => {
        const [x, y] = px(e.centre);
        const [x2] = px([e.centre[0] + e.radius, e.centre[1], e.centre[2]]);
        return [x, y, 2 * Math.abs(x2 - x) + 2];
      });
      let cold = 0, face = 0;
      for (let y = 0; y < h; ++y)
        for (let x = 0; x < w; ++x) {
          const i = 4 * (y * w + x);
          if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) <= 12) continue;
          if (discs.some(([ex, ey, r]) => (x - ex) ** 2 + (y - ey) ** 2 < r * r)) continue;
          face++;
          if (d[i + 2] > d[i] + 10) cold++;
        }
      return { frame: view.dataset.frame, cold, face, size: w * h };
    });
  }, eyes);
  t.diagnostic(JSON.stringify(cells));
  for (const [k, c] of cells.entries()) {
    assert.ok(c.face > 0.2 * c.size, `candidate ${k + 1}: its face fills the cell (${c.face} of ${c.size} pixels)`);
    assert.equal(c.cold, 0, `candidate ${k + 1} (frame ${c.frame}): no face pixel bluer than red (${c.cold} of ${c.face})`);
  }
  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
});
