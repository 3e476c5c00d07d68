// evaluation_jspsych.test.mjs — the jsPsych experiment that export_jspsych writes, run as a
// participant runs it: a tiny static HTTP server (node:http) serves the exported directory
// as is, Debian's Chromium opens index.html?participant=N and goes through the whole study
// by mouse (participant 0) and keyboard (participant 1) with scripted answers, and the CSV
// the page keeps in window.mienStudyCsv (and downloads) is written back for the C++ import.
//
// Fed by the GoogleTest EvaluationJspsych.ChromiumRunsTheStudyAndItsCsvImportsAsAnswered
// (tests/evolver/evaluation_jspsych_test.cpp), which writes DIR/study (the export) and
// DIR/script.json (the answers to give, the words no page may show), then runs
//
//   MIEN_JSPSYCH_DIR=DIR node --test tests/evolver/browser/evaluation_jspsych.test.mjs
//
// and imports DIR/participant-N.csv. MIEN_WRITE_DOCS=1 writes docs/evaluation_trial.png
// and docs/evaluation_pair.png (else they go to DIR). An export made with --jatos (its
// study.json says "jatos") is run against mock_jatos.js, which the GoogleTest
// EvaluationJspsych.ChromiumRunsTheJatosExportAndJatosGetsTheCsv copies in as jatos.js: the
// participant id comes from jatos.workerId and the CSV is what the page submitted.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { launchBrowser, readPngInfo, REPO_ROOT, TEST_TIMEOUT_MS } from '../../studio/browser/harness.mjs';
import { trialIs, atPeak, radioByKeyboard, pageText, assertBlind, shotAtPeak, assertTrialFits } from '../../studio/browser/study_page.mjs';

const DIR = process.env.MIEN_JSPSYCH_DIR;
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.glb': 'model/gltf-binary' };

// Serves `root` read-only on 127.0.0.1; records every path asked for and which were missing.
function serve(root) {
  const asked = [];
  const missing = [];
  const server = http.createServer((req, res) => {
    const p = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    asked.push(p);
    const file = path.join(root, path.normalize(p === '/' ? '/index.html' : p));
    if (!file.startsWith(root) || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
      missing.push(p);
      res.writeHead(404, { 'Content-Type': 'text/plain', Connection: 'close' }).end(`not found: ${p}`);
      return;
    }
    res.writeHead(200, { 'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream', Connection: 'close' });
    res.end(fs.readFileSync(file));
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve({
    origin: `http://127.0.0.1:${server.address().port}`, asked, missing,
    close: () => new Promise((r) => { server.closeAllConnections(); server.close(r); }),
  })));
}

// A mouse click on the element's centre. Playwright's default first waits for the element
// to keep its box over two animation frames, and with the face rendering in software
// (SwiftShader) a frame takes long enough to make that wait most of a trial's time; the
// trial's page does not move (trialIs waits for it to be drawn first).
const click = (page, selector) => page.click(selector, { force: true });

// Share of the face canvas's pixels (per view) that differ from its clear colour: the head is drawn.
const coverage = (page) => page.evaluate(() => {
  const gl = document.querySelector('canvas.mien-face');
  const c = document.createElement('canvas');
  c.width = gl.width; c.height = gl.height;
  const ctx = c.getContext('2d');
  ctx.drawImage(gl, 0, 0);
  const views = Math.round(gl.width / gl.height);
  return [...Array(views).keys()].map((v) => {
    const d = ctx.getImageData(v * gl.height, 0, gl.height, gl.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 0xf2) + Math.abs(d[i + 1] - 0xf2) + Math.abs(d[i + 2] - 0xf2) > 30) n++;
    return n / (d.length / 4);
  });
});

