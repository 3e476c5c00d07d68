// mien.mjs — mien's runtime in JavaScript: the C API (mien/mien.h) compiled to
// WebAssembly (mien_core.mjs + mien.wasm, built by `cmake --workflow --preset wasm`),
// wrapped for the web and Node.
//
//   const mien = await Mien.load();
//   const bank = mien.Bank.open(await (await fetch('my.mienbank')).arrayBuffer());
//   const face = bank.expresser({ seed: 7 });
//   const rig = bank.rigMap(mesh.morphTargetDictionary);
//   face.express('anger', 0.7);
//   // every frame: no allocation, no garbage
//   face.update(dt);
//   rig.apply(face, mesh.morphTargetInfluences);
//
// Weights are Float32Array views over the module's memory, made again only when that
// memory grows (which only set-up calls can make it do). Errors are thrown as `Error`s
// carrying the runtime's one-line message, with `code` the status name ("corrupt", ...).
// Handles are freed by close(); closing a bank closes what was made from it.
import createMienModule from './mien_core.mjs';

const EMOTIONS = ['neutral', 'happiness', 'sadness', 'anger', 'fear', 'surprise', 'disgust'];
const REGIONS = ['brows', 'lids', 'midFace', 'mouth', 'turns'];
const AFTER_PLAY = ['hold', 'loop', 'relax'];
const EXPRESS_STATUS = ['ok', 'no variant', 'intensity clamped', 'no free slot', 'invalid argument'];
const PHASES = ['rest', 'play', 'hold', 'relax'];
// The order of mienjs_layout's indices (src/mien_js.c).
const LAYOUT = [
  'sizeofError', 'errorCode', 'errorMessage',
  'sizeofOptions', 'seed', 'transitionSeconds', 'afterPlay', 'relaxSeconds', 'maxGain', 'ratingPreference',
  'intensityWidth', 'liveliness',
  'sizeofLiveliness', 'enabled', 'blink', 'gaze', 'breathing', 'headMotion', 'stillness', 'breathsPerMinute',
  'eyeYawDegrees', 'eyePitchDegrees', 'headYawDegrees', 'headPitchDegrees',
  'sizeofResult', 'resultStatus', 'resultEmotion', 'resultVariant',
  'sizeofStatus', 'stBlinks', 'stBlinking', 'stEyeContact', 'stEyeYaw', 'stEyePitch', 'stHeadYaw', 'stHeadPitch',
  'sizeofTiming', 'tmFps', 'tmFramesPerKey', 'tmHoldFrames',
];
const OPTION_FLOATS = ['transitionSeconds', 'relaxSeconds', 'maxGain', 'ratingPreference', 'intensityWidth'];
const LIVELINESS_FLOATS = ['blink', 'gaze', 'breathing', 'headMotion', 'stillness', 'breathsPerMinute',
  'eyeYawDegrees', 'eyePitchDegrees', 'headYawDegrees', 'headPitchDegrees'];

let loading = null;  // the promise of the one Mien
let runtime = null;  // its Runtime, once loaded

function quote(value) {
  const s = String(value);
  return JSON.stringify(s.length > 64 ? `${s.slice(0, 64)}...` : s);
}

function indexOf(table, value, what) {
  if (typeof value === 'number' && Number.isInteger(value) && value >= 0 && value < table.length) return value;
  const i = table.indexOf(value);
  if (i < 0) throw new Error(`mien: ${quote(value)} is not a ${what} (one of ${table.join(', ')})`);
  return i;
}

async function wasmBytes(options) {
  if (options.wasmBinary) return options.wasmBinary;
  const url = options.wasmUrl ? new URL(options.wasmUrl, import.meta.url) : new URL('./mien.wasm', import.meta.url);
  if (url.protocol === 'file:' && typeof process === 'object' && process.versions?.node) {
    const { readFile } = await import('node:fs/promises');
    return readFile(url);
  }
  const response = await fetch(url);
  if (!response.ok) throw new Error(`mien: cannot load ${url}: HTTP ${response.status}`);
  return response.arrayBuffer();
}

