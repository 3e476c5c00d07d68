// The eyeballs the page draws for rigs whose own eyes show nothing (state.eyes, from
// mien/rig/eyes.hpp): with the ICT-FaceKit head (../shared/assets, skipped when absent)
// the manual editor's preview has two eyeball meshes inside the head, in its sockets,
// showing an iris where the eye looks; AU61 (eyes turn left) turns both towards the
// subject's left (+x), in the scene and on the canvas.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { startStudio, stopStudio, launchBrowser, getState, REPO_ROOT, TEST_TIMEOUT_MS } from './harness.mjs';

const ICT = path.join(REPO_ROOT, '..', 'shared', 'assets', 'ict-facekit', 'ict_facekit_expressions.glb');
const haveIct = fs.existsSync(ICT);
const slider = (control) => `#editor input[type=range][data-control="${control}"]`;

// The editor preview's cell: its eyeballs (world position, radius, rotation, the
// world direction of the eye's front), the head's world bounds (the model alone), and
// on the canvas, around each eye, the centroid of the iris-coloured pixels the eyeballs
// put there (the cell is drawn once more without them to tell their pixels from the
// skin's: a skin tone is as brown as the iris).
function inspect(page, placement) {
  const forward = Object.fromEntries(placement.eyes.map((e) => [`eyeball-${e.side}`, e.forward || [0, 0, 1]]));
  return page.evaluate(async (forward) => {
    const viewer = window.mienViewer;
    const cell = [...viewer.cells].find((c) => c.el.closest('#editor-preview'));
    if (!cell || !cell.model) return null;
    cell.scene.updateMatrixWorld(true);
    const Box3 = viewer.rig.box.constructor;
    const head = new Box3().setFromObject(cell.model);
    const gl = document.getElementById('gl');
    const snapshot = () => {
      const c = document.createElement('canvas');
      c.width = gl.width; c.height = gl.height;
      const ctx = c.getContext('2d', { willReadFrequently: true });
      ctx.drawImage(gl, 0, 0);
      return ctx;
    };
    if (!cell.pose) throw new Error('the preview holds no pose to draw again');
    const redrawn = () => new Promise((resolve, reject) => {
      cell.shownKey = null;
      const t0 = performance.now();
      const check = () => {
        if (cell.shownKey === cell.pose) requestAnimationFrame(() => resolve());
        else if (performance.now() - t0 > 60000) reject(new Error('the preview was not drawn again within 60 s'));
        else requestAnimationFrame(check);
      };
      requestAnimationFrame(check);
    });
    const ctx = snapshot();
    for (const g of cell.eyes) g.visible = false;
    await redrawn();
    const bare = snapshot();
    for (const g of cell.eyes) g.visible = true;
    await redrawn();
    const r = cell.el.getBoundingClientRect();
    const toScreen = (v) => {
      const p = v.clone().project(cell.camera);
      return [r.left + (p.x + 1) / 2 * r.width, r.top + (1 - p.y) / 2 * r.height];
    };
    const eyes = cell.eyes.map((g) => {
      const mesh = g.children.find((o) => o.isMesh);
      const centre = g.getWorldPosition(g.position.clone());
      const box = new Box3().setFromObject(g);
      const radius = mesh ? mesh.geometry.parameters.radius : 0;
      // the eye's front at rest: the placement's forward in the group's frame
      const fwd = g.position.clone().set(...(forward[g.name] || [0, 0, 1])).normalize();
      const front = fwd.applyQuaternion(g.getWorldQuaternion(g.quaternion.clone()));
      // iris pixels (brown: red well above blue) in a window of twice the eye's radius,
      // where the eyeballs change the picture
      const [cx, cy] = toScreen(centre);
      const edge = toScreen(centre.clone().setX(centre.x + radius));
      const w = Math.max(3, Math.ceil(Math.abs(edge[0] - cx) * 2));
      const x0 = Math.round(cx - w), y0 = Math.round(cy - w);
      const d = ctx.getImageData(x0, y0, 2 * w + 1, 2 * w + 1).data;
      const b = bare.getImageData(x0, y0, 2 * w + 1, 2 * w + 1).data;
      let n = 0, sx = 0, light = 0;
      for (let y = 0; y <= 2 * w; ++y) {
        for (let x = 0; x <= 2 * w; ++x) {
          const i = 4 * (y * (2 * w + 1) + x);
          if (Math.abs(d[i] - b[i]) + Math.abs(d[i + 1] - b[i + 1]) + Math.abs(d[i + 2] - b[i + 2]) <= 30) continue;
          if (d[i] - d[i + 2] > 30 && d[i] > 40) { n++; sx += x0 + x; }
          if (d[i] > 200 && d[i + 1] > 200 && d[i + 2] > 190) light++;
        }
      }
      return {
        name: g.name, inScene: g.parent === cell.scene, hasMesh: !!mesh, visible: g.visible && !!mesh && mesh.visible,
        vertexColours: !!(mesh && mesh.geometry.getAttribute('color')),
        centre: centre.toArray(), radius, box: [box.min.toArray(), box.max.toArray()],
        rotation: [g.rotation.x, g.rotation.y, g.rotation.z], front: front.toArray(),
        screen: [cx, cy], iris: n, irisX: n ? sx / n : null, sclera: light,
      };
    });
    return {
      ready: document.querySelector('#editor-preview').dataset.ready,
      head: [head.min.toArray(), head.max.toArray()], eyes,
    };
  }, forward);
}

