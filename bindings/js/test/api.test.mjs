// api.test.mjs — what a web developer relies on beyond bit-equality: errors as Errors
// with the runtime's messages, weights views that stay valid (and the same object)
// frame after frame and survive the module's memory growing, three.js's
// morphTargetDictionary / morphTargetInfluences, crowds equal to single agents, close().
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Mien } from '../mien.mjs';
import { bankBytes } from './helpers.mjs';

const mien = await Mien.load();

test('load is idempotent and names the versions', async () => {
  assert.equal(await Mien.load(), mien);
  assert.match(mien.version, /^\d+\.\d+\.\d+$/);
  assert.equal(mien.abiVersion, 2);
  assert.equal(mien.bankFormatVersion, 1);
});

test('bad arguments throw Errors with one-line messages', () => {
  const bank = mien.Bank.open(bankBytes());
  const face = bank.expresser({ seed: 1 });
  assert.throws(() => face.express('joy', 0.5), (e) => e instanceof Error && /"joy" is not a emotion/.test(e.message));
  assert.throws(() => bank.expresser({ maxGain: 0.5 }), (e) => e.code === 'invalid argument' && /max_gain/.test(e.message));
  assert.throws(() => bank.expresser({ afterPlay: 'sometimes' }), /afterPlay/);
  assert.throws(() => face.liveliness({ blink: 2 }), (e) => e.code === 'invalid argument' && !e.message.includes('\n'));
  assert.throws(() => bank.rigMap(['jawOpen'], { rows: [{ from: 'AU999', to: 'jawOpen', weight: 1 }] }),
    (e) => e.code === 'invalid' && /AU999/.test(e.message));
  assert.throws(() => mien.Bank.open('not bytes'), TypeError);
  bank.close();
  assert.throws(() => face.update(0.016), /the expresser is closed/);
  assert.throws(() => bank.expresser(), /the bank is closed/);
});

test('express, blend, lookAt, liveliness answer as mien.h says', () => {
  const bank = mien.Bank.open(bankBytes());
  assert.ok(bank.controls.includes('AU12'));
  assert.equal(bank.findControl('AU12'), bank.controls.indexOf('AU12'));
  assert.ok(bank.variantCount('anger') > 0);
  const face = bank.expresser({ seed: 3n, liveliness: { enabled: true } });
  const r = face.express('anger', 0.7);
  assert.equal(r.status, 'ok');
  assert.equal(r.emotion, 'anger');
  assert.ok(r.variant >= 0 && r.variant < bank.variantCount('anger'));
  assert.equal(face.express('anger', 7).status, 'intensity clamped');
  assert.equal(face.blend('happiness', 0.5, 0.2).status, 'ok');
  face.lookAt(25, -5);
  for (let i = 0; i < 120; ++i) face.update(1 / 60);
  assert.equal(face.blendAmount('happiness'), 0.5, 'mixed in at the asked intensity');
  const s = face.livelinessStatus();
  assert.ok(s.eyeYaw > 10 && s.eyeYaw <= 26, `eyes turned towards 25 degrees: ${s.eyeYaw}`);
  face.liveliness(false);
  assert.equal(face.phase, 'hold');
  bank.close();
});

test('weights: the same Float32Array every frame, remade only when memory grows', () => {
  const bytes = bankBytes();
  const bank = mien.Bank.open(bytes);
  const face = bank.expresser({ seed: 9 });
  face.express('surprise', 0.9);
  const w = face.weights;
  assert.ok(w instanceof Float32Array);
  assert.equal(w.length, bank.controlCount);
  face.update(0.1);
  assert.equal(face.weights, w, 'no new view per frame');
  const before = Array.from(w);
  face.update(0.1);
  assert.notDeepEqual(Array.from(face.weights), before, 'the view shows the new frame');
  // Grow the module's memory (banks are copied in): the old view is detached, a new one made.
  const heap = mien.rt.m.HEAPU8.buffer;
  const others = [];
  while (mien.rt.m.HEAPU8.buffer === heap) others.push(mien.Bank.open(new Uint8Array(bytes).fill(0, 0, 0)));
  const w2 = face.weights;
  assert.notEqual(w2, w);
  assert.equal(w2.length, bank.controlCount);
  const twin = bank.expresser({ seed: 9 });
  twin.express('surprise', 0.9);
  twin.update(0.1);
  twin.update(0.1);
  assert.deepEqual(Array.from(w2), Array.from(twin.weights), 'the new view reads the same agent');
  for (const b of others) b.close();
  bank.close();
});

