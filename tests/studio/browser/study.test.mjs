// Study mode (docs/studio.md, "Study mode"; the design in docs/evaluation.md): the
// designer finds the dissertation's defaults (24 rated + 12 pairs) in the Study tab,
// is refused a design the bank is short of, and composes by mouse the smallest design
// (one animation per emotion and source, one pair per emotion: 12 + 6; the page's code is
// the same for any size, and a trial costs seconds of software rendering) from a bank with evolved variants (the ECA sample's, built with
// mien-evolver) and manual ones (made here through the Manual editor's API), adds a
// participant, and a participant opens their link in a browser of their own. They answer
// every trial with scripted answers, some by keyboard and some by mouse, reloading the
// page once mid-way. Checked: the page resumes at the first unanswered trial; each trial
// is posted once with its scripted answer and the stored answers are exactly those; the
// page is blind (no text it shows and no response it receives names a variant, a
// source or carries the studio token); the results view shows what the answers imply,
// beside the dissertation's figures.
//
// The bank: MIEN_STUDY_BANK, else the ECA sample's bank of the build MIEN_EVOLVER is in
// (<build>/samples/eca_demo/eca_demo.mienbank, made by the build's mien_eca_bank target).
// MIEN_WRITE_DOCS=1 writes docs/study_participant.png and docs/study_results.png.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {
  REPO_ROOT, startStudio, stopStudio, launchBrowser, api, getState, emotionName, evolverPath, readPngInfo, tmpDir,
  TEST_TIMEOUT_MS,
} from './harness.mjs';
import { trialIs, radioByKeyboard, pageText, assertBlind, shotAtPeak, assertTrialFits } from './study_page.mjs';

const EMOTIONS = ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise'];
const SOURCES = ['evolved', 'manual'];
const CHOICES = ['Anger', 'Disgust', 'Fear', 'Happiness', 'Sadness', 'Surprise', 'None of the above'];
const SCALES = ['intensity', 'naturalness', 'sincerity', 'credibility'];
const RATED = 12;
const PAIRS = 6;
const RELOAD_AFTER = 5;    // rated trials answered before the participant reloads the page

// The EMFACS prototypes (mien::facs composites): a manual animation per emotion made of
// its AUs, and a second one made of the emotion's composite control.
const PROTOTYPE = {
  anger: ['AU4', 'AU5', 'AU7', 'AU23'], disgust: ['AU9', 'AU15', 'AU16'], fear: ['AU1', 'AU2', 'AU4', 'AU5', 'AU7', 'AU20', 'AU26'],
  happiness: ['AU6', 'AU12'], sadness: ['AU1', 'AU4', 'AU15'], surprise: ['AU1', 'AU2', 'AU5', 'AU26'],
};

// Scripted answers: every rated answer differs from the others (identification and
// intensity by k mod 7, naturalness by k div 7), so a stored answer names its trial.
function ratedAnswer(k) {
  return {
    identification: CHOICES[k % 7], intensity: 1 + (k % 7), naturalness: 1 + Math.floor(k / 7),
    sincerity: 7 - (k % 7), credibility: 1 + ((3 * k) % 7),
  };
}
const pairAnswer = (k) => (k % 3 === 1 ? 'right' : 'left');
const byKeyboard = (k) => k % 3 === 0;

function bankPath() {
  if (process.env.MIEN_STUDY_BANK) return path.resolve(process.env.MIEN_STUDY_BANK);
  return path.resolve(path.dirname(evolverPath()), '../../samples/eca_demo/eca_demo.mienbank');
}

// --- the participant's page ----------------------------------------------------------

async function answerRated(page, k) {
  const a = ratedAnswer(k);
  if (byKeyboard(k)) {
    await radioByKeyboard(page, 'identification', CHOICES, a.identification);
    for (const s of SCALES) await radioByKeyboard(page, s, [1, 2, 3, 4, 5, 6, 7], a[s]);
    await page.focus('#jspsych-survey-html-form-next');
    await page.keyboard.press('Enter');
  } else {
    await page.click(`input[name="identification"][value="${a.identification}"]`);
    for (const s of SCALES) await page.click(`input[name="${s}"][value="${a[s]}"]`);
    await page.click('#jspsych-survey-html-form-next');
  }
}

