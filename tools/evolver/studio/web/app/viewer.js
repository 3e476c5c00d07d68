// viewer.js — one WebGLRenderer on one page-wide canvas; every animation cell is an
// element of the page whose rectangle the renderer draws into with scissor/viewport
// (browsers cap WebGL contexts, so there is never more than one). Each cell holds its
// own clone of the loaded glTF scene (geometry shared, morphTargetInfluences its own)
// and plays frames the server sampled: frame f sets
//   mesh.morphTargetInfluences[mesh.morphTargetDictionary[targets[t]]] = frames[f][t]
// on every mesh that has the target, one frame every 1/fps seconds, looping. The page
// never interpolates. Rigs whose eyeballs do not show (ARKit rigs: untextured or none)
// get eyeballs the server placed (state.eyes, from the C++ eye finder, mien/rig/eyes.hpp):
// spheres with sclera, iris and pupil, turned by the frames' eyeLook columns.
// Shading, lights and tone mapping: face_shading.js (shared by every view of faces).
// A cell frames the face (brows to chin: what the expression targets move) or, with
// setFraming('head'), the whole head as the CPU renderer's frame_face() does.
// A paused cell given new frames shows their apex (apexFrame). Where the system asks for
// reduced motion (prefers-reduced-motion: reduce), cells start paused: the designer's
// views show each face still at its apex and play on request (docs/studio.md).
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { clone as cloneSkinned } from 'three/addons/utils/SkeletonUtils.js';
import { prepareFaceRig, addFaceLights, configureRenderer, ownSkins, disposeOwnSkins } from './face_shading.js';

const CELL_BG = new THREE.Color(0x2b2f36);
const FOV = 22;
const FRESH_PER_FRAME = 8;  // cells with new frames drawn in one animation frame at most (tick)

// The same colours and angular bands as add_eyeballs() in tools/rig/src/eyes.cpp.
const EYE = {
  pupil: [0.02, 0.02, 0.025], irisIn: [0.42, 0.28, 0.15], irisOut: [0.20, 0.12, 0.07],
  sclera: [0.90, 0.88, 0.85], scleraBack: [0.75, 0.70, 0.68],
};
// The operating system's "reduce motion" setting, read when a cell or a generation starts.
export const reducedMotion = () =>
  typeof matchMedia === 'function' && matchMedia('(prefers-reduced-motion: reduce)').matches;

// The frame where the targets move most in total (the sum of the weights): the apex of
// the expression, shown by a paused cell. The first such frame on ties; 0 for none.
export function apexFrame(frames) {
  let best = 0, most = -Infinity;
  (frames || []).forEach((f, i) => {
    let sum = 0;
    for (const w of f) sum += Math.abs(w);
    if (sum > most) { most = sum; best = i; }
  });
  return best;
}

const mix = (a, b, t) => a.map((v, i) => v + (b[i] - v) * t);

function eyeColour(theta, irisRad, pupilRad) {
  if (theta <= pupilRad) return EYE.pupil;
  const edge = irisRad * 0.8;
  const out13 = EYE.irisOut.map((v) => v * 1.3);
  if (theta <= edge) return mix(EYE.irisIn, out13, (theta - pupilRad) / (edge - pupilRad));
  if (theta <= irisRad) return mix(out13, EYE.irisOut.map((v) => v * 0.6), (theta - edge) / (irisRad - edge));
  return mix(EYE.sclera, EYE.scleraBack, (theta - irisRad) / (Math.PI - irisRad));
}

// One eyeball per eye of `eyes` (the server's placement): a sphere whose pole faces the
// eye's forward direction, inside a group placed at the eye's centre (rotate the group).
// The rig's own untextured eye parts the server found inside each eyeball (eye.covered,
// vertex indices in glTF order) are pulled inside it, as add_eyeballs() does for the CLI.
// Only where the rig is one mesh with the server's vertex count (indices line up).
function recessCovered(scene, eyes) {
  if (!eyes || !Array.isArray(eyes.eyes) || !eyes.vertex_count) return;
  const meshes = [];
  scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
  if (meshes.length !== 1) return;
  const mesh = meshes[0];
  const pos = mesh.geometry.getAttribute('position');
  if (!pos || pos.count !== eyes.vertex_count) return;
  const world = mesh.matrixWorld, inv = world.clone().invert();
  const p = new THREE.Vector3();
  for (const e of eyes.eyes) {
    const c = new THREE.Vector3(...e.centre);
    for (const i of e.covered || []) {
      if (i >= pos.count) continue;
      p.fromBufferAttribute(pos, i).applyMatrix4(world);
      const d = p.sub(c);
      const l = d.length();
      if (l > 0.96 * e.radius) {
        d.multiplyScalar((0.96 * e.radius) / l).add(c).applyMatrix4(inv);
        pos.setXYZ(i, d.x, d.y, d.z);
      }
    }
  }
  pos.needsUpdate = true;
  mesh.geometry.computeBoundingSphere();
}

