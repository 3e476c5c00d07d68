// compare_builds.mjs — one agent's update + copy (points.mjs) through two or more builds of
// the package in one Node process, in alternating rounds: for trying a compiler or linker
// option. Each DIR holds a build's mien.mjs, mien_core.mjs and mien.wasm (copy them from
// bindings/js after each `cmake --build`). Eleven rounds, each timing every build once (a
// median of 9 repetitions of N calls); the ratio to the first build is taken within each
// round and the median over the rounds is printed, so load that comes and goes touches
// both sides. docs/BENCHMARKS.md, "Bindings", quotes what it gave.
//   node bindings/js/bench/compare_builds.mjs [--n N] DIR1 DIR2 ...
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { points } from './points.mjs';
import { bankBytes } from '../test/helpers.mjs';

const args = process.argv.slice(2);
let n = 300_000;
if (args[0] === '--n') { n = Number(args[1]); args.splice(0, 2); }
if (args.length < 2) throw new Error('usage: compare_builds.mjs [--n N] DIR1 DIR2 ...');
const ROUNDS = 11;
const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];
const bytes = bankBytes();
const builds = [];
for (const dir of args) {
  const { Mien } = await import(pathToFileURL(path.resolve(dir, 'mien.mjs')).href);
  builds.push({ dir, mien: await Mien.load(), runs: [] });
}
for (let r = 0; r < ROUNDS; ++r) for (const b of builds) b.runs.push(points(b.mien, bytes, n));
for (const b of builds) {
  const ratio = median(b.runs.map((x, i) => x.update / builds[0].runs[i].update));
  console.log(`${b.dir}: update + copy ${median(b.runs.map((x) => x.update)).toFixed(1)} ns, ` +
    `${ratio.toFixed(3)} x the first; crowd frame ${median(b.runs.map((x) => x.crowd)).toFixed(1)} us`);
}
