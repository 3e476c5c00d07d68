// generation.js — the generation view: the eight candidates of the active run looping,
// their ratings, what predicts each one's rating (the `mien` designer model's prediction,
// else the surrogate's rank in the population), samples, the keyboard, and the focus
// view (F, the ⤢ button or a double click: one candidate large with its keyframes;
// Escape closes).
import { h, setText, setAttr, fmt, isTyping } from './dom.js';
import { act } from './api.js';
import { reducedMotion } from './viewer.js';

const RATE_KEYS = 'qwertyuiop';

export class GenerationView {
  constructor(ctx) {
    this.ctx = ctx;
    this.root = document.getElementById('generation');
    this.selected = 0;
    this.key = 0;            // keyframe shown while stepping (paused)
    this.stepping = false;   // true after , or . while paused: the selected cell shows keys[key]
    this.playing = !reducedMotion();
    this.keep = new Set();   // ids ticked "keep too" (page-local, this generation only)
    this.genKey = null;      // run id + generation the cells show
    this.pending = null;     // the Next/Satisfied/Abort request in flight
    this.cells = [];         // {el, cell, id, framesKey, ...}
    this.focus = null;       // the focus view while open: {index, big, keys: [cells], framesKey}
    this.build();
    document.addEventListener('keydown', (e) => this.onKey(e));
    // A focused button must not also react to Space/Enter (the shortcuts handle them).
    document.addEventListener('keyup', (e) => {
      if (this.active() && e.key === ' ' && !isTyping(e.target)) e.preventDefault();
    });
    ctx.viewer.onRendered(() => this.checkReady());
  }

  build() {
    const b = (id, label, title, fn) => h('button', { type: 'button', id, title, onclick: fn }, label);
    this.elEmotion = h('span', { id: 'gen-emotion' }, '–');
    this.elStrategy = h('span', { id: 'gen-strategy', title: 'the run\'s strategy' }, '–');
    this.elCounter = h('span', { id: 'gen-counter' }, '– / –');
    this.elSurrogate = h('span', { id: 'surrogate-stats' }, 'surrogate –');
    this.elBusyText = h('span', { class: 'busy-text' });
    this.elProgress = h('progress', { max: 1, value: 0, hidden: true });
    this.elBusy = h('span', { id: 'busy', 'data-busy': '', hidden: true }, h('span', { class: 'spinner' }), this.elBusyText, this.elProgress);
    this.elKey = h('span', { id: 'key-indicator' }, 'key –');
    this.btnPlay = b('btn-play', 'Pause', 'Play / pause all (Space)', () => this.togglePlay());
    this.toolbar = h('div', { class: 'toolbar' },
      b('btn-next', 'Next generation ⏎', 'Breed the next generation (Enter)', () => this.next()),
      this.btnPlay,
      h('span', { class: 'group' },
        b('btn-key-prev', '◀', 'Previous keyframe of the selected candidate (,)', () => this.stepKey(-1)),
        this.elKey,
        b('btn-key-next', '▶', 'Next keyframe of the selected candidate (.)', () => this.stepKey(1))),
      b('btn-add-positive', '+ positive', 'Add the shown keyframe to the positive samples (+)', () => this.addSample(true)),
      b('btn-add-negative', '− negative', 'Add the shown keyframe to the negative samples (-)', () => this.addSample(false)),
      b('btn-retrain', 'Retrain surrogate', 'Train the surrogate on its samples plus this generation\'s', () => this.retrain()),
      b('btn-satisfied', 'Satisfied ✓', 'The best rated (and the ticked "keep too") go to the bank; the run ends', () => this.satisfied()),
      b('btn-abort', 'Abort', 'End the run without saving to the bank', () => this.abort()));
    this.elNoRun = h('div', { class: 'no-run', hidden: true },
      h('p', {}, 'No run is active. ', h('a', { href: '#start', onclick: (e) => { e.preventDefault(); this.ctx.showTab('start'); } }, 'Start a run'), '.'));
    this.elResult = h('div', { id: 'last-result', hidden: true });
    this.grid = h('div', { class: 'grid', id: 'candidates' });
    for (let i = 0; i < 8; i++) this.cells.push(this.makeCell(i));
    this.elSamples = h('ul', { id: 'samples-list' });
    this.elSamplesBox = h('div', { class: 'samples' }, h('h3', {}, 'Samples added this generation'), this.elSamples,
      h('p', { class: 'empty hint' }, 'none yet — pause, pick a keyframe and press + or −'));
    this.elHelp = h('p', { class: 'help', id: 'keyboard-help' },
      h('kbd', {}, '1'), '–', h('kbd', {}, '8'), ' / ', h('kbd', {}, '←'), h('kbd', {}, '→'), ' select · ',
      h('kbd', {}, 'q w e r t y u i o p'), ' rate 1–10 · ', h('kbd', {}, '↑'), h('kbd', {}, '↓'), ' ±1 · ',
      h('kbd', {}, 'Enter'), ' next generation · ', h('kbd', {}, 'Space'), ' play/pause · ',
      h('kbd', {}, ','), h('kbd', {}, '.'), ' keyframe back/forward (paused) · ',
      h('kbd', {}, '+'), h('kbd', {}, '−'), ' add the shown keyframe as positive/negative sample');
    this.elRunBox = h('div', { class: 'run-box' },
      h('div', { class: 'gen-header' },
        this.elEmotion, h('span', { class: 'sep' }, '·'), this.elStrategy,
        h('span', { class: 'sep' }, '·'), h('span', {}, 'generation ', this.elCounter),
        h('span', { class: 'sep' }, '·'), this.elSurrogate, this.elBusy),
      this.toolbar, this.grid, this.elHelp, this.elSamplesBox);
    this.root.append(this.elResult, this.elNoRun, this.elRunBox);
  }