class Runtime {
  constructor(m) {
    this.m = m;
    this.at = {};
    LAYOUT.forEach((name, i) => { this.at[name] = m._mienjs_layout(i); });
    // One scratch block for the structs the calls fill: error, options, result, status, timing.
    const a = this.at;
    this.errorPtr = m._malloc(a.sizeofError);
    this.optionsPtr = m._malloc(a.sizeofOptions);
    this.resultPtr = m._malloc(a.sizeofResult);
    this.statusPtr = m._malloc(a.sizeofStatus);
    this.timingPtr = m._malloc(a.sizeofTiming);
    this.countPtr = m._malloc(8);
  }

  get f32() { return this.m.HEAPF32; }
  get i32() { return this.m.HEAP32; }
  get u32() { return this.m.HEAPU32; }
  get u8() { return this.m.HEAPU8; }

  // Throws the C API's error (the struct at errorPtr) when status is not MIEN_OK.
  check(status) {
    if (status === 0) return;
    const message = this.m.UTF8ToString(this.errorPtr + this.at.errorMessage);
    const error = new Error(message || `mien: ${this.m.UTF8ToString(this.m._mien_status_name(status))}`);
    error.code = this.m.UTF8ToString(this.m._mien_status_name(status));
    throw error;
  }

  string(s) {
    const n = this.m.lengthBytesUTF8(s) + 1;
    const p = this.m._malloc(n);
    this.m.stringToUTF8(s, p, n);
    return p;
  }

  // Fills the options struct at optionsPtr with the defaults, then the living face's
  // fields given (mien.h's names, camelCase); returns the liveliness struct's address.
  writeLiveliness(o = {}) {
    const a = this.at;
    const base = this.optionsPtr + a.liveliness;
    this.m._mien_expresser_options_init(this.optionsPtr);
    if (o.enabled !== undefined) this.i32[(base + a.enabled) >> 2] = o.enabled ? 1 : 0;
    for (const k of LIVELINESS_FLOATS) if (o[k] !== undefined) this.f32[(base + a[k]) >> 2] = o[k];
    return base;
  }

  // Fills the options struct: defaults, then the fields given.
  writeOptions(o = {}) {
    const a = this.at;
    const p = this.optionsPtr;
    this.writeLiveliness(o.liveliness ?? {});
    const seed = BigInt.asUintN(64, BigInt(o.seed ?? 0));
    this.u32[(p + a.seed) >> 2] = Number(seed & 0xffffffffn);
    this.u32[(p + a.seed + 4) >> 2] = Number(seed >> 32n);
    if (o.afterPlay !== undefined) this.i32[(p + a.afterPlay) >> 2] = indexOf(AFTER_PLAY, o.afterPlay, 'afterPlay');
    for (const k of OPTION_FLOATS) if (o[k] !== undefined) this.f32[(p + a[k]) >> 2] = o[k];
    return p;
  }

  result() {
    const a = this.at;
    const i = this.i32;
    return {
      status: EXPRESS_STATUS[i[(this.resultPtr + a.resultStatus) >> 2]],
      emotion: EMOTIONS[i[(this.resultPtr + a.resultEmotion) >> 2]],
      variant: i[(this.resultPtr + a.resultVariant) >> 2],
    };
  }
}

// A view of `count` floats at `ptr` in the module's memory, made again after it grows.
class View {
  constructor(rt, ptr, count) {
    this.rt = rt;
    this.ptr = ptr;
    this.count = count;
    this.view = new Float32Array(rt.f32.buffer, ptr, count);
  }

  get array() {
    if (this.view.buffer !== this.rt.m.HEAPF32.buffer) this.view = new Float32Array(this.rt.m.HEAPF32.buffer, this.ptr, this.count);
    return this.view;
  }
}

function alive(handle, what) {
  if (!handle) throw new Error(`mien: the ${what} is closed`);
}