// Share of each face's pixels that differ between the pause (neutral) and the peak: the
// morphs are drawn, not just set. Each picture is read in the same call that finds the
// faces neutral or at their peak, so no frame is drawn in between (a frame of software
// rendering may take longer than the peak is held).
async function morphsDrawn(page) {
  const grab = () => {
    const gl = document.querySelector('canvas.mien-face');
    const c = document.createElement('canvas');
    c.width = gl.width; c.height = gl.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(gl, 0, 0);
    return ctx.getImageData(0, 0, c.width, c.height).data;
  };
  await page.waitForFunction(`window.mienTrial.now.every((w) => w < 0.01) && Boolean(window.mienNeutral = (${grab})())`);
  await page.waitForFunction(`(${atPeak})() && Boolean(window.mienPeak = (${grab})())`);
  return page.evaluate(`(() => {
    const a = window.mienNeutral, b = window.mienPeak;
    const w = document.querySelector('canvas.mien-face').width, h = document.querySelector('canvas.mien-face').height;
    return [...Array(Math.round(w / h)).keys()].map((v) => {
      let n = 0;
      for (let y = 0; y < h; y++) for (let x = v * h; x < (v + 1) * h; x++) {
        const i = 4 * (y * w + x);
        if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 24) n++;
      }
      return n / (h * h);
    });
  })()`);
}

async function shotAtPeakFor(page, name) {
  await shotAtPeak(page, shotPath(name));
  assert.ok(readPngInfo(shotPath(name)).bytes > 20_000);
}

const shotPath = (name) => (process.env.MIEN_WRITE_DOCS === '1' ? path.join(REPO_ROOT, 'docs', name) : path.join(DIR, name));