export function makeEyes(eyes) {
  if (!eyes || !Array.isArray(eyes.eyes) || !eyes.eyes.length) return [];
  const iris = THREE.MathUtils.degToRad(eyes.iris_deg || 23);
  const pupil = THREE.MathUtils.degToRad(eyes.pupil_deg || 8.5);
  const material = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.3, metalness: 0 });
  return eyes.eyes.map((e) => {
    const geo = new THREE.SphereGeometry(e.radius, 48, 96);
    geo.rotateX(Math.PI / 2);  // the pole (+y) to the front (+z)
    const fwd = new THREE.Vector3(...(e.forward || [0, 0, 1])).normalize();
    geo.applyQuaternion(new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 0, 1), fwd));
    const pos = geo.getAttribute('position');
    const colours = new Float32Array(pos.count * 3);
    const p = new THREE.Vector3();
    for (let i = 0; i < pos.count; ++i) {
      p.fromBufferAttribute(pos, i).normalize();
      colours.set(eyeColour(Math.acos(Math.max(-1, Math.min(1, p.dot(fwd)))), iris, pupil), 3 * i);
    }
    geo.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    const group = new THREE.Group();
    group.position.set(...e.centre);
    group.rotation.order = 'YXZ';  // yaw about +y, then pitch: as the C++ look rotations
    group.add(new THREE.Mesh(geo, material));
    group.userData.look = e.look || [];
    group.name = `eyeball-${e.side}`;
    return group;
  });
}

export class Cell {
  constructor(viewer, el) {
    this.viewer = viewer;
    this.el = el;
    this.scene = new THREE.Scene();
    this.scene.background = null;
    this.lights = addFaceLights(this.scene);
    this.framing = 'face';
    this.camera = new THREE.PerspectiveCamera(FOV, 1, 0.01, 100);
    this.model = null;
    this.rigKey = null;
    this.bindings = [];       // [influences array, influence index, target column]
    this.eyes = [];           // eyeball groups (rigs whose own eyes do not show)
    this.eyeBindings = [];    // [eye group, target column, yaw degrees, pitch degrees]
    this.frames = null;       // frames[f][t]
    this.targets = null;      // column names of frames
    this.fps = 24;
    this.time = 0;
    this.playing = !reducedMotion();
    this.pose = null;         // weights shown instead of the frames (a keyframe), or null
    this.token = null;        // caller's name for the frames now set
    this.drawnToken = null;   // token of the frames last drawn with the rig loaded
    this.shownKey = null;     // what was last drawn (frame index or pose), to skip redraws
    this.lastRect = '';
  }

  // frames: [[...target weights...]], opts: {fps, targets, token}
  setFrames(frames, { fps = 24, targets, token = null } = {}) {
    this.frames = Array.isArray(frames) && frames.length ? frames : null;
    this.fps = fps > 0 ? fps : 24;
    if (targets !== this.targets) {
      this.targets = targets || null;
      this.bind();
    }
    this.token = token;
    this.drawnToken = null;
    this.time = this.playing ? 0 : apexFrame(this.frames) / this.fps;
    this.shownKey = null;
  }

  setPlaying(on) {
    if (this.playing !== on) { this.playing = on; this.shownKey = null; }
  }

  setPose(weights) {
    if (this.pose !== weights) { this.pose = weights || null; this.shownKey = null; }
  }

  restart() { this.time = 0; this.shownKey = null; }

  frameIndex() {
    if (!this.frames) return -1;
    return Math.floor(this.time * this.fps + 1e-6) % this.frames.length;
  }

  attachModel(rig) {
    if (this.model) {
      this.scene.remove(this.model);
      disposeOwnSkins(this.model);
    }
    for (const e of this.eyes) this.scene.remove(e);
    this.model = null;
    this.eyes = [];
    this.rigKey = null;
    if (rig) {
      this.model = rig.skinned ? cloneSkinned(rig.scene) : rig.scene.clone(true);
      this.model.traverse((o) => { if (o.isMesh) o.frustumCulled = false; });
      ownSkins(this.model);
      this.scene.add(this.model);
      this.eyes = (rig.eyes || []).map((e) => {
        const c = e.clone(true);
        c.userData.look = e.userData.look;
        this.scene.add(c);
        return c;
      });
      this.rigKey = rig.key;
      this.frame(rig);
    }
    this.bind();
    this.drawnToken = null;
    this.shownKey = null;
  }

