// editor.js — the manual editor: keyframes set by hand with one slider per control
// (labelled as FACS names it: "AU12 lip corner puller"),
// previewed with frames the server samples (POST /api/preview, debounced), saved as
// manual animations and exported to the bank. The draft is the only page-local data.
import { reducedMotion } from './viewer.js';
import { h, fillSelect, setText, setAttr, fmtDate, controlLabel, controlText } from './dom.js';
import { get, post, act, showNotice } from './api.js';

const DEBOUNCE_MS = 150;

export class EditorView {
  constructor(ctx) {
    this.ctx = ctx;
    this.root = document.getElementById('editor');
    this.draft = { id: 0, keyframes: [] };
    this.key = 0;
    this.controls = [];
    this.previewTimer = null;
    this.previewSeq = 0;
    this.previewToken = null;
    this.previewKeys = null;
    this.listVersion = -1;
    this.build();
    ctx.viewer.onRendered(() => this.checkReady());
  }

  build() {
    this.emotion = h('select', { id: 'editor-emotion' });
    this.name = h('input', { type: 'text', id: 'editor-name', placeholder: 'name', value: 'untitled' });
    this.nkeys = h('input', { type: 'number', id: 'editor-keys', min: 1, max: 64, step: 1, value: 5 });
    this.nkeys.addEventListener('change', () => this.resize(Number(this.nkeys.value)));
    this.idLabel = h('span', { id: 'editor-id', class: 'hint' }, 'new');
    this.btnSave = h('button', { type: 'button', id: 'editor-save', class: 'primary' }, 'Save');
    this.btnSave.addEventListener('click', () => this.save());
    this.btnNew = h('button', { type: 'button', id: 'editor-new' }, 'New');
    this.btnNew.addEventListener('click', () => this.reset());
    this.btnZero = h('button', { type: 'button', id: 'editor-zero-key', title: 'every control of this key to 0' }, 'Clear key');
    this.btnZero.addEventListener('click', () => { this.draft.keyframes[this.key].fill(0); this.syncSliders(); this.schedulePreview(); });
    this.btnCopy = h('button', { type: 'button', id: 'editor-copy-prev', title: 'copy the previous key into this one' }, 'Copy previous key');
    this.btnCopy.addEventListener('click', () => {
      if (this.key === 0) return;
      this.draft.keyframes[this.key] = [...this.draft.keyframes[this.key - 1]];
      this.syncSliders(); this.schedulePreview();
    });
    this.holdKey = h('input', { type: 'checkbox', id: 'editor-hold-key' });
    this.holdKey.addEventListener('change', () => this.showPose());
    this.tabs = h('div', { class: 'key-tabs', role: 'tablist' });
    this.sliders = h('div', { class: 'sliders' });
    this.previewView = h('div', { class: 'view' });
    this.preview = h('div', { id: 'editor-preview', class: 'preview-cell', 'data-ready': '0' }, this.previewView);
    this.cell = this.ctx.viewer.add(this.previewView);
    this.cell.setPlaying(true);
    // where the system asks for reduced motion the preview starts holding the selected key
    this.holdKey.checked = reducedMotion();
    this.list = h('ul', { id: 'editor-list' });
    this.listTitle = h('h3', { id: 'editor-list-title' }, 'Saved animations');  // with their count: the list scrolls in its own box
    this.root.append(
      h('h2', {}, 'Manual editor'),
      h('div', { class: 'editor-layout' },
        h('div', { class: 'editor-left' },
          h('div', { class: 'row' },
            h('label', { class: 'field' }, h('span', {}, 'emotion'), this.emotion),
            h('label', { class: 'field' }, h('span', {}, 'name'), this.name),
            h('label', { class: 'field' }, h('span', {}, 'keys'), this.nkeys),
            h('span', { class: 'field' }, h('span', {}, 'id'), this.idLabel)),
          h('div', { class: 'row' }, this.tabs),
          h('div', { class: 'row' }, this.btnZero, this.btnCopy),
          this.sliders),
        h('div', { class: 'editor-right' },
          this.preview,
          h('label', { class: 'hint' }, this.holdKey, ' show the selected key instead of playing'),
          h('div', { class: 'row actions' }, this.btnSave, this.btnNew),
          this.listTitle, this.list)));
  }