  makeCell(i) {
    const ratingButtons = [];
    for (let r = 1; r <= 10; r++) {
      ratingButtons.push(h('button', {
        type: 'button', class: 'rate', 'data-rating': r, title: `rate ${r} (${RATE_KEYS[r - 1]})`,
        onclick: (e) => { e.currentTarget.blur(); this.select(i); this.rate(i, r); },
      }, String(r)));
    }
    const rating = h('span', { class: 'rating' }, '–');
    const surrogate = h('span', { class: 'surrogate' }, '–');
    const figureLabel = h('span', { class: 'figure-label' }, 'surrogate rank ');
    const keyLabel = h('span', { class: 'cell-key' }, '');
    const keep = h('input', { type: 'checkbox', class: 'keep' });
    keep.addEventListener('change', () => {
      const id = this.cells[i].id;
      if (!id) return;
      if (keep.checked) this.keep.add(id); else this.keep.delete(id);
    });
    const view = h('div', { class: 'view' });
    const el = h('div', { class: 'candidate', 'data-index': i, 'data-id': '' },
      h('div', { class: 'cell-head' },
        h('span', { class: 'index' }, String(i + 1)),
        h('span', { class: 'label' }, 'rating ', rating),
        h('span', { class: 'label figure' }, figureLabel, surrogate), keyLabel,
        h('button', { type: 'button', class: 'focus-open', title: 'Show this candidate large with its keyframes (F)', 'aria-label': 'focus',
          onclick: (e) => { e.currentTarget.blur(); this.select(i); this.openFocus(i); } }, '⤢')),
      view,
      h('div', { class: 'rates' }, ratingButtons),
      h('label', { class: 'keep-label' }, keep, ' keep too'));
    el.addEventListener('click', (e) => {
      if (e.target.closest('button, input, label')) return;
      this.select(i);
    });
    view.addEventListener('dblclick', () => { this.select(i); this.openFocus(i); });
    this.grid.append(el);
    const cell = this.ctx.viewer.add(view);
    return { el, view, cell, rating, surrogate, figureLabel, keyLabel, keep, ratingButtons, id: null, framesKey: null };
  }

  active() { return this.ctx.currentTab() === 'generation' && !!this.run(); }
  run() { const s = this.ctx.state(); return s && s.run ? s.run : null; }
  candidate(i = this.selected) { const r = this.run(); return r && r.candidates ? r.candidates[i] : null; }

