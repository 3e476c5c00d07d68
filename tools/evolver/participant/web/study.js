// study.js — the mien participant evaluation as a jsPsych 8 experiment (compiled into
// mien-evolver from tools/evolver/participant/web and written by export_jspsych;
// docs/evaluation.md, "The jsPsych experiment"). One page load is
// one participant: ?participant=N picks the order in study.json (a whole number below
// the number of participants is that index; any other id, e.g. a Pavlovia or
// Prolific one, is hashed to an index: FNV-1a 32-bit of its UTF-8, modulo the
// participants). Part 1 shows each rated animation on its own with the five questions;
// part 2 shows the pairs side by side. At the end jsPsych's CSV is downloaded and kept in
// window.mienStudyCsv. Served by the studio's Study mode, study.json has a "session"
// (one participant, the trials already answered, where to post answers): answered trials
// are skipped, each answer is posted as its trial ends (window.mienSaved counts those
// the server confirmed) and nothing is downloaded. The faces are shaded, lit and framed
// as the studio shows them to the designer: face_shading.js is the studio's module
// (tools/evolver/studio/web/app/face_shading.js), copied beside this file.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { prepareFaceRig, addFaceLights, configureRenderer, ownSkins } from './face_shading.js';

const SIZE = 360;  // px of one face
const FOV = 22;    // the studio's (viewer.js)

function fnv1a(text) {
  let h = 0x811c9dc5;
  for (const b of new TextEncoder().encode(text)) h = Math.imul(h ^ b, 0x01000193) >>> 0;
  return h;
}

function participantOf(study, jatos) {
  // Under JATOS the study link's query parameters reach the page as jatos.urlQueryParameters.
  const q = new URLSearchParams(window.location.search);
  const j = (jatos && jatos.urlQueryParameters) || {};
  const text = (v) => (v === undefined || v === null ? null : String(v));
  const get = (k) => q.get(k) ?? text(j[k]);
  const raw = get('participant') ?? get('PROLIFIC_PID') ?? get('workerId') ?? (jatos ? text(jatos.workerId) : null);
  const id = raw === null ? '' : raw.trim();
  if (id === '') return null;
  const n = /^[0-9]{1,9}$/.test(id) ? Number(id) : -1;
  return { id, index: n >= 0 && n < study.participants ? n : fnv1a(id) % study.participants };
}

const escapeHtml = (s) => String(s).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);

// The face: a WebGL canvas showing one or two views of the rig side by side, each playing
// one animation in a loop with a neutral pause at the end. One renderer serves every
// trial (sized for the trial's views, its canvas moved into the trial's stage), so the
// rig's shaders are compiled once, not once per trial. The rig is prepared once by the
// studio's shading (morph normals, crease colours, cavity term, skin material) and every
// view gets the studio's lights; the camera frames what the studio's 'face' framing
// does (the box the expression targets move, brows to chin; viewer.js Cell.frame).
class Face {
  constructor(gltf, pauseSeconds) {
    this.gltf = gltf;
    this.pause = pauseSeconds;
    this.clips = new Map(gltf.animations.map((c) => [c.name, c]));
    this.renderer = null;
    gltf.scene.updateMatrixWorld(true);
    const box = new THREE.Box3().setFromObject(gltf.scene, true);  // the rest pose
    const { faceBox } = prepareFaceRig(gltf.scene);
    const size = box.getSize(new THREE.Vector3());
    let fitH, fitW;
    if (faceBox) {
      const fs = faceBox.getSize(new THREE.Vector3());
      this.focus = new THREE.Vector3((faceBox.min.x + faceBox.max.x) / 2, (faceBox.min.y + faceBox.max.y) / 2, (box.min.z + box.max.z) / 2);
      fitH = fs.y * 1.06;
      fitW = fs.x * 1.06;
    } else {
      // no targets: from under the top of the head down to the chin
      const top = box.max.y - size.y * 0.08;
      const bottom = box.max.y - size.y * 0.66;
      this.focus = new THREE.Vector3((box.min.x + box.max.x) / 2, (top + bottom) / 2, (box.min.z + box.max.z) / 2);
      fitH = top - bottom;
      fitW = size.x;
    }
    const tan = Math.tan(THREE.MathUtils.degToRad(FOV / 2));
    this.distance = Math.max(fitH / 2 / tan, fitW / 2 / tan) * 1.04 + size.z / 2;
    this.size = size;
    this.views = [];
    this.start = 0;
    this.frame = null;
  }