async function answerPair(page, k) {
  const button = `#jspsych-html-button-response-btngroup button[data-choice="${pairAnswer(k) === 'left' ? 0 : 1}"]`;
  if (byKeyboard(k)) { await page.focus(button); await page.keyboard.press('Enter'); } else await page.click(button);
}

const startButton = '#jspsych-html-button-response-btngroup button';
// The JSON chunk of a GLB (the names it carries; the rest is binary data).
function glbJson(bytes) {
  assert.equal(bytes.toString('latin1', 0, 4), 'glTF', 'face.glb is a GLB');
  const length = bytes.readUInt32LE(12);
  assert.equal(bytes.toString('latin1', 16, 20), 'JSON');
  return bytes.toString('utf8', 20, 20 + length);
}

// The page's vendored libraries are the installed packages' files (their source-map
// comment dropped), so they carry nothing of the study (three.js's comments do say
// "manual"). Returns the package file a vendored path is, or null.
const VENDORED = {
  'vendor/jspsych/jspsych.js': 'jspsych/dist/index.browser.min.js',
  'vendor/jspsych/jspsych.css': 'jspsych/css/jspsych.css',
  'vendor/jspsych/plugin-survey-html-form.js': '@jspsych/plugin-survey-html-form/dist/index.browser.min.js',
  'vendor/jspsych/plugin-html-button-response.js': '@jspsych/plugin-html-button-response/dist/index.browser.min.js',
  'vendor/three/three.module.js': 'three/build/three.module.js',
  'vendor/three/three.core.js': 'three/build/three.core.js',
  'vendor/three/addons/loaders/GLTFLoader.js': 'three/examples/jsm/loaders/GLTFLoader.js',
  'vendor/three/addons/utils/BufferGeometryUtils.js': 'three/examples/jsm/utils/BufferGeometryUtils.js',
  'vendor/three/addons/utils/SkeletonUtils.js': 'three/examples/jsm/utils/SkeletonUtils.js',
};

function assertVendored(rel, body) {
  const from = VENDORED[rel];
  assert.ok(from, `the page loads ${rel}, which is none of the vendored files`);
  const original = fs.readFileSync(path.join(REPO_ROOT, 'node_modules', from), 'utf8');
  const copy = body.toString('utf8');
  assert.ok(original.startsWith(copy), `${rel} is ${from} as installed`);
  const rest = original.slice(copy.length);
  assert.ok(rest === '' || rest.startsWith('//# sourceMappingURL='), `${rel} is ${from} but for its source-map comment`);
}

const docPath = (name, dir) => (process.env.MIEN_WRITE_DOCS === '1' ? path.join(REPO_ROOT, 'docs', name) : path.join(dir, name));

// --- the answers back ----------------------------------------------------------------

function parseCsv(text) {
  const lines = text.split(/\r?\n/).filter((l) => l !== '');
  const header = lines[0].split(',');
  return lines.slice(1).map((l) => {
    const f = l.split(',');
    assert.equal(f.length, header.length, `a CSV row of ${header.length} fields: ${l}`);
    return Object.fromEntries(header.map((k, i) => [k, f[i]]));
  });
}

// The identified emotion as the answers CSV spells it ("none" for None of the above).
const storedIdentification = (choice) => (choice === 'None of the above' ? 'none' : choice.toLowerCase());

// --- the bank -------------------------------------------------------------------------

// Two manual animations per emotion through the Manual editor's API, exported to the bank.
async function addManualAnimations(studio) {
  const state = await getState(studio);
  const controls = state.controls;
  const key = (weights) => controls.map((c) => weights[c] || 0);
  for (const e of EMOTIONS) {
    const emotion = emotionName(state, e);
    const aus = PROTOTYPE[e];
    for (const c of aus) assert.ok(controls.includes(c), `the studio's controls have ${c}`);
    const composite = controls.find((c) => c.toLowerCase() === e);
    assert.ok(composite, `the studio's controls have the ${e} composite`);
    const made = [
      { name: `${e} prototype`, keyframes: [0.3, 0.8, 0.6].map((w) => key(Object.fromEntries(aus.map((c) => [c, w])))) },
      { name: `${e} composite`, keyframes: [0.5, 1.0].map((w) => key({ [composite]: w })) },
    ];
    for (const m of made) {
      const saved = await api(studio, 'POST', '/api/manual', { body: { id: 0, emotion, name: m.name, keyframes: m.keyframes } });
      assert.equal(saved.status, 200, `POST /api/manual: ${saved.text}`);
      const exported = await api(studio, 'POST', '/api/manual/export', { body: { id: saved.json.animation.id } });
      assert.equal(exported.status, 200, `POST /api/manual/export: ${exported.text}`);
    }
  }
}

