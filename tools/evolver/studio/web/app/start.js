// start.js — the "Start a run" screen: the strategy, emotion, the GA's numbers, which
// controls evolve or stay locked (named as FACS names them), the rig; Start run → POST
// /api/run. The emotion and Start run come first, so the one thing a new user needs is
// above the fold at 1024×700.
import { h, fillSelect, setText, controlLabel } from './dom.js';
import { act } from './api.js';

const NUMBERS = [
  ['population', 'population', 'n_p: chromosomes per generation', 1],
  ['genes', 'genes (keyframes)', 'n: keyframes per chromosome', 1],
  ['random_controls', 'random controls', 'n_r: random non-target controls that also evolve', 1],
  ['tournament', 'tournament', 'tournament size', 1],
  ['p_crossover', 'p crossover', 'p_c', 'any'],
  ['p_mutation', 'p mutation', 'p_m per gene', 'any'],
  ['max_generations', 'max generations', 'the run ends at this generation', 1],
  ['seed', 'seed', 'the run is reproducible from it', 1],
];

// The strategies a run can use (docs/evolver.md), the studio's default first.
export const STRATEGIES = [
  ['mien', 'starts from the emotion\'s credible FACS faces, evolves natural motion, never shows contradictory AUs, ' +
    'learns your ratings as you go and shows eight distinct faces'],
  ['seed', 'the dissertation\'s IGA: random start, independent keyframes — for comparison and the Table 29 replay'],
];
const DESCRIPTION = Object.fromEntries(STRATEGIES);

export class StartView {
  constructor(ctx) {
    this.ctx = ctx;
    this.root = document.getElementById('start');
    this.filled = false;       // inputs prefilled from state.defaults once (then the user's)
    this.controlsKey = '';
    this.build();
  }

  build() {
    this.elActive = h('div', { class: 'active-run', id: 'start-active', hidden: true });
    this.strategy = h('select', { id: 'start-strategy', name: 'strategy' },
      STRATEGIES.map(([name]) => h('option', { value: name }, name)));
    this.strategy.value = STRATEGIES[0][0];
    this.strategyDesc = h('p', { id: 'start-strategy-desc', class: 'hint strategy-desc', 'aria-live': 'polite' });
    this.strategyShown = this.strategy.value;
    this.strategy.addEventListener('change', () => this.strategyChanged());
    this.emotion = h('select', { id: 'start-emotion' });
    this.rig = h('select', { id: 'start-rig', title: 'the rig candidates are shown on' });
    this.rig.addEventListener('change', () => {
      const s = this.ctx.state();
      if (s && this.rig.value !== s.rig) act('POST', '/api/rig', { name: this.rig.value });
    });
    this.inputs = {};
    const fields = NUMBERS.map(([key, label, title, step]) => {
      const input = h('input', { type: 'number', id: `start-${key}`, name: key, step, min: step === 'any' ? 0 : undefined, max: step === 'any' ? 1 : undefined, title });
      this.inputs[key] = input;
      return h('label', { class: 'field', for: `start-${key}` }, h('span', {}, label), input);
    });
    this.btnStart = h('button', { type: 'submit', id: 'start-run', class: 'primary' }, 'Start run');
    this.btnRecommended = h('button', { type: 'button', id: 'start-recommended', title: 'evolve / lock as recommended for this emotion' }, 'Recommended');
    this.btnRecommended.addEventListener('click', () => this.recommended());
    this.btnAuto = h('button', { type: 'button', id: 'start-all-auto', title: 'every control: auto' }, 'All auto');
    this.btnAuto.addEventListener('click', () => this.setAll({}));
    this.btnDefaults = h('button', { type: 'button', id: 'start-defaults' }, 'Reset to defaults');
    this.btnDefaults.addEventListener('click', () => { this.filled = false; this.update(this.ctx.state()); });
    this.table = h('tbody');
    this.form = h('form', { id: 'start-form', onsubmit: (e) => { e.preventDefault(); this.start(); } },
      h('p', { id: 'start-hint', class: 'start-hint' },
        'Pick an emotion and press ', h('b', {}, 'Start run'), ': the studio shows eight animations to rate 1–10. ',
        'Everything below it is optional.'),
      h('div', { class: 'row start-main' },
        h('label', { class: 'field', for: 'start-emotion' }, h('span', {}, 'emotion'), this.emotion),
        h('label', { class: 'field', for: 'start-rig' }, h('span', {}, 'rig'), this.rig),
        this.btnStart, this.btnDefaults),
      h('div', { class: 'strategy-box' },
        h('label', { class: 'field', for: 'start-strategy' }, h('span', {}, 'Strategy'), this.strategy),
        this.strategyDesc),
      h('div', { class: 'row numbers' }, fields),
      h('h3', {}, 'Controls'),
      h('p', { class: 'hint' }, 'auto: the emotion\'s own AUs plus the random ones evolve (docs/evolver.md); ',
        'evolve: an explicit list (replaces auto); lock: never evolves. The dissertation lets the designer choose ',
        'which AUs evolve and keeps head and eye turns locked: ', this.btnRecommended, ' ', this.btnAuto),
      h('div', { class: 'controls-table' }, h('table', {}, h('thead', {}, h('tr', {}, h('th', {}, 'control'), h('th', {}, 'evolve?'), h('th', {}, 'control'), h('th', {}, 'evolve?'), h('th', {}, 'control'), h('th', {}, 'evolve?'))), this.table)));
    this.root.append(h('h2', {}, 'Start a run'), this.elActive, this.form);
    this.describe();
  }

