// export_gltf.test.mjs — a `mien-evolver export gltf` file as a game engine sees it:
// three.js's GLTFLoader loads the .glb in Debian's Chromium, an AnimationMixer plays
// named animations, and mesh.morphTargetInfluences at key frames, in the hold, on the
// way back and between frames are what the runtime previews at those times. When
// ../shared/assets has Face Cap, the same for an export onto it (`--rig`): its 4 meshes in
// the scene, its own 4 clips kept beside the variants, its head mesh playing them.
//
// The expected values come from the runtime, not from JavaScript: the GoogleTest
// ExportGltf.ChromiumPlaysTheExportInThreeJsAsTheRuntimePreviews (tests/evolver/export_gltf_test.cpp)
// writes out.glb and expected.json (mien::sample_preview through mien::RigMap::apply at
// chosen times; between frames also the linear interpolation of the two baked frames)
// into a directory and runs this file on it:
//
//   MIEN_EXPORT_GLTF_DIR=DIR node --test tests/evolver/browser/export_gltf.test.mjs
//
// three.js and GLTFLoader are served from node_modules (npm `three`) through
// playwright's page.route on a made-up origin; nothing is rendered.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { launchBrowser, REPO_ROOT, TEST_TIMEOUT_MS } from '../../studio/browser/harness.mjs';

const DIR = process.env.MIEN_EXPORT_GLTF_DIR;
const ORIGIN = 'http://mien-export.test';
const THREE = path.join(REPO_ROOT, 'node_modules', 'three');

const PAGE = `<!doctype html><meta charset="utf-8"><title>export gltf</title>
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
window.mienPlay = async (url, checks, targets) => {
  const gltf = await new GLTFLoader().loadAsync(url);
  const meshes = [];
  gltf.scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
  const names = (o) => Object.entries(o.morphTargetDictionary).sort((a, b) => a[1] - b[1]).map(([n]) => n);
  // the mesh whose morph targets are the rig's (the default head's parts, Face Cap's head)
  const morph = meshes.filter((o) => o.morphTargetInfluences && JSON.stringify(names(o)) === JSON.stringify(targets));
  const mesh = morph[0] ?? meshes.find((o) => o.morphTargetInfluences);
  const clips = Object.fromEntries(gltf.animations.map((c) => [c.name, c]));
  const samples = checks.map(({ animation, time }) => {
    const clip = clips[animation];
    if (!clip) return null;
    const mixer = new THREE.AnimationMixer(gltf.scene);
    mixer.clipAction(clip).play();
    mixer.setTime(time);
    return Array.from(mesh.morphTargetInfluences);
  });
  return {
    names: gltf.animations.map((c) => c.name),
    durations: Object.fromEntries(gltf.animations.map((c) => [c.name, c.duration])),
    targets: mesh ? names(mesh) : [],
    meshes: meshes.length,
    samples,
  };
};
window.mienReady = true;
</script>`;

const TYPES = { '.js': 'text/javascript', '.glb': 'model/gltf-binary', '.html': 'text/html' };

// One export checked: its clips, the rig's targets on the mesh, the influences at the checked times.
async function check(page, e) {
  const got = await page.evaluate(([url, checks, targets]) => window.mienPlay(url, checks, targets),
    [`/${e.glb}`, e.checks.map(({ animation, time }) => ({ animation, time })), e.targets]);
  assert.equal(got.names.length, e.animations, `${e.glb}: one clip per variant (and the rig's own): ${got.names.join(', ')}`);
  for (const own of e.own_animations ?? []) assert.ok(got.names.includes(own), `${e.glb}: the rig's own clip "${own}" is kept`);
  if (e.meshes !== undefined) assert.equal(got.meshes, e.meshes, `${e.glb}: every mesh of the rig is in the scene`);
  assert.deepEqual(got.targets, e.targets, `${e.glb}: morphTargetDictionary holds the rig's target names in order`);
  for (const [name, seconds] of Object.entries(e.durations)) {
    assert.ok(name in got.durations, `a clip named "${name}" (got ${got.names.join(', ')})`);
    assert.ok(Math.abs(got.durations[name] - seconds) < 1e-5, `${name}: duration ${got.durations[name]} s, the runtime's cycle ${seconds} s`);
  }
  e.checks.forEach((c, i) => {
    const w = got.samples[i];
    assert.ok(w, `clip "${c.animation}" found`);
    assert.equal(w.length, c.runtime.length, `${c.animation}: one influence per target`);
    for (let t = 0; t < w.length; t++) {
      const where = `${e.glb}: ${c.animation} at ${c.time.toFixed(4)} s, ${e.targets[t]}`;
      assert.ok(Math.abs(w[t] - c.lerp[t]) <= c.tolerance_lerp,
        `${where}: three.js ${w[t]}, the baked frames interpolated ${c.lerp[t]}`);
      assert.ok(Math.abs(w[t] - c.runtime[t]) <= c.tolerance_runtime,
        `${where}: three.js ${w[t]}, the runtime ${c.runtime[t]} (tolerance ${c.tolerance_runtime})`);
    }
  });
  // the checks are not vacuous: the face moves at some of the chosen times
  assert.ok(got.samples.some((w) => w && Math.max(...w) > 0.3), `${e.glb}: some checked time shows the expression`);
}

test('three.js plays the exported animations as the runtime previews them', { timeout: TEST_TIMEOUT_MS, skip: !DIR && 'MIEN_EXPORT_GLTF_DIR is not set (run by the GoogleTest ExportGltf.ChromiumPlaysTheExportInThreeJsAsTheRuntimePreviews)' }, async () => {
  const expected = JSON.parse(fs.readFileSync(path.join(DIR, 'expected.json'), 'utf8'));
  // the default head's export, then (when ../shared has it) the export onto a real rig
  const exports = [expected, ...(expected.rig ? [expected.rig] : [])];
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    await page.route(`${ORIGIN}/**`, (route) => {
      const p = decodeURIComponent(new URL(route.request().url()).pathname);
      let file = null;
      if (p === '/') return route.fulfill({ status: 200, contentType: TYPES['.html'], body: PAGE });
      if (p.startsWith('/three/')) file = path.join(THREE, path.normalize(p.slice('/three/'.length)));
      else if (exports.some((e) => p === `/${e.glb}`)) file = path.join(DIR, p.slice(1));
      if (!file || !file.startsWith(p.startsWith('/three/') ? THREE : DIR) || !fs.existsSync(file)) {
        return route.fulfill({ status: 404, body: `not found: ${p}` });
      }
      return route.fulfill({ status: 200, contentType: TYPES[path.extname(file)] || 'application/octet-stream', body: fs.readFileSync(file) });
    });
    await page.goto(`${ORIGIN}/`);
    await page.waitForFunction(() => window.mienReady === true);
    for (const e of exports) await check(page, e);
    assert.deepEqual(browser.errors, [], 'no uncaught page errors');
  } finally {
    await browser.close();
  }
});