  update(state) {
    const run = state.run;
    this.updateResult(state);
    this.elNoRun.hidden = !!run;
    this.elRunBox.hidden = !run;
    if (!run) {
      this.closeFocus();
      this.genKey = null;
      setAttr(this.root, 'data-ready', '0');
      this.root.removeAttribute('data-generation');
      for (const c of this.cells) { c.cell.setFrames(null); c.id = null; c.framesKey = null; setAttr(c.el, 'data-id', ''); }
      return;
    }
    const genKey = `${run.id}/${run.generation}`;
    if (genKey !== this.genKey) {
      this.genKey = genKey;
      this.selected = 0;
      this.key = 0;
      this.stepping = false;
      this.playing = !reducedMotion();   // a new generation plays (paused at the apexes where motion is reduced)
      for (const c of this.cells) c.cell.setPlaying(this.playing);   // before setFrames: a paused cell starts at the apex
      this.keep.clear();
      setAttr(this.root, 'data-ready', '0');
    }
    setAttr(this.root, 'data-generation', String(run.generation));
    setAttr(this.root, 'data-run', String(run.id));
    setText(this.elEmotion, run.emotion);
    setText(this.elStrategy, `${run.strategy || 'seed'}${run.population ? `, population ${run.population}` : ''}`);
    setText(this.elCounter, `${run.generation ?? '–'} / ${run.max_generations}`);
    const s = run.surrogate;
    if (s) {
      setText(this.elSurrogate, `surrogate TPR ${fmt(s.tpr)} · FPR ${fmt(s.fpr)} · AUC ${fmt(s.auc)}` +
        (s.samples !== undefined ? ` · ${s.samples} samples` : '') + (s.retrained ? ' · retrained' : ''));
      setAttr(this.elSurrogate, 'data-retrained', s.retrained ? '1' : '0');
    } else {
      setText(this.elSurrogate, 'surrogate TPR – · FPR – · AUC –');
      setAttr(this.elSurrogate, 'data-retrained', '0');
    }
    this.updateBusy(state);

    const cands = run.candidates || [];
    const fps = run.fps || 24;
    this.cells.forEach((c, i) => {
      const cand = cands[i];
      c.el.hidden = !cand;
      if (!cand) { c.cell.setFrames(null); c.id = null; c.framesKey = null; return; }
      const framesKey = `${genKey}|${cand.id}|${state.rig}|${(state.targets || []).length}`;
      if (framesKey !== c.framesKey) {
        c.framesKey = framesKey;
        c.cell.setFrames(cand.frames, { fps, targets: state.targets, token: framesKey });
      }
      c.id = cand.id;
      setAttr(c.el, 'data-id', cand.id);
      const rated = cand.rating !== null && cand.rating !== undefined;
      setText(c.rating, rated ? String(cand.rating) : '–');
      setAttr(c.el, 'data-rating', rated ? String(cand.rating) : '');
      c.el.classList.toggle('rated', rated);
      c.ratingButtons.forEach((btn, r) => btn.classList.toggle('on', rated && cand.rating === r + 1));
      const fig = figureText(cand);
      setText(c.figureLabel, fig.label);
      setText(c.surrogate, fig.value);
      c.surrogate.title = fig.title;
      setAttr(c.el, 'data-figure', fig.kind);
      c.keep.checked = this.keep.has(cand.id);
    });
    if (this.selected >= cands.length) this.selected = 0;

    const samples = run.samples || [];
    const known = this.elSamples.children.length === samples.length &&
      samples.every((sm, i) => this.elSamples.children[i].dataset.key === `${sm.id}/${sm.key}/${sm.positive}`);
    if (!known) {
      this.elSamples.replaceChildren(...samples.map((sm) => {
        const idx = cands.findIndex((c) => c.id === sm.id);
        return h('li', { class: sm.positive ? 'positive' : 'negative', dataset: { key: `${sm.id}/${sm.key}/${sm.positive}`, id: sm.id } },
          `${sm.positive ? '+' : '−'} ${idx >= 0 ? `#${idx + 1} ` : ''}${sm.id} key ${sm.key + 1}`,
          h('button', { type: 'button', class: 'remove', title: 'take it back', onclick: () => act('POST', '/api/sample/remove', { id: sm.id, key: sm.key }) }, '×'));
      }));
    }
    this.elSamplesBox.querySelector('.empty').hidden = samples.length > 0;
    const busy = !!state.busy;
    for (const id of ['btn-next', 'btn-satisfied', 'btn-retrain']) document.getElementById(id).disabled = busy;
    this.refreshSelection();
    this.updateFocus();
    this.checkReady();
  }

  // --- the focus view --------------------------------------------------------------