export class Bank {
  // Verifies and opens a bank's bytes (ArrayBuffer, typed array or DataView): copied
  // into the module, so the caller's buffer may go. Throws the runtime's message.
  static open(bytes) {
    if (!runtime) throw new Error('mien: call `await Mien.load()` before Bank.open');
    return new Bank(runtime, bytes);
  }

  constructor(rt, bytes) {
    const m = rt.m;
    let view;
    if (bytes instanceof ArrayBuffer) view = new Uint8Array(bytes);
    else if (ArrayBuffer.isView(bytes)) view = new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    else throw new TypeError('mien: Bank.open takes an ArrayBuffer or a typed array');
    this.rt = rt;
    this.dataPtr = m._malloc(Math.max(view.length, 1));  // malloc aligns to 8, as a bank needs
    rt.u8.set(view, this.dataPtr);
    const out = rt.countPtr;
    const status = m._mien_bank_open(this.dataPtr, view.length, out, rt.errorPtr);
    if (status !== 0) {
      m._free(this.dataPtr);
      rt.check(status);
    }
    this.handle = rt.u32[out >> 2];
    this.children = new Set();
    const n = m._mien_bank_control_count(this.handle);
    const buf = m._malloc(256);
    this.controls = [];
    for (let c = 0; c < n; ++c) {
      m._mien_bank_control_name(this.handle, c, buf, 256);
      this.controls.push(m.UTF8ToString(buf));
    }
    m._free(buf);
    m._mienjs_timing(this.handle, rt.timingPtr);
    const a = rt.at;
    this.timing = {
      fps: rt.f32[(rt.timingPtr + a.tmFps) >> 2],
      framesPerKey: rt.m.HEAPU16[(rt.timingPtr + a.tmFramesPerKey) >> 1],
      holdFrames: rt.m.HEAPU16[(rt.timingPtr + a.tmHoldFrames) >> 1],
    };
  }

  get controlCount() { return this.controls.length; }

  findControl(name) { return this.controls.indexOf(name); }

  variantCount(emotion) {
    alive(this.handle, 'bank');
    const e = indexOf(EMOTIONS, emotion, 'emotion');
    this.rt.m._mien_bank_variant_count(this.handle, e, this.rt.countPtr);
    return this.rt.u32[this.rt.countPtr >> 2];
  }

  // One agent. Options: seed (number or BigInt), afterPlay ('hold'|'loop'|'relax'),
  // transitionSeconds, relaxSeconds, maxGain, ratingPreference, intensityWidth,
  // liveliness: {enabled, blink, gaze, breathing, headMotion, stillness,
  // breathsPerMinute, eyeYawDegrees, ...} (mien.h's fields, camelCase).
  expresser(options = {}) {
    alive(this.handle, 'bank');
    const rt = this.rt;
    const status = rt.m._mien_expresser_create(this.handle, rt.writeOptions(options), rt.countPtr, rt.errorPtr);
    rt.check(status);
    const e = new Expresser(this, rt.u32[rt.countPtr >> 2], null, null);
    this.children.add(e);
    return e;
  }

  // `count` agents in one array, agent i seeded options.seed + i, updated by one call.
  crowd(count, options = {}) {
    alive(this.handle, 'bank');
    const rt = this.rt;
    const status = rt.m._mien_crowd_create(this.handle, count, rt.writeOptions(options), rt.countPtr, rt.errorPtr);
    rt.check(status);
    const c = new Crowd(this, rt.u32[rt.countPtr >> 2], count);
    this.children.add(c);
    return c;
  }

  // The bank's controls onto a rig's morph targets: `targets` is three.js's
  // mesh.morphTargetDictionary ({name: index}) or an array of names in the rig's order.
  // Options: arkit (default true), expandComposites (default true), rows: [{from, to, weight}].
  rigMap(targets, options = {}) {
    alive(this.handle, 'bank');
    const rig = new RigMap(this, targets, options);
    this.children.add(rig);
    return rig;
  }

