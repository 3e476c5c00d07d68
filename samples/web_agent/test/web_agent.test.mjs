// web_agent.test.mjs — the web sample in Debian's Chromium: it loads the default head and
// the sample bank through the npm package, the emotion buttons and the intensity slider
// change the face, mixing and look-at work, a crowd of 1,000 agents runs beside it, and
// a screenshot shows a face (many colours, changed by an expression).
//   MIEN_WRITE_DOCS=1: also writes samples/web_agent/screenshot.png
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { launchBrowser } from '../../../tests/studio/browser/harness.mjs';
import { REPO_ROOT, reference, serve } from '../../../bindings/js/test/helpers.mjs';

// Settles the face for `ms` of page time, then reads what the test asserts on.
async function look(page, ms = 1500) {
  await page.waitForTimeout(ms);
  return page.evaluate(() => {
    const s = window.mienAgent;
    let max = 0;
    let moved = 0;
    for (const r of s.rigs) for (const v of r.mesh.morphTargetInfluences) { max = Math.max(max, v); if (v > 0.02) moved++; }
    return {
      emotion: s.face.emotion, mixed: s.face.blendAmount('happiness'), max, moved,
      eyeYaw: s.face.livelinessStatus().eyeYaw, status: document.getElementById('status').textContent,
      frames: s.frames,
    };
  });
}

// The canvas' pixels, analysed in the page: distinct colours, share not background, and
// a hash-free fingerprint (64 x 64 grey thumbnail) to compare two states.
async function pixels(page) {
  return page.evaluate(() => {
    const src = document.getElementById('face');
    const c = document.createElement('canvas');
    c.width = 64; c.height = 64;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0, 64, 64);
    const d = g.getImageData(0, 0, 64, 64).data;
    const big = document.createElement('canvas');
    big.width = src.width; big.height = src.height;
    const bg = big.getContext('2d');
    bg.drawImage(src, 0, 0);
    const full = bg.getImageData(0, 0, big.width, big.height).data;
    const colours = new Set();
    let face = 0;
    for (let i = 0; i < full.length; i += 4) {
      colours.add((full[i] << 16) | (full[i + 1] << 8) | full[i + 2]);
      if (Math.abs(full[i] - 0x23) + Math.abs(full[i + 1] - 0x27) + Math.abs(full[i + 2] - 0x2e) > 24) face++;
    }
    const thumb = [];
    for (let i = 0; i < d.length; i += 4) thumb.push((d[i] + d[i + 1] + d[i + 2]) / 3);
    return { colours: colours.size, faceShare: face / (full.length / 4), thumb };
  });
}

// An ARKit-named head by others (Face Cap), when ../shared/assets has it.
const FACECAP = path.resolve(REPO_ROOT, '../shared/assets/facecap/facecap_decoded.glb');

