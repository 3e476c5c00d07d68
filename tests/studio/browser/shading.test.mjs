// The studio's face shading beside the CPU renderer's: neutral and the six EMFACS
// prototypes drawn by the studio's viewer (face_shading.js) with the CPU renderer's
// camera (Cell.setFraming('head') = frame_face()) and by `mien-evolver render
// --prototype`, same rig (the default head), same size. Asserts that
//  - folds read in the studio at least as strongly as in the CPU render: the mean change
//    of brightness from neutral to anger inside the brow and nose region is at least
//    0.8 × the CPU render's change there (measured 1.02 ×), and the region gets darker
//    on the whole (the crease term: 1.58 grey levels net at 180 px; −0.26 without it,
//    where the brows only move — the test fails then);
//  - a symmetric pose shades symmetrically: drawn again with the lights mirrored (the key
//    from the other side, SHADING.keySide), neutral, happiness and surprise are the
//    mirror images of their first pictures (mean |first − mirrored second| over the face
//    below a bound measured here);
//  - under the chin reads as a soft shadow, not a dark band: its brightness against the
//    cheeks' is at least 0.85 × the CPU render's (0.73 against 0.83; 0.53 before the
//    lights' bounce from below was raised);
//  - the nose's shadow ends at the nose: the skin between it and the upper lip is lit as
//    the cheeks beside it, in the studio and in the CPU render, while its underside is
//    in shadow (the head of 9da7753 fails: its nose read as a band across the face);
//  - the studio's face framing makes the face fill its cell (and more than the head
//    framing does);
//  - the morph slots (face_shading.js: only a pose's non-zero targets are read) draw the
//    same pixels as three.js's own morph loops.
// MIEN_WRITE_DOCS=1 writes docs/studio_shading.png (CPU renders above, the studio below).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import {
  REPO_ROOT, startStudio, stopStudio, launchBrowser, api, getState, evolverPath, readPngInfo, tmpDir, TEST_TIMEOUT_MS,
} from './harness.mjs';

const SIZE = 180;
const POSES = ['neutral', 'anger', 'happiness', 'sadness', 'fear', 'surprise', 'disgust'];

