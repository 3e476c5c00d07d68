// replay.mjs — plays bindings/tests/sequence.txt through the npm package's API and
// prints what bindings/tests/replay.c prints through the C API, so the two texts must
// be equal to the last bit. Runs in Node and in a page (no Node imports).
const STATUS = ['ok', 'no variant', 'intensity clamped', 'no free slot', 'invalid argument'];

function bits(label, weights) {
  const u = new Uint32Array(weights.buffer, weights.byteOffset, weights.length);
  let s = label;
  for (const b of u) s += ` ${b.toString(16).padStart(8, '0')}`;
  return s;
}

export function replay(mien, bankBytes, script) {
  const bank = mien.Bank.open(bankBytes);
  const out = [];
  const options = { seed: 0n, liveliness: { enabled: false } };
  const emotions = ['neutral', 'happiness', 'sadness', 'anger', 'fear', 'surprise', 'disgust'];
  const regions = ['brows', 'lids', 'midFace', 'mouth', 'turns'];
  let face = null;
  let rig = null;
  const said = (r) => out.push(`express ${STATUS.indexOf(r.status)} ${emotions.indexOf(r.emotion)} ${r.variant}`);
  try {
    for (const raw of script.split('\n')) {
      const w = raw.trim().split(/\s+/);
      if (!w[0] || w[0].startsWith('#')) continue;
      const n = w.slice(1).map(Number);
      switch (w[0]) {
        case 'seed': options.seed = BigInt(w[1]); break;
        case 'liveliness': options.liveliness = { enabled: n[0] !== 0 }; break;
        case 'create': face = bank.expresser(options); break;
        case 'express': said(face.express(emotions[n[0]], n[1])); break;
        case 'blend': said(face.blend(emotions[n[0]], n[1], n[2])); break;
        case 'look': face.lookAt(n[0], n[1]); break;
        case 'ahead': face.lookAhead(); break;
        case 'speaking': face.setSpeaking(n[0] !== 0); break;
        case 'gain': face.setRegionGain(regions[n[0]], n[1], n[2]); break;
        case 'update':
          for (let i = 0; i < n[1]; ++i) face.update(n[0]);
          out.push(bits('weights', face.weights));
          break;
        case 'rig': rig?.close(); rig = bank.rigMap(w.slice(1)); break;
        case 'apply': rig.apply(face); out.push(bits('targets', rig.weights)); break;
        default: throw new Error(`replay: cannot read the script line: ${raw}`);
      }
    }
  } finally {
    bank.close();
  }
  return `${out.join('\n')}\n`;
}
