// study.js — the Study tab: the dissertation's participant evaluation (docs/evaluation.md)
// run inside the studio. The designer composes a study from the bank (evolved variants
// and the Manual editor's exported animations), adds participants and sends each one
// their own link (/take/<key>/, a blind page that needs no token), follows their
// progress, and reads the results beside the dissertation's figures.
import { h, fmt, setText } from './dom.js';
import { get, act, withToken, showNotice, showMessage } from './api.js';

export const EMOTIONS = ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise'];
const SOURCES = ['evolved', 'manual'];
// The dissertation calls the evolved animations "IGA" (its JSON keys).
const DISSERTATION_KEY = { evolved: 'iga', manual: 'manual' };
const POLL_MS = 5000;  // progress of the participants while the tab is shown

// The compose form's numbers: [key, label, default, title]. The defaults are the
// dissertation's design: 24 rated (2 per emotion and source) + 12 pairs (2 per emotion).
const NUMBERS = [
  ['rated', 'rated per emotion and source', 2, 'animations each participant rates, per emotion and source'],
  ['pairs', 'pairs per emotion', 2, 'evolved-vs-manual pairs per emotion'],
  ['participants', 'planned participants', 8, 'each one gets their own presentation order'],
  ['seed', 'seed', 1, 'the draw and every order are reproducible from it'],
];

export class StudyView {
  constructor(ctx) {
    this.ctx = ctx;
    this.root = document.getElementById('study');
    this.studies = new Map();   // id → {el, head, tbody, label}
    this.selected = null;       // the study whose results are shown
    this.loading = false;
    this.loadedVersion = -1;
    this.reportSeq = 0;
    this.reportKey = null;     // the selected study and its answer counts, as last loaded
    this.timer = null;
    this.bank = null;
    this.build();
  }

  build() {
    this.inputs = {};
    const fields = NUMBERS.map(([key, label, value, title]) => {
      const input = h('input', { type: 'number', id: `study-${key}`, name: key, min: key === 'participants' ? 1 : 0, step: 1, value, title });
      input.addEventListener('input', () => this.showNeeds());
      this.inputs[key] = input;
      return h('label', { class: 'field', for: `study-${key}` }, h('span', {}, label), input);
    });
    this.name = h('input', { type: 'text', id: 'study-name', name: 'name', placeholder: 'name (optional)' });
    this.training = h('input', { type: 'checkbox', id: 'study-training', name: 'training' });
    this.btnCreate = h('button', { type: 'submit', id: 'study-create', class: 'primary' }, 'Compose study');
    this.design = h('p', { id: 'study-design', class: 'hint' });
    this.bankBox = h('div', { id: 'study-bank', class: 'study-bank' });
    const form = h('form', { id: 'study-compose', class: 'study-compose' },
      h('div', { class: 'row' }, h('label', { class: 'field', for: 'study-name' }, h('span', {}, 'name'), this.name), fields),
      h('label', { class: 'check' }, this.training, ' answers may train the surrogate',
        h('span', { class: 'hint' }, ' (a credible right identification is a positive, a wrong one a negative)')),
      this.design,
      h('div', { class: 'row actions' }, this.btnCreate));
    form.addEventListener('submit', (e) => { e.preventDefault(); this.create(); });
    this.list = h('div', { id: 'study-list' });
    this.results = h('div', { id: 'study-results', class: 'study-results' });
    this.btnRefresh = h('button', { type: 'button', id: 'study-refresh', title: 'load the studies and answers again' }, 'Refresh');
    this.btnRefresh.addEventListener('click', () => { this.reportKey = null; this.refresh(true); });
    this.root.append(
      h('h2', {}, 'Study ', this.btnRefresh),
      h('p', { class: 'hint study-intro' },
        'The dissertation\'s participant evaluation: each participant rates animations one at a time without knowing ' +
        'whether they were evolved or made by hand, then picks the better one of evolved-vs-manual pairs. ' +
        'See docs/evaluation.md.'),
      h('div', { class: 'study-top' },
        h('section', { class: 'study-new' }, h('h3', {}, 'New study'), form),
        h('section', { class: 'study-bank-box' }, h('h3', {}, 'In the bank'), this.bankBox)),
      h('h3', {}, 'Studies'), this.list,
      this.results);
    this.showNeeds();
  }

  // Called on every new state; loads again only when the studio's version moved.
  update() {
    if (this.ctx.currentTab() === 'study') this.refresh();
  }

