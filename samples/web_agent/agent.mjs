// agent.mjs — mien's web sample: a three.js face driven by the npm package (bindings/js)
// in the page: emotion buttons, an intensity slider, mixing, look-at following the
// pointer and the living face; a crowd of up to 10,000 agents updated beside it to show
// the update's cost per frame. Served from the repository root (README.md):
//   ?rig=URL   a glTF binary with morph targets (default: the default head the release
//              build writes, build/release/default_head.glb)
//   ?bank=URL  a .mienbank (default: the ECA sample's, build/release/samples/eca_demo/)
// Drop a .glb or .mienbank on the page to swap either.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { Mien } from '/bindings/js/mien.mjs';
import { prepareFaceRig, addFaceLights, configureRenderer } from '/tools/evolver/studio/web/app/face_shading.js';

const params = new URLSearchParams(location.search);
const RIG_URL = params.get('rig') || '/build/release/default_head.glb';
const BANK_URL = params.get('bank') || '/build/release/samples/eca_demo/eca_demo.mienbank';
const EMOTIONS = ['happiness', 'sadness', 'anger', 'fear', 'surprise', 'disgust', 'neutral'];
const $ = (id) => document.getElementById(id);

const canvas = $('face');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
configureRenderer(renderer);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x23272e);
const camera = new THREE.PerspectiveCamera(22, 1, 0.01, 100);
const lights = addFaceLights(scene);

const state = {
  mien: null, bank: null, face: null, crowd: null, rigs: [], model: null, focus: null, fit: 1, depth: 0,
  intensity: 0.8, primary: null, mixed: null, pointer: null, updateMs: 0, frames: 0,
};
// What the Chromium test (samples/web_agent/test) reads.
window.mienAgent = state;

function setStatus(text) { $('status').textContent = text; }

function fail(e) {
  console.error(e);
  setStatus(`error: ${e.message || e}`);
  document.body.dataset.error = e.message || String(e);
}

async function fetchBytes(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  return r.arrayBuffer();
}

// The bank: a new expresser (liveliness as the checkbox says), a crowd, rig maps.
function useBank(bytes) {
  const bank = state.mien.Bank.open(bytes);  // throws the runtime's message when refused
  state.bank?.close();
  state.bank = bank;
  state.face = bank.expresser({ seed: 7, liveliness: { enabled: $('liveliness').checked } });
  makeCrowd();
  mapRig();
  state.primary = state.mixed = null;
  markButtons();
}

function makeCrowd() {
  state.crowd?.close();
  const n = Number($('crowd').value);
  state.crowd = n > 1 ? state.bank.crowd(n, { seed: 100, afterPlay: 'loop', liveliness: { enabled: true } }) : null;
  if (state.crowd) for (let i = 0; i < n; ++i) state.crowd.agent(i).express(EMOTIONS[i % 6], 0.5 + 0.5 * ((i * 7919) % 100) / 100);
}

// One rig map per mesh (each glTF primitive has its own morphTargetDictionary).
function mapRig() {
  for (const r of state.rigs) r.map.close();
  state.rigs = [];
  if (!state.model || !state.bank) return;
  state.model.traverse((o) => {
    if (o.isMesh && o.morphTargetDictionary && o.morphTargetInfluences) {
      state.rigs.push({ mesh: o, map: state.bank.rigMap(o.morphTargetDictionary) });
    }
  });
}

async function useRig(bytes) {
  const gltf = await new GLTFLoader().parseAsync(bytes, '');
  const model = gltf.scene || gltf.scenes[0];
  const { faceBox } = prepareFaceRig(model);
  if (state.model) scene.remove(state.model);
  state.model = model;
  scene.add(model);
  // The head from its top to just under the chin (at most 1.68 widths tall, as the
  // studio's head framing).
  const box = new THREE.Box3().setFromObject(model, true);
  if (box.isEmpty()) box.set(new THREE.Vector3(-0.1, -0.1, -0.1), new THREE.Vector3(0.1, 0.1, 0.1));
  const size = box.getSize(new THREE.Vector3());
  const lo = box.min.clone(), hi = box.max.clone();
  if (faceBox) lo.y = Math.max(lo.y, faceBox.min.y - 0.12 * (faceBox.max.y - faceBox.min.y));  // down to the chin
  if (hi.y - lo.y > 1.68 * size.x) lo.y = hi.y - 1.68 * size.x;
  state.focus = lo.clone().add(hi).multiplyScalar(0.5);
  state.fit = Math.max(hi.y - lo.y, size.x) * 1.08;
  state.depth = size.z;
  lights.place(state.focus, Math.max(size.x, size.y, size.z) * 2);
  mapRig();
  resize();
}

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  if (state.focus) {
    const tan = Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
    const dist = Math.max(state.fit / 2 / tan, state.fit / 2 / (tan * camera.aspect)) + state.depth / 2;
    camera.near = dist / 100;
    camera.far = dist * 10;
    camera.position.set(state.focus.x, state.focus.y, state.focus.z + dist);
    camera.lookAt(state.focus);
  }
  camera.updateProjectionMatrix();
}