  close() {
    if (!this.handle) return;
    for (const child of this.children) child.close();
    this.rt.m._mien_bank_close(this.handle);
    this.rt.m._free(this.dataPtr);
    this.handle = 0;
  }
}

export class Expresser {
  constructor(bank, handle, weightsAt, owner) {
    const rt = bank.rt;
    this.rt = rt;
    this.bank = bank;
    this.handle = handle;
    this.count = bank.controlCount;
    this.owner = owner;  // a crowd's agent: the crowd owns the handle and the weights
    this.ownsWeights = weightsAt === null;
    this.weightsPtr = weightsAt ?? rt.m._malloc(Math.max(this.count, 1) * 4);
    if (this.ownsWeights) rt.m._mien_weights(handle, this.weightsPtr, this.count);
    this.w = new View(rt, this.weightsPtr, this.count);
    this.m = rt.m;
  }

  // What the face shows, one weight per bank control in bank.controls' order, in [0,1].
  get weights() { return this.w.array; }

  express(emotion, intensity = 1) {
    alive(this.handle, 'expresser');
    this.m._mienjs_express(this.handle, indexOf(EMOTIONS, emotion, 'emotion'), intensity, this.rt.resultPtr);
    return this.rt.result();
  }

  blend(emotion, intensity = 1, fadeSeconds = 0.3) {
    alive(this.handle, 'expresser');
    this.m._mienjs_blend(this.handle, indexOf(EMOTIONS, emotion, 'emotion'), intensity, fadeSeconds, this.rt.resultPtr);
    return this.rt.result();
  }

  blendAmount(emotion) {
    alive(this.handle, 'expresser');
    this.m._mien_blend_amount(this.handle, indexOf(EMOTIONS, emotion, 'emotion'), this.rt.countPtr);
    return this.rt.f32[this.rt.countPtr >> 2];
  }

  drive(control, amount, seconds = 0) {
    alive(this.handle, 'expresser');
    const c = typeof control === 'string' ? this.bank.findControl(control) : control;
    if (c < 0) throw new Error(`mien: the bank has no control ${quote(control)}`);
    this.rt.check(this.m._mien_drive(this.handle, c, amount, seconds, this.rt.errorPtr));
  }

  setRegionGain(region, gain, seconds = 0) {
    alive(this.handle, 'expresser');
    this.m._mien_set_region_gain(this.handle, indexOf(REGIONS, region, 'region'), gain, seconds);
  }

  giveRegion(region) { alive(this.handle, 'expresser'); this.m._mien_give_region(this.handle, indexOf(REGIONS, region, 'region')); }
  claimRegion(region) { alive(this.handle, 'expresser'); this.m._mien_claim_region(this.handle, indexOf(REGIONS, region, 'region')); }

  // Degrees; the eyes lead, the head follows (needs liveliness enabled to move).
  lookAt(yawDegrees, pitchDegrees) { if (this.handle) this.m._mien_look_at(this.handle, yawDegrees, pitchDegrees); }
  lookAhead() { if (this.handle) this.m._mien_look_ahead(this.handle); }
  setSpeaking(speaking) { if (this.handle) this.m._mien_set_speaking(this.handle, speaking ? 1 : 0); }

  // Sets the living face's dials (mien.h's mien_liveliness_options, camelCase; fields
  // not given keep the defaults); `true`/`false` turns it on or off with the defaults.
  liveliness(options) {
    alive(this.handle, 'expresser');
    const o = typeof options === 'boolean' ? { enabled: options } : options;
    const rt = this.rt;
    rt.check(this.m._mien_set_liveliness(this.handle, rt.writeLiveliness(o), rt.errorPtr));
  }