  // Called when the tab is shown (forced) and on new states while it is shown. While the
  // tab is shown it also reloads every few seconds: participants' answers arrive from
  // other browsers.
  async refresh(force = false) {
    const s = this.ctx.state();
    const v = s ? s.version : 0;
    this.schedule();
    if (this.loading || (!force && v === this.loadedVersion)) return;
    this.loading = true;
    try {
      const answer = await get('/api/studies', { quiet: !force });
      this.loadedVersion = v;
      this.render(answer);
    } catch { /* shown in #message when forced */ } finally { this.loading = false; }
  }

  schedule() {
    clearTimeout(this.timer);
    if (this.ctx.currentTab() !== 'study') return;
    this.timer = setTimeout(() => { if (this.ctx.currentTab() === 'study') this.refresh(true); }, POLL_MS);
  }

  render(answer) {
    this.bank = answer.bank || null;
    this.renderBank();
    this.showNeeds();
    const studies = answer.studies || [];
    this.renderList(studies);
    if (this.selected !== null && !studies.some((st) => String(st.id) === String(this.selected))) this.selected = null;
    if (this.selected === null && studies.length) this.selected = studies[studies.length - 1].id;
    this.root.dataset.studies = String(studies.length);
    const shown = studies.find((st) => String(st.id) === String(this.selected));
    if (!shown) { this.reportKey = null; this.results.replaceChildren(); return; }
    // the report again only when the selected study's answers changed
    const key = `${shown.id}|${shown.ratings}|${shown.preferences}|${(shown.participants || []).length}`;
    if (key !== this.reportKey) { this.reportKey = key; this.loadReport(shown.id); }
  }

  // The bank's variants per emotion and source: what a study can be drawn from.
  renderBank() {
    const b = this.bank || {};
    const count = (src, e) => Number((b[src] || {})[e] || 0);
    this.bankBox.replaceChildren(
      h('table', { class: 'study-counts' },
        h('thead', {}, h('tr', {}, h('th', {}, 'emotion'), SOURCES.map((src) => h('th', {}, src)))),
        h('tbody', {}, EMOTIONS.map((e) => h('tr', { dataset: { emotion: e } }, h('td', {}, e),
          SOURCES.map((src) => h('td', { class: 'count', dataset: { emotion: e, source: src } }, String(count(src, e)))))))),
      h('p', { class: 'hint' }, 'Evolved: the variants runs added to the bank. Manual: the animations made in the ',
        h('a', { href: '#editor' }, 'Manual editor'), ' and put into the bank with its "Export to bank" button.'),
      h('p', { class: 'hint bank-file' }, b.path ? `bank file: ${b.path}` : ''));
  }

  numbers() {
    const out = {};
    for (const [key, , def] of NUMBERS) {
      const n = Number(this.inputs[key].value);
      out[key] = Number.isFinite(n) && this.inputs[key].value !== '' ? Math.round(n) : def;
    }
    return out;
  }

  // What the form asks for, and the bank's cells that are too short for it.
  showNeeds() {
    const n = this.numbers();
    const need = Math.max(n.rated, n.pairs);
    setText(this.design, `${n.rated * 2 * EMOTIONS.length} rated (${n.rated} per emotion and source) + ` +
      `${n.pairs * EMOTIONS.length} pairs (${n.pairs} per emotion) for each of ${n.participants} participants; ` +
      `needs ${need} distinct variants per emotion and source.`);
    for (const td of this.bankBox.querySelectorAll('td.count')) {
      td.classList.toggle('short', Number(td.textContent) < need);
    }
  }

  async create() {
    const n = this.numbers();
    const body = { rated: n.rated, pairs: n.pairs, participants: n.participants, seed: n.seed, training: this.training.checked };
    if (this.name.value.trim()) body.name = this.name.value.trim();
    this.btnCreate.disabled = true;
    try {
      const answer = await act('POST', '/api/study', body);
      if (answer && answer.study) {
        this.selected = answer.study.id;
        showNotice(`Composed study ${answer.study.id}: add its participants below.`);
        await this.refresh(true);
      }
    } finally { this.btnCreate.disabled = false; }
  }

