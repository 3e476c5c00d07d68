// evaluation_jspsych.cpp — the participant evaluation as a self-contained jsPsych 8
// experiment and its CSV back (mien/evolver/evaluation_jspsych.hpp). The page's own
// files (index.html, study.js, study.css) are the constants below; the libraries are
// copied from node_modules.
#include "mien/evolver/evaluation_jspsych.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "mien/evolver/random.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig_map.hpp"
#include "mien/tools/preview.hpp"

namespace mien::evolver::evaluation {

namespace {

namespace fs = std::filesystem;

// Random-stream tag of the blind animation names (evaluation.cpp's tags are ...01, ...02).
constexpr std::uint64_t kTagNames = 0x65'76'61'6c'03;

constexpr const char* kGlb = "face.glb";

// The questions exactly as docs/evaluation.md quotes the dissertation.
constexpr const char* kIdentificationPrompt = "Select the facial expression being displayed:";
constexpr const char* kNoneOfTheAboveLabel = "None of the above";
constexpr std::array<const char*, kScaleCount> kScalePrompts = {
    "Rate Intensity on a scale from 1-7, with 1 being the least intense and 7 being the most intense. Intensity "
    "is the degree to which an emotion appears to be felt. For example, a low intensity anger appears as "
    "irritation, whereas a high intensity anger appears as rage.",
    "Rate Naturalness on a scale from 1-7, with 1 being the least natural, and 7 being the most natural. An "
    "expression is natural if it is something people normally do. Any artistic or technical faults in the "
    "animation should be considered unnatural.",
    "Rate Sincerity on a scale from 1-7, with 1 meaning the avatar appears to be faking or pretending, and 7 "
    "meaning the avatar appears to really mean the underlying emotion.",
    "Rate Credibility on a scale from 1-7, with 1 being the least credible and 7 being the most credible. "
    "Credibility reflects how believable or realistic the animation is."};
constexpr const char* kPairQuestion = "Which sequence captures the essence of the expression better?";

// The files copied from node_modules (npm packages pinned in the root package.json):
// the browser bundles of jsPsych and its plugins (each defines a global), three.js's
// module build and GLTFLoader with what it imports.
struct Vendored {
  const char* from;  // relative to node_modules
  const char* to;    // relative to the export directory
};
constexpr std::array<Vendored, 11> kVendored = {{
    {"jspsych/dist/index.browser.min.js", "vendor/jspsych/jspsych.js"},
    {"jspsych/css/jspsych.css", "vendor/jspsych/jspsych.css"},
    {"@jspsych/plugin-survey-html-form/dist/index.browser.min.js", "vendor/jspsych/plugin-survey-html-form.js"},
    {"@jspsych/plugin-html-button-response/dist/index.browser.min.js",
     "vendor/jspsych/plugin-html-button-response.js"},
    {"three/build/three.module.js", "vendor/three/three.module.js"},
    {"three/build/three.core.js", "vendor/three/three.core.js"},
    {"three/examples/jsm/loaders/GLTFLoader.js", "vendor/three/addons/loaders/GLTFLoader.js"},
    {"three/examples/jsm/utils/BufferGeometryUtils.js", "vendor/three/addons/utils/BufferGeometryUtils.js"},
    {"three/examples/jsm/utils/SkeletonUtils.js", "vendor/three/addons/utils/SkeletonUtils.js"},
    {"three/LICENSE", "vendor/three/LICENSE"},
    {"jspsych/package.json", "vendor/jspsych/package.json"},  // its MIT licence and version
}};

constexpr const char* kIndexHtml = R"page(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Facial expressions</title>
<link rel="icon" href="data:,">
<link rel="stylesheet" href="vendor/jspsych/jspsych.css">
<link rel="stylesheet" href="study.css">
<script src="vendor/jspsych/jspsych.js"></script>
<script src="vendor/jspsych/plugin-html-button-response.js"></script>
<script src="vendor/jspsych/plugin-survey-html-form.js"></script>
<script type="importmap">{"imports": {"three": "./vendor/three/three.module.js", "three/addons/": "./vendor/three/addons/"}}</script>
<script type="module" src="study.js"></script>
</head>
<body><noscript>This study needs JavaScript.</noscript></body>
</html>
)page";

constexpr const char* kStudyJs = R"page(// study.js — the mien participant evaluation as a jsPsych 8 experiment (written by
// mien's export_jspsych; docs/evaluation.md, "The jsPsych experiment"). One page load is
// one participant: ?participant=N picks the order in study.json (a whole number below
// the number of participants is that index; any other id, e.g. a Pavlovia or
// Prolific one, is hashed to an index: FNV-1a 32-bit of its UTF-8, modulo the
// participants). Part 1 shows each rated animation on its own with the five questions;
// part 2 shows the pairs side by side. At the end jsPsych's CSV is downloaded and kept in
// window.mienStudyCsv. Served by the studio's Study mode, study.json has a "session"
// (one participant, the trials already answered, where to post answers): answered trials
// are skipped, each answer is posted as its trial ends (window.mienSaved counts those
// the server confirmed) and nothing is downloaded.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

const SIZE = 360;  // px of one face
const FOV = 24;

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
// rig's shaders are compiled once, not once per trial.
class Face {
  constructor(gltf, pauseSeconds) {
    this.gltf = gltf;
    this.pause = pauseSeconds;
    this.clips = new Map(gltf.animations.map((c) => [c.name, c]));
    this.renderer = null;
    const box = new THREE.Box3().setFromObject(gltf.scene);
    const size = box.getSize(new THREE.Vector3());
    // from just under the top of the head down to the chin
    const top = box.max.y - size.y * 0.06;
    const bottom = box.max.y - size.y * 0.7;
    this.focus = new THREE.Vector3((box.min.x + box.max.x) / 2, (top + bottom) / 2, (box.min.z + box.max.z) / 2);
    const tan = Math.tan(THREE.MathUtils.degToRad(FOV / 2));
    this.distance = Math.max((top - bottom) / 2 / tan, size.x / 2 / tan) * 1.05 + size.z / 2;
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
    scene.add(model);
    scene.add(new THREE.AmbientLight(0xffffff, 1.2));
    const light = new THREE.DirectionalLight(0xffffff, 2.2);
    light.position.set(this.focus.x + this.size.x, this.focus.y + this.size.y, this.focus.z + 2 * this.size.z + 1);
    light.target.position.copy(this.focus);
    scene.add(light, light.target);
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
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
      this.renderer.setPixelRatio(1);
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
    const seconds = (performance.now() - this.start) / 1000;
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
    // for tests: frames drawn; per view the strongest weight shown now and in its animation
    if (window.mienTrial) {
      Object.assign(window.mienTrial, {
        frames: this.frames, peak: this.peak, now: this.views.map((v) => v.now), strongest: this.views.map((v) => v.strongest),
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
    stimulus: stageHtml(`<p class="mien-progress">${position + 1} / ${order.pairs.length}</p>
<p class="mien-emotion">${escapeHtml(p.emotion)}</p>`),
    prompt: `<p class="mien-pair-question">${escapeHtml(q.pair)}</p>`,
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
)page";

constexpr const char* kStudyCss = R"page(/* study.css — the look of mien's jsPsych study: the face (360 px) above the questions,
   plain and legible, as in the dissertation's Figure 2. */
body { background: #ffffff; color: #1a1a1a; font-family: "Open Sans", "Arial", sans-serif; }
.jspsych-content { max-width: 780px; }
.mien-message { max-width: 640px; margin: 0 auto; text-align: left; font-size: 18px; line-height: 1.5; }
.mien-progress { margin: 4px 0; color: #666666; font-size: 14px; }
.mien-emotion { margin: 4px 0 8px; font-size: 24px; font-weight: bold; }
.mien-stage { display: flex; justify-content: center; }
.mien-face { display: block; border-radius: 6px; }
.mien-replay-row { margin: 6px 0 10px; }
.mien-replay { font-size: 14px; padding: 4px 14px; }
#jspsych-survey-html-form { text-align: left; }
.mien-question { border: none; margin: 0 0 10px; padding: 0; }
.mien-question legend { font-size: 15px; line-height: 1.4; padding: 0; margin-bottom: 4px; }
.mien-choices { display: flex; flex-wrap: wrap; gap: 4px 18px; font-size: 16px; }
.mien-choice { white-space: nowrap; cursor: pointer; }
.mien-scale { display: flex; gap: 6px; }
.mien-point { display: flex; flex-direction: column; align-items: center; width: 40px; font-size: 15px; cursor: pointer; }
#jspsych-survey-html-form-next { display: block; margin: 14px auto 24px; }
.mien-pair-question { font-size: 18px; }
#jspsych-html-button-response-btngroup { display: flex; justify-content: center; gap: 0; }
#jspsych-html-button-response-btngroup .jspsych-btn { width: 200px; margin: 0 80px; }
)page";

// The page's own files, by their path in the export directory.
constexpr std::array<std::pair<const char*, const char*>, 3> kPageFiles = {
    {{"index.html", kIndexHtml}, {"study.js", kStudyJs}, {"study.css", kStudyCss}}};

// Animation slots: rated stimulus i is slot i; pair j's evolved side is slot R + 2j, its
// manual side R + 2j + 1. Each slot gets the name "a<k>", k a seeded random permutation
// of the slots, so neither a name nor the order of face.glb follows the design's order
// (which groups emotions and sources).
std::vector<std::string> slot_names(const Design& d, std::uint64_t seed) {
  const std::size_t n = d.rated.size() + 2 * d.pairs.size();
  std::vector<std::size_t> k(n);
  std::iota(k.begin(), k.end(), std::size_t(0));
  Rng rng = derive_rng(seed, {kTagNames});
  std::shuffle(k.begin(), k.end(), rng);
  std::vector<std::string> names(n);
  for (std::size_t s = 0; s < n; ++s) names[s] = "a" + std::to_string(k[s]);
  return names;
}

std::size_t pair_slot(const Design& d, std::size_t pair, Source side) {
  return d.rated.size() + 2 * pair + (side == Source::Evolved ? 0 : 1);
}

std::string capitalised(std::string_view s) {
  std::string out(s);
  if (!out.empty() && out[0] >= 'a' && out[0] <= 'z') out[0] = static_cast<char>(out[0] - 'a' + 'A');
  return out;
}

std::vector<std::string> choice_labels() {
  std::vector<std::string> v;
  for (Emotion e : kChoiceEmotions) v.push_back(capitalised(mien::name_of(e)));
  v.emplace_back(kNoneOfTheAboveLabel);
  return v;
}

void write_file(const fs::path& path, std::string_view bytes) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  std::ofstream out(path, std::ios::binary);
  if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (ec || !out) throw std::runtime_error(path.string() + ": cannot write");
}

// A vendored file's text without a last "//# sourceMappingURL=" line: the maps are not
// shipped, and the comments point at a CDN.
std::string read_vendored(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": missing; run `npm ci` in the source tree");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path.string() + ": cannot read");
  std::size_t end = s.size();
  while (end > 0 && (s[end - 1] == '\n' || s[end - 1] == '\r')) --end;
  const std::size_t start = s.rfind('\n', end == 0 ? 0 : end - 1);
  const std::size_t line = start == std::string::npos ? 0 : start + 1;
  if (s.compare(line, 21, "//# sourceMappingURL=") == 0) s.resize(line);
  return s;
}

struct Located {
  std::size_t bank = 0;
  VariantView variant;
};

Located locate(std::span<const Bank> banks, Emotion e, const std::string& id) {
  for (std::size_t b = 0; b < banks.size(); ++b)
    for (std::size_t i = 0; i < banks[b].variant_count(e); ++i)
      if (banks[b].variant(e, i).id == id) return {b, banks[b].variant(e, i)};
  throw std::invalid_argument("no bank has the " + std::string(mien::name_of(e)) + " variant '" + id + "'");
}

// One loop cycle of a variant's runtime preview, one key per frame at the bank's fps,
// the last frame back at neutral (as `mien-evolver export gltf` bakes it).
rig::MorphAnimation bake(const Bank& bank, const VariantView& v, const RigMap& map, std::size_t targets) {
  const Timing& timing = bank.timing();
  const std::size_t C = bank.control_count();
  std::vector<float> keys(std::size_t(v.key_count) * C), cw(C), tw(targets);
  for (std::size_t k = 0; k < v.key_count; ++k)
    for (std::size_t c = 0; c < C; ++c) keys[k * C + c] = v.weight(k, c, C);
  const std::size_t n = (std::size_t(v.key_count) + 1) * timing.frames_per_key + timing.hold_frames;
  rig::MorphAnimation a;
  a.times.reserve(n + 1);
  a.weights.reserve((n + 1) * targets);
  for (std::size_t f = 0; f <= n; ++f) {
    const float t = static_cast<float>(f) / timing.fps;
    mien::sample_preview(keys, v.key_count, C, timing, f == n ? 0.0f : t, true, cw);
    map.apply(cw, tw);
    a.times.push_back(t);
    a.weights.insert(a.weights.end(), tw.begin(), tw.end());
  }
  return a;
}

// study.json: every participant's order, or (only >= 0) participant `only`'s alone.
nlohmann::json study_json(const Design& d, const JspsychOptions& o, const std::vector<std::string>& names,
                          int only = -1) {
  nlohmann::json scales = nlohmann::json::array();
  for (std::size_t s = 0; s < kScaleCount; ++s)
    scales.push_back({{"name", std::string(name_of(static_cast<Scale>(s)))}, {"prompt", kScalePrompts[s]}});
  nlohmann::json orders = nlohmann::json::array();
  for (int p = only >= 0 ? only : 0; p < (only >= 0 ? only + 1 : o.participants); ++p) {
    const Presentation pr = present(d, o.seed, p);
    nlohmann::json rated = nlohmann::json::array(), pairs = nlohmann::json::array();
    for (int i : pr.rated_order) rated.push_back(names[static_cast<std::size_t>(i)]);
    for (std::size_t k = 0; k < pr.pair_order.size(); ++k) {
      const auto j = static_cast<std::size_t>(pr.pair_order[k]);
      const Source left = pr.evolved_left[k] ? Source::Evolved : Source::Manual;
      const Source right = pr.evolved_left[k] ? Source::Manual : Source::Evolved;
      pairs.push_back({{"emotion", capitalised(mien::name_of(d.pairs[j].emotion))},
                       {"left", names[pair_slot(d, j, left)]},
                       {"right", names[pair_slot(d, j, right)]}});
    }
    orders.push_back({{"rated", rated}, {"pairs", pairs}});
  }
  const std::string r = std::to_string(d.rated.size()), n = std::to_string(d.pairs.size());
  const nlohmann::json text = {
      {"welcome",
       {"Thank you for taking part. You will see short animations of a face and answer questions about them.",
        "Part 1: " + r + " animations, one at a time. Each plays in a repeating loop with a pause at the end; "
        "press Replay to see it again from the start. Answer all five questions below the face, then press Next."}},
      {"part2",
       {"Part 2: " + n + " pairs of animations side by side. The expression they show is named above them.",
        std::string("For each pair, answer the question below the faces with Left or Right: ") + kPairQuestion}},
      {"done", "Thank you: the study is complete. Your browser has saved your answers as a CSV file."},
      {"sending", "Thank you: the study is complete. Sending your answers..."},
      {"sent", "Thank you: the study is complete and your answers are sent."},
      {"start", "Start"},
      {"next", "Next"},
      {"left", "Left"},
      {"right", "Right"}};
  nlohmann::json j = {{"format", "mien jsPsych study 1"},
          {"participants", o.participants},
          {"animations", kGlb},
          {"pause_seconds", o.pause_seconds},
          {"questions",
           {{"identification", {{"prompt", kIdentificationPrompt}, {"choices", choice_labels()}}},
            {"scales", scales},
            {"pair", kPairQuestion}}},
          {"text", text},
          {"orders", orders}};
  if (only >= 0) j["participant"] = only;
  if (o.jatos) j["jatos"] = true;
  return j;
}

// --- the CSV ---------------------------------------------------------------------------

struct Record {
  std::size_t line = 0;  // where it starts, from 1
  std::vector<std::string> fields;
};

[[noreturn]] void fail(std::size_t line, const std::string& what) {
  throw std::invalid_argument("line " + std::to_string(line) + ": " + what);
}

// RFC 4180 records: fields separated by commas, records by CRLF or LF; a field in double
// quotes may hold commas, line breaks and "" for a quote (jsPsych quotes every field).
std::vector<Record> parse_csv(std::string_view s) {
  std::vector<Record> out;
  std::size_t i = 0, line = 1;
  while (i < s.size()) {
    Record r;
    r.line = line;
    for (;;) {
      std::string field;
      if (i < s.size() && s[i] == '"') {
        const std::size_t opened = line;
        ++i;
        for (;;) {
          if (i >= s.size()) fail(opened, "a quoted field is not closed");
          if (s[i] == '"') {
            if (i + 1 < s.size() && s[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (s[i] == '\n') ++line;
          field += s[i++];
        }
        if (i < s.size() && s[i] != ',' && s[i] != '\r' && s[i] != '\n') fail(line, "text after a closing quote");
      } else {
        while (i < s.size() && s[i] != ',' && s[i] != '\r' && s[i] != '\n') {
          if (s[i] == '"') fail(line, "a quote inside an unquoted field");
          field += s[i++];
        }
      }
      r.fields.push_back(std::move(field));
      if (i < s.size() && s[i] == ',') {
        ++i;
        continue;
      }
      if (i < s.size() && s[i] == '\r') ++i;
      if (i < s.size() && s[i] == '\n') ++i;
      ++line;
      break;
    }
    if (!(r.fields.size() == 1 && r.fields[0].empty())) out.push_back(std::move(r));
  }
  return out;
}

class Rows {
 public:
  explicit Rows(std::vector<Record> records) : records_(std::move(records)) {
    if (records_.empty()) throw std::invalid_argument("line 1: the CSV is empty");
    const auto& h = records_[0].fields;
    for (std::size_t c = 0; c < h.size(); ++c) columns_.emplace(h[c], c);
    if (!columns_.count("mien_task"))
      fail(1, "no column 'mien_task': not the data of a mien jsPsych study");
  }
  const std::vector<Record>& records() const { return records_; }
  const std::string& get(const Record& r, const std::string& column) const {
    const auto it = columns_.find(column);
    if (it == columns_.end()) fail(r.line, "no column '" + column + "'");
    return r.fields[it->second];
  }
  bool is_header(const Record& r) const { return r.fields == records_[0].fields; }

 private:
  std::vector<Record> records_;
  std::map<std::string, std::size_t> columns_;
};

long whole_of(const std::string& column, const std::string& v) {
  long x = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size())
    throw std::invalid_argument(column + " '" + v + "' is not a whole number");
  return x;
}

double number_of(const std::string& column, const std::string& v) {
  double x = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size())
    throw std::invalid_argument(column + " '" + v + "' is not a number");
  return x;
}

// One trial's answer (task "rate" or "pair") read from its fields, checked against what
// `shown` presented at its position under the blind names.
Answer read_trial(const TrialFields& field, const Design& design, const std::vector<std::string>& names,
                  const Presentation& pr, int participant, const std::string& who) {
  const std::string task = field("mien_task");
  if (task != "rate" && task != "pair") throw std::invalid_argument("unknown task '" + task + "'");
  const long k = whole_of("mien_position", field("mien_position"));
  const std::size_t count = task == "rate" ? pr.rated_order.size() : pr.pair_order.size();
  if (k < 0 || static_cast<std::size_t>(k) >= count)
    throw std::invalid_argument(task + " position " + std::to_string(k) + " is outside the study's " +
                                std::to_string(count));
  const auto pos = static_cast<std::size_t>(k);
  const std::string where = "participant " + std::to_string(participant) + "'s " + task + " position " + std::to_string(k);
  auto animation = [&](const std::string& column, const std::string& expected) {
    const std::string got = field(column);
    if (std::find(names.begin(), names.end(), got) == names.end())
      throw std::invalid_argument("unknown animation '" + got + "'");
    if (got != expected)
      throw std::invalid_argument("animation '" + got + "' is not what " + where + " showed ('" + expected + "')");
  };
  if (task == "rate") {
    Rating rating;
    rating.participant = who;
    rating.stimulus = pr.rated_order[pos];
    animation("mien_animation", names[static_cast<std::size_t>(rating.stimulus)]);
    const std::vector<std::string> labels = choice_labels();
    const std::string id = field("identification");
    const auto c = std::find(labels.begin(), labels.end(), id);
    if (c == labels.end()) throw std::invalid_argument("identification '" + id + "' is not one of the choices");
    const auto choice = static_cast<std::size_t>(c - labels.begin());
    if (choice != kNoneOfTheAbove) rating.identified = kChoiceEmotions[choice];
    for (std::size_t s = 0; s < kScaleCount; ++s) {
      const std::string column(name_of(static_cast<Scale>(s)));
      rating.scale[s] = static_cast<int>(whole_of(column, field(column)));
    }
    rating.reaction_seconds = number_of("mien_first_answer_ms", field("mien_first_answer_ms")) / 1000.0;
    check(design, rating);
    return rating;
  }
  const auto j = static_cast<std::size_t>(pr.pair_order[pos]);
  const bool evolved_left = pr.evolved_left[pos];
  animation("mien_left", names[pair_slot(design, j, evolved_left ? Source::Evolved : Source::Manual)]);
  animation("mien_right", names[pair_slot(design, j, evolved_left ? Source::Manual : Source::Evolved)]);
  const std::string side = field("mien_chosen");
  if (side != "left" && side != "right") throw std::invalid_argument("mien_chosen '" + side + "' is neither left nor right");
  Preference pref;
  pref.participant = who;
  pref.pair = static_cast<int>(j);
  pref.chosen = (side == "left") == evolved_left ? Source::Evolved : Source::Manual;
  check(design, pref);
  return pref;
}

}  // namespace

namespace {

// face.glb: the rig with one baked animation per slot, in name order (a0 first).
std::vector<std::uint8_t> face_glb(std::span<const Bank> banks, const Design& design, const JspsychOptions& o) {
  if (design.rated.empty() && design.pairs.empty()) throw std::invalid_argument("the design shows no animations");
  const rig::Rig& rig = o.rig ? *o.rig : rig::default_rig();
  if (rig.targets.empty()) throw std::invalid_argument(rig.name + ": the rig has no morph targets to animate");
  std::vector<std::pair<Emotion, const std::string*>> slots;
  for (const Stimulus& s : design.rated) slots.emplace_back(s.emotion, &s.variant_id);
  for (const Pair& p : design.pairs) {
    slots.emplace_back(p.emotion, &p.evolved_id);
    slots.emplace_back(p.emotion, &p.manual_id);
  }
  std::vector<Located> located;
  for (const auto& [e, id] : slots) located.push_back(locate(banks, e, *id));

  const std::vector<std::string> target_names = rig.target_names();
  const std::vector<std::string_view> views(target_names.begin(), target_names.end());
  std::map<std::size_t, RigMap> maps;
  std::uintmax_t floats = 0;
  for (const Located& l : located) {
    if (!maps.count(l.bank)) {
      auto m = RigMap::build(banks[l.bank], views);
      if (!m) throw std::invalid_argument(rig.name + ": cannot map a bank's controls to its targets: " +
                                          std::string(m.error().what()));
      maps.emplace(l.bank, m.value());
    }
    const Timing& t = banks[l.bank].timing();
    floats += ((std::size_t(l.variant.key_count) + 1) * t.frames_per_key + t.hold_frames + 1) * (target_names.size() + 1);
  }
  if (floats * sizeof(float) > rig::gltf_limits::kFileBytes)
    throw std::invalid_argument("the animations would take more than " + std::to_string(rig::gltf_limits::kFileBytes) +
                                " bytes");
  const std::vector<std::string> names = slot_names(design, o.seed);
  std::vector<rig::MorphAnimation> anims(slots.size());
  for (std::size_t s = 0; s < slots.size(); ++s) {
    const std::size_t k = std::stoul(names[s].substr(1));
    anims[k] = bake(banks[located[s].bank], located[s].variant, maps.at(located[s].bank), target_names.size());
    anims[k].name = names[s];
  }
  return rig::glb_bytes(rig, anims);
}

}  // namespace

JspsychExport export_jspsych(const fs::path& dir, std::span<const Bank> banks, const Design& design,
                             const JspsychOptions& o) {
  if (o.participants < 1) throw std::invalid_argument("a study needs at least 1 participant");
  if (!std::isfinite(o.pause_seconds) || o.pause_seconds < 0)
    throw std::invalid_argument("the pause must be a finite number of seconds >= 0");
  // Every variant and vendored file is found (and the face baked) before anything is written.
  const std::vector<std::uint8_t> glb = face_glb(banks, design, o);
  std::vector<std::string> vendored;
  for (const Vendored& v : kVendored) vendored.push_back(read_vendored(o.node_modules / v.from));

  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec))
    throw std::runtime_error(dir.string() + ": exists and is not empty");
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the directory: " + ec.message());

