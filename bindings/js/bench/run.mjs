// run.mjs — the bindings' benchmark in one run: the native C API (replay.c --bench), the
// WASM build in Node and in Chromium, and the C# binding under mono (when built), on the
// release build's sample bank. Five rounds, each timing every runtime one after the other
// (each a median of 9 repetitions); a ratio is taken within its round, and the table gives
// the median over the rounds, so load that comes and goes touches both sides of a ratio.
// docs/BENCHMARKS.md, "Bindings", has the figures.
//   node bindings/js/bench/run.mjs [N]      (after the release and wasm workflows)
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { Mien } from '../mien.mjs';
import { points } from './points.mjs';
import { REPO_ROOT, bankBytes, reference, serve } from '../test/helpers.mjs';
import { launchBrowser } from '../../../tests/studio/browser/harness.mjs';

const n = Number(process.argv[2] || 1_000_000);
const ROUNDS = 5;
const { replay, bank } = reference();
const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];
const grab = (out, re) => Number(re.exec(out)[1]);
const cs = path.join(path.dirname(replay), 'csharp/MienReplay.exe');
const mien = await Mien.load();
const bytes = bankBytes();

const server = await serve(REPO_ROOT, { '/reference/': path.dirname(bank) });
const browser = await launchBrowser();
const page = await browser.newPage(`${server.base}/bindings/js/test/blank.html`);
const chrome = await page.evaluate(() => navigator.userAgent.match(/Chrome\/[\d.]+/)[0]);
const runtimes = {
  'native C API': () => {
    const out = execFileSync(replay, ['--bench', bank, String(n)], { encoding: 'utf8' });
    return {
      update: grab(out, /update\+copy: ([\d.]+) ns/), apart: grab(out, /update, copy \(two calls\): ([\d.]+) ns/),
      call: grab(out, /empty call: ([\d.]+) ns/), crowd: grab(out, /1000 agents: ([\d.]+) us/),
    };
  },
  [`WASM, Node ${process.version}`]: () => points(mien, bytes, n),
  [`WASM, ${chrome}`]: () => page.evaluate(async (count) => {
    const { Mien: M } = await import('/bindings/js/mien.mjs');
    const { points: p } = await import('/bindings/js/bench/points.mjs');
    const b = await (await fetch('/reference/eca_demo.mienbank')).arrayBuffer();
    return p(await M.load(), b, count);
  }, n),
};
if (fs.existsSync(cs)) {
  const version = execFileSync('mono', ['--version'], { encoding: 'utf8' }).match(/version ([\d.]+)/)[1];
  // Twice: with mono's default thread suspension (hybrid: every P/Invoke enters and leaves
  // a GC-safe region) and with MONO_THREADS_SUSPEND=preemptive (the host's choice, not the
  // binding's: it is read when mono starts).
  const mono = (suspend) => () => {
    const out = execFileSync('mono', [cs, '--bench', bank, String(n)], {
      encoding: 'utf8',
      env: { ...process.env, LD_LIBRARY_PATH: path.resolve(path.dirname(replay), '../runtime'), ...(suspend ? { MONO_THREADS_SUSPEND: suspend } : {}) },
    });
    return {
      update: grab(out, /update\+copy: ([\d.]+) ns/), apart: grab(out, /update, copy \(two calls\): ([\d.]+) ns/),
      call: grab(out, /empty call: ([\d.]+) ns/), crowd: grab(out, /1000 agents: ([\d.]+) us/),
    };
  };
  runtimes[`C#, mono ${version}`] = mono(null);
  runtimes[`C#, mono ${version}, MONO_THREADS_SUSPEND=preemptive`] = mono('preemptive');
}
const rounds = [];
try {
  for (let r = 0; r < ROUNDS; ++r) {
    const round = {};
    for (const [name, run] of Object.entries(runtimes)) round[name] = await run();
    rounds.push(round);
  }
} finally {
  await browser.close();
  await server.close();
}
const base = 'native C API';
console.log(`| runtime | update + copy, one agent | ratio | as two calls | ratio | empty call | frame of 1,000 agents | ratio |`);
console.log('|---|---|---|---|---|---|---|---|');
for (const name of Object.keys(runtimes)) {
  const u = median(rounds.map((r) => r[name].update));
  const ur = median(rounds.map((r) => r[name].update / r[base].update));
  const c = median(rounds.map((r) => r[name].crowd));
  const cr = median(rounds.map((r) => r[name].crowd / r[base].crowd));
  const call = median(rounds.map((r) => r[name].call));
  // Update and copy as two calls (mien_update, mien_weights): natively and in C#; the npm
  // package has the one call only. Its ratio is to the native one-call figure.
  const apart = rounds[0][name].apart === undefined ? '—' : `${median(rounds.map((r) => r[name].apart)).toFixed(1)} ns`;
  const ar = rounds[0][name].apart === undefined ? '—' : `${median(rounds.map((r) => r[name].apart / r[base].update)).toFixed(2)} ×`;
  console.log(`| ${name} | ${u.toFixed(1)} ns | ${ur.toFixed(2)} × | ${apart} | ${ar} | ${call.toFixed(1)} ns | ${c.toFixed(1)} µs | ${cr.toFixed(2)} × |`);
}