  bind() {
    this.bindings = [];
    this.eyeBindings = [];
    if (!this.model || !this.targets) return;
    for (const eye of this.eyes) {
      eye.rotation.set(0, 0, 0);
      for (const l of eye.userData.look) {
        const t = this.targets.indexOf(l.target);
        if (t >= 0) this.eyeBindings.push([eye, t, l.yaw_deg || 0, l.pitch_deg || 0]);
      }
    }
    this.model.traverse((o) => {
      if (!o.isMesh || !o.morphTargetDictionary || !o.morphTargetInfluences) return;
      o.morphTargetInfluences.fill(0);
      this.targets.forEach((name, t) => {
        const i = o.morphTargetDictionary[name];
        if (i !== undefined) this.bindings.push([o.morphTargetInfluences, i, t]);
      });
    });
  }

  apply(weights) {
    for (const [inf, i, t] of this.bindings) {
      const w = Number(weights[t]);
      inf[i] = Number.isFinite(w) ? w : 0;
    }
    for (const eye of this.eyes) eye.rotation.set(0, 0, 0);
    for (const [eye, t, yaw, pitch] of this.eyeBindings) {
      const w = Number(weights[t]);
      if (!Number.isFinite(w)) continue;
      eye.rotation.y += THREE.MathUtils.degToRad(yaw * w);
      eye.rotation.x -= THREE.MathUtils.degToRad(pitch * w);  // +pitch: the front up
    }
  }

  // 'face' (default): brows to chin; 'head': the CPU renderer's frame_face() (whole head,
  // at most 1.68 × its width tall from the top, 20° field of view, 8 % margin).
  setFraming(mode) {
    this.framing = mode === 'head' ? 'head' : 'face';
    if (this.viewer.rig && this.model) this.frame(this.viewer.rig);
    this.shownKey = null;
  }

  // Camera in front of the head (+Z, glTF's forward), looking at the face.
  frame(rig) {
    const { box } = rig;
    const size = box.getSize(new THREE.Vector3());
    this.fov = FOV;
    if (this.framing === 'head') {
      const lo = box.min.clone(), hi = box.max.clone();
      if (hi.y - lo.y > 1.68 * size.x) lo.y = hi.y - 1.68 * size.x;
      this.focus = lo.clone().add(hi).multiplyScalar(0.5);
      this.fitH = this.fitW = Math.max(hi.y - lo.y, size.x) * 1.08;
      this.fov = 20;
    } else if (rig.faceBox) {
      // the box the expression targets move, from the top of the raised brows to the
      // dropped chin, with a small margin
      const f = rig.faceBox, fs = f.getSize(new THREE.Vector3());
      this.focus = new THREE.Vector3((f.min.x + f.max.x) / 2, (f.min.y + f.max.y) / 2, (box.min.z + box.max.z) / 2);
      this.fitH = fs.y * 1.06;
      this.fitW = fs.x * 1.06;
    } else {
      // no targets: the old head framing, from under the top of the box to the chin
      const top = box.max.y - size.y * 0.08;
      const bottom = box.max.y - size.y * 0.66;
      this.focus = new THREE.Vector3((box.min.x + box.max.x) / 2, (top + bottom) / 2, (box.min.z + box.max.z) / 2);
      this.fitH = top - bottom;
      this.fitW = size.x;
    }
    this.depth = size.z;
    this.lights.place(this.focus, Math.max(size.x, size.y, size.z) * 2);
  }

  placeCamera(aspect) {
    if (!this.focus) return;
    const tan = Math.tan(THREE.MathUtils.degToRad(this.fov / 2));
    const dist = this.framing === 'head'
      ? this.fitH / 2 / tan + this.depth / 2
      : Math.max(this.fitH / 2 / tan, this.fitW / 2 / (tan * aspect)) * 1.04 + this.depth / 2;
    this.camera.fov = this.fov;
    this.camera.aspect = aspect;
    this.camera.near = Math.max(0.001, dist / 100);
    this.camera.far = dist * 10;
    this.camera.position.set(this.focus.x, this.focus.y, this.focus.z + dist);
    this.camera.lookAt(this.focus);
    this.camera.updateProjectionMatrix();
  }