  view(name) {
    const clip = this.clips.get(name);
    if (!clip) throw new Error(`face.glb has no animation ${name}`);
    const scene = new THREE.Scene();
    const model = this.gltf.scene.clone(true);
    model.traverse((o) => { if (o.isMesh) o.frustumCulled = false; });  // morphs move past the rest box
    ownSkins(model);  // its own materials: each view's morph slots are its own
    scene.add(model);
    addFaceLights(scene).place(this.focus, Math.max(this.size.x, this.size.y, this.size.z) * 2);
    const camera = new THREE.PerspectiveCamera(FOV, 1, this.distance / 100, this.distance * 10);
    camera.position.set(this.focus.x, this.focus.y, this.focus.z + this.distance);
    camera.lookAt(this.focus);
    const mixer = new THREE.AnimationMixer(model);
    const action = mixer.clipAction(clip);
    action.play();
    const meshes = [];
    model.traverse((o) => { if (o.isMesh && o.morphTargetInfluences) meshes.push(o); });
    const strongest = Math.max(...clip.tracks.map((t) => t.values.reduce((a, b) => Math.max(a, b), 0)));
    const keys = clip.tracks[0].times;  // one key per frame of the bank (export gltf's baking)
    const fps = keys.length > 1 ? (keys.length - 1) / clip.duration : 1;
    return { scene, camera, mixer, action, duration: clip.duration, fps, meshes, strongest, now: 0 };
  }

  // Shows the named animations side by side in `stage` from their start.
  play(stage, names) {
    this.stop();
    this.views = names.map((n) => this.view(n));
    if (!this.renderer) {
      // multisampled (one or two faces, not the studio's grid of eight: smooth lips and
      // lids are worth the cost), the studio's tone mapping and output colour space
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
      this.renderer.setPixelRatio(1);
      configureRenderer(this.renderer);
      // three.js restores its state when a lost context comes back; draw the views again then
      this.renderer.domElement.addEventListener('webglcontextrestored', () => { this.shownKey = null; });
      this.renderer.setClearColor(0xf2f2f2, 1);
      this.renderer.setScissorTest(true);
      this.renderer.domElement.className = 'mien-face';
    }
    this.renderer.setSize(SIZE * names.length, SIZE);
    stage.appendChild(this.renderer.domElement);
    this.peak = 0;
    this.frames = 0;
    this.restart();
    const tick = () => { this.draw(); this.frame = requestAnimationFrame(tick); };
    tick();
    return this.start;
  }

  restart() { this.start = performance.now(); this.shownKey = null; }

  // Draws the baked frame each view is at (the runtime's weights exactly, at the bank's
  // fps; nothing is drawn while no view changes frame, e.g. in the pause).
  draw() {
    const clock = performance.now();
    const seconds = (clock - this.start) / 1000;
    const shown = this.views.map((v) => {
      // one cycle (its last frame is neutral, as its first), then the pause at neutral
      const t = seconds % (v.duration + this.pause);
      return t < v.duration ? Math.floor(t * v.fps + 1e-6) : 0;
    });
    const key = shown.join(' ');
    if (key === this.shownKey) return;
    this.shownKey = key;
    this.views.forEach((v, i) => {
      v.action.time = shown[i] / v.fps;
      v.mixer.update(0);
      v.now = 0;
      for (const m of v.meshes) for (const w of m.morphTargetInfluences) v.now = Math.max(v.now, w);
      this.peak = Math.max(this.peak, v.now);
      this.renderer.setViewport(i * SIZE, 0, SIZE, SIZE);
      this.renderer.setScissor(i * SIZE, 0, SIZE, SIZE);
      this.renderer.render(v.scene, v.camera);
    });
    this.frames += 1;
    // for tests: frames drawn; per view the strongest weight shown now and in its
    // animation; the clock (performance.now()) the frames shown were drawn for
    if (window.mienTrial) {
      Object.assign(window.mienTrial, {
        frames: this.frames, peak: this.peak, now: this.views.map((v) => v.now), strongest: this.views.map((v) => v.strongest),
        drawnAt: clock,
      });
    }
  }