  renderList(studies) {
    const seen = new Set();
    for (const st of studies) {
      const id = String(st.id);
      seen.add(id);
      let entry = this.studies.get(id);
      if (!entry) entry = this.makeStudy(id);
      this.fillStudy(entry, st);
    }
    for (const [id, entry] of this.studies) {
      if (!seen.has(id)) { entry.el.remove(); this.studies.delete(id); }
    }
    const els = studies.map((st) => this.studies.get(String(st.id)).el);
    const same = els.length === this.list.children.length && els.every((el, i) => this.list.children[i] === el);
    if (!same) this.list.replaceChildren(...els);
    if (!studies.length) this.list.replaceChildren(h('p', { class: 'hint empty' }, 'No study yet: compose one above.'));
  }

  // One study's box; the "Add participant" input survives the redraws.
  makeStudy(id) {
    const head = h('div', { class: 'study-head' });
    const tbody = h('tbody', {});
    const label = h('input', { type: 'text', class: 'participant-label', placeholder: 'label (optional)', 'aria-label': 'participant label' });
    const add = h('button', { type: 'submit', class: 'add-participant' }, 'Add participant');
    const addForm = h('form', { class: 'row add-row' }, label, add);
    addForm.addEventListener('submit', (e) => { e.preventDefault(); this.addParticipant(id, label); });
    const results = h('button', { type: 'button', class: 'show-results' }, 'Results');
    results.addEventListener('click', () => { this.selected = id; this.markSelected(); this.reportKey = null; this.loadReport(id); });
    const el = h('div', { class: 'study', dataset: { study: id } },
      h('div', { class: 'row' }, head, results),
      h('table', { class: 'participants' },
        h('thead', {}, h('tr', {}, ['participant', 'link', '', 'rated', 'pairs'].map((t) => h('th', {}, t)))),
        tbody),
      addForm);
    const entry = { el, head, tbody, label };
    this.studies.set(id, entry);
    return entry;
  }

  fillStudy(entry, st) {
    const parts = st.participants || [];
    entry.el.dataset.ratings = String(st.ratings ?? 0);
    entry.el.dataset.preferences = String(st.preferences ?? 0);
    entry.head.replaceChildren(
      h('span', { class: 'study-name' }, st.name || `study ${st.id}`),
      h('span', { class: 'hint' }, ` · id ${st.id} · ${st.rated} rated + ${st.pairs} pairs each · ` +
        `${parts.length} of ${st.planned} planned participants · seed ${st.seed} · ` +
        `${st.training ? 'answers train the surrogate' : 'answers do not train the surrogate'} · ` +
        `${st.ratings ?? 0} ratings, ${st.preferences ?? 0} preferences stored`));
    this.markSelected();
    const key = JSON.stringify(parts);
    if (key === entry.partsKey) return;   // keeps a link's selection through the polls
    entry.partsKey = key;
    entry.tbody.replaceChildren(...parts.map((p) => this.participantRow(p)));
    if (!parts.length) entry.tbody.append(h('tr', {}, h('td', { colspan: 5, class: 'hint' }, 'no participant yet')));
  }

  participantRow(p) {
    const url = new URL(p.link, location.origin).href;
    const link = h('input', { type: 'text', class: 'link', readonly: true, value: url, 'aria-label': `link of ${p.label}`, onfocus: (e) => e.target.select() });
    const copy = h('button', { type: 'button', class: 'copy', title: 'copy the link' }, 'Copy');
    copy.addEventListener('click', () => copyText(url, link, p.label));
    const done = p.rated_done >= p.rated_total && p.pairs_done >= p.pairs_total;
    return h('tr', { class: `participant${done ? ' done' : ''}`, dataset: { participant: p.label, index: p.index } },
      h('td', { class: 'label' }, p.label),
      h('td', {}, link),
      h('td', {}, copy, ' ', h('a', { href: url, target: '_blank', rel: 'noopener', class: 'open' }, 'open')),
      h('td', { class: 'rated-progress' }, `${p.rated_done}/${p.rated_total}`),
      h('td', { class: 'pairs-progress' }, `${p.pairs_done}/${p.pairs_total}`));
  }

  markSelected() {
    for (const [id, entry] of this.studies) entry.el.classList.toggle('selected', String(this.selected) === id);
  }

  async addParticipant(id, input) {
    const body = { study: Number.isNaN(Number(id)) ? id : Number(id) };
    if (input.value.trim()) body.label = input.value.trim();
    const answer = await act('POST', '/api/study/participant', body);
    if (answer && answer.participant) {
      input.value = '';
      showNotice(`Added ${answer.participant.label}: send them their link.`);
      if (answer.study) this.fillStudy(this.studies.get(String(answer.study.id)) || this.makeStudy(String(answer.study.id)), answer.study);
      this.refresh(true);
    }
  }

