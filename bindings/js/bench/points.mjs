// points.mjs — the bindings' benchmark points through the npm package, in Node or a page:
// the same points bindings/tests/replay.c --bench times through the native C API.
//  (1) one agent's update + weights copy 0.1 s into the blend from happiness to anger
//      (dt = 0 keeps the point fixed; expresser.update is one call doing both:
//      mien_update_weights), ns per call;
//  (1b) one empty call into the module (mien_abi_version), ns;
//  (2) a frame of 1,000 agents with the living face: crowd.update(1/60), which updates
//      every agent and copies every agent's weights, us per frame. Medians of 9.
const median = (runs) => runs.sort((a, b) => a - b)[runs.length >> 1];

export function points(mien, bankBytes, n) {
  const bank = mien.Bank.open(bankBytes);
  const face = bank.expresser({ seed: 7 });
  face.express('happiness', 0.8);
  for (let i = 0; i < 60; ++i) face.update(1 / 60);
  face.express('anger', 0.8);
  face.update(0.1);
  const runs = [];
  for (let r = 0; r < 9; ++r) {
    const t0 = performance.now();
    for (let k = 0; k < n; ++k) face.update(0);
    runs.push(((performance.now() - t0) * 1e6) / n);
  }
  const update = median(runs);
  // One empty call into the module (mien_abi_version): the cost of crossing alone.
  const abi = mien.rt.m._mien_abi_version;
  let sum = 0;
  const calls = [];
  for (let r = 0; r < 9; ++r) {
    const t0 = performance.now();
    for (let k = 0; k < n; ++k) sum += abi();
    calls.push(((performance.now() - t0) * 1e6) / n);
  }
  if (sum !== 2 * 9 * n) throw new Error('mien_abi_version is not 2');
  const emotions = ['happiness', 'sadness', 'anger', 'fear', 'surprise', 'disgust'];
  const crowd = bank.crowd(1000, { seed: 100, afterPlay: 'loop', liveliness: { enabled: true } });
  for (let i = 0; i < 1000; ++i) crowd.agent(i).express(emotions[i % 6], Math.fround(0.5 + (0.5 * ((i * 7919) % 100)) / 100));
  for (let f = 0; f < 120; ++f) crowd.update(1 / 60);
  const frames = [];
  for (let r = 0; r < 9; ++r) {
    const t0 = performance.now();
    for (let k = 0; k < 100; ++k) crowd.update(1 / 60);
    frames.push(((performance.now() - t0) * 1000) / 100);
  }
  bank.close();
  return { update, call: median(calls), crowd: median(frames) };
}