test('ICT-FaceKit: eyeballs in the sockets, turned by AU61', {
  timeout: TEST_TIMEOUT_MS,
  skip: haveIct ? false : `no ${ICT} (../shared absent)`,
}, async (t) => {
  const studio = await startStudio({ args: ['--rig', ICT] });
  t.after(() => studio.stop());
  const state = await getState(studio);
  assert.ok(state.eyes && Array.isArray(state.eyes.eyes), `state.eyes: ${JSON.stringify(state.eyes)?.slice(0, 200)}`);
  assert.deepEqual(state.eyes.eyes.map((e) => e.side).sort(), ['left', 'right'], 'the server places two eyes for ICT');
  const browser = await launchBrowser();
  t.after(() => browser.close());
  const page = await browser.newPage(studio.url);

  await page.click('#tab-editor');
  await page.waitForSelector('#editor:not([hidden])');
  await page.waitForSelector('#editor-preview[data-ready="1"]');
  await page.check('#editor-hold-key');   // show key 1 as a still pose
  await page.waitForFunction(() => {
    const c = [...window.mienViewer.cells].find((x) => x.el.closest('#editor-preview'));
    return c && c.pose && c.shownKey === c.pose;
  });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

  const rest = await inspect(page, state.eyes);
  assert.ok(rest, 'the editor preview has the rig');
  assert.equal(rest.eyes.length, 2, 'two eyeballs in the preview scene');
  const [hmin, hmax] = rest.head;
  const hsize = hmax.map((v, i) => v - hmin[i]);
  for (const e of rest.eyes) {
    const placed = state.eyes.eyes.find((x) => `eyeball-${x.side}` === e.name);
    assert.ok(placed, `${e.name} is one of the server's eyes`);
    assert.ok(e.inScene && e.hasMesh && e.visible && e.vertexColours, `${e.name}: a visible, coloured mesh in the scene`);
    e.centre.forEach((v, i) => assert.ok(Math.abs(v - placed.centre[i]) < 1e-6, `${e.name} at the server's centre`));
    assert.ok(Math.abs(e.radius - placed.radius) < 1e-6, `${e.name} has the server's radius`);
    assert.ok(e.radius > 0.01 * hsize[0] && e.radius < 0.2 * hsize[0], `${e.name}: radius ${e.radius} for a head ${hsize[0]} wide`);
    for (let i = 0; i < 3; ++i) {
      assert.ok(e.box[0][i] >= hmin[i] && e.box[1][i] <= hmax[i],
        `${e.name} lies inside the head's bounds (axis ${i}: ${e.box[0][i]}..${e.box[1][i]} in ${hmin[i]}..${hmax[i]})`);
    }
    // in a socket: the upper half of the head, towards its front
    assert.ok(e.centre[1] > hmin[1] + 0.5 * hsize[1], `${e.name} in the upper half of the head`);
    assert.ok(e.centre[2] > hmin[2] + 0.5 * hsize[2], `${e.name} in the front half of the head`);
    assert.ok(Math.abs(e.rotation[0]) < 1e-6 && Math.abs(e.rotation[1]) < 1e-6, `${e.name} looks ahead at neutral`);
    // on the canvas: an iris shows around the eye's centre, and some sclera
    assert.ok(e.iris >= 4, `${e.name}: iris pixels on the canvas (${e.iris}), not a hole`);
    assert.ok(e.sclera >= 2, `${e.name}: sclera pixels on the canvas (${e.sclera})`);
  }
  const left = rest.eyes.find((e) => e.name === 'eyeball-left');
  const right = rest.eyes.find((e) => e.name === 'eyeball-right');
  assert.ok(left && right && left.centre[0] > right.centre[0], 'the subject\'s left eye at +x');

  // AU61 (eyes turn left) on the shown key: both eyes turn towards +x
  await page.fill(slider('AU61'), '1');
  await page.waitForFunction(() => {
    const c = [...window.mienViewer.cells].find((x) => x.el.closest('#editor-preview'));
    return c && c.shownKey === c.pose && c.eyes.length === 2 && c.eyes.every((g) => Math.abs(g.rotation.y) > 0.01) &&
      document.querySelector('#editor-preview').dataset.ready === '1';
  });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const turned = await inspect(page, state.eyes);
  for (const e of turned.eyes) {
    const before = rest.eyes.find((x) => x.name === e.name);
    const deg = (e.rotation[1] * 180) / Math.PI;
    assert.ok(deg > 10 && deg < 40, `${e.name} turned ${deg.toFixed(1)}° about y`);
    assert.ok(e.front[0] > 0.15, `${e.name} looks towards the subject's left (+x): front ${e.front}`);
    e.centre.forEach((v, i) => assert.ok(Math.abs(v - before.centre[i]) < 1e-9, `${e.name} turns in place`));
    assert.ok(e.iris >= 4 && before.irisX !== null, `${e.name}: iris still shows (${e.iris})`);
    // the camera looks down -z, so +x is to the right on the canvas
    assert.ok(e.irisX > before.irisX + 0.5, `${e.name}: the iris moves right on the canvas (${before.irisX} → ${e.irisX})`);
  }

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