  buildFocus() {
    this.elFocusTitle = h('span', { class: 'focus-title' });
    this.elFocusFigure = h('span', { class: 'focus-figure' });
    this.elFocusRating = h('span', { class: 'rating' }, '–');
    this.elFocusView = h('div', { class: 'focus-view' });
    this.elFocusKeys = h('div', { class: 'focus-keys' });
    const rates = [];
    for (let r = 1; r <= 10; r++) {
      rates.push(h('button', { type: 'button', class: 'rate', 'data-rating': r, title: `rate ${r} (${RATE_KEYS[r - 1]})`,
        onclick: (e) => { e.currentTarget.blur(); if (this.focus) this.rate(this.focus.index, r); } }, String(r)));
    }
    this.focusRates = rates;
    this.elFocus = h('div', { id: 'focus', hidden: true, role: 'dialog', 'aria-label': 'one candidate large' },
      h('div', { class: 'focus-head' }, this.elFocusTitle, h('span', { class: 'label' }, 'rating ', this.elFocusRating), this.elFocusFigure,
        h('span', { class: 'hint' }, '←/→ another candidate · q–p rate · Esc closes'),
        h('button', { type: 'button', id: 'focus-close', title: 'Back to the eight (Escape)', onclick: () => this.closeFocus() }, '✕')),
      this.elFocusView,
      h('div', { class: 'rates' }, rates),
      h('h3', {}, 'Keyframes'),
      this.elFocusKeys);
    this.grid.after(this.elFocus);
  }

  openFocus(i = this.selected) {
    const cand = this.candidate(i);
    if (!cand) return;
    if (!this.elFocus) this.buildFocus();
    if (!this.focus) {
      this.focus = { index: i, big: this.ctx.viewer.add(this.elFocusView), keys: [], framesKey: null };
    }
    this.focus.index = i;
    this.grid.hidden = true;
    this.elFocus.hidden = false;
    this.root.dataset.focus = String(i);
    this.updateFocus();
  }

  closeFocus() {
    if (!this.focus) return;
    this.focus.big.dispose();
    for (const k of this.focus.keys) k.cell.dispose();
    this.focus = null;
    this.elFocus.hidden = true;
    this.elFocusKeys.replaceChildren();
    this.grid.hidden = false;
    delete this.root.dataset.focus;
  }

  updateFocus() {
    const f = this.focus;
    if (!f) return;
    const state = this.ctx.state();
    const run = this.run();
    const cand = this.candidate(f.index);
    if (!run || !cand) { this.closeFocus(); return; }
    const framesKey = this.cells[f.index].framesKey;
    if (framesKey !== f.framesKey) {
      f.framesKey = framesKey;
      f.big.setFrames(cand.frames, { fps: run.fps || 24, targets: state.targets, token: `focus|${framesKey}` });
      for (const k of f.keys) k.cell.dispose();
      f.keys = (cand.keys || []).map((pose, k) => {
        const view = h('div', { class: 'focus-key-view' });
        const el = h('figure', { class: 'focus-key', dataset: { key: k } }, view, h('figcaption', {}, `key ${k + 1}`));
        this.elFocusKeys.append(el);
        const cell = this.ctx.viewer.add(view);
        cell.setFrames([pose], { fps: run.fps || 24, targets: state.targets, token: `focus|${framesKey}|${k}` });
        cell.setPose(pose);
        return { el, cell };
      });
      this.elFocusKeys.replaceChildren(...f.keys.map((k) => k.el));
    }
    f.big.setPlaying(this.playing);
    setText(this.elFocusTitle, `candidate ${f.index + 1} of ${run.candidates.length}`);
    const rated = cand.rating !== null && cand.rating !== undefined;
    setText(this.elFocusRating, rated ? String(cand.rating) : '–');
    this.focusRates.forEach((b, r) => b.classList.toggle('on', rated && cand.rating === r + 1));
    const fig = figureText(cand);
    setText(this.elFocusFigure, `${fig.label}${fig.value}`);
    this.elFocusFigure.title = fig.title;
    this.elFocus.dataset.index = String(f.index);
  }

  updateBusy(state) {
    const busy = state.busy || '';
    setAttr(this.elBusy, 'data-busy', busy);
    this.elBusy.hidden = !busy;
    const t = state.training;
    if (busy === 'training' && t && t.max_epochs > 0) {
      setText(this.elBusyText, ` training ${t.epoch} / ${t.max_epochs}`);
      this.elProgress.hidden = false;
      this.elProgress.max = t.max_epochs;
      this.elProgress.value = t.epoch;
    } else {
      setText(this.elBusyText, busy ? ` ${busy}…` : '');
      this.elProgress.hidden = true;
    }
  }