  async loadReport(id) {
    const seq = ++this.reportSeq;
    let report;
    try {
      report = await get(`/api/study/report?study=${encodeURIComponent(id)}`, { quiet: true });
    } catch (e) {
      if (seq === this.reportSeq) this.results.replaceChildren(h('p', { class: 'hint' }, `No results: ${e.message || e}`));
      return;
    }
    if (seq !== this.reportSeq) return;   // a newer one is on its way
    this.renderReport(id, report);
  }

  renderReport(id, r) {
    const st = r.study || {};
    const diss = r.dissertation || {};
    const rows = r.rows || [];
    const row = (emotion, source) => rows.find((x) => x.emotion === emotion && x.source === source);
    const order = [...EMOTIONS, 'all'];
    const rules = r.intervals || {};
    const bounds = rules.scale_bounds || [1, 7];
    const download = h('a', { id: 'study-answers-csv', href: withToken(`/api/study/answers.csv?study=${encodeURIComponent(id)}`), download: st.answers_file || `mien-study-${id}-answers.csv` }, 'Download answers (CSV)');
    this.results.dataset.study = String(id);
    this.results.dataset.participants = String(r.participants ?? 0);
    this.results.replaceChildren(
      h('h3', {}, `Results of ${st.name || `study ${id}`} `, download),
      h('p', { class: 'hint' }, `${plural(r.participants ?? 0, 'participant')} answered · ${plural(st.ratings ?? 0, 'rating')}, ${plural(st.preferences ?? 0, 'preference')}. ` +
        'Beside each figure, the dissertation\'s (its "IGA" is evolved here), from 8 participants: ' +
        `${diss.presented ?? 16} presented per emotion and source, ${diss.presented_all ?? 96} in all.`),
      h('div', { class: 'study-blocks' },
        block('Identification', identificationTable(order, row, diss)),
        block('Preference: pairs in which the evolved animation was chosen', preferenceTable(order, r.preference || [], diss)),
        block('Confusion (answers per choice)', confusionTable(order, row, r.choices || [])),
        block(`Reaction time (s): mean [95% t-interval, a normal approximation] · ${intervalRules(r.intervals, `lower end clipped at ${rules.reaction_low ?? 0}`)}`, reactionTable(order, row)),
        block(`Scales (${bounds[0]}–${bounds[1]}): mean [95% t-interval] · the dissertation's mean · ${intervalRules(r.intervals, `clipped to ${bounds[0]}–${bounds[1]}`)}`, scalesTable(order, row, r.scales || [], diss))));
  }
}

function plural(n, word) { return `${n} ${word}${n === 1 ? '' : 's'}`; }

function block(title, content) { return h('section', { class: 'study-block' }, h('h4', {}, title), content); }

function pct(x) { return x === null || x === undefined || Number.isNaN(Number(x)) ? '–' : `${Math.round(Number(x) * 100)}%`; }

// A mean with its interval as the server made it (evaluation_stats.hpp): none below
// min_n ("n too small"), marked * where the t-interval was clipped to the measure's bounds.
function interval(c) {
  if (!c || !c.n) return '–';
  if (!c.interval || c.low === null || c.low === undefined || c.high === null || c.high === undefined)
    return `${fmt(c.mean)} (n ${c.n}: too small)`;
  return `${fmt(c.mean)} [${fmt(c.low)}, ${fmt(c.high)}]${c.clipped ? '*' : ''} (n ${c.n})`;
}

function intervalRules(rules, clip) {
  const minN = rules && rules.min_n ? rules.min_n : 3;
  return `* ${clip}; no interval for n < ${minN}`;
}

// The dissertation's figure for a cell: its sums are out of `presented` per emotion
// (`presented_all` for all), printed here as a mean or a share.
function presentedOf(diss, emotion) { return emotion === 'all' ? diss.presented_all : diss.presented; }
function dissSum(diss, source, measure, emotion) {
  const t = diss[DISSERTATION_KEY[source]];
  const v = t && t[measure] ? t[measure][emotion] : undefined;
  return v === undefined || v === null ? null : Number(v);
}

