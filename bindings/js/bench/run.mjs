// run.mjs — the bindings' benchmark in one run: the native C API (replay.c --bench), the
// WASM build in Node and in Chromium, and the C# binding under mono (when built), on the
// release build's sample bank. docs/BENCHMARKS.md, "Bindings", has the figures.
//   node bindings/js/bench/run.mjs [N]      (after the release and wasm workflows)
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { Mien } from '../mien.mjs';
import { points } from './points.mjs';
import { REPO_ROOT, bankBytes, reference, serve } from '../test/helpers.mjs';
import { launchBrowser } from '../../../tests/studio/browser/harness.mjs';

const n = Number(process.argv[2] || 2_000_000);
const { replay, bank } = reference();
const rows = [];
const nativeOut = execFileSync(replay, ['--bench', bank, String(n)], { encoding: 'utf8' });
const native = {
  update: Number(/update\+copy: ([\d.]+) ns/.exec(nativeOut)[1]),
  crowd: Number(/1000 agents: ([\d.]+) us/.exec(nativeOut)[1]),
};
rows.push(['native C API', native]);
rows.push(['WASM, Node ' + process.version, points(await Mien.load(), bankBytes(), n)]);

const server = await serve(REPO_ROOT, { '/reference/': path.dirname(bank) });
const browser = await launchBrowser();
try {
  const page = await browser.newPage(`${server.base}/bindings/js/test/blank.html`);
  const got = await page.evaluate(async (count) => {
    const { Mien: M } = await import('/bindings/js/mien.mjs');
    const { points: p } = await import('/bindings/js/bench/points.mjs');
    const bytes = await (await fetch('/reference/eca_demo.mienbank')).arrayBuffer();
    return { ...p(await M.load(), bytes, count), agent: navigator.userAgent.match(/Chrome\/[\d.]+/)[0] };
  }, n);
  rows.push([`WASM, ${got.agent}`, got]);
} finally {
  await browser.close();
  await server.close();
}

const cs = path.join(path.dirname(replay), 'csharp/MienReplay.exe');
if (fs.existsSync(cs)) {
  const out = execFileSync('mono', [cs, '--bench', bank, String(n)], {
    encoding: 'utf8', env: { ...process.env, LD_LIBRARY_PATH: path.resolve(path.dirname(replay), '../runtime') },
  });
  rows.push(['C#, mono ' + execFileSync('mono', ['--version'], { encoding: 'utf8' }).match(/version ([\d.]+)/)[1],
    { update: Number(/update\+copy: ([\d.]+) ns/.exec(out)[1]), crowd: Number(/1000 agents: ([\d.]+) us/.exec(out)[1]) }]);
}

console.log('| runtime | update + copy, one agent | ratio | frame of 1,000 agents | ratio |');
console.log('|---|---|---|---|---|');
for (const [name, r] of rows) {
  const crowd = r.crowd === undefined ? '—' : `${r.crowd.toFixed(1)} µs`;
  const cr = r.crowd === undefined ? '—' : `${(r.crowd / native.crowd).toFixed(2)} ×`;
  console.log(`| ${name} | ${r.update.toFixed(1)} ns | ${(r.update / native.update).toFixed(2)} × | ${crowd} | ${cr} |`);
}