  dispose() {
    if (this.model) disposeOwnSkins(this.model);
    this.viewer.remove(this);
  }
}

export class Viewer {
  constructor(canvas) {
    this.canvas = canvas;
    this.cells = new Set();
    this.rig = null;
    this.rigKey = null;
    this.rigLoading = null;
    this.hooks = new Set();
    this.error = null;
    this.lastVisible = '';
    this.perFrame = 64;   // cells drawn per animation frame, adapted in loop()
    this.holds = 0;       // > 0: draw nothing (hold(): the page waits for new frames)
    this.slow = 0;
    this.lastTime = performance.now();
    try {
      this.renderer = new THREE.WebGLRenderer({
        canvas, antialias: false, alpha: true, powerPreference: 'low-power',
        preserveDrawingBuffer: true,
      });
      this.renderer.setPixelRatio(1);
      configureRenderer(this.renderer);
      this.renderer.shadowMap.enabled = false;
      this.renderer.autoClear = false;
      canvas.addEventListener('webglcontextlost', (e) => {
        e.preventDefault();
        this.error = 'The WebGL context was lost; reload the page.';
        if (this.onError) this.onError(this.error);
      });
    } catch (e) {
      this.renderer = null;
      this.error = `WebGL is not available, animations cannot be shown (${e.message || e}).`;
    }
    this.loop = this.loop.bind(this);
    requestAnimationFrame(this.loop);
  }

  add(el) {
    const cell = new Cell(this, el);
    if (this.rig) cell.attachModel(this.rig);
    this.cells.add(cell);
    return cell;
  }

  remove(cell) { this.cells.delete(cell); }

  // Draws nothing until the returned release() is called: while the page waits for an
  // answer that replaces every cell's frames (the next generation), drawing the old ones
  // only delays it (under a software rasteriser a draw holds the main thread for tens of
  // milliseconds, and the answer is applied after the frames queued before it).
  hold() {
    this.holds++;
    let released = false;
    return () => { if (!released) { released = true; this.holds--; } };
  }

  // Called after every drawn frame; return nothing. Used for data-ready attributes.
  onRendered(fn) { this.hooks.add(fn); }

  get rigReady() { return !!this.rig; }

  // Loads the rig once per key (the server's rig name); fetchBuffer() → ArrayBuffer;
  // eyes: the server's eyeball placement for this rig (state.eyes) or null.
  async loadRig(key, fetchBuffer, eyes = null) {
    if (key === this.rigKey && (this.rig || this.rigLoading)) return this.rigLoading;
    this.rigKey = key;
    const loading = (async () => {
      const buffer = await fetchBuffer();
      const gltf = await new GLTFLoader().parseAsync(buffer, '');
      if (this.rigKey !== key) return;  // another rig was asked for meanwhile
      const scene = gltf.scene || gltf.scenes[0];
      scene.updateMatrixWorld(true);
      let skinned = false;
      scene.traverse((o) => { if (o.isSkinnedMesh) skinned = true; });
      recessCovered(scene, eyes);
      const { faceBox } = prepareFaceRig(scene);
      const box = new THREE.Box3().setFromObject(scene, true);  // rest pose (not the targets' reach)
      if (box.isEmpty()) box.set(new THREE.Vector3(-0.1, -0.1, -0.1), new THREE.Vector3(0.1, 0.1, 0.1));
      const old = this.rig;
      this.rig = { key, scene, box, faceBox, skinned, eyes: makeEyes(eyes) };
      for (const cell of this.cells) cell.attachModel(this.rig);
      if (old) [old.scene, ...old.eyes].forEach((root) => root.traverse((o) => {
        if (o.geometry) o.geometry.dispose();
        if (o.material) (Array.isArray(o.material) ? o.material : [o.material]).forEach((m) => m.dispose());
      }));
    })();
    this.rigLoading = loading;
    try { await loading; } catch (e) {
      if (this.rigKey === key) { this.rigKey = null; this.rigLoading = null; }
      throw e;
    }
    if (this.rigLoading === loading) this.rigLoading = null;
  }

