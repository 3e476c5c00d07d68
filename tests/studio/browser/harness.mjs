// harness.mjs — shared helpers of the studio's browser tests (node --test).
//
//   MIEN_EVOLVER=build/release/tools/evolver/mien-evolver node --test tests/studio/browser/
//
// Each test starts its own `mien-evolver studio --project <fresh tmp>/p.db --port 0`,
// reads the URL it prints ("mien studio: http://127.0.0.1:PORT/?token=T"), drives
// Debian's Chromium (software GL: SwiftShader) with playwright-core, and stops the
// server with SIGINT, which must end it with status 0.
//
// Environment:
//   MIEN_EVOLVER     the mien-evolver binary (required)
//   MIEN_STUDIO_WEB  serve the page from this directory (--web) instead of the build's
//                    copy, e.g. tools/evolver/studio/web while editing the page
//   MIEN_WRITE_DOCS  =1: the screenshot test writes docs/studio_generation.png
//   MIEN_KEEP_TMP    =1: keep the temporary directories (projects, profiles, screenshot)
import { spawn } from 'node:child_process';
import http from 'node:http';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

export const REPO_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
export const CHROMIUM = process.env.MIEN_CHROMIUM || '/usr/bin/chromium';
export const URL_PREFIX = 'mien studio: ';

// Timeouts are failure guards only (2 cores, software rendering): nothing asserts speed.
export const WAIT_MS = 180_000;
export const TEST_TIMEOUT_MS = 900_000;

// Small, fast run parameters.
export const SMALL_RUN = { population: 30, genes: 3, random_controls: 3, tournament: 4, max_generations: 5, seed: 7 };

export function evolverPath() {
  const p = process.env.MIEN_EVOLVER;
  if (!p) {
    throw new Error('MIEN_EVOLVER is not set: point it at the mien-evolver binary, e.g. ' +
      'MIEN_EVOLVER=build/release/tools/evolver/mien-evolver node --test tests/studio/browser/');
  }
  const abs = path.resolve(p);
  if (!fs.existsSync(abs)) throw new Error(`MIEN_EVOLVER=${p}: no such file`);
  return abs;
}

const tmpDirs = [];
process.on('exit', () => {
  if (process.env.MIEN_KEEP_TMP === '1') return;
  for (const d of tmpDirs) { try { fs.rmSync(d, { recursive: true, force: true }); } catch { /* best effort */ } }
});

// A fresh temporary directory, removed when the test process ends (unless MIEN_KEEP_TMP=1).
export function tmpDir(tag = 'studio') {
  const d = fs.mkdtempSync(path.join(os.tmpdir(), `mien-${tag}-`));
  tmpDirs.push(d);
  return d;
}

// Starts `mien-evolver studio` on <dir>/p.db. Returns {url, base, token, port, dir,
// proc, output(), stop()}; stop() sends SIGINT and resolves with the exit status.
export async function startStudio({ dir = tmpDir(), args = [] } = {}) {
  const bin = evolverPath();
  const argv = ['studio', '--project', path.join(dir, 'p.db'), '--port', '0', ...args];
  if (process.env.MIEN_STUDIO_WEB) argv.push('--web', path.resolve(process.env.MIEN_STUDIO_WEB));
  const proc = spawn(bin, argv, { cwd: dir, stdio: ['ignore', 'pipe', 'pipe'] });
  let stdout = '';
  let stderr = '';
  const exited = new Promise((resolve) => proc.on('exit', (code, signal) => resolve({ code, signal })));
  const url = await new Promise((resolve, reject) => {
    const guard = setTimeout(() => reject(new Error(`mien-evolver studio printed no URL within ${WAIT_MS} ms\n${stdout}${stderr}`)), WAIT_MS);
    proc.stdout.on('data', (d) => {
      stdout += d;
      const line = stdout.split('\n').find((l) => l.startsWith(URL_PREFIX));
      if (line) { clearTimeout(guard); resolve(line.slice(URL_PREFIX.length).trim()); }
    });
    proc.stderr.on('data', (d) => { stderr += d; });
    proc.on('error', (e) => { clearTimeout(guard); reject(e); });
    exited.then(({ code, signal }) => {
      clearTimeout(guard);
      reject(new Error(`mien-evolver studio ended (status ${code}, signal ${signal}) before printing its URL:\n${stdout}${stderr}`));
    });
  });
  const u = new URL(url);
  assert.equal(u.hostname, '127.0.0.1', `the studio listens on loopback only: ${url}`);
  const token = u.searchParams.get('token');
  assert.ok(token, `the printed URL carries the token: ${url}`);
  let stopped = null;
  const studio = {
    url, token, dir, proc,
    base: `${u.protocol}//${u.host}`,
    port: Number(u.port),
    output: () => stdout + stderr,
    exited,
    stop() {
      if (stopped) return stopped;
      stopped = (async () => {
        if (proc.exitCode === null && proc.signalCode === null) proc.kill('SIGINT');
        let timer;
        const guard = new Promise((resolve) => {
          timer = setTimeout(() => { proc.kill('SIGKILL'); resolve({ code: null, signal: 'SIGKILL (no exit within the guard after SIGINT)' }); }, WAIT_MS);
        });
        const r = await Promise.race([exited, guard]);
        clearTimeout(timer);
        return r;
      })();
      return stopped;
    },
  };
  return studio;
}