  describe() {
    const s = this.strategy.value;
    setText(this.strategyDesc, DESCRIPTION[s] || '');
    this.strategyDesc.dataset.strategy = s;
  }

  // The description follows the selection; the population follows the strategy's
  // default unless the designer has typed another one.
  strategyChanged() {
    const st = this.ctx.state() || {};
    const pops = st.strategies || {};
    const was = pops[this.strategyShown] && pops[this.strategyShown].population;
    const now = pops[this.strategy.value] && pops[this.strategy.value].population;
    const input = this.inputs.population;
    if (now !== undefined && (input.value.trim() === '' || Number(input.value) === was)) input.value = now;
    this.strategyShown = this.strategy.value;
    this.describe();
  }

  update(state) {
    fillSelect(this.emotion, state.emotions || []);
    fillSelect(this.rig, state.rigs || [], state.rig);
    if (state.rig && this.rig.value !== state.rig) this.rig.value = state.rig;
    const controls = state.controls || [];
    const key = `${controls.join(',')}|${Object.keys(state.facs_names || {}).length}`;
    if (key !== this.controlsKey) {
      this.controlsKey = key;
      this.selects = {};
      const rows = [];
      const cols = 3;
      const per = Math.ceil(controls.length / cols);
      for (let r = 0; r < per; r++) {
        const tds = [];
        for (let c = 0; c < cols; c++) {
          const name = controls[c * per + r];
          if (!name) { tds.push(h('td'), h('td')); continue; }
          const sel = h('select', { 'data-control': name, class: 'mode' },
            h('option', { value: 'auto' }, 'auto'), h('option', { value: 'evolve' }, 'evolve'), h('option', { value: 'lock' }, 'lock'));
          sel.addEventListener('change', () => { sel.dataset.mode = sel.value; });
          sel.setAttribute('aria-label', `${name} ${(state.facs_names || {})[name] || ''}`.trim());
          this.selects[name] = sel;
          tds.push(h('td', { class: 'name', 'data-control': name }, controlLabel(name, state.facs_names)), h('td', {}, sel));
        }
        rows.push(h('tr', {}, tds));
      }
      this.table.replaceChildren(...rows);
      this.filled = false;
    }
    if (!this.filled && state.defaults) {
      const d = state.defaults;
      for (const [k, input] of Object.entries(this.inputs)) if (d[k] !== undefined) input.value = d[k];
      if (d.emotion && (state.emotions || []).includes(d.emotion)) this.emotion.value = d.emotion;
      if (d.strategy && DESCRIPTION[d.strategy]) this.strategy.value = d.strategy;
      this.strategyShown = this.strategy.value;
      this.describe();
      this.setAll({ evolve: d.evolve || [], lock: d.lock || [] });
      this.filled = true;
    }
    const run = state.run;
    this.elActive.hidden = !run;
    if (run) {
      this.elActive.replaceChildren(
        h('p', {}, `A run is active: ${run.id}, ${run.emotion}, strategy ${run.strategy || 'seed'}, generation ${run.generation} / ${run.max_generations}. Only one run is active at a time — `,
          h('a', { href: '#generation', onclick: (e) => { e.preventDefault(); this.ctx.showTab('generation'); } }, 'go to the generation view'), '.'));
    }
    this.btnStart.disabled = !!run || !!state.busy;
    setText(this.btnStart, state.busy && !run ? `Start run (${state.busy}…)` : 'Start run');
  }

  setAll({ evolve = [], lock = [] }) {
    const ev = new Set(evolve.map((x) => x.toLowerCase()));
    const lk = new Set(lock.map((x) => x.toLowerCase()));
    for (const [name, sel] of Object.entries(this.selects || {})) {
      const n = name.toLowerCase();
      sel.value = lk.has(n) ? 'lock' : ev.has(n) ? 'evolve' : 'auto';
      sel.dataset.mode = sel.value;
    }
  }

  recommended() {
    const s = this.ctx.state();
    const rec = s && s.recommended ? s.recommended[this.emotion.value] : null;
    if (!rec) return;
    this.setAll({ evolve: rec.evolve || [], lock: rec.lock || [] });
  }

  body() {
    const body = { strategy: this.strategy.value, emotion: this.emotion.value };
    for (const [k, input] of Object.entries(this.inputs)) {
      if (input.value.trim() === '') continue;
      const v = Number(input.value);
      body[k] = Number.isFinite(v) ? v : input.value;
    }
    body.evolve = [];
    body.lock = [];
    for (const [name, sel] of Object.entries(this.selects || {})) {
      if (sel.value === 'evolve') body.evolve.push(name);
      else if (sel.value === 'lock') body.lock.push(name);
    }
    return body;
  }

  async start() {
    this.btnStart.disabled = true;
    setText(this.btnStart, 'Starting…');
    const answer = await act('POST', '/api/run', this.body());
    if (answer) this.ctx.showTab('generation');
    this.update(this.ctx.state());
  }
}