  loop(now) {
    requestAnimationFrame(this.loop);
    const period = now - this.lastTime;
    const dt = Math.min(0.25, Math.max(0, period / 1000));
    this.lastTime = now;
    // The GPU's pace shows in the frame period: when frames take long (a software
    // rasteriser), draw fewer cells a frame so input and the page stay responsive.
    if (this.drewLast) {
      if (period > 70) this.perFrame = Math.max(1, Math.floor(this.perFrame / 2));
      else if (period < 30 && this.perFrame < 64) this.perFrame++;
    }
    if (!this.renderer || this.holds > 0) { this.drewLast = false; return; }
    try { this.tick(dt); } catch (e) { console.error(e); }
  }

  // Draws the cells whose shown frame changed, oldest first, at most perFrame of them
  // per animation frame (but every cell with frames it never drew: see below): on a GPU
  // that is all of them every frame; on a software rasteriser (SwiftShader) the cells
  // take turns and the page stays responsive. The drawing buffer is preserved, so cells not redrawn keep their image.
  tick(dt) {
    const W = this.canvas.clientWidth;
    const H = this.canvas.clientHeight;
    let full = false;
    const size = this.renderer.getSize(new THREE.Vector2());
    if (size.x !== W || size.y !== H) {
      this.renderer.setSize(W, H, false);
      full = true;
    }
    const visible = [];
    let signature = '';
    for (const cell of this.cells) {
      if (cell.playing && cell.frames && !cell.pose) cell.time += dt;
      if (!cell.el.isConnected) continue;
      const r = cell.el.getBoundingClientRect();
      if (r.width < 2 || r.height < 2 || r.bottom <= 0 || r.right <= 0 || r.top >= H || r.left >= W) continue;
      const rect = `${Math.round(r.left)},${Math.round(r.top)},${Math.round(r.width)},${Math.round(r.height)}`;
      signature += rect + ';';
      visible.push({ cell, r, rect });
    }
    if (signature !== this.lastVisible) full = true;
    this.lastVisible = signature;
    const renderer = this.renderer;
    if (full) {
      renderer.setScissorTest(false);
      renderer.setClearColor(0x000000, 0);
      renderer.clear(true, true, false);
      for (const v of visible) v.cell.shownKey = null;
    }
    const stale = [];
    for (const v of visible) {
      const { cell } = v;
      v.shown = !cell.model ? 'none' : cell.pose ? cell.pose : cell.frameIndex();
      if (v.shown !== cell.shownKey || v.rect !== cell.lastRect) stale.push(v);
    }
    this.drewLast = stale.length > 0;
    if (!stale.length) return;
    // never drawn with these frames first, then the one waiting longest
    stale.sort((a, b) => ((a.cell.drawnToken === a.cell.token) - (b.cell.drawnToken === b.cell.token)) ||
      (a.cell.lastDraw || 0) - (b.cell.lastDraw || 0));
    renderer.setScissorTest(true);
    // Cells with frames never drawn (a new generation) are drawn in this frame, up to
    // FRESH_PER_FRAME of them (one eight; the bank's many cells still take a few frames,
    // so opening it does not hold the page for seconds), the rest take turns: the
    // designer waits for the new eight, and under a software rasteriser taking turns
    // would put a frame's own cost (presenting the canvas) between each of them.
    let fresh = 0;
    for (const { cell } of stale) if (cell.frames && cell.drawnToken !== cell.token) fresh++;
    const budget = Math.max(this.perFrame, Math.min(fresh, FRESH_PER_FRAME));
    let drawn = 0;
    for (const { cell, r, rect, shown } of stale) {
      if (drawn++ >= budget) break;
      const x = Math.round(r.left);
      const y = Math.round(H - r.bottom);
      const w = Math.round(r.width);
      const hgt = Math.round(r.height);
      renderer.setViewport(x, y, w, hgt);
      renderer.setScissor(x, y, w, hgt);
      renderer.setClearColor(CELL_BG, 1);
      renderer.clear(true, true, false);
      if (cell.model) {
        if (cell.pose) cell.apply(cell.pose);
        else if (cell.frames && shown >= 0) cell.apply(cell.frames[shown]);
        cell.placeCamera(w / hgt);
        renderer.render(cell.scene, cell.camera);
        if (cell.frames) cell.drawnToken = cell.token;
      }
      cell.shownKey = shown;
      const frameAttr = typeof shown === 'number' ? String(shown) : shown === 'none' ? 'none' : 'pose';
      if (cell.el.dataset.frame !== frameAttr) cell.el.dataset.frame = frameAttr;   // the frame on show, for tests
      cell.lastRect = rect;
      cell.lastDraw = performance.now();
    }
    for (const fn of this.hooks) {
      try { fn(); } catch (e) { console.error(e); }
    }
  }
}