// Stops the server and asserts a clean shutdown (status 0).
export async function stopStudio(studio) {
  const r = await studio.stop();
  assert.equal(r.code, 0, `SIGINT ends mien-evolver studio cleanly (got status ${r.code}, signal ${r.signal}):\n${studio.output()}`);
}

// One call to the API from Node. opts: {body (object → JSON), raw (string/Buffer body),
// token (default the studio's; null = none), headers}. Answers {status, json, text, bytes}.
// No keep-alive: an idle kept-alive connection would hold the server's shutdown.
export function api(studio, method, p, opts = {}) {
  const headers = { Connection: 'close', ...(opts.headers || {}) };
  const token = opts.token === undefined ? studio.token : opts.token;
  if (token !== null) headers['X-Mien-Token'] = token;
  let body;
  if (opts.raw !== undefined) { body = Buffer.from(opts.raw); headers['Content-Type'] ??= 'application/json'; }
  else if (opts.body !== undefined) { body = Buffer.from(JSON.stringify(opts.body)); headers['Content-Type'] = 'application/json'; }
  if (body) headers['Content-Length'] = body.length;
  return new Promise((resolve, reject) => {
    const req = http.request(studio.base + p, { method, headers, agent: false }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('error', reject);
      res.on('end', () => {
        const bytes = Buffer.concat(chunks);
        const text = bytes.toString('utf8');
        let json = null;
        try { json = JSON.parse(text); } catch { /* not JSON */ }
        resolve({ status: res.statusCode, json, text, bytes, headers: res.headers });
      });
    });
    req.on('error', reject);
    req.setTimeout(WAIT_MS, () => req.destroy(new Error(`${method} ${p}: no answer within ${WAIT_MS} ms`)));
    req.end(body);
  });
}

export async function getState(studio) {
  const r = await api(studio, 'GET', '/api/state');
  assert.equal(r.status, 200, `GET /api/state: ${r.text}`);
  return r.json;
}

// The emotion as the server spells it (state.emotions), found case-insensitively.
export function emotionName(state, wanted) {
  const e = (state.emotions || []).find((x) => x.toLowerCase() === wanted.toLowerCase());
  assert.ok(e, `state.emotions has ${wanted}: ${JSON.stringify(state.emotions)}`);
  return e;
}

// Starts a run through the API (for tests about something else than the start screen).
export async function startRunApi(studio, emotion = 'anger', params = SMALL_RUN) {
  const state = await getState(studio);
  const r = await api(studio, 'POST', '/api/run', { body: { emotion: emotionName(state, emotion), ...params } });
  assert.equal(r.status, 200, `POST /api/run: ${r.text}`);
  assert.ok(r.json.run && r.json.run.candidates.length === 8, 'the run shows eight candidates');
  return r.json;
}