  stop() {
    if (this.frame !== null) cancelAnimationFrame(this.frame);
    this.frame = null;
    for (const v of this.views) v.mixer.stopAllAction();
    this.views = [];
    if (this.renderer) this.renderer.domElement.remove();  // kept for the next trial
  }
}

function stageHtml(extra = '') {
  return `${extra}<div class="mien-stage"></div>
<p class="mien-replay-row"><button type="button" class="jspsych-btn mien-replay">Replay</button></p>`;
}

function questionsHtml(q) {
  const id = q.identification;
  const choices = id.choices.map((c) => `<label class="mien-choice"><input type="radio" name="identification" value="${escapeHtml(c)}" required> ${escapeHtml(c)}</label>`).join('\n');
  const scales = q.scales.map((s, i) => {
    const points = [1, 2, 3, 4, 5, 6, 7].map((v) => `<label class="mien-point"><input type="radio" name="${s.name}" value="${v}" required><span>${v}</span></label>`).join('');
    return `<fieldset class="mien-question" data-question="${s.name}"><legend>${i + 2}. ${escapeHtml(s.prompt)}</legend>
<div class="mien-scale">${points}</div></fieldset>`;
  }).join('\n');
  return `<fieldset class="mien-question" data-question="identification"><legend>1. ${escapeHtml(id.prompt)}</legend>
<div class="mien-choices">${choices}</div></fieldset>
${scales}`;
}

function message(html) {
  document.body.innerHTML = `<div class="mien-message">${html}</div>`;
}