  // Blinks, eye contact and the eye and head angles now, into `out` (reused: no garbage).
  livelinessStatus(out = {}) {
    alive(this.handle, 'expresser');
    const rt = this.rt;
    const a = rt.at;
    const p = rt.statusPtr;
    this.m._mienjs_liveliness(this.handle, p);
    out.blinks = rt.u32[(p + a.stBlinks) >> 2];
    out.blinking = rt.i32[(p + a.stBlinking) >> 2] !== 0;
    out.eyeContact = rt.i32[(p + a.stEyeContact) >> 2] !== 0;
    out.eyeYaw = rt.f32[(p + a.stEyeYaw) >> 2];
    out.eyePitch = rt.f32[(p + a.stEyePitch) >> 2];
    out.headYaw = rt.f32[(p + a.stHeadYaw) >> 2];
    out.headPitch = rt.f32[(p + a.stHeadPitch) >> 2];
    return out;
  }

  get emotion() { return EMOTIONS[this.m._mien_expresser_emotion(this.handle)]; }
  get variant() { return this.m._mien_expresser_variant(this.handle); }
  get phase() { return PHASES[this.m._mien_expresser_phase(this.handle)]; }

  // Advances time by dt seconds and refreshes `weights`. One call into the module; no
  // allocation, no garbage.
  update(dt) {
    if (!this.handle) alive(0, 'expresser');
    this.m._mien_update_weights(this.handle, dt, this.weightsPtr, this.count);
  }

  close() {
    if (!this.handle) return;
    if (!this.owner) {
      this.m._mien_expresser_destroy(this.handle);
      this.m._free(this.weightsPtr);
      this.bank.children.delete(this);
    }
    this.handle = 0;
  }
}

export class Crowd {
  constructor(bank, handle, count) {
    const rt = bank.rt;
    this.rt = rt;
    this.bank = bank;
    this.handle = handle;
    this.size = count;
    this.stride = bank.controlCount;
    this.weightsPtr = rt.m._malloc(Math.max(count * this.stride, 1) * 4);
    rt.u8.fill(0, this.weightsPtr, this.weightsPtr + count * this.stride * 4);
    this.w = new View(rt, this.weightsPtr, count * this.stride);
    this.agents = [];
    for (let i = 0; i < count; ++i) {
      const h = rt.m._mien_crowd_agent(handle, i);
      const agent = new Expresser(bank, h, this.weightsPtr + i * this.stride * 4, this);
      rt.m._mien_weights(h, agent.weightsPtr, this.stride);
      this.agents.push(agent);
    }
  }

  agent(i) { return this.agents[i]; }

  // Every agent's weights, agent i at [i * stride, (i + 1) * stride).
  get weights() { return this.w.array; }

  // mien_crowd_update over every agent (the batched update_all), then their weights.
  update(dt) {
    if (!this.handle) alive(0, 'crowd');
    this.rt.m._mienjs_crowd_update(this.handle, dt, this.weightsPtr, this.stride);
  }

  close() {
    if (!this.handle) return;
    for (const a of this.agents) a.handle = 0;
    this.rt.m._mien_crowd_destroy(this.handle);
    this.rt.m._free(this.weightsPtr);
    this.bank.children.delete(this);
    this.handle = 0;
  }
}