async function variantIds(studio) {
  const bank = await api(studio, 'GET', '/api/bank');
  assert.equal(bank.status, 200, bank.text);
  return Object.values(bank.json.emotions).flat().map((v) => v.id);
}

// --- the test -------------------------------------------------------------------------

test('study mode: compose, a participant by link (blind, resumes after a reload), results', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const source = bankPath();
  assert.ok(fs.existsSync(source), `${source}: no such bank; build the ECA sample's bank (target mien_eca_bank) or set MIEN_STUDY_BANK`);
  const dir = tmpDir('study');
  const bankFile = path.join(dir, 'study.mienbank');
  fs.copyFileSync(source, bankFile);
  const studio = await startStudio({ dir, args: ['--bank', bankFile] });
  t.after(() => studio.stop());
  await addManualAnimations(studio);
  const ids = await variantIds(studio);

  const designer = await launchBrowser();
  t.after(() => designer.close());
  await designer.context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: studio.base });
  const page = await designer.newPage(studio.url);

  // --- the designer: the bank's counts, the defaults, a refused and a composed study
  await page.click('#tab-study');
  await page.waitForSelector('#study:not([hidden])');
  const studies = await api(studio, 'GET', '/api/studies');
  assert.equal(studies.status, 200, studies.text);
  const counts = studies.json.bank;
  for (const e of EMOTIONS) {
    assert.ok(counts.evolved[e] >= 2, `the bank has 2+ evolved ${e} variants: ${JSON.stringify(counts)}`);
    assert.equal(counts.manual[e], 2, `the bank has the 2 manual ${e} animations made here`);
    for (const src of SOURCES) {
      await page.waitForFunction(([em, s, n]) =>
        document.querySelector(`#study-bank td.count[data-emotion="${em}"][data-source="${s}"]`)?.textContent === String(n),
      [e, src, counts[src][e]]);
    }
  }
  assert.match(await page.textContent('#study-bank'), /Manual editor/, 'says where manual animations come from');
  for (const [k, v] of [['rated', '2'], ['pairs', '2'], ['participants', '8'], ['seed', '1']]) {
    assert.equal(await page.inputValue(`#study-${k}`), v, `the ${k} default is the dissertation's`);
  }
  assert.equal(await page.isChecked('#study-training'), false, 'answers do not train the surrogate unless asked');
  assert.match(await page.textContent('#study-design'), /24 rated .* 12 pairs/);

  // 3 rated per emotion and source needs 3 manual animations of each emotion: refused, saying which
  await page.fill('#study-rated', '3');
  await page.waitForSelector('#study-bank td.count.short[data-source="manual"]');
  await page.click('#study-create');
  await page.waitForSelector('#message:not([hidden])');
  const refusal = await page.textContent('#message .text');
  assert.match(refusal, /\bmanual\b/i, `the error names the source that is short: ${refusal}`);
  assert.match(refusal, new RegExp(`\\b(${EMOTIONS.join('|')})\\b`, 'i'), `the error names the emotion: ${refusal}`);
  assert.equal((await api(studio, 'GET', '/api/studies')).json.studies.length, 0, 'nothing composed');
  await page.click('#message .close');

  await page.fill('#study-rated', '1');
  await page.fill('#study-pairs', '1');
  await page.waitForFunction(() => /\b12 rated .* 6 pairs/.test(document.querySelector('#study-design').textContent));
  await page.click('#study-name');
  await page.keyboard.type('pilot');
  await page.click('#study-create');
  await page.waitForSelector('#study-list .study[data-study]');
  const studyId = await page.getAttribute('#study-list .study', 'data-study');
  const box = `#study-list .study[data-study="${studyId}"]`;
  const composed = (await api(studio, 'GET', '/api/studies')).json.studies;
  assert.equal(composed.length, 1);
  assert.equal(String(composed[0].id), studyId);
  assert.deepEqual([composed[0].name, composed[0].rated, composed[0].pairs, composed[0].planned, composed[0].seed, composed[0].training],
    ['pilot', RATED, PAIRS, 8, 1, false], 'the design as composed in the form');

  // participants: the default label, one named, a duplicate name refused
  await page.click(`${box} .add-participant`);
  await page.waitForSelector(`${box} tr.participant[data-participant="P1"]`);
  await page.click(`${box} .participant-label`);
  await page.keyboard.type('Ana');
  await page.click(`${box} .add-participant`);
  await page.waitForSelector(`${box} tr.participant[data-participant="Ana"]`);
  await page.click(`${box} .participant-label`);
  await page.keyboard.type('Ana');
  await page.click(`${box} .add-participant`);
  await page.waitForSelector('#message:not([hidden])');
  assert.equal(await page.locator(`${box} tr.participant`).count(), 2, 'a duplicate label adds nobody');
  await page.click('#message .close');

  const row = `${box} tr.participant[data-participant="P1"]`;
  const link = await page.inputValue(`${row} input.link`);
  assert.match(link, new RegExp(`^${studio.base}/take/[0-9a-f]{32}/$`), 'an absolute link with the participant\'s own key');
  assert.notEqual(link, await page.inputValue(`${box} tr.participant[data-participant="Ana"] input.link`), 'each participant has their own link');
  assert.ok(!link.includes(studio.token), 'the link does not carry the studio token');
  assert.equal((await page.textContent(`${row} .rated-progress`)).trim(), `0/${RATED}`);
  assert.equal((await page.textContent(`${row} .pairs-progress`)).trim(), `0/${PAIRS}`);
  await page.click(`${row} .copy`);
  await page.waitForFunction((want) => navigator.clipboard.readText().then((t) => t === want), link);

  // --- the participant, in a browser of their own
  const participant = await launchBrowser();
  t.after(() => participant.close());
  const take = await participant.newPage();
  await take.setViewportSize({ width: 1280, height: 900 });
  const posted = [];     // the answers it posts
  const asked = [];      // every address it asks for
  const answered = [];   // {url, method} of every response it gets
  take.on('request', (r) => {
    if (r.url().startsWith('data:')) return;
    asked.push(r.url());
    if (r.method() === 'POST') posted.push({ url: r.url(), body: JSON.parse(r.postData() || 'null') });
  });
  // The bodies are read again by the test, not from the browser: Chromium may end a
  // streamed fetch (GLTFLoader reads face.glb as a stream) in ERR_ABORTED after its last
  // byte, so 'requestfinished' is not a reliable record of what the page got.
  take.on('response', (r) => {
    if (!r.url().startsWith('data:')) answered.push({ url: r.url(), method: r.request().method() });
  });
  const replies = [];    // the bodies of the answers' replies, as far as Chromium kept them
  take.on('requestfinished', (r) => {
    if (r.method() === 'POST') replies.push(r.response().then((res) => res.body()).then((body) => ({ url: r.url(), method: 'POST', body }), () => null));
  });
  const shotDir = tmpDir('study-shots');

  let shot = null;
  await take.goto(link);
  await take.click(startButton);
  for (let k = 0; k < RELOAD_AFTER; k++) {
    await trialIs(take, 'rate', k);
    if (k === 0) {
      assertBlind(await pageText(take), ids, 'the first rated trial');
      await assertTrialFits(take, 'rate', 'the first rated trial');
      await take.waitForFunction(() => window.mienTrial.strongest[0] > 0.1);
    }
    // the picture: the first clearly moving face, at its peak
    if (!shot && (k === RELOAD_AFTER - 1 || (await take.evaluate(() => window.mienTrial.strongest[0])) > 0.6)) {
      shot = docPath('study_participant.png', shotDir);
      await shotAtPeak(take, shot);
      assert.ok(readPngInfo(shot).bytes > 20_000, 'a picture of the trial');
    }
    await answerRated(take, k);
  }
  await take.waitForFunction((n) => window.mienSaved === n, RELOAD_AFTER);

  // the designer sees the progress
  await page.click('#study-refresh');
  await page.waitForFunction(([sel, want]) => document.querySelector(sel)?.textContent.trim() === want, [`${row} .rated-progress`, `${RELOAD_AFTER}/${RATED}`]);

  // reload mid-way: the first screen says how many are done, then the first unanswered trial
  await take.reload();
  await take.waitForSelector(startButton);
  assert.match(await pageText(take), new RegExp(`\\b${RELOAD_AFTER}\\b`), 'the first screen says how many are done');
  await take.click(startButton);
  for (let k = RELOAD_AFTER; k < RATED; k++) {
    await trialIs(take, 'rate', k);
    await answerRated(take, k);
  }
  await take.click(startButton);   // part 2
  for (let k = 0; k < PAIRS; k++) {
    await trialIs(take, 'pair', k);
    if (k === 0) {
      assertBlind(await pageText(take), ids, 'the first pair');
      await assertTrialFits(take, 'pair', 'the first pair');
    }
    await answerPair(take, k);
  }
  await take.waitForFunction((n) => window.mienSaved === n, RATED - RELOAD_AFTER + PAIRS);
  await take.waitForFunction(() => !document.querySelector('#jspsych-html-button-response-btngroup, #jspsych-survey-html-form'));
  const last = await pageText(take);
  assertBlind(last, ids, 'the last page');
  assert.match(last, /saved/i, 'the last page says the answers are saved');

  // every trial posted once, with its scripted answer, to the participant's own address
  const answerUrl = new URL('answer', link).href;
  assert.ok(posted.every((p) => p.url === answerUrl), `answers go to ${answerUrl} only: ${posted.map((p) => p.url)}`);
  const ratedPosts = posted.filter((p) => p.body.mien_task === 'rate');
  const pairPosts = posted.filter((p) => p.body.mien_task === 'pair');
  assert.deepEqual(ratedPosts.map((p) => Number(p.body.mien_position)), [...Array(RATED).keys()], 'each rated trial once, in order');
  assert.deepEqual(pairPosts.map((p) => Number(p.body.mien_position)), [...Array(PAIRS).keys()], 'each pair once, in order');
  for (const p of ratedPosts) {
    const a = ratedAnswer(Number(p.body.mien_position));
    assert.deepEqual([p.body.identification, ...SCALES.map((s) => Number(p.body[s]))], [a.identification, ...SCALES.map((s) => a[s])]);
  }
  for (const p of pairPosts) assert.equal(p.body.mien_chosen, pairAnswer(Number(p.body.mien_position)));

  // blind: nothing the page received names a variant or a source, or carries the token
  assert.ok(asked.every((u) => u.startsWith(new URL('/take/', link).href) && !u.includes('/api/')), `the page asks only under its link: ${asked}`);
  const gets = [...new Set(answered.filter((a) => a.method === 'GET').map((a) => a.url))];
  const bodies = await Promise.all([
    ...gets.map(async (url) => {
      const reply = await fetch(url);
      assert.equal(reply.status, 200, url);
      return { url, method: 'GET', body: Buffer.from(await reply.arrayBuffer()) };
    }),
    ...replies]);
  assert.ok(gets.some((u) => u.endsWith('study.json')) && gets.some((u) => u.endsWith('.glb')), `the page loaded its study and its face: ${gets}`);
  for (const { url, body } of bodies.filter((b) => b?.body)) {
    const rel = new URL(url).pathname.replace(/^\/take\/[0-9a-f]{32}\//, '');
    const text = body.toString('latin1');
    for (const w of [...ids, studio.token]) assert.ok(!text.includes(w), `${rel} carries "${w === studio.token ? 'the studio token' : w}"`);
    if (rel.startsWith('vendor/')) assertVendored(rel, body);
    else assertBlind(rel.endsWith('.glb') ? glbJson(body) : body.toString('utf8'), ids, rel);
  }

  // --- the stored answers are the scripted ones
  const csvReply = await api(studio, 'GET', `/api/study/answers.csv?study=${studyId}`);
  assert.equal(csvReply.status, 200, csvReply.text);
  const answers = parseCsv(csvReply.text);
  const ratings = answers.filter((a) => a.kind === 'rating');
  const prefs = answers.filter((a) => a.kind === 'preference');
  const tuple = (id, scales) => [id, ...scales].join(' ');
  assert.deepEqual(ratings.map((r) => tuple(r.identified, SCALES.map((s) => Number(r[s])))).sort(),
    [...Array(RATED).keys()].map((k) => { const a = ratedAnswer(k); return tuple(storedIdentification(a.identification), SCALES.map((s) => a[s])); }).sort(),
    `the ${RATED} stored ratings are the scripted answers, each once`);
  assert.equal(new Set(ratings.map((r) => r.index)).size, RATED, 'every rated animation answered once');
  assert.equal(prefs.length, PAIRS);
  assert.equal(new Set(prefs.map((r) => r.index)).size, PAIRS, 'every pair answered once');

  // --- the results view: what those answers imply, beside the dissertation's figures
  const report = (await api(studio, 'GET', `/api/study/report?study=${studyId}`)).json;
  const diss = JSON.parse(fs.readFileSync(path.join(REPO_ROOT, 'tools/evolver/data/evaluation_dissertation.json'), 'utf8'));
  await page.click('#study-refresh');
  await page.waitForFunction(([sel, want]) => document.querySelector(sel)?.textContent.trim() === want, [`${row} .rated-progress`, `${RATED}/${RATED}`]);
  assert.equal((await page.textContent(`${row} .pairs-progress`)).trim(), `${PAIRS}/${PAIRS}`);
  await page.click(`${box} .show-results`);
  await page.waitForSelector(`#study-results[data-study="${studyId}"][data-participants="1"]`);
  for (const e of [...EMOTIONS, 'all']) {
    for (const src of SOURCES) {
      const mine = ratings.filter((r) => (e === 'all' || r.emotion === e) && r.source === src);
      const identified = mine.filter((r) => (e === 'all' ? r.identified === r.emotion : r.identified === e)).length;
      const cell = await page.textContent(`#study-results td.identified[data-emotion="${e}"][data-source="${src}"]`);
      assert.equal(cell.split(' ')[0], `${identified}/${mine.length}`, `identification of ${e} (${src})`);
      const reportRow = report.rows.find((x) => x.emotion === e && x.source === src);
      assert.equal(reportRow.identified, identified);
      const of = e === 'all' ? diss.presented_all : diss.presented;
      const d = diss[src === 'evolved' ? 'iga' : 'manual'].identification[e];
      assert.equal(await page.textContent(`#study-results td.dissertation[data-emotion="${e}"][data-source="${src}"]`),
        `${d}/${of} (${Math.round((100 * d) / of)}%)`, `the dissertation's identification of ${e} (${src}) beside it`);
    }
  }
  // one confusion row and one scale mean, from the answers
  const angerEvolved = ratings.filter((r) => r.emotion === 'anger' && r.source === 'evolved');
  const confusion = await page.$$eval('#study-results table.confusion tr[data-emotion="anger"][data-source="evolved"] td.count', (tds) => tds.map((td) => Number(td.textContent)));
  assert.deepEqual(confusion, CHOICES.map((c) => angerEvolved.filter((r) => r.identified === storedIdentification(c)).length), 'the confusion row of anger (evolved)');
  const intensity = angerEvolved.reduce((a, r) => a + Number(r.intensity), 0) / angerEvolved.length;
  assert.match(await page.textContent('#study-results table.scales tr[data-emotion="anger"][data-source="evolved"] td[data-scale="intensity"] .mean'),
    new RegExp(`^${intensity.toFixed(2).replace('.', '\\.')} `), 'the mean intensity of anger (evolved)');
  assert.match(await page.textContent('#study-results table.scales tr[data-emotion="anger"][data-source="evolved"] td[data-scale="intensity"] .mean'), new RegExp(`\\(n ${angerEvolved.length}: too small\\)$`), 'fewer than 3 answers give no interval, and the page says so');
  const evolvedChosen = prefs.filter((p) => p.chosen === 'evolved').length;
  assert.equal(await page.getAttribute('#study-results table.preference tr[data-emotion="all"]', 'data-chosen'), String(evolvedChosen));
  assert.equal(await page.getAttribute('#study-results table.preference tr[data-emotion="all"]', 'data-shown'), String(PAIRS));
  assert.equal(await page.textContent('#study-results table.preference tr[data-emotion="all"] td.dissertation'),
    `${diss.preference.all.iga}/${diss.presented_all} (${Math.round((100 * diss.preference.all.iga) / diss.presented_all)}%)`);

  // the CSV link works with the page's token
  const href = await page.getAttribute('#study-answers-csv', 'href');
  const download = await page.evaluate((u) => fetch(u).then((r) => r.text()), href);
  assert.equal(download, csvReply.text, 'Download answers (CSV) is every answer');

  const resultsShot = docPath('study_results.png', shotDir);
  await page.locator('#study-results').screenshot({ path: resultsShot });
  assert.ok(readPngInfo(resultsShot).bytes > 20_000, 'a picture of the results');

  assert.deepEqual(designer.errors, [], 'no uncaught errors in the designer\'s page');
  assert.deepEqual(participant.errors, [], 'no uncaught errors in the participant\'s page');
  await participant.close();
  await designer.close();
  await stopStudio(studio);
});
