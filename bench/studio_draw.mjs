// bench/studio_draw.mjs — what one face costs to draw in the studio's viewer, in Debian's
// headless Chromium with software GL (SwiftShader, as in the tests and on machines
// without a GPU): the default head in a generation cell, posed at the middle of each
// of the first generation's eight anger animations, drawn with the morph slots
// (face_shading.js) and with three.js's own morph loops, and with no morph targets at
// all (the floor). Each draw is waited for (a one-pixel readPixels). Reports the
// median of each and the ratios, measured in one run.
//
//   MIEN_EVOLVER=build/release/tools/evolver/mien-evolver node bench/studio_draw.mjs [rounds]
//
// A measurement, not a test: nothing here passes or fails on time.
import { api, launchBrowser, startStudio, stopStudio, waitGeneration } from '../tests/studio/browser/harness.mjs';

const rounds = Number(process.argv[2] || 5);
const studio = await startStudio();
const browser = await launchBrowser();
try {
  const page = await browser.newPage(studio.url);
  const started = await api(studio, 'POST', '/api/run', { body: { emotion: 'anger', population: 30, max_generations: 5, seed: 3 } });
  if (started.status !== 200) throw new Error(`POST /api/run: ${started.text}`);
  await waitGeneration(page, started.json.run.generation);
  const r = await page.evaluate(async (rounds) => {
    const shading = await import('/app/face_shading.js');
    const v = window.mienViewer;
    const R = v.renderer;
    const gl = R.getContext();
    const cells = [...v.cells].filter((c) => c.model && c.frames && c.el.isConnected);
    const box = cells[0].el.getBoundingClientRect();
    const w = Math.round(box.width), h = Math.round(box.height);
    const sync = () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
    const measure = () => {
      const times = [];
      R.setScissorTest(true);
      R.setViewport(0, 0, w, h);
      R.setScissor(0, 0, w, h);
      for (const c of cells) {
        c.apply(c.frames[Math.floor(c.frames.length / 2)]);
        c.placeCamera(w / h);
        R.render(c.scene, c.camera);  // compiles what this pose needs
        sync();
        for (let i = 0; i < rounds; i++) {
          const t = performance.now();
          R.render(c.scene, c.camera);
          sync();
          times.push(performance.now() - t);
        }
      }
      return median(times);
    };
    const slots = measure();
    shading.SHADING.morphSlots = false;
    const loops = measure();
    shading.SHADING.morphSlots = true;
    // the floor: the same meshes without morph targets
    for (const c of cells) c.model.traverse((o) => {
      if (!o.isMesh || !o.morphTargetInfluences) return;
      const g = o.geometry.clone();
      g.morphAttributes = {};
      o.geometry = g;
      o.morphTargetInfluences = undefined;
      o.morphTargetDictionary = undefined;
    });
    const floor = measure();
    let vertices = 0, targets = 0;
    cells[0].model.traverse((o) => { if (o.isMesh) { vertices += o.geometry.attributes.position.count; } });
    v.rig.scene.traverse((o) => { if (o.isMesh && o.morphTargetInfluences) targets = Math.max(targets, o.morphTargetInfluences.length); });
    return { w, h, cells: cells.length, vertices, targets, slots, loops, floor };
  }, rounds);
  console.log(`default head (${r.vertices} vertices, ${r.targets} targets), a ${r.w}×${r.h} cell, ${r.cells} poses × ${rounds} draws:`);
  console.log(`  morph slots        median ${r.slots.toFixed(1)} ms`);
  console.log(`  three.js loops     median ${r.loops.toFixed(1)} ms   (${(r.loops / r.slots).toFixed(2)} × the slots)`);
  console.log(`  no morph targets   median ${r.floor.toFixed(1)} ms   (the slots ${(r.slots / r.floor).toFixed(2)} × this floor)`);
} finally {
  await browser.close();
  await stopStudio(studio);
}