test('a participant goes through the whole jsPsych study by mouse and keyboard', { timeout: TEST_TIMEOUT_MS, skip: !DIR && 'MIEN_JSPSYCH_DIR is not set (run by the GoogleTest EvaluationJspsych.ChromiumRunsTheStudyAndItsCsvImportsAsAnswered)' }, async (t) => {
  const script = JSON.parse(fs.readFileSync(path.join(DIR, 'script.json'), 'utf8'));
  const study = JSON.parse(fs.readFileSync(path.join(DIR, 'study', 'study.json'), 'utf8'));
  const choices = study.questions.identification.choices;
  const server = await serve(path.join(DIR, 'study'));
  t.after(() => server.close());
  const browser = await launchBrowser();
  t.after(() => browser.close());
  const page = await browser.newPage();
  await page.setViewportSize({ width: 1280, height: 900 });  // a common laptop window: a whole trial fits it
  const foreign = [];
  page.on('request', (r) => { if (!r.url().startsWith(server.origin)) foreign.push(r.url()); });

  for (const run of script.runs) {
    await t.test(`participant ${run.participant} by ${run.input}`, async () => {
      const order = study.orders[run.participant];
      await page.goto(study.jatos ? `${server.origin}/index.html` : `${server.origin}/index.html?participant=${run.participant}`);
      await page.click('#jspsych-html-button-response-btngroup button');  // Start
      for (let k = 0; k < order.rated.length; k++) {
        await trialIs(page, 'rate', k);
        if (k === 0) await assertTrialFits(page, 'rate', `rated trial ${k}`);
        const a = run.rated[k];
        if (run.input === 'mouse') {
          await click(page, `input[name="identification"][value="${a.identification}"]`);
          for (const s of study.questions.scales) await click(page, `input[name="${s.name}"][value="${a[s.name]}"]`);
        } else {
          await radioByKeyboard(page, 'identification', choices, a.identification);
          for (const s of study.questions.scales) await radioByKeyboard(page, s.name, [1, 2, 3, 4, 5, 6, 7], a[s.name]);
        }
        if (k === 0) {
          const text = await pageText(page);
          assertBlind(text, script.forbidden, `rated trial ${k}`);
          assert.ok(text.includes(study.questions.identification.prompt), 'the identification question is shown');
          for (const s of study.questions.scales) assert.ok(text.includes(s.prompt), `the ${s.name} question is shown`);
          assert.ok((await coverage(page))[0] > 0.05, 'the face is drawn');
          // the face moves: back to neutral in the pause, then its strongest again on the next loop
          await page.waitForFunction(() => window.mienTrial.strongest[0] > 0.1 && window.mienTrial.now[0] < 0.01);
          await page.waitForFunction(atPeak);
          if (run.participant === 0 && !study.jatos) await shotAtPeakFor(page, 'evaluation_trial.png');
        }
        if (k === order.rated.length - 1) {
          const moved = await morphsDrawn(page);
          assert.ok(moved[0] > 0.003, `the last rated face is drawn with its morphs: ${moved}`);
        }
        if (run.input === 'mouse') await click(page, '#jspsych-survey-html-form-next');
        else { await page.focus('#jspsych-survey-html-form-next'); await page.keyboard.press('Enter'); }
      }
      await page.click('#jspsych-html-button-response-btngroup button');  // Start part 2
      let download = null;
      for (let k = 0; k < order.pairs.length; k++) {
        await trialIs(page, 'pair', k);
        if (k === 0) {
          await assertTrialFits(page, 'pair', `pair ${k}`);
          const text = await pageText(page);
          assertBlind(text, script.forbidden, `pair ${k}`);
          assert.ok(text.includes(study.questions.pair), 'the pair question is shown');
          assert.ok(text.includes(order.pairs[k].emotion), 'the pair names its emotion');
          const cov = await coverage(page);
          assert.equal(cov.length, 2, 'two faces side by side');
          assert.ok(cov.every((c) => c > 0.05), `both faces are drawn: ${cov}`);
        }
        // the picture: the first surprise pair (a strong expression), both faces at their peak
        if (run.participant === 0 && !study.jatos && k === order.pairs.findIndex((p) => p.emotion === 'Surprise')) {
          const moved = await morphsDrawn(page);
          const lost = await page.evaluate(() => document.querySelector('canvas.mien-face').getContext('webgl2').isContextLost());
          assert.ok(moved.every((m) => m > 0.003), `both faces are drawn with their morphs: ${moved} (WebGL context lost: ${lost})`);
          await shotAtPeakFor(page, 'evaluation_pair.png');
        }
        if (k === order.pairs.length - 1 && !study.jatos) download = page.waitForEvent('download');
        const button = `#jspsych-html-button-response-btngroup button[data-choice="${run.pairs[k] === 'left' ? 0 : 1}"]`;
        if (run.input === 'mouse') await click(page, button);
        else { await page.focus(button); await page.keyboard.press('Enter'); }
      }
      await page.waitForFunction(() => typeof window.mienStudyCsv === 'string');
      const csv = await page.evaluate(() => window.mienStudyCsv);
      if (study.jatos) {
        await page.waitForFunction(() => window.mockJatos.ended);
        const sent = await page.evaluate(() => window.mockJatos.submitted);
        assert.deepEqual(sent, [csv], 'JATOS got the CSV, once, before the study ended');
      } else {
        const saved = await download;
        assert.match(saved.suggestedFilename(), new RegExp(`^mien-study-participant-${run.participant}-`));
        assert.equal(fs.readFileSync(await saved.path(), 'utf8'), csv, 'the download is the CSV');
      }
      assertBlind(await pageText(page), script.forbidden, 'the last page');
      fs.writeFileSync(path.join(DIR, `participant-${run.participant}.csv`), csv);
    });
  }
  assert.deepEqual(server.missing, [], 'every file the page asked for is in the directory');
  assert.ok(server.asked.includes('/face.glb') && server.asked.includes('/vendor/three/three.core.js'), `the page loaded its files: ${server.asked}`);
  assert.equal(server.asked.includes('/jatos.js'), Boolean(study.jatos), 'jatos.js is asked for by a JATOS export only');
  assert.deepEqual(foreign, [], 'the page asks nothing of any other host');
  assert.deepEqual(browser.errors, [], 'no uncaught page errors');
});