  updateResult(state) {
    const r = state.last_result;
    this.elResult.hidden = !r || !!state.run;
    if (!r) return;
    const added = r.added || [];
    this.elResult.replaceChildren(
      h('h3', {}, `Run ${r.run_id} ended: `, h('span', { class: 'status', 'data-status': r.status }, r.status)),
      added.length
        ? h('p', {}, 'Added to the bank: ', h('span', { class: 'added' }, added.join(', ')), ' — ',
            h('a', { href: '#bank', onclick: (e) => { e.preventDefault(); this.ctx.showTab('bank'); } }, 'see the bank'))
        : h('p', {}, 'Nothing was added to the bank.'));
    this.elResult.dataset.status = r.status || '';
  }

  // data-ready="1" once every cell has the current rig and has drawn this generation's
  // frames (back to "0" while a new generation or another rig is on its way).
  checkReady() {
    const state = this.ctx.state();
    const run = this.run();
    const n = run && run.candidates ? run.candidates.length : 0;
    const ready = n > 0 && this.cells.slice(0, n).every((c) =>
      c.framesKey && c.cell.model && c.cell.rigKey === state.rig && c.cell.drawnToken === c.framesKey);
    setAttr(this.root, 'data-ready', ready ? '1' : '0');
  }

  // --- selection, playback, keyframes ---------------------------------------------

  select(i) {
    const run = this.run();
    if (!run || i < 0 || i >= (run.candidates || []).length) return;
    if (i !== this.selected) {
      this.selected = i;
      const cand = this.candidate();
      const n = cand && cand.keys ? cand.keys.length : 0;
      if (this.key >= n) this.key = Math.max(0, n - 1);
    }
    if (this.focus && this.focus.index !== i) { this.focus.index = i; this.updateFocus(); }
    this.refreshSelection();
  }

  togglePlay() {
    this.playing = !this.playing;
    if (this.playing) this.stepping = false;
    this.refreshSelection();
  }

  stepKey(d) {
    const cand = this.candidate();
    if (!cand || !cand.keys || !cand.keys.length) return;
    const n = cand.keys.length;
    if (this.playing) { this.playing = false; }
    if (!this.stepping) { this.stepping = true; this.key = this.shownKey(); }
    else this.key = (this.key + d + n) % n;
    this.refreshSelection();
  }

  // The keyframe the selected candidate shows now: the stepped one while paused, else
  // the key its loop has last reached (key i is at frame (i+1)·frames_per_key).
  shownKey() {
    const cand = this.candidate();
    if (!cand || !cand.keys || !cand.keys.length) return 0;
    const n = cand.keys.length;
    if (this.stepping) return Math.min(this.key, n - 1);
    const f = this.cells[this.selected].cell.frameIndex();
    const fpk = (this.run() && this.run().frames_per_key) || 4;
    return Math.max(0, Math.min(n - 1, Math.round(f / fpk) - 1));
  }

  refreshSelection() {
    const run = this.run();
    setText(this.btnPlay, this.playing ? 'Pause' : 'Play');
    this.btnPlay.setAttribute('aria-pressed', this.playing ? 'false' : 'true');
    this.root.dataset.playing = this.playing ? '1' : '0';
    this.cells.forEach((c, i) => {
      const sel = i === this.selected && !!run;
      c.el.classList.toggle('selected', sel);
      c.cell.setPlaying(this.playing);
      const cand = run && run.candidates ? run.candidates[i] : null;
      const showKey = sel && !this.playing && this.stepping && cand && cand.keys && cand.keys.length;
      c.cell.setPose(showKey ? cand.keys[Math.min(this.key, cand.keys.length - 1)] : null);
      setText(c.keyLabel, showKey ? `key ${Math.min(this.key, cand.keys.length - 1) + 1}/${cand.keys.length}` : '');
    });
    if (this.focus) this.focus.big.setPlaying(this.playing);
    const cand = this.candidate();
    if (cand && cand.keys && cand.keys.length) {
      setText(this.elKey, this.stepping && !this.playing
        ? `key ${Math.min(this.key, cand.keys.length - 1) + 1}/${cand.keys.length}`
        : `key –/${cand.keys.length}`);
    } else setText(this.elKey, 'key –');
  }