test('rigMap over three.js morphTargetDictionary writes morphTargetInfluences', () => {
  const bank = mien.Bank.open(bankBytes());
  const dict = { jawOpen: 0, eyeBlinkLeft: 1, eyeBlinkRight: 2, mouthSmileLeft: 3, mouthSmileRight: 4, browInnerUp: 5, tongueOut: 6 };
  const influences = new Array(7).fill(0);
  const rig = bank.rigMap(dict);
  assert.deepEqual(rig.undrivenTargets, ['tongueOut']);
  const face = bank.expresser({ seed: 2 });
  face.express('happiness', 1);
  for (let i = 0; i < 60; ++i) face.update(1 / 60);
  assert.equal(rig.apply(face, influences), influences);
  assert.ok(influences[3] > 0.2 && influences[3] === influences[4], `a symmetric smile: ${influences}`);
  assert.equal(influences[6], 0);
  assert.deepEqual(influences, Array.from(rig.weights));
  bank.close();
  assert.throws(() => rig.apply(face, influences), /closed/);
});

test('rigMap names survive the module memory growing while they are copied in', () => {
  const bank = mien.Bank.open(bankBytes());
  const heap = mien.rt.m.HEAPU8.buffer;
  // 600 names of 48 KB: ~29 MB of strings, more than the module's first 16 MB.
  const long = Array.from({ length: 600 }, (_, i) => `extra${i}_${'x'.repeat(48 * 1024)}`);
  const rig = bank.rigMap(['jawOpen', ...long, 'mouthSmileLeft']);
  assert.notEqual(mien.rt.m.HEAPU8.buffer, heap, 'the memory grew');
  assert.equal(rig.undrivenTargets.length, 600);
  assert.deepEqual(rig.undrivenTargets.slice(0, 2), long.slice(0, 2));
  const face = bank.expresser({ seed: 2 });
  face.express('happiness', 1);
  for (let i = 0; i < 60; ++i) face.update(1 / 60);
  rig.apply(face);
  assert.ok(rig.weights[601] > 0.2, 'the smile target after the long names is driven');
  bank.close();
});

test('a crowd: one call updates every agent, each as a single agent of its seed', () => {
  const bank = mien.Bank.open(bankBytes());
  const crowd = bank.crowd(5, { seed: 40, afterPlay: 'loop' });
  const singles = [0, 1, 2, 3, 4].map((i) => bank.expresser({ seed: 40 + i, afterPlay: 'loop' }));
  ['anger', 'fear', 'happiness', 'sadness', 'surprise'].forEach((e, i) => {
    crowd.agent(i).express(e, 0.8);
    singles[i].express(e, 0.8);
  });
  for (let f = 0; f < 90; ++f) {
    crowd.update(1 / 60);
    for (const s of singles) s.update(1 / 60);
  }
  const n = bank.controlCount;
  singles.forEach((s, i) => {
    assert.deepEqual(Array.from(crowd.weights.subarray(i * n, (i + 1) * n)), Array.from(s.weights));
    assert.deepEqual(Array.from(crowd.agent(i).weights), Array.from(s.weights));
  });
  bank.close();
  assert.throws(() => crowd.update(0.1), /the crowd is closed/);
});

test('no garbage per frame: 300,000 frames of update + apply + crowd.update start no GC', async () => {
  const { PerformanceObserver, performance } = await import('node:perf_hooks');
  const bank = mien.Bank.open(bankBytes());
  const face = bank.expresser({ seed: 1, liveliness: { enabled: true } });
  face.express('anger', 0.8);
  face.blend('surprise', 0.4);
  const influences = [0, 0, 0, 0];
  const rig = bank.rigMap({ jawOpen: 0, eyeBlinkLeft: 1, mouthSmileLeft: 2, browInnerUp: 3 });
  const crowd = bank.crowd(10, { seed: 3, liveliness: { enabled: true } });
  const gcs = [];
  const observer = new PerformanceObserver((list) => gcs.push(...list.getEntries()));
  observer.observe({ entryTypes: ['gc'] });
  // Collections that started inside [t0, t1] (the loop is synchronous: no idle-time task runs in it).
  const frames = (n, garbage) => {
    const t0 = performance.now();
    for (let i = 0; i < n; ++i) {
      face.update(1 / 60);
      rig.apply(face, influences);
      crowd.update(1 / 60);
      if (garbage) garbage.push({ i });  // the control: one small object per frame
    }
    return [t0, performance.now()];
  };
  const during = async ([t0, t1]) => {
    await new Promise((resolve) => setTimeout(resolve, 100));
    return gcs.filter((e) => e.startTime >= t0 && e.startTime <= t1).length;
  };
  frames(10_000);  // optimised before measuring
  assert.equal(await during(frames(300_000)), 0, 'no collection during 300,000 clean frames');
  assert.ok(await during(frames(300_000, [])) > 0, 'the same loop making one object a frame does collect');
  observer.disconnect();
  assert.ok(influences.some((v) => v > 0) || face.weights.some((v) => v > 0));
  bank.close();
});