test('studio shading beside the CPU renderer', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const dir = tmpDir('shading');
  // the CPU renders (the CLI as a user calls it)
  const cpu = {};
  for (const p of POSES) {
    const out = path.join(dir, `${p}.png`);
    const pose = p === 'neutral' ? ['--pose', 'AU1=0'] : ['--prototype', p];
    execFileSync(evolverPath(), ['render', ...pose, '--size', String(SIZE), '-o', out], { stdio: 'pipe' });
    cpu[p] = `data:image/png;base64,${fs.readFileSync(out).toString('base64')}`;
  }

  const studio = await startStudio();
  t.after(() => studio.stop());
  const state = await getState(studio);
  // each prototype's pose on the rig's targets, through the studio's own control → target map
  const poses = {};
  for (const p of POSES) {
    const w = state.controls.map((c) => (c.toLowerCase() === p ? 1 : 0));
    const r = await api(studio, 'POST', '/api/preview', { body: { keyframes: [w] } });
    assert.equal(r.status, 200, `POST /api/preview: ${r.text}`);
    poses[p] = r.json.keys[0];
  }
  if (POSES.slice(1).some((p) => poses[p].every((x) => x === 0))) assert.fail('every prototype moves some target');

  const browser = await launchBrowser();
  t.after(() => browser.close());
  const page = await browser.newPage();
  await page.setViewportSize({ width: 1440, height: 900 });
  await page.goto(studio.url);
  await page.waitForFunction(() => window.mienViewer && window.mienViewer.rigReady && window.mienState);

  const result = await page.evaluate(async ({ POSES, SIZE, cpu, poses, targets }) => {
    const THREE = await import('/vendor/three/three.module.js');
    document.querySelector('main').hidden = true;
    document.querySelector('header').hidden = true;
    const box = document.createElement('div');
    box.id = 'shading-compare';
    box.style.cssText = `position:absolute;left:0;top:0;display:grid;grid-template-columns:110px repeat(${POSES.length},${SIZE}px);gap:6px;padding:8px;color:#ccc;font:13px sans-serif;align-items:center`;
    const label = (t) => { const d = document.createElement('div'); d.textContent = t; return d; };
    box.append(label(''), ...POSES.map(label));
    box.append(label('CPU renderer'));
    const imgs = POSES.map((p) => { const i = new Image(SIZE, SIZE); i.src = cpu[p]; box.append(i); return i; });
    const rows = {};
    for (const [row, framing] of [['studio', 'head'], ['studio face', 'face']]) {
      box.append(label(row === 'studio' ? 'studio (same camera)' : 'studio (face framing)'));
      rows[row] = POSES.map((p) => {
        const el = document.createElement('div');
        el.style.cssText = `width:${SIZE}px;height:${SIZE}px`;
        box.append(el);
        const cell = window.mienViewer.add(el);
        cell.setFraming(framing);
        cell.setFrames([poses[p]], { targets, token: p });
        cell.setPose(poses[p]);
        return { p, el, cell };
      });
    }
    document.body.append(box);
    await Promise.all(imgs.map((i) => i.decode()));
    // wait until every cell has been drawn with its pose
    await new Promise((resolve, reject) => {
      const t0 = performance.now();
      const check = () => {
        const waiting = Object.values(rows).flat().filter((r) => !(r.cell.model && r.cell.shownKey === r.cell.pose));
        if (!waiting.length) resolve();
        else if (performance.now() - t0 > 120000) reject(new Error(`cells never drawn: ${waiting.map((r) => r.p)}`));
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
    const lum = (d) => { const o = new Float32Array(d.length / 4); for (let i = 0; i < o.length; ++i) o[i] = 0.2126 * d[4 * i] + 0.7152 * d[4 * i + 1] + 0.0722 * d[4 * i + 2]; return o; };
    const cellLum = (el) => { const r = el.getBoundingClientRect(); return lum(ctx.getImageData(Math.round(r.left), Math.round(r.top), SIZE, SIZE).data); };
    const imgLum = (img) => { const c = document.createElement('canvas'); c.width = c.height = SIZE; const x = c.getContext('2d'); x.drawImage(img, 0, 0, SIZE, SIZE); return lum(x.getImageData(0, 0, SIZE, SIZE).data); };
    const studio = Object.fromEntries(rows.studio.map((r) => [r.p, cellLum(r.el)]));
    const cpuL = Object.fromEntries(POSES.map((p, i) => [p, imgLum(imgs[i])]));

    // the brow and nose region: the upper half of the face box's central 60 %, projected
    // with the studio cell's camera (the same camera as the CPU's)
    const cam = rows.studio[0].cell.camera;
    const fb = window.mienViewer.rig.faceBox;
    const proj = (x, y) => { const v = new THREE.Vector3(x, y, fb.max.z).project(cam); return [(v.x + 1) / 2 * SIZE, (1 - v.y) / 2 * SIZE]; };
    const w = fb.max.x - fb.min.x, hgt = fb.max.y - fb.min.y;
    const [rx0, ry0] = proj(fb.min.x + 0.2 * w, fb.max.y);
    const [rx1, ry1] = proj(fb.max.x - 0.2 * w, fb.max.y - 0.5 * hgt);
    const region = [Math.max(0, Math.floor(rx0)), Math.max(0, Math.floor(ry0)), Math.min(SIZE, Math.ceil(rx1)), Math.min(SIZE, Math.ceil(ry1))];
    const change = (a, b) => {
      let s = 0, n = 0;
      for (let y = region[1]; y < region[3]; ++y) for (let x = region[0]; x < region[2]; ++x) { s += Math.abs(a[y * SIZE + x] - b[y * SIZE + x]); n++; }
      return s / n;
    };
    // net darkening (neutral − pose, signed): a brow that only moves darkens where it
    // comes and lightens where it leaves; folds and creases darken
    const darkening = (a, b) => {
      let s = 0, n = 0;
      for (let y = region[1]; y < region[3]; ++y) for (let x = region[0]; x < region[2]; ++x) { s += a[y * SIZE + x] - b[y * SIZE + x]; n++; }
      return s / n;
    };
    // mirror error about the image's centre column (the camera looks at the head's centre)
    // over pixels that show the face in either picture: `a` against `b` mirrored (b = a:
    // the picture against its own mirror image)
    const mirror = (a, b = a) => {
      const bg = a[0];
      let s = 0, n = 0;
      for (let y = 0; y < SIZE; ++y) for (let x = 0; x < SIZE; ++x) {
        const l = a[y * SIZE + x], r = b[y * SIZE + SIZE - 1 - x];
        if (Math.abs(l - bg) < 4 && Math.abs(r - bg) < 4) continue;
        s += Math.abs(l - r); n++;
      }
      return n ? s / n : 0;
    };
    const coverage = (a) => { const bg = a[0]; let n = 0; for (const v of a) if (Math.abs(v - bg) > 6) n++; return n / a.length; };
    // the face's height in the face-framed cell: rows of the cell that show something
    const faceRows = (a) => { const bg = a[0]; let top = -1, bot = -1; for (let y = 0; y < SIZE; ++y) { let any = false; for (let x = 0; x < SIZE; ++x) if (Math.abs(a[y * SIZE + x] - bg) > 6) { any = true; break; } if (any) { if (top < 0) top = y; bot = y; } } return top < 0 ? 0 : bot - top + 1; };
    const faceCell = cellLum(rows['studio face'][0].el);
    // under the chin: the central strip (40 % of the face box's width) from the chin to
    // 10 % of the face's height below it, against the same strip at the cheeks' height
    // (40 % of the face's height above the chin); a surface facing down is lit by the
    // bounce from below, so it reads as a soft shadow, not as a dark band
    const [cx0] = proj(fb.min.x + 0.3 * w, 0);
    const [cx1] = proj(fb.max.x - 0.3 * w, 0);
    const chin = fb.userData.chinY;
    const rowOf = (y) => Math.round(proj(0, y)[1]);
    const strip = (a, y0, y1) => {
      let s = 0, n = 0;
      for (let y = Math.max(0, Math.min(y0, y1)); y < Math.min(SIZE, Math.max(y0, y1)); ++y)
        for (let x = Math.max(0, Math.floor(cx0)); x < Math.min(SIZE, Math.ceil(cx1)); ++x) { s += a[y * SIZE + x]; n++; }
      return n ? s / n : 0;
    };
    const chinBand = (a) => strip(a, rowOf(chin), rowOf(chin - 0.1 * hgt)) / strip(a, rowOf(chin + 0.35 * hgt), rowOf(chin + 0.45 * hgt));
    // under the nose: the nose's underside on the default head (tools/rig/src/head.cpp,
    // `relief`: the tip at y −36 mm, back to the lip by −45 mm; the nostrils at ±7.5 mm)
    // against the cheeks beside it at the same rows (|x| 28–40 mm): a soft shadow with
    // the nostrils in it, not a brown band across the face
    const boxMean = (a, x0, x1, y0, y1) => {
      let s = 0, n = 0;
      const [px0] = proj(x0, 0), [px1] = proj(x1, 0);
      for (let y = Math.max(0, Math.min(rowOf(y0), rowOf(y1))); y <= Math.min(SIZE - 1, Math.max(rowOf(y0), rowOf(y1))); ++y)
        for (let x = Math.max(0, Math.round(Math.min(px0, px1))); x <= Math.min(SIZE - 1, Math.round(Math.max(px0, px1))); ++x) { s += a[y * SIZE + x]; n++; }
      return n ? s / n : 0;
    };
    const noseBand = (a) => boxMean(a, -0.012, 0.012, -0.045, -0.037) /
      (0.5 * (boxMean(a, -0.040, -0.028, -0.045, -0.037) + boxMean(a, 0.028, 0.040, -0.045, -0.037)));
    // the nose's sides (tools/rig/src/head.cpp, `relief`: a ridge of half-width 6–10 mm
    // from the root to the tip): its flank on the key's side (the viewer's left) against
    // the other one, at the nose's middle (y −25 … −10 mm, |x| 5–11 mm)
    const noseSides = (a) => boxMean(a, -0.011, -0.005, -0.025, -0.010) / boxMean(a, 0.005, 0.011, -0.025, -0.010);
    const lipBand = (a) => boxMean(a, -0.012, 0.012, -0.051, -0.046) /
      (0.5 * (boxMean(a, -0.040, -0.028, -0.051, -0.046) + boxMean(a, 0.028, 0.040, -0.051, -0.046)));

    // the morph slots (face_shading.js) draw what three.js's own morph loops draw: the
    // same cells again with the slots off, pixel by pixel
    const slotsOf = (cell) => { let n; cell.model.traverse((o) => { if (o.isMesh && n === undefined && o.morphTargetInfluences) n = o.material.defines.MIEN_MORPH_SLOTS; }); return n; };
    const slotted = rows.studio.filter((r) => slotsOf(r.cell) !== undefined).map((r) => r.p);
    const shading = await import('/app/face_shading.js');
    // every cell of the first row drawn again with its pose
    const redrawn = () => new Promise((resolve, reject) => {
      const t0 = performance.now();
      const check = () => {
        if (rows.studio.every((r) => r.cell.shownKey === r.cell.pose)) resolve();
        else if (performance.now() - t0 > 120000) reject(new Error('cells never drawn again'));
        else requestAnimationFrame(check);
      };
      check();
    });
    shading.SHADING.morphSlots = false;
    for (const r of rows.studio) r.cell.restart();
    await redrawn();
    shading.SHADING.morphSlots = true;
    ctx.drawImage(gl, 0, 0);
    let slotDiffMax = 0, slotDiffSum = 0, slotN = 0;
    for (const r of rows.studio) {
      const b = cellLum(r.el), a = studio[r.p];
      for (let i = 0; i < a.length; ++i) { const d = Math.abs(a[i] - b[i]); slotDiffMax = Math.max(slotDiffMax, d); slotDiffSum += d; slotN++; }
    }
    // the same cells with the lights mirrored (the key from the viewer's right): a pose
    // that deforms and shades symmetrically gives the mirror image of its first picture
    shading.SHADING.keySide = -1;
    for (const r of rows.studio) r.cell.setFraming(r.cell.framing);
    await redrawn();
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    ctx.drawImage(gl, 0, 0);
    const mirrored = Object.fromEntries(rows.studio.map((r) => [r.p, cellLum(r.el)]));
    shading.SHADING.keySide = 1;
    for (const r of rows.studio) r.cell.setFraming(r.cell.framing);
    await redrawn();
    return {
      slotted, slotDiffMax, slotDiffMean: slotDiffSum / slotN,
      region,
      studioAnger: change(studio.neutral, studio.anger),
      cpuAnger: change(cpuL.neutral, cpuL.anger),
      studioDarker: darkening(studio.neutral, studio.anger),
      cpuDarker: darkening(cpuL.neutral, cpuL.anger),
      studioMirror: Object.fromEntries(['neutral', 'happiness', 'surprise'].map((p) => [p, mirror(studio[p], mirrored[p])])),
      studioOneSided: mirror(studio.neutral),
      cpuMirror: { neutral: mirror(cpuL.neutral), happiness: mirror(cpuL.happiness) },
      coverageHead: coverage(studio.neutral),
      coverageFace: coverage(faceCell),
      faceRows: faceRows(faceCell),
      studioChin: chinBand(studio.neutral),
      cpuChin: chinBand(cpuL.neutral),
      studioNose: noseBand(studio.neutral),
      cpuNose: noseBand(cpuL.neutral),
      studioNoseSides: noseSides(studio.neutral),
      cpuNoseSides: noseSides(cpuL.neutral),
      studioLip: lipBand(studio.neutral),
      cpuLip: lipBand(cpuL.neutral),
      rect: box.getBoundingClientRect().toJSON(),
    };
  }, { POSES, SIZE, cpu, poses, targets: state.targets });
  t.diagnostic(JSON.stringify(result));

  const out = process.env.MIEN_WRITE_DOCS === '1' ? path.join(REPO_ROOT, 'docs', 'studio_shading.png') : path.join(dir, 'studio_shading.png');
  await page.screenshot({ path: out, clip: result.rect });
  const png = readPngInfo(out);
  assert.ok(png.width >= 7 * SIZE, `the side-by-side picture (${png.width}×${png.height})`);
  t.diagnostic(`side by side: ${out}`);


  assert.ok(result.region[2] - result.region[0] > 20 && result.region[3] - result.region[1] > 20, `a brow/nose region of some size: ${result.region}`);
  assert.ok(result.studioAnger >= 0.8 * result.cpuAnger,
    `anger changes the brow and nose region in the studio (${result.studioAnger.toFixed(2)}) at least 0.8 × as much as in the CPU render (${result.cpuAnger.toFixed(2)})`);
  assert.ok(result.studioDarker > 0.75,
    `anger's folds darken the brow and nose region in the studio: net ${result.studioDarker.toFixed(2)} grey levels darker than neutral ` +
    '(measured 1.58 with the crease term, −0.26 without it)');
  for (const [p, e] of Object.entries(result.studioMirror))
    assert.ok(e < 1, `the symmetric ${p} pose shades symmetrically in the studio: with the lights mirrored it is its own mirror image within ${e.toFixed(2)} grey levels`);
  // and the comparison can fail: one picture against its own mirror image differs by the key's side
  assert.ok(result.studioOneSided > 4, `the key light is to one side: neutral against its own mirror image differs by ${result.studioOneSided.toFixed(2)} grey levels`);
  assert.ok(result.studioChin >= 0.85 * result.cpuChin,
    `under the chin reads as a soft shadow, not a dark band: ${result.studioChin.toFixed(2)} of the cheeks' brightness ` +
    `(the CPU render ${result.cpuChin.toFixed(2)}; 0.53 with the old dark ground bounce, 0.73 with the warm one)`);
  // the nose's shadow is under the nose and ends there: the skin between the nose and
  // the upper lip is lit as the cheeks beside it (measured 1.06 in the studio, 1.02 in the
  // CPU render; 0.91 and 0.79 with the head and shading of 9da7753, whose nose turned back
  // over 14 mm and read in the studio as a brown band across the face), and the nose's
  // underside, with the nostrils painted in it, is darker than the cheeks (0.70 and 0.58)
  for (const [where, lip, nose] of [['studio', result.studioLip, result.studioNose], ['CPU render', result.cpuLip, result.cpuNose]]) {
    assert.ok(lip >= 0.95, `in the ${where}, the skin between the nose and the upper lip is lit as the cheeks beside it: ${lip.toFixed(2)} of their brightness`);
    assert.ok(nose < 0.85, `in the ${where}, the nose's underside is in shadow: ${nose.toFixed(2)} of the cheeks' brightness`);
  }
  // the nose has sides, as in the CPU render: its flank on the key's side lit more than the
  // other (measured 1.24 in the studio, 1.14 in the CPU render; about 1 with the symmetric
  // lights this page had until 2026-12-21, when the nose read only by the shadow under it)
  assert.ok(result.studioNoseSides >= 0.95 * result.cpuNoseSides && result.cpuNoseSides > 1.05,
    `the nose's lit flank is ${result.studioNoseSides.toFixed(2)} × the other in the studio (the CPU render ${result.cpuNoseSides.toFixed(2)})`);
  assert.ok(result.coverageFace > 1.3 * result.coverageHead && result.coverageFace > 0.45,
    `the face framing fills the cell (${result.coverageFace.toFixed(2)} of it, head framing ${result.coverageHead.toFixed(2)})`);

  assert.ok(result.slotted.length >= 4, `most prototypes draw through the morph slots (${result.slotted})`);
  assert.ok(result.slotDiffMax <= 3 && result.slotDiffMean < 0.05,
    `the morph slots draw what three.js's morph loops draw: largest difference ${result.slotDiffMax.toFixed(2)} grey levels, mean ${result.slotDiffMean.toFixed(4)}`);
  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
