// Brows on a browless rig in the studio: ICT-FaceKit (../shared/assets, skipped when
// absent) has ARKit brow targets but a brow-less white skin; the server paints brows along
// the brow targets into the .glb the page loads (COLOR_0, mien::rig::glb_with_brows) and the
// page draws them with the rig's own material (face_shading.js). In five face-framed cells
// (neutral, AU4 → browDown, AU1 → browInnerUp, the anger and sadness prototypes, through the
// studio's own control → target map) it asserts that
//  - at rest the brows are darker than the forehead above them (the same columns, shifted
//    up by half the brow-to-eye distance), on both sides;
//  - the dark band follows the targets: AU4 lowers it, AU1 raises its inner half.
// MIEN_WRITE_DOCS=1 writes docs/studio_brows_ict.png (the five cells).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {
  REPO_ROOT, startStudio, stopStudio, launchBrowser, api, getState, readPngInfo, tmpDir, TEST_TIMEOUT_MS,
} from './harness.mjs';

const ICT = path.join(REPO_ROOT, '..', 'shared', 'assets', 'ict-facekit', 'ict_facekit_expressions.glb');
const haveIct = fs.existsSync(ICT);
const SIZE = 300;
const POSES = [
  ['neutral', {}, 'neutral'],
  ['au4', { AU4: 1 }, 'AU4 (browDown)'],
  ['au1', { AU1: 1 }, 'AU1 (browInnerUp)'],
  ['anger', { anger: 1 }, 'anger'],
  ['sadness', { sadness: 1 }, 'sadness'],
];