// A browser with a fresh profile. Returns {context, newPage(opts), close()}.
// reducedMotion: 'reduce' emulates the system setting (the studio's views start paused,
// each face still at its apex, and draw nothing more until something changes): for the
// tests about something else than the animations, which then leave the CPU to the
// studio and the other tests instead of software-rendering eight faces without end.
export async function launchBrowser({ reducedMotion = 'no-preference' } = {}) {
  const profile = tmpDir('chromium');
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    reducedMotion,
    viewport: { width: 1400, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--use-angle=swiftshader',
      '--disable-background-networking', '--disable-dev-shm-usage', '--no-first-run'],
  });
  const errors = [];
  const browser = {
    context,
    errors,   // uncaught page errors of every page (tests assert there are none)
    async newPage(url) {
      const page = await context.newPage();
      page.setDefaultTimeout(WAIT_MS);
      page.on('pageerror', (e) => errors.push(`${page.url()}: ${e.message}`));
      page.on('dialog', (d) => d.accept());   // confirm() of delete/abort
      if (url) await page.goto(url);
      return page;
    },
    async close() {
      await context.close().catch(() => {});
    },
  };
  return browser;
}

// --- page helpers -------------------------------------------------------------------

export const pageState = (page) => page.evaluate(() => window.mienState || null);

// Waits until the page shows generation g with all eight cells playing.
export async function waitGeneration(page, g) {
  await page.waitForSelector(`#generation[data-ready="1"][data-generation="${g}"]`, { state: 'attached' });
  await page.waitForSelector('#generation:not([hidden])');
}

// Fills the Start screen and presses Start.
export async function startRunFromPage(page, emotion = 'anger', params = SMALL_RUN) {
  await page.click('#tab-start');
  await page.waitForSelector('#start-emotion option', { state: 'attached' });
  const value = await page.$$eval('#start-emotion option', (os, want) =>
    os.map((o) => o.value).find((v) => v.toLowerCase() === want), emotion.toLowerCase());
  assert.ok(value, `the emotion select offers ${emotion}`);
  await page.selectOption('#start-emotion', value);
  for (const [k, v] of Object.entries(params)) await page.fill(`#start-${k}`, String(v));
  await page.click('#start-run');
}

export async function ratingShown(page, index) {
  return (await page.textContent(`.candidate[data-index="${index}"] .rating`)).trim();
}

// Selects candidate i with its number key and rates it with q..p; waits for the
// server's answer to show.
export async function rateWithKeyboard(page, index, rating) {
  await page.keyboard.press(String(index + 1));
  await page.waitForSelector(`.candidate[data-index="${index}"].selected`);
  await page.keyboard.press('qwertyuiop'[rating - 1]);
  await page.waitForFunction(([i, r]) => {
    const el = document.querySelector(`.candidate[data-index="${i}"] .rating`);
    return el && el.textContent.trim() === String(r);
  }, [index, rating]);
}

export async function candidateIds(page) {
  return page.$$eval('#generation .candidate', (els) => els.map((e) => e.dataset.id));
}

// Share of each candidate cell's pixels on the WebGL canvas that differ from the cell
// background, i.e. that show the head (the canvas keeps its drawing buffer).
export async function cellCoverage(page, selector = '#generation .candidate .view') {
  return page.evaluate((sel) => {
    const gl = document.getElementById('gl');
    const c = document.createElement('canvas');
    c.width = gl.width; c.height = gl.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(gl, 0, 0);
    return [...document.querySelectorAll(sel)].map((v) => {
      const r = v.getBoundingClientRect();
      const d = ctx.getImageData(Math.round(r.left), Math.round(r.top), Math.max(1, Math.round(r.width)), Math.max(1, Math.round(r.height))).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - 0x2b) + Math.abs(d[i + 1] - 0x2f) + Math.abs(d[i + 2] - 0x36) > 40) n++;
      }
      return n / (d.length / 4);
    });
  }, selector);
}

// PNG header check: signature, IHDR size; returns {width, height, bytes}.
export function readPngInfo(file) {
  const b = fs.readFileSync(file);
  assert.ok(b.length > 24, `${file} is a file of some size`);
  assert.deepEqual([...b.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a], `${file} is a PNG`);
  assert.equal(b.toString('latin1', 12, 16), 'IHDR');
  return { width: b.readUInt32BE(16), height: b.readUInt32BE(20), bytes: b.length };
}