  JspsychExport out;
  out.animations = design.rated.size() + 2 * design.pairs.size();
  write_file(dir / kGlb, std::string_view(reinterpret_cast<const char*>(glb.data()), glb.size()));
  out.files.emplace_back(kGlb);
  write_file(dir / "study.json", study_json(design, o, slot_names(design, o.seed)).dump(1) + "\n");
  out.files.emplace_back("study.json");
  for (const auto& [name, text] : kPageFiles) {
    std::string page = text;
    if (o.jatos && std::string_view(name) == "index.html") {  // JATOS serves jatos.js beside the page
      const std::string before = "<script type=\"module\" src=\"study.js\">";
      page.insert(page.find(before), "<script src=\"jatos.js\"></script>\n");
    }
    write_file(dir / name, page);
    out.files.emplace_back(name);
  }
  for (std::size_t v = 0; v < kVendored.size(); ++v) {
    write_file(dir / kVendored[v].to, vendored[v]);
    out.files.emplace_back(kVendored[v].to);
  }
  return out;
}

JspsychAnswers import_jspsych_csv(std::string_view csv, const Design& design, std::uint64_t seed, int participants) {
  if (participants < 1) throw std::invalid_argument("a study needs at least 1 participant");
  const Rows rows(parse_csv(csv));
  const std::vector<std::string> names = slot_names(design, seed);
  std::map<int, Presentation> shown;
  std::set<std::pair<std::string, int>> rated_seen, paired_seen;
  JspsychAnswers out;
  for (std::size_t n = 1; n < rows.records().size(); ++n) {
    const Record& r = rows.records()[n];
    if (r.fields.size() != rows.records()[0].fields.size())
      fail(r.line, std::to_string(r.fields.size()) + " fields; the header has " +
                       std::to_string(rows.records()[0].fields.size()));
    if (rows.is_header(r)) continue;
    if (rows.get(r, "mien_task").empty()) continue;  // instructions
    try {
      const long p = whole_of("mien_participant", rows.get(r, "mien_participant"));
      if (p < 0 || p >= participants)
        fail(r.line, "participant " + std::to_string(p) + " is outside 0.." + std::to_string(participants - 1));
      const std::string& who = rows.get(r, "mien_participant_id");
      if (who.empty()) fail(r.line, "no participant id");
      auto at = shown.find(static_cast<int>(p));
      if (at == shown.end()) at = shown.emplace(static_cast<int>(p), present(design, seed, static_cast<int>(p))).first;
      const Answer a =
          read_trial([&](const std::string& c) { return rows.get(r, c); }, design, names, at->second, int(p), who);
      const std::string where = "participant " + std::to_string(p) + "'s " + rows.get(r, "mien_task") + " position " +
                                rows.get(r, "mien_position");
      if (const auto* rating = std::get_if<Rating>(&a)) {
        if (!rated_seen.emplace(who, rating->stimulus).second)
          fail(r.line, "participant '" + who + "' answered " + where + " twice");
        out.ratings.push_back(*rating);
      } else {
        const Preference& pref = std::get<Preference>(a);
        if (!paired_seen.emplace(who, pref.pair).second)
          fail(r.line, "participant '" + who + "' answered " + where + " twice");
        out.preferences.push_back(pref);
      }
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      if (what.rfind("line ", 0) == 0) throw;
      fail(r.line, what);
    }
  }
  return out;
}

Answer read_jspsych_trial(const TrialFields& field, const Design& design, std::uint64_t seed, int participant,
                          const std::string& participant_id) {
  if (participant < 0) throw std::invalid_argument("a participant number is >= 0");
  if (participant_id.empty()) throw std::invalid_argument("no participant id");
  return read_trial(field, design, slot_names(design, seed), present(design, seed, participant), participant,
                    participant_id);
}

std::vector<std::uint8_t> jspsych_face_glb(std::span<const Bank> banks, const Design& design,
                                           const JspsychOptions& options) {
  return face_glb(banks, design, options);
}

nlohmann::json jspsych_participant_json(const Design& design, const JspsychOptions& options, int number) {
  if (number < 0) throw std::invalid_argument("a participant number is >= 0");
  return study_json(design, options, slot_names(design, options.seed), number);
}

std::optional<std::string> jspsych_page_file(std::string_view path, const fs::path& node_modules) {
  for (const auto& [name, text] : kPageFiles)
    if (path == name) return std::string(text);
  for (const Vendored& v : kVendored)
    if (path == v.to) return read_vendored(node_modules / v.from);
  return std::nullopt;
}

}  // namespace mien::evolver::evaluation
