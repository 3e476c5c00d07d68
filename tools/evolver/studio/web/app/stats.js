// stats.js — the stats view: every run of the project (with its strategy), per-run curves of the
// ratings and surrogate score on their own axes, per-emotion ROC curves of the surrogates.
import { h, fmt } from './dom.js';
import { refreshView } from './api.js';
import { dualPlot, rocPlot } from './svg.js';

export class StatsView {
  constructor(ctx) {
    this.ctx = ctx;
    this.root = document.getElementById('stats');
    this.body = h('div', { class: 'stats-body' }, h('p', { class: 'hint' }, 'loading…'));
    this.root.append(h('h2', {}, 'Stats'), this.body);
    this.loadedVersion = -1;
    this.loading = false;
  }

  // Called when the tab is shown and on every new state while it is shown.
  refresh(force = false) { return refreshView(this, '/api/stats', 'stats', force); }

  render(stats) {
    const runs = stats.runs || [];
    const surrogates = stats.surrogates || {};
    const rocs = Object.entries(surrogates).filter(([, sg]) => sg).map(([emotion, sg]) =>
      h('figure', { class: 'roc-figure', dataset: { emotion } },
        rocPlot({ roc: sg.roc || [], auc: sg.auc, tpr: sg.tpr, fpr: sg.fpr, title: emotion }),
        h('figcaption', {}, `${emotion}: AUC ${fmt(sg.auc, 3)} · TPR ${fmt(sg.tpr)} · FPR ${fmt(sg.fpr)}`,
          sg.samples !== undefined ? ` · ${sg.samples} samples` : '', sg.id !== undefined ? ` · surrogate ${sg.id}` : '')));
    const rows = runs.map((r) => {
      const hist = r.history || [];
      // ratings (1–10) on the left axis, the surrogate (0–genes: its score sums one
      // value in [0,1] per gene) on the right
      const surrMax = Number(r.genes) > 0 ? Number(r.genes)
        : Math.max(1, Math.ceil(Math.max(0, ...hist.map((g) => num(g.best_surrogate)).filter(Number.isFinite))));
      const plot = dualPlot({
        title: `${r.id} ${r.emotion} (${r.strategy || 'seed'})`,
        left: { label: 'rating (1–10)', min: 1, max: 10, series: [
          { label: 'best rating', cls: 'best-subj', values: hist.map((g) => [g.generation, rating(g.best_subjective)]) },
          { label: 'mean rating', cls: 'mean-subj', values: hist.map((g) => [g.generation, rating(g.mean_subjective)]) }] },
        right: { label: `surrogate (0–${surrMax})`, min: 0, max: surrMax, series: [
          { label: 'best surrogate', cls: 'best-surr', values: hist.map((g) => [g.generation, num(g.best_surrogate)]) },
          { label: 'mean surrogate', cls: 'mean-surr', values: hist.map((g) => [g.generation, num(g.mean_surrogate)]) }] },
        marks: hist.filter((g) => g.retrained).map((g) => g.generation),
      });
      return [
        h('tr', { class: 'run', dataset: { id: r.id } },
          h('td', {}, r.id), h('td', { class: 'strategy' }, r.strategy || 'seed'), h('td', {}, r.emotion),
          h('td', { class: 'population' }, r.population ?? '–'), h('td', {}, r.status),
          h('td', {}, r.converged ? 'yes' : 'no'), h('td', {}, r.satisfaction === null || r.satisfaction === undefined ? '–' : fmt(r.satisfaction)),
          h('td', {}, r.generations ?? '–'), h('td', {}, r.ratings ?? '–'), h('td', {}, r.rater ?? '–')),
        h('tr', { class: 'run-plot-row' }, h('td', { colspan: 10 }, hist.length ? plot : h('span', { class: 'hint' }, 'no generation stored yet'))),
      ];
    });
    this.body.replaceChildren(
      h('h3', {}, 'Surrogates'),
      rocs.length ? h('div', { class: 'rocs' }, rocs) : h('p', { class: 'hint' }, 'no surrogate yet'),
      h('h3', {}, 'Runs'),
      runs.length
        ? h('table', { class: 'runs' },
            h('thead', {}, h('tr', {}, ['run', 'strategy', 'emotion', 'population', 'status', 'converged', 'satisfaction', 'generations', 'ratings', 'rater'].map((t) => h('th', {}, t)))),
            h('tbody', {}, rows))
        : h('p', { class: 'hint' }, 'no runs yet'));
  }
}

function num(x) { return x === null || x === undefined ? NaN : Number(x); }
// a generation's rating figure; 0 means none was rated (no point)
function rating(x) { const v = num(x); return v >= 1 ? v : NaN; }