test('ICT-FaceKit: the studio draws brows that follow the brow targets', {
  timeout: TEST_TIMEOUT_MS,
  skip: haveIct ? false : `no ${ICT} (../shared absent)`,
}, async (t) => {
  const dir = tmpDir('brows');
  const studio = await startStudio({ args: ['--rig', ICT] });
  t.after(() => studio.stop());
  const state = await getState(studio);
  assert.equal(state.eyes.eyes.length, 2, 'the server places two eyes for ICT');
  const poses = {};
  for (const [name, controls] of POSES) {
    const w = state.controls.map((c) => controls[c] ?? controls[c.toLowerCase()] ?? 0);
    const r = await api(studio, 'POST', '/api/preview', { body: { keyframes: [w] } });
    assert.equal(r.status, 200, `POST /api/preview: ${r.text}`);
    poses[name] = r.json.keys[0];
  }
  const weight = (pose, target) => poses[pose][state.targets.indexOf(target)];
  assert.ok(weight('au4', 'browDown_L') > 0.5 && weight('au4', 'browDown_R') > 0.5, 'AU4 drives browDown');
  assert.ok(weight('au1', 'browInnerUp_L') > 0.5 || weight('au1', 'browInnerUp') > 0.5, 'AU1 drives browInnerUp');

  const browser = await launchBrowser();
  t.after(() => browser.close());
  const page = await browser.newPage();
  await page.setViewportSize({ width: 1600, height: 800 });
  await page.goto(studio.url);
  await page.waitForFunction(() => window.mienViewer && window.mienViewer.rigReady && window.mienState);

  const result = await page.evaluate(async ({ POSES, SIZE, poses, targets, eyes }) => {
    const THREE = await import('/vendor/three/three.module.js');
    document.querySelector('main').hidden = true;
    document.querySelector('header').hidden = true;
    const box = document.createElement('div');
    box.style.cssText = `position:absolute;left:0;top:0;display:grid;grid-template-columns:repeat(${POSES.length},${SIZE}px);gap:6px;padding:8px;color:#ccc;font:13px sans-serif;text-align:center`;
    for (const [, , label] of POSES) { const d = document.createElement('div'); d.textContent = label; box.append(d); }
    const cells = POSES.map(([name]) => {
      const el = document.createElement('div');
      el.style.cssText = `width:${SIZE}px;height:${SIZE}px`;
      box.append(el);
      const cell = window.mienViewer.add(el);
      cell.setFrames([poses[name]], { targets, token: name });
      cell.setPose(poses[name]);
      return { name, el, cell };
    });
    document.body.append(box);
    await new Promise((resolve, reject) => {
      const t0 = performance.now();
      const check = () => {
        const waiting = cells.filter((c) => !(c.cell.model && c.cell.shownKey === c.cell.pose));
        if (!waiting.length) resolve();
        else if (performance.now() - t0 > 120000) reject(new Error(`cells never drawn: ${waiting.map((c) => c.name)}`));
        else requestAnimationFrame(check);
      };
      check();
    });
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));

    const gl = document.getElementById('gl');
    const c2 = document.createElement('canvas');
    c2.width = gl.width; c2.height = gl.height;
    const ctx = c2.getContext('2d', { willReadFrequently: true });
    ctx.drawImage(gl, 0, 0);
    const lumOf = (el) => {
      const r = el.getBoundingClientRect();
      const d = ctx.getImageData(Math.round(r.left), Math.round(r.top), SIZE, SIZE).data;
      const o = new Float32Array(SIZE * SIZE);
      for (let i = 0; i < o.length; ++i) o[i] = 0.2126 * d[4 * i] + 0.7152 * d[4 * i + 1] + 0.0722 * d[4 * i + 2];
      return o;
    };
    const lum = Object.fromEntries(cells.map((c) => [c.name, lumOf(c.el)]));

    // the brow vertices: the ones whose colour the painted COLOR_0 darkened below half the
    // mesh's lightest (the base colour face_shading.js keeps per vertex, the skin tone;
    // the cavity term alone darkens by at most 0.3)
    const rest = cells[0].cell;
    rest.scene.updateMatrixWorld(true);
    const meshes = [];
    rest.model.traverse((o) => { if (o.isMesh && o.geometry.getAttribute('color')) meshes.push(o); });
    const cam = rest.camera;
    const toPx = (v) => { const p = v.clone().project(cam); return [(p.x + 1) / 2 * SIZE, (1 - p.y) / 2 * SIZE]; };
    const brow = { left: [], right: [] };
    let midX = 0;
    { const l = eyes.find((e) => e.side === 'left'), r = eyes.find((e) => e.side === 'right'); midX = (l.centre[0] + r.centre[0]) / 2; }
    for (const m of meshes) {
      const col = m.geometry.getAttribute('color'), pos = m.geometry.getAttribute('position'), nrm = m.geometry.getAttribute('normal');
      const v = new THREE.Vector3();
      let lightest = 0;
      for (let i = 0; i < col.count; ++i) lightest = Math.max(lightest, col.getX(i));
      for (let i = 0; i < col.count; ++i) {
        if (col.getX(i) >= 0.5 * lightest || (nrm && nrm.getZ(i) < 0.3)) continue;
        v.fromBufferAttribute(pos, i).applyMatrix4(m.matrixWorld);
        brow[v.x > midX ? 'left' : 'right'].push(toPx(v));
      }
    }
    const eyePx = Object.fromEntries(eyes.map((e) => [e.side, toPx(new THREE.Vector3(...e.centre))]));
    const at = (img, x, y) => img[Math.round(y) * SIZE + Math.round(x)];
    const sides = {};
    for (const side of ['left', 'right']) {
      const px = brow[side];
      if (!px.length) { sides[side] = { vertices: 0 }; continue; }
      const xs = px.map((p) => p[0]), ys = px.map((p) => p[1]);
      const x0 = Math.min(...xs), x1 = Math.max(...xs), yTop = Math.min(...ys), yBot = Math.max(...ys);
      const cy = ys.reduce((a, b) => a + b, 0) / ys.length;
      const gap = eyePx[side][1] - cy;  // brow centre to eye centre, in pixels
      const up = 0.5 * gap;
      const onCell = (y) => y >= 0 && y < SIZE;
      const browLum = px.reduce((a, p) => a + at(lum.neutral, p[0], p[1]), 0) / px.length;
      const fore = px.filter((p) => onCell(p[1] - up));
      const foreLum = fore.reduce((a, p) => a + at(lum.neutral, p[0], p[1] - up), 0) / Math.max(1, fore.length);
      // the dark band's height in a pose: over the brow's columns (inner / outer half),
      // from the forehead sample line to halfway down to the eye, the mean row of the
      // pixels darker than halfway between brow and forehead at rest
      const thresh = (browLum + foreLum) / 2;
      const inner = side === 'left' ? (x) => x < (x0 + x1) / 2 : (x) => x > (x0 + x1) / 2;
      const band = (img, part) => {
        let s = 0, n = 0;
        for (let y = Math.max(0, Math.floor(yTop - up)); y <= Math.min(SIZE - 1, Math.ceil(yBot + 0.5 * gap)); ++y)
          for (let x = Math.floor(x0); x <= Math.ceil(x1); ++x) {
            if (part === 'inner' && !inner(x)) continue;
            if (img[y * SIZE + x] < thresh) { s += y; n++; }
          }
        return n ? s / n : null;
      };
      sides[side] = {
        vertices: px.length, columns: [x0, x1], rows: [yTop, yBot], gap, browLum, foreLum, foreSamples: fore.length,
        band: Object.fromEntries(cells.map((c) => [c.name, band(lum[c.name])])),
        inner: Object.fromEntries(cells.map((c) => [c.name, band(lum[c.name], 'inner')])),
      };
    }
    return { sides, rect: box.getBoundingClientRect().toJSON() };
  }, { POSES, SIZE, poses, targets: state.targets, eyes: state.eyes.eyes });
  t.diagnostic(JSON.stringify(result.sides, (k, v) => (typeof v === 'number' ? Math.round(v * 10) / 10 : v)));

  const out = process.env.MIEN_WRITE_DOCS === '1' ? path.join(REPO_ROOT, 'docs', 'studio_brows_ict.png') : path.join(dir, 'studio_brows_ict.png');
  await page.screenshot({ path: out, clip: result.rect });
  const png = readPngInfo(out);
  assert.ok(png.width >= POSES.length * SIZE, `the picture (${png.width}×${png.height})`);
  t.diagnostic(`picture: ${out}`);

  for (const side of ['left', 'right']) {
    const s = result.sides[side];
    assert.ok(s.vertices >= 20, `${side}: the painted brow's vertices are on show (${s.vertices})`);
    assert.ok(s.foreSamples >= 0.8 * s.vertices, `${side}: the forehead above the brow is in the cell`);
    assert.ok(s.foreLum - s.browLum > 40,
      `${side}: the brow (${s.browLum.toFixed(1)}) is darker than the forehead above it (${s.foreLum.toFixed(1)}) by > 40 grey levels at rest`);
    for (const p of Object.keys(s.band)) assert.ok(s.band[p] !== null && s.inner[p] !== null, `${side}: a dark band in ${p}`);
    assert.ok(s.band.au4 > s.band.neutral + 2,
      `${side}: AU4 (browDown) lowers the dark band: row ${s.band.neutral.toFixed(1)} → ${s.band.au4.toFixed(1)}`);
    assert.ok(s.inner.au1 < s.inner.neutral - 2,
      `${side}: AU1 (browInnerUp) raises its inner half: row ${s.inner.neutral.toFixed(1)} → ${s.inner.au1.toFixed(1)}`);
  }

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