export class RigMap {
  constructor(bank, targets, options) {
    const rt = bank.rt;
    const m = rt.m;
    let names;
    if (Array.isArray(targets)) names = targets.map(String);
    else if (targets && typeof targets === 'object') {
      names = [];
      for (const [name, index] of Object.entries(targets)) names[index] = name;
      for (let i = 0; i < names.length; ++i) if (names[i] === undefined) names[i] = '';
    } else throw new TypeError('mien: rigMap takes mesh.morphTargetDictionary or an array of target names');
    this.rt = rt;
    this.bank = bank;
    this.targets = names;
    const frees = [];
    const str = (s) => { const p = rt.string(s); frees.push(p); return p; };
    const namesPtr = m._malloc(Math.max(names.length, 1) * 4);
    frees.push(namesPtr);
    // Each string first, then the heap view: a malloc may grow the memory and detach the
    // view an assignment's left side would have read before its right side ran.
    names.forEach((n, i) => { const p = str(n); rt.u32[(namesPtr >> 2) + i] = p; });
    // mien_rig_map_options: {int32 arkit, int32 expand_composites, rows*, size_t count}
    // (wasm32: four 4-byte fields); mien_mapping_row: {from*, to*, float weight}.
    const rows = options.rows ?? [];
    const rowsPtr = m._malloc(Math.max(rows.length, 1) * 12);
    frees.push(rowsPtr);
    rows.forEach((r, i) => {
      const p = (rowsPtr >> 2) + i * 3;
      const from = str(String(r.from));
      const to = str(String(r.to));
      rt.u32[p] = from;
      rt.u32[p + 1] = to;
      rt.f32[p + 2] = r.weight ?? 1;
    });
    const opt = m._malloc(16);
    frees.push(opt);
    m._mien_rig_map_options_init(opt);
    if (options.arkit !== undefined) rt.i32[opt >> 2] = options.arkit ? 1 : 0;
    if (options.expandComposites !== undefined) rt.i32[(opt >> 2) + 1] = options.expandComposites ? 1 : 0;
    rt.u32[(opt >> 2) + 2] = rows.length ? rowsPtr : 0;
    rt.u32[(opt >> 2) + 3] = rows.length;
    let status;
    try {
      status = m._mien_rig_map_build(bank.handle, namesPtr, names.length, opt, rt.countPtr, rt.errorPtr);
    } finally {
      for (const p of frees) m._free(p);
    }
    rt.check(status);
    this.handle = rt.u32[rt.countPtr >> 2];
    this.count = names.length;
    this.controlCount = bank.controlCount;
    this.outPtr = m._malloc(Math.max(this.count, 1) * 4);
    this.out = new View(rt, this.outPtr, this.count);
    const list = (fn, n, of) => {
      const p = m._malloc(Math.max(n, 1) * 2);
      const k = fn(this.handle, p, n);
      const r = Array.from(m.HEAPU16.subarray(p >> 1, (p >> 1) + k), (i) => of[i]);
      m._free(p);
      return r;
    };
    this.unmappedControls = list(m._mien_rig_map_unmapped_controls, bank.controlCount, bank.controls);
    this.undrivenTargets = list(m._mien_rig_map_undriven_targets, this.count, names);
    this.m = m;
  }

  // The last apply's target weights (one per target, in the rig's order).
  get weights() { return this.out.array; }

  // target weights = the map of the expresser's (or crowd agent's) weights, written into
  // `out` (three.js's mesh.morphTargetInfluences, an Array or typed array) when given.
  // No allocation.
  apply(expresser, out) {
    if (!this.handle) alive(0, 'rig map');
    if (!expresser.handle) alive(0, 'expresser');
    this.m._mien_rig_map_apply(this.handle, expresser.weightsPtr, this.controlCount, this.outPtr, this.count);
    if (out) {
      const w = this.out.array;
      const n = Math.min(out.length, w.length);
      for (let i = 0; i < n; ++i) out[i] = w[i];
    }
    return out;
  }

  close() {
    if (!this.handle) return;
    this.m._mien_rig_map_destroy(this.handle);
    this.m._free(this.outPtr);
    this.bank.children.delete(this);
    this.handle = 0;
  }
}

export class Mien {
  // Loads and instantiates mien.wasm once (later calls return the same). Options:
  // wasmBinary (the bytes, if you have them), wasmUrl (where mien.wasm is; default next
  // to this file).
  static load(options = {}) {
    if (!loading) {
      loading = (async () => {
        const m = await createMienModule({ wasmBinary: await wasmBytes(options) });
        const mien = new Mien(new Runtime(m));
        runtime = mien.rt;
        return mien;
      })();
      loading.catch(() => { loading = null; });
    }
    return loading;
  }

  constructor(rt) {
    this.rt = rt;
    this.Bank = Bank;
    this.version = rt.m.UTF8ToString(rt.m._mien_version());
    this.abiVersion = rt.m._mien_abi_version();
    this.bankFormatVersion = rt.m._mien_bank_format_version();
  }
}

export { EMOTIONS, REGIONS };
export default Mien;