  update(state) {
    fillSelect(this.emotion, state.emotions || []);
    const controls = state.controls || [];
    const names = state.facs_names || {};
    const namesKey = Object.keys(names).length;
    if (controls.join(',') !== this.controls.join(',') || namesKey !== this.namesKey) {
      this.controls = controls;
      this.namesKey = namesKey;
      this.buildSliders(names);
      if (!this.draft.keyframes.length || this.draft.keyframes[0].length !== controls.length) this.reset();
      else this.syncSliders();
    }
    const targetsKey = `${state.rig}|${(state.targets || []).join(',')}`;
    if (targetsKey !== this.lastTargets) {
      this.lastTargets = targetsKey;
      this.schedulePreview(0);
    }
  }

  fps() {
    const s = this.ctx.state();
    return (this.previewFps) || (s && s.run && s.run.fps) || 24;
  }

  // One row per control: its FACS label and value on a line, the slider under them,
  // so a long name never runs into the value or the next column.
  buildSliders(names = {}) {
    this.inputs = this.controls.map((name, i) => {
      const out = h('output', { class: 'val' }, '0.00');
      const input = h('input', { type: 'range', min: 0, max: 1, step: 0.01, value: 0, 'data-control': name, 'aria-label': controlText(name, names) });
      input.addEventListener('input', () => {
        const v = Math.max(0, Math.min(1, Number(input.value)));
        this.draft.keyframes[this.key][i] = v;
        out.textContent = v.toFixed(2);
        this.schedulePreview();
      });
      return { input, out, row: h('label', { class: 'slider', 'data-control': name }, h('span', { class: 'name' }, controlLabel(name, names)), input, out) };
    });
    this.sliders.replaceChildren(...this.inputs.map((x) => x.row));
  }

  reset() {
    this.draft = { id: 0, keyframes: [] };
    this.name.value = 'untitled';
    this.nkeys.value = 5;
    this.resize(5);
    setText(this.idLabel, 'new');
  }

  resize(n) {
    n = Math.max(1, Math.min(64, Math.round(Number.isFinite(n) ? n : 5)));
    this.nkeys.value = n;
    const kf = this.draft.keyframes;
    while (kf.length < n) kf.push(kf.length ? [...kf[kf.length - 1]] : new Array(this.controls.length).fill(0));
    kf.length = n;
    if (this.key >= n) this.key = n - 1;
    this.renderTabs();
    this.syncSliders();
    this.schedulePreview();
  }

  renderTabs() {
    const n = this.draft.keyframes.length;
    this.tabs.replaceChildren(...Array.from({ length: n }, (_, k) =>
      h('button', { type: 'button', class: `key-tab${k === this.key ? ' selected' : ''}`, 'data-key': k, role: 'tab',
        'aria-selected': k === this.key ? 'true' : 'false', onclick: () => this.selectKey(k) }, `key ${k + 1}`)));
  }

  selectKey(k) {
    this.key = k;
    for (const b of this.tabs.children) {
      const on = Number(b.dataset.key) === k;
      b.classList.toggle('selected', on);
      b.setAttribute('aria-selected', on ? 'true' : 'false');
    }
    this.syncSliders();
    this.showPose();
  }

  syncSliders() {
    const key = this.draft.keyframes[this.key] || [];
    (this.inputs || []).forEach(({ input, out }, i) => {
      const v = key[i] || 0;
      input.value = v;
      out.textContent = v.toFixed(2);
    });
  }

  schedulePreview(delay = DEBOUNCE_MS) {
    clearTimeout(this.previewTimer);
    this.previewTimer = setTimeout(() => this.requestPreview(), delay);
  }