test('the web sample: buttons, slider, mixing, look-at, a crowd, a dropped ARKit head, a screenshot', { timeout: 600_000 }, async (t) => {
  // The default head and the bank come from the release build (MIEN_REFERENCE_BUILD).
  const build = path.resolve(reference().bank, '../../..');
  const head = path.join(build, 'default_head.glb');
  assert.ok(fs.existsSync(head), `${head} is missing: build the release preset first`);
  const server = await serve(REPO_ROOT, { '/reference/': build, '/shared/': path.dirname(FACECAP) });
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    await page.setViewportSize({ width: 720, height: 480 });
    await page.goto(`${server.base}/samples/web_agent/?rig=/reference/default_head.glb&bank=/reference/samples/eca_demo/eca_demo.mienbank`);
    await page.waitForFunction(() => document.body.dataset.ready || document.body.dataset.error);
    assert.equal(await page.evaluate(() => document.body.dataset.error ?? ''), '');
    assert.ok((await page.evaluate(() => window.mienAgent.rigs.length)) >= 1, 'the head has meshes with morph targets');

    // Neutral first: the reference picture.
    await page.click('#express button[data-emotion="neutral"]');
    await page.locator('#liveliness').uncheck();
    const calm = await look(page, 2000);
    assert.equal(calm.emotion, 'neutral');
    const calmPixels = await pixels(page);

    // Anger at full intensity, then weak: the slider scales the same emotion.
    await page.locator('#intensity').fill('1');
    await page.click('#express button[data-emotion="anger"]');
    assert.equal(await page.getAttribute('#express button[data-emotion="anger"]', 'aria-pressed'), 'true');
    const strong = await look(page, 2500);
    assert.equal(strong.emotion, 'anger');
    assert.match(strong.status, /^anger, variant \d+/);
    assert.ok(strong.moved >= 3 && strong.max > 0.2, JSON.stringify(strong));
    const angerPixels = await pixels(page);
    await page.locator('#intensity').fill('0.3');
    assert.equal(await page.textContent('#intensity-value'), '0.30');
    const weak = await look(page, 2500);
    assert.equal(weak.emotion, 'anger');
    assert.ok(weak.max < strong.max * 0.8 && weak.max > 0, `weaker at 0.3: ${weak.max} vs ${strong.max}`);

    // The screenshot: a lit face (many colours, most of the canvas not background) that an
    // expression visibly changes.
    assert.ok(angerPixels.colours > 2000, `colours: ${angerPixels.colours}`);
    assert.ok(angerPixels.faceShare > 0.2, `face share: ${angerPixels.faceShare}`);
    const diff = angerPixels.thumb.reduce((a, v, i) => a + (Math.abs(v - calmPixels.thumb[i]) > 4 ? 1 : 0), 0);
    assert.ok(diff >= 20, `anger changes ${diff} of 4096 thumbnail pixels`);

    // Mixing happiness in; look-at follows the pointer (the living face on).
    await page.click('#blend button[data-emotion="happiness"]');
    assert.ok((await look(page, 1500)).mixed > 0.25);
    await page.locator('#liveliness').check();
    const box = await page.locator('#face').boundingBox();
    await page.mouse.move(box.x + box.width * 0.95, box.y + box.height * 0.5);
    const right = await look(page, 2000);
    await page.mouse.move(box.x + box.width * 0.05, box.y + box.height * 0.5);
    const left = await look(page, 2000);
    assert.ok(right.eyeYaw > 5 && left.eyeYaw < -5, `eyes follow: ${right.eyeYaw} then ${left.eyeYaw}`);

    // 1,000 agents updated beside it, every frame.
    await page.selectOption('#crowd', '1000');
    const before = await page.evaluate(() => window.mienAgent.frames);
    await page.waitForFunction((f) => window.mienAgent.frames > f + 10, before);
    const crowd = await page.evaluate(() => {
      const c = window.mienAgent.crowd;
      let moving = 0;
      for (let i = 0; i < c.size; ++i) if (c.agent(i).weights.some((v) => v > 0.05)) moving++;
      return { size: c.size, moving, timing: document.getElementById('timing').textContent };
    });
    assert.equal(crowd.size, 1000);
    assert.ok(crowd.moving > 900, JSON.stringify(crowd));
    assert.match(crowd.timing, /ms per frame for 1001 agents/);

    // An ARKit glb dropped on the page replaces the head; the bank drives its targets.
    if (fs.existsSync(FACECAP)) {
      await page.selectOption('#crowd', '1');
      await page.evaluate(async () => {
        const bytes = await (await fetch('/shared/facecap_decoded.glb')).arrayBuffer();
        const drop = new DataTransfer();
        drop.items.add(new File([bytes], 'facecap.glb', { type: 'model/gltf-binary' }));
        document.dispatchEvent(new DragEvent('drop', { dataTransfer: drop, bubbles: true, cancelable: true }));
      });
      await page.waitForFunction(() => window.mienAgent.rigs.some((r) => 'mouthSmile_L' in r.mesh.morphTargetDictionary));
      await page.click('#express button[data-emotion="happiness"]');
      const arkit = await look(page, 2500);
      assert.equal(arkit.emotion, 'happiness');
      const smile = await page.evaluate(() => {
        const r = window.mienAgent.rigs.find((x) => 'mouthSmile_L' in x.mesh.morphTargetDictionary);
        const d = r.mesh.morphTargetDictionary, w = r.mesh.morphTargetInfluences;
        return [w[d.mouthSmile_L], w[d.mouthSmile_R]];
      });
      assert.ok(smile[0] > 0.2 && smile[0] === smile[1], `Face Cap smiles: ${smile}`);
      assert.equal(await page.evaluate(() => document.body.dataset.error ?? ''), '');
    } else {
      t.diagnostic(`${FACECAP} is absent: the dropped ARKit head is not tested`);
    }

    if (process.env.MIEN_WRITE_DOCS === '1') {
      await page.goto(`${server.base}/samples/web_agent/?rig=/reference/default_head.glb&bank=/reference/samples/eca_demo/eca_demo.mienbank`);
      await page.waitForFunction(() => document.body.dataset.ready || document.body.dataset.error);
      await page.selectOption('#crowd', '1');
      await page.locator('#follow').uncheck();
      await page.locator('#intensity').fill('0.8');
      await page.click('#express button[data-emotion="surprise"]');
      await page.click('#blend button[data-emotion="happiness"]');
      await page.waitForTimeout(2500);
      await page.screenshot({ path: path.join(REPO_ROOT, 'samples/web_agent/screenshot.png') });
    }
    assert.deepEqual(browser.errors, []);
  } finally {
    await browser.close();
    await server.close();
  }
});