  // --- actions -----------------------------------------------------------------------

  rate(i, r) {
    const cand = this.candidate(i);
    if (!cand) return;
    act('POST', '/api/rate', { id: cand.id, rating: r });
  }

  bump(d) {
    const cand = this.candidate();
    if (!cand) return;
    const cur = cand.rating === null || cand.rating === undefined ? (d > 0 ? 0 : 11) : cand.rating;
    const r = Math.max(1, Math.min(10, cur + d));
    if (r !== cand.rating) this.rate(this.selected, r);
  }

  addSample(positive) {
    const cand = this.candidate();
    if (!cand) return;
    act('POST', '/api/sample', { id: cand.id, key: this.shownKey(), positive });
  }

  // Next / Satisfied / Abort wait for the server (breeding); a second press meanwhile
  // is ignored rather than sent.
  async once(path, body) {
    if (this.pending) return;
    this.pending = path;
    this.root.dataset.pending = path;
    try { await act('POST', path, body); } finally {
      this.pending = null;
      this.root.dataset.pending = '';
    }
  }

  // The eight shown are rated: hold the drawing until the next eight arrive.
  async next() {
    if (this.pending) return;
    const release = this.ctx.viewer.hold();
    try { await this.once('/api/next', {}); } finally { release(); }
  }

  retrain() { act('POST', '/api/retrain', {}); }

  satisfied() {
    const run = this.run();
    const ids = new Set((run && run.candidates || []).map((c) => c.id));
    this.once('/api/satisfied', { also: [...this.keep].filter((id) => ids.has(id)) });
  }

  abort() {
    if (!confirm('Abort this run? Nothing of it goes to the bank.')) return;
    this.once('/api/abort', {});
  }

  onKey(e) {
    if (!this.active() || e.ctrlKey || e.metaKey || e.altKey || isTyping(e.target)) return;
    const k = e.key;
    let handled = true;
    if (k >= '1' && k <= '8') this.select(Number(k) - 1);
    else if (k === 'ArrowLeft') this.select(Math.max(0, this.selected - 1));
    else if (k === 'ArrowRight') this.select(Math.min((this.run().candidates || []).length - 1, this.selected + 1));
    else if (RATE_KEYS.includes(k.toLowerCase()) && k.length === 1) this.rate(this.selected, RATE_KEYS.indexOf(k.toLowerCase()) + 1);
    else if (k === 'ArrowUp') this.bump(1);
    else if (k === 'ArrowDown') this.bump(-1);
    else if (k === 'Enter' && !this.focus) this.next();
    else if (k === 'f' || k === 'F') { if (this.focus) this.closeFocus(); else this.openFocus(this.selected); }
    else if (k === 'Escape' && this.focus) this.closeFocus();
    else if (k === ' ' || k === 'Spacebar') this.togglePlay();
    else if (k === ',') this.stepKey(-1);
    else if (k === '.') this.stepKey(1);
    else if (k === '+' || k === '=') this.addSample(true);
    else if (k === '-' || k === '_') this.addSample(false);
    else handled = false;
    if (handled) e.preventDefault();
  }
}

// What predicts the designer's rating of `cand`, for the label beside its face: the
// `mien` designer model's expected rating (1–10, before this eight was rated), else the
// surrogate's rank in the whole population (1 = its highest score), else its raw score.
export function figureText(cand) {
  if (cand.predicted !== undefined && cand.predicted !== null) {
    const sd = cand.predicted_sd !== undefined ? ` ± ${fmt(cand.predicted_sd, 1)}` : '';
    return { kind: 'predicted', label: 'predicted ', value: fmt(cand.predicted, 1),
      title: `the designer model's expected rating (1–10, from the ratings so far and the surrogate)${sd}` };
  }
  if (cand.surrogate_rank !== undefined && cand.surrogate_rank !== null) {
    return { kind: 'rank', label: 'surrogate rank ', value: `${cand.surrogate_rank} of ${cand.population}`,
      title: `the surrogate's score ${fmt(cand.surrogate)} ranks ${cand.surrogate_rank} of ${cand.population} in the population` };
  }
  return { kind: 'surrogate', label: 'surrogate ', value: fmt(cand.surrogate), title: 'the surrogate\'s score (0–genes)' };
}