  async requestPreview() {
    if (!this.controls.length || !this.draft.keyframes.length) return;
    const seq = ++this.previewSeq;
    let answer;
    try {
      answer = await post('/api/preview', { keyframes: this.draft.keyframes.map((k) => [...k]) });
    } catch { return; }
    if (seq !== this.previewSeq) return;  // a newer preview is on its way
    const state = this.ctx.state() || {};
    if (answer.timing && answer.timing.fps) this.previewFps = answer.timing.fps;
    this.previewToken = `p${seq}`;
    this.previewKeys = answer.keys || null;
    setAttr(this.preview, 'data-ready', '0');
    this.cell.setFrames(answer.frames, { fps: this.fps(), targets: answer.targets || state.targets, token: this.previewToken });
    this.showPose();
  }

  showPose() {
    const keys = this.previewKeys;
    this.cell.setPose(this.holdKey.checked && keys && keys[this.key] ? keys[this.key] : null);
  }

  checkReady() {
    const state = this.ctx.state();
    const ready = !!this.previewToken && this.cell.drawnToken === this.previewToken && !!this.cell.model &&
      !!state && this.cell.rigKey === state.rig;
    setAttr(this.preview, 'data-ready', ready ? '1' : '0');
  }

  async save() {
    const body = {
      id: this.draft.id || 0,
      emotion: this.emotion.value,
      name: this.name.value,
      keyframes: this.draft.keyframes.map((k) => [...k]),
    };
    const answer = await act('POST', '/api/manual', body);
    if (answer && answer.animation) {
      this.draft.id = answer.animation.id;
      setText(this.idLabel, String(answer.animation.id));
      showNotice(`Saved "${answer.animation.name}" (id ${answer.animation.id}).`);
    }
    this.refreshList(true);
  }

  load(a) {
    this.draft = { id: a.id, keyframes: (a.keyframes || []).map((k) => this.controls.map((_, i) => Number(k[i]) || 0)) };
    if (!this.draft.keyframes.length) this.draft.keyframes.push(new Array(this.controls.length).fill(0));
    if ((this.ctx.state().emotions || []).includes(a.emotion)) this.emotion.value = a.emotion;
    this.name.value = a.name || '';
    setText(this.idLabel, String(a.id));
    this.key = 0;
    this.resize(this.draft.keyframes.length);
  }

  async remove(a) {
    if (!confirm(`Delete the manual animation "${a.name}"?`)) return;
    await act('POST', '/api/manual/delete', { id: a.id });
    if (this.draft.id === a.id) { this.draft.id = 0; setText(this.idLabel, 'new'); }
    this.refreshList(true);
  }

  async exportToBank(a) {
    const answer = await act('POST', '/api/manual/export', { id: a.id });
    // exported again unchanged: the server adds nothing and says so
    if (answer && answer.already) showNotice(answer.message || `Already in the bank as ${answer.bank_id}: nothing was added.`);
    else if (answer && answer.bank_id) showNotice(`Exported to the bank as ${answer.bank_id}.`);
    this.refreshList(true);
  }

  async refreshList(force = false) {
    const s = this.ctx.state();
    const v = s ? s.version : 0;
    if (!force && v === this.listVersion) return;
    let answer;
    try { answer = await get('/api/manual'); } catch { return; }
    this.listVersion = v;
    const anims = answer.animations || [];
    this.list.replaceChildren(...anims.map((a) => h('li', { class: 'animation', dataset: { id: a.id, exported: a.exported || '' } },
      h('span', { class: 'name' }, a.name || '(no name)'),
      h('span', { class: 'hint' }, ` ${a.emotion} · ${(a.keyframes || []).length} keys · id ${a.id} · ${fmtDate(a.created_unix)}`),
      a.exported ? h('span', { class: 'exported' }, ` · in the bank as ${a.exported}`) : '',
      h('span', { class: 'buttons' },
        h('button', { type: 'button', class: 'load', onclick: () => this.load(a) }, 'Load'),
        h('button', { type: 'button', class: 'delete', onclick: () => this.remove(a) }, 'Delete'),
        h('button', { type: 'button', class: 'export', onclick: () => this.exportToBank(a) }, 'Export to bank')))));
    if (!anims.length) this.list.append(h('li', { class: 'hint empty' }, 'none saved yet'));
    setText(this.listTitle, anims.length ? `Saved animations (${anims.length})` : 'Saved animations');
  }
}