function markButtons() {
  for (const b of document.querySelectorAll('#express button')) b.setAttribute('aria-pressed', String(b.dataset.emotion === state.primary));
  for (const b of document.querySelectorAll('#blend button')) b.setAttribute('aria-pressed', String(b.dataset.emotion === state.mixed));
}

function express(emotion) {
  const r = state.face.express(emotion, state.intensity);
  state.primary = emotion === 'neutral' ? null : emotion;
  state.mixed = null;
  markButtons();
  state.said = r;
}

function blend(emotion) {
  const again = state.mixed === emotion;
  state.face.blend(emotion, again ? 0 : state.intensity, 0.4);  // a second press fades it out
  state.mixed = again ? null : emotion;
  markButtons();
}

function buildControls() {
  for (const e of EMOTIONS) {
    const b = document.createElement('button');
    b.textContent = e;
    b.dataset.emotion = e;
    b.addEventListener('click', () => express(e));
    $('express').append(b);
    if (e === 'neutral') continue;
    const m = document.createElement('button');
    m.textContent = `+ ${e}`;
    m.dataset.emotion = e;
    m.addEventListener('click', () => blend(e));
    $('blend').append(m);
  }
  $('intensity').addEventListener('input', () => {
    state.intensity = Number($('intensity').value);
    $('intensity-value').textContent = state.intensity.toFixed(2);
    if (state.primary) state.face.express(state.primary, state.intensity);  // the same emotion, stronger or weaker
  });
  $('liveliness').addEventListener('change', () => state.face.liveliness({ enabled: $('liveliness').checked }));
  $('follow').addEventListener('change', () => { if (!$('follow').checked) state.face.lookAhead(); });
  $('crowd').addEventListener('change', makeCrowd);
  canvas.addEventListener('pointermove', (ev) => {
    if (!$('follow').checked || !state.face) return;
    const r = canvas.getBoundingClientRect();
    const x = (ev.clientX - r.left) / r.width - 0.5, y = (ev.clientY - r.top) / r.height - 0.5;
    state.pointer = { yaw: x * 50, pitch: -y * 30 };
    state.face.lookAt(state.pointer.yaw, state.pointer.pitch);  // degrees: positive yaw to the agent's left
  });
  canvas.addEventListener('pointerleave', () => { if (state.face) state.face.lookAhead(); });
  document.addEventListener('dragover', (ev) => { ev.preventDefault(); document.body.classList.add('dragging'); });
  document.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
  document.addEventListener('drop', async (ev) => {
    ev.preventDefault();
    document.body.classList.remove('dragging');
    for (const file of ev.dataTransfer.files) {
      try {
        const bytes = await file.arrayBuffer();
        if (/\.mienbank$/i.test(file.name)) useBank(bytes); else await useRig(bytes);
      } catch (e) { fail(e); }
    }
  });
  window.addEventListener('resize', resize);
}

let last = performance.now();
function frame(now) {
  requestAnimationFrame(frame);
  const dt = Math.min(0.1, (now - last) / 1000);
  last = now;
  if (!state.face) return;
  const t0 = performance.now();
  state.face.update(dt);
  state.crowd?.update(dt);
  const t1 = performance.now();
  for (const r of state.rigs) r.map.apply(state.face, r.mesh.morphTargetInfluences);
  state.updateMs = state.updateMs * 0.95 + (t1 - t0) * 0.05;
  state.frames++;
  if (now - (state.shown ?? 0) > 250) {
    state.shown = now;
    const n = state.crowd ? state.crowd.size + 1 : 1;
    $('timing').textContent = `update: ${state.updateMs.toFixed(3)} ms per frame for ${n} agent${n > 1 ? 's' : ''}`;
    const s = state.face.livelinessStatus(state.live ??= {});
    setStatus(`${state.face.emotion}${state.mixed ? ` + ${state.mixed}` : ''}, variant ${state.face.variant}, ${state.face.phase}` +
      ` · ${s.blinks} blinks · eyes ${s.eyeYaw.toFixed(0)}°, ${s.eyePitch.toFixed(0)}°`);
  }
  renderer.render(scene, camera);
}

try {
  buildControls();
  state.mien = await Mien.load();
  const [rig, bank] = await Promise.all([fetchBytes(RIG_URL), fetchBytes(BANK_URL)]);
  useBank(bank);
  await useRig(rig);
  express('happiness');
  requestAnimationFrame(frame);
  document.body.dataset.ready = '1';
} catch (e) {
  fail(e);
}