function table(cls, headers, body) {
  return h('table', { class: `study-table ${cls}` }, h('thead', {}, h('tr', {}, headers.map((t) => h('th', {}, t)))), h('tbody', {}, body));
}

function identificationTable(order, row, diss) {
  return table('identification', ['emotion', 'evolved', 'dissertation (IGA)', 'manual', 'dissertation (manual)'],
    order.map((e) => h('tr', { dataset: { emotion: e } }, h('td', {}, e), SOURCES.map((src) => {
      const x = row(e, src);
      const sum = dissSum(diss, src, 'identification', e);
      const of = presentedOf(diss, e);
      return [
        h('td', { class: 'identified', dataset: { emotion: e, source: src, identified: x ? x.identified : 0, presented: x ? x.presented : 0 } },
          x ? `${x.identified}/${x.presented} (${pct(x.rate)})` : '–'),
        h('td', { class: 'dissertation', dataset: { emotion: e, source: src } }, sum === null ? '–' : `${sum}/${of} (${pct(sum / of)})`),
      ];
    }))));
}

function confusionTable(order, row, choices) {
  const body = [];
  for (const e of order) {
    for (const src of SOURCES) {
      const x = row(e, src);
      const counts = x && x.confusion ? x.confusion : choices.map(() => 0);
      body.push(h('tr', { dataset: { emotion: e, source: src } }, h('td', {}, e), h('td', {}, src),
        choices.map((c, i) => {
          const intended = c.toLowerCase() === e;
          return h('td', { class: `count${intended ? ' intended' : ''}${counts[i] ? '' : ' zero'}`, dataset: { choice: c } }, String(counts[i] ?? 0));
        })));
    }
  }
  return table('confusion', ['emotion', 'source', ...choices], body);
}

function scalesTable(order, row, scales, diss) {
  const body = [];
  for (const e of order) {
    for (const src of SOURCES) {
      const x = row(e, src);
      const of = presentedOf(diss, e);
      body.push(h('tr', { dataset: { emotion: e, source: src } }, h('td', {}, e), h('td', {}, src),
        scales.map((s) => {
          const sum = dissSum(diss, src, s, e);
          return h('td', { class: 'scale', dataset: { scale: s } },
            h('span', { class: 'mean' }, interval(x && x.scales ? x.scales[s] : null)),
            h('span', { class: 'dissertation' }, sum === null ? '' : ` · diss. ${fmt(sum / of)}`));
        })));
    }
  }
  return table('scales', ['emotion', 'source', ...scales], body);
}

function reactionTable(order, row) {
  return table('reaction', ['emotion', 'evolved', 'manual'],
    order.map((e) => h('tr', { dataset: { emotion: e } }, h('td', {}, e),
      SOURCES.map((src) => { const x = row(e, src); return h('td', { dataset: { source: src } }, interval(x ? x.reaction : null)); }))));
}

function preferenceTable(order, prefs, diss) {
  const p = (diss && diss.preference) || {};
  return table('preference', ['emotion', 'shown', 'evolved chosen', 'share', 'p (two-sided binomial)', 'dissertation (IGA preferred)'],
    order.map((e) => {
      const x = prefs.find((y) => y.emotion === e);
      const d = p[e];
      const of = presentedOf(diss, e);
      return h('tr', { dataset: { emotion: e, shown: x ? x.shown : 0, chosen: x ? x.evolved_chosen : 0 } }, h('td', {}, e),
        h('td', { class: 'shown' }, x ? String(x.shown) : '0'),
        h('td', { class: 'chosen' }, x ? String(x.evolved_chosen) : '0'),
        h('td', { class: 'share' }, x && x.shown ? pct(x.share) : '–'),
        h('td', { class: 'p' }, x && x.shown ? fmt(x.p, 3) : '–'),
        h('td', { class: 'dissertation' }, d ? `${d.iga}/${of} (${pct(d.iga / of)})` : '–'));
    }));
}

// Copies a participant's link: the Clipboard API where the page may use it, else the
// selected text of the link's field.
async function copyText(text, input, label) {
  try {
    await navigator.clipboard.writeText(text);
    showNotice(`Copied the link of ${label}.`);
    return;
  } catch { /* no permission: fall back to the selection */ }
  input.focus();
  input.select();
  if (document.execCommand && document.execCommand('copy')) showNotice(`Copied the link of ${label}.`);
  else showMessage(`The browser did not let the page copy: the link of ${label} is selected, copy it with Ctrl+C.`);
}