async function main() {
  const reply = await fetch('study.json', { cache: 'no-store' });
  if (!reply.ok) throw new Error((await reply.json().catch(() => ({}))).error ?? `HTTP ${reply.status}`);
  const study = await reply.json();
  const session = study.session ?? null;
  // Exported for JATOS: jatos.js (served by JATOS) must be there and ready first.
  const jatos = study.jatos ? window.jatos : null;
  if (study.jatos && !jatos) throw new Error('this copy of the study is for JATOS, but jatos.js did not load: run it from JATOS');
  if (jatos) await new Promise((resolve) => jatos.onLoad(resolve));
  const who = session ? { id: session.participant_id, index: study.participant } : participantOf(study, jatos);
  if (!who) {
    message('<p>This link lacks the participant: open it with <code>?participant=N</code>.</p>');
    return;
  }
  const order = session ? study.orders[0] : study.orders[who.index];
  const gltf = await new GLTFLoader().loadAsync(study.animations);
  const face = new Face(gltf, study.pause_seconds);
  const q = study.questions;
  const fileName = `mien-study-participant-${who.index}-${who.id.replace(/[^A-Za-z0-9_-]/g, '_').slice(0, 64)}.csv`;

  let saving = Promise.resolve();
  let failed = false;
  window.mienSaved = 0;
  const posted = ['mien_task', 'mien_position', 'mien_animation', 'mien_left', 'mien_right', 'mien_chosen',
    'identification', ...q.scales.map((s) => s.name), 'mien_first_answer_ms'];
  const save = (data) => {
    if (!session) return;
    const body = {};
    for (const k of posted) if (data[k] !== undefined) body[k] = String(data[k]);
    saving = saving.then(async () => {
      const r = await fetch(session.answer, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
      const reply = await r.json().catch(() => ({}));
      if (!r.ok || reply.saved !== true) throw new Error(reply.error ?? `HTTP ${r.status}`);
      window.mienSaved += 1;
    });
    saving.catch((e) => {
      if (failed) return;
      failed = true;
      jsPsych.abortExperiment();
      message(`<p>Your answer could not be saved: ${escapeHtml(e.message)}</p><p>Reload this page to go on where you left off.</p>`);
    });
  };

  const jsPsych = initJsPsych({
    on_finish: () => {
      if (session) {
        saving.then(() => message(`<p>${escapeHtml(study.text.done)}</p>`), () => {});
        return;
      }
      const csv = jsPsych.data.get().csv();
      window.mienStudyCsv = csv;
      if (jatos) {
        message(`<p>${escapeHtml(study.text.sending)}</p>`);
        Promise.resolve(jatos.submitResultData(csv)).then(() => {
          message(`<p>${escapeHtml(study.text.sent)}</p>`);
          jatos.endStudy();
        }, (e) => message(`<p>Your answers could not be sent: ${escapeHtml(String(e && e.message ? e.message : e))}</p>`));
        return;
      }
      jsPsych.data.get().localSave('csv', fileName);
      message(`<p>${escapeHtml(study.text.done)}</p>
<p><button type="button" class="jspsych-btn" id="mien-download">Download the answers again</button></p>`);
      document.getElementById('mien-download').addEventListener('click', () => jsPsych.data.get().localSave('csv', fileName));
    },
  });
  jsPsych.data.addProperties({ mien_participant: who.index, mien_participant_id: who.id });

  const onReplay = () => {
    for (const b of document.querySelectorAll('.mien-replay')) b.addEventListener('click', () => face.restart());
  };

  const rated = order.rated.map((name, position) => {
    let started = 0;
    let first = null;
    return {
      type: jsPsychSurveyHtmlForm,
      css_classes: ['mien-rate'],  // the face beside the questions on a wide screen (study.css)
      preamble: stageHtml(`<p class="mien-progress">${position + 1} / ${order.rated.length}</p>`),
      html: questionsHtml(q),
      button_label: study.text.next,
      data: { mien_task: 'rate', mien_position: position, mien_animation: name },
      on_load: () => {
        window.mienTrial = { task: 'rate', position, frames: 0, peak: 0 };
        started = face.play(document.querySelector('.mien-stage'), [name]);
        onReplay();
        const form = document.getElementById('jspsych-survey-html-form');
        const answered = () => { if (first === null) first = performance.now(); };
        form.addEventListener('input', answered);
        form.addEventListener('change', answered);
      },
      on_finish: (data) => {
        face.stop();
        data.identification = data.response.identification;
        for (const s of q.scales) data[s.name] = Number(data.response[s.name]);
        data.mien_first_answer_ms = first - started;
        save(data);
      },
    };
  }).filter((_, position) => !session || !session.answered.rate[position]);

  const pairs = order.pairs.map((p, position) => ({
    type: jsPsychHtmlButtonResponse,
    // the question between the faces and the Left/Right buttons (jsPsych's prompt would go below them)
    stimulus: `${stageHtml(`<p class="mien-progress">${position + 1} / ${order.pairs.length}</p>
<p class="mien-emotion">${escapeHtml(p.emotion)}</p>`)}
<p class="mien-pair-question">${escapeHtml(q.pair)}</p>`,
    choices: [study.text.left, study.text.right],
    data: { mien_task: 'pair', mien_position: position, mien_left: p.left, mien_right: p.right },
    on_load: () => {
      window.mienTrial = { task: 'pair', position, frames: 0, peak: 0 };
      face.play(document.querySelector('.mien-stage'), [p.left, p.right]);
      onReplay();
    },
    on_finish: (data) => {
      face.stop();
      data.mien_chosen = data.response === 0 ? 'left' : data.response === 1 ? 'right' : '';
      save(data);
    },
  })).filter((_, position) => !session || !session.answered.pair[position]);

  const screen = (html, button) => ({
    type: jsPsychHtmlButtonResponse,
    stimulus: `<div class="mien-message">${html}</div>`,
    choices: [button],
    on_load: () => { window.mienTrial = { task: 'screen', frames: 0, peak: 0 }; },
  });
  const paragraphs = (list) => list.map((t) => `<p>${escapeHtml(t)}</p>`).join('');
  if (!rated.length && !pairs.length) {  // a session whose every answer is stored
    message(`<p>${escapeHtml(study.text.done)}</p>`);
    return;
  }
  await jsPsych.run([
    screen(paragraphs(study.text.welcome), study.text.start),
    ...rated,
    ...(pairs.length ? [screen(paragraphs(study.text.part2), study.text.start), ...pairs] : []),
  ]);
}

main().catch((e) => {
  message(`<p>The study could not start: ${escapeHtml(e.message)}</p>`);
  throw e;
});
