// bench/studio_latency.mjs — how long the designer waits in the studio: from pressing
// Enter (all eight rated) to the next eight animations playing in the page, at a small
// and a large population (n_p 100 and 10,000), in Debian's headless Chromium with
// software GL. Reports the median and range over several generations, split into the
// server's part (`next_ms`: store the reply, breed, score, store the generation) and
// the page's part: the new state applied in the page, then every cell drawn once (with
// software GL, drawing dominates: the viewer draws a few cells per frame to stay
// responsive, about ten cell draws a second here). The server's part is also measured
// with no browser running (the browser competes for the cores). The same wait is also
// timed inside the page (from the Enter key's event to the GPU done drawing the eight),
// without the test driver's round trips. The driver's figures poll once per animation
// frame, which under software GL is 100-300 ms: up to one frame more than the wait.
//
//   MIEN_EVOLVER=build/release/tools/evolver/mien-evolver node bench/studio_latency.mjs [generations]
//
// A measurement, not a test: nothing here passes or fails on time.
import { api, getState, launchBrowser, startStudio, stopStudio, waitGeneration } from '../tests/studio/browser/harness.mjs';

const generations = Number(process.argv[2] || 8);
const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
const fmt = (a) => `median ${median(a).toFixed(0)} ms (${Math.min(...a).toFixed(0)}–${Math.max(...a).toFixed(0)})`;

// The server alone, no browser attached: rate eight and POST /api/next over the API.
async function serverAlone(population) {
  const studio = await startStudio();
  try {
    const started = await api(studio, 'POST', '/api/run', {
      body: { emotion: 'happiness', population, max_generations: generations + 2, seed: 3 },
    });
    if (started.status !== 200) throw new Error(`POST /api/run: ${started.text}`);
    let state = started.json;
    const server = [];
    for (let i = 0; i < generations; ++i) {
      for (const c of state.run.candidates) await api(studio, 'POST', '/api/rate', { body: { id: c.id, rating: 5 } });
      state = (await api(studio, 'POST', '/api/next', { body: {} })).json;
      server.push(state.next_ms);
    }
    console.log(`n_p ${population} (${generations} generations), no browser: the server's part ${fmt(server)}`);
  } finally {
    await stopStudio(studio);
  }
}

for (const population of [100, 10000]) {
  await serverAlone(population);
  const studio = await startStudio();
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage(studio.url);
    const started = await api(studio, 'POST', '/api/run', {
      body: { emotion: 'happiness', population, max_generations: generations + 2, seed: 3 },
    });
    if (started.status !== 200) throw new Error(`POST /api/run: ${started.text}`);
    let g = started.json.run.generation;
    await waitGeneration(page, g);
    // The same wait timed inside the page, where the designer is: from the Enter key's
    // event to the moment the GPU has finished drawing the eight (the frame in which the
    // grid says data-ready="1" issued their draws; a 1-pixel readPixels then waits for
    // the GPU process to complete them). The end-to-end figure above also holds the
    // test driver's own round trips (a key press sent over CDP, selector polling).
    await page.evaluate(() => {
      window.mienLatency = [];
      let enter = null;
      window.addEventListener('keydown', (e) => { if (e.key === 'Enter') enter = e.timeStamp; }, true);
      const grid = document.querySelector('#generation');
      new MutationObserver(() => {
        if (enter === null || grid.dataset.ready !== '1') return;
        const issued = performance.now();
        const gl = window.mienViewer.renderer.getContext();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
        window.mienLatency.push({ issued: issued - enter, drawn: performance.now() - enter });
        enter = null;
      }).observe(grid, { attributes: true, attributeFilter: ['data-ready'] });
    });
    const total = [], server = [], inPage = [];
    for (let i = 0; i < generations; ++i) {
      const state = await getState(studio);
      for (const c of state.run.candidates) await api(studio, 'POST', '/api/rate', { body: { id: c.id, rating: 5 } });
      await page.waitForFunction(() => [...document.querySelectorAll('#generation .candidate .rating')]
        .every((e) => e.textContent.trim() === '5'));
      const next = page.waitForResponse((r) => r.url().includes('/api/next'));
      ++g;
      // Both waits start with the key press and poll once per animation frame: the new
      // state in the page, and the eight drawn and shown (the grid of generation g ready
      // and not hidden, in one poll, so that the driver's own polls do not add frames in
      // series to the figure; waitGeneration, after, also checks Playwright's visibility).
      const t0 = Date.now();
      const stateShown = page.waitForFunction((gen) => window.mienState?.run?.generation === gen, g)
        .then(() => inPage.push(Date.now() - t0));
      const eightShown = page.waitForFunction((gen) => {
        const grid = document.querySelector('#generation');
        return grid && grid.dataset.ready === '1' && grid.dataset.generation === String(gen) && !grid.hidden;
      }, g).then(() => total.push(Date.now() - t0));
      const shown = Promise.all([stateShown, eightShown]);
      shown.catch(() => {});   // awaited below; a failed press must not leave it unhandled
      await page.keyboard.press('Enter');
      const answer = await (await next).json();
      await shown;
      await waitGeneration(page, g);   // the same conditions as the tests wait for
      server.push(answer.next_ms);
    }
    const timed = await page.evaluate(() => window.mienLatency);
    console.log(`n_p ${population} (${generations} generations): Enter → eight new animations playing ${fmt(total)}; ` +
      `the new state in the page ${fmt(inPage)}; the server's part ${fmt(server)}`);
    console.log(`n_p ${population}, timed in the page (${timed.length} generations): Enter → the eight's draws issued ` +
      `${fmt(timed.map((x) => x.issued))}; → the GPU done drawing them ${fmt(timed.map((x) => x.drawn))}`);
  } finally {
    await browser.close();
    await stopStudio(studio);
  }
}
