// index.d.ts — types of mien.mjs (the npm package "mien"): mien's runtime in WebAssembly.

export type Emotion = 'neutral' | 'happiness' | 'sadness' | 'anger' | 'fear' | 'surprise' | 'disgust';
export type Region = 'brows' | 'lids' | 'midFace' | 'mouth' | 'turns';
export type ExpressStatus = 'ok' | 'no variant' | 'intensity clamped' | 'no free slot' | 'invalid argument';
export type Phase = 'rest' | 'play' | 'hold' | 'relax';

export const EMOTIONS: readonly Emotion[];
export const REGIONS: readonly Region[];

/** Thrown by every call that fails: `message` is the runtime's one line, `code` the status name. */
export interface MienError extends Error {
  code?: 'empty' | 'truncated' | 'foreign' | 'corrupt' | 'checksum mismatch' | 'unsupported version' | 'invalid' |
    'capacity exceeded' | 'invalid argument' | 'out of memory';
}

/** The living face's dials (mien.h's mien_liveliness_options); omitted fields keep the defaults. */
export interface LivelinessOptions {
  enabled?: boolean;
  blink?: number;
  gaze?: number;
  breathing?: number;
  headMotion?: number;
  stillness?: number;
  breathsPerMinute?: number;
  eyeYawDegrees?: number;
  eyePitchDegrees?: number;
  headYawDegrees?: number;
  headPitchDegrees?: number;
}

/** mien.h's mien_expresser_options; omitted fields keep the runtime's defaults. */
export interface ExpresserOptions {
  seed?: number | bigint;
  afterPlay?: 'hold' | 'loop' | 'relax';
  transitionSeconds?: number;
  relaxSeconds?: number;
  maxGain?: number;
  ratingPreference?: number;
  intensityWidth?: number;
  liveliness?: LivelinessOptions;
}

export interface ExpressResult {
  status: ExpressStatus;
  /** What the face now shows. */
  emotion: Emotion;
  /** Index within the emotion's variants, -1 if none. */
  variant: number;
}

export interface LivelinessStatus {
  blinks: number;
  blinking: boolean;
  eyeContact: boolean;
  eyeYaw: number;
  eyePitch: number;
  headYaw: number;
  headPitch: number;
}

export interface MappingRow {
  from: string;
  to: string;
  weight?: number;
}

export interface RigMapOptions {
  arkit?: boolean;
  expandComposites?: boolean;
  rows?: MappingRow[];
}

export class Expresser {
  /** One weight per bank control (bank.controls' order), in [0,1]; the same view every frame. */
  readonly weights: Float32Array;
  readonly emotion: Emotion;
  readonly variant: number;
  readonly phase: Phase;
  express(emotion: Emotion | number, intensity?: number): ExpressResult;
  blend(emotion: Emotion | number, intensity?: number, fadeSeconds?: number): ExpressResult;
  blendAmount(emotion: Emotion | number): number;
  drive(control: string | number, amount: number, seconds?: number): void;
  setRegionGain(region: Region | number, gain: number, seconds?: number): void;
  giveRegion(region: Region | number): void;
  claimRegion(region: Region | number): void;
  lookAt(yawDegrees: number, pitchDegrees: number): void;
  lookAhead(): void;
  setSpeaking(speaking: boolean): void;
  liveliness(options: LivelinessOptions | boolean): void;
  livelinessStatus(out?: Partial<LivelinessStatus>): LivelinessStatus;
  /** Advances time by dt seconds and refreshes `weights`: no allocation. */
  update(dt: number): void;
  close(): void;
}

export class Crowd {
  readonly size: number;
  /** Floats per agent in `weights` (the bank's control count). */
  readonly stride: number;
  /** Every agent's weights, agent i at [i * stride, (i + 1) * stride). */
  readonly weights: Float32Array;
  agent(index: number): Expresser;
  /** mien_crowd_update over every agent, then their weights: one call, no allocation. */
  update(dt: number): void;
  close(): void;
}

export class RigMap {
  readonly targets: string[];
  readonly unmappedControls: string[];
  readonly undrivenTargets: string[];
  /** The last apply's target weights, in the rig's order. */
  readonly weights: Float32Array;
  /** Maps the expresser's weights onto the rig's targets, into `out` when given: no allocation. */
  apply<T extends ArrayLike<number> & { [i: number]: number }>(expresser: Expresser, out?: T): T | undefined;
  close(): void;
}

export class Bank {
  /** Verifies and opens a bank (copied into the module). Throws a MienError when refused. */
  static open(bytes: ArrayBuffer | ArrayBufferView): Bank;
  readonly controls: string[];
  readonly controlCount: number;
  readonly timing: { fps: number; framesPerKey: number; holdFrames: number };
  findControl(name: string): number;
  variantCount(emotion: Emotion | number): number;
  expresser(options?: ExpresserOptions): Expresser;
  crowd(count: number, options?: ExpresserOptions): Crowd;
  /** `targets`: three.js's mesh.morphTargetDictionary, or the target names in the rig's order. */
  rigMap(targets: Record<string, number> | string[], options?: RigMapOptions): RigMap;
  /** Frees the bank and every expresser, crowd and rig map made from it. */
  close(): void;
}

export interface LoadOptions {
  wasmBinary?: ArrayBuffer | Uint8Array;
  wasmUrl?: string | URL;
}

export class Mien {
  /** Loads mien.wasm once; later calls return the same instance. */
  static load(options?: LoadOptions): Promise<Mien>;
  readonly Bank: typeof Bank;
  readonly version: string;
  readonly abiVersion: number;
  readonly bankFormatVersion: number;
}

export default Mien;
