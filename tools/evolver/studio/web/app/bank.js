// bank.js — the bank view: every variant of the bank file, per emotion, looping, with
// its figures and provenance; delete; download the file.
import { h, fmt, fmtDate } from './dom.js';
import { act, refreshView, withToken } from './api.js';

export class BankView {
  constructor(ctx) {
    this.ctx = ctx;
    this.root = document.getElementById('bank');
    this.cells = new Map();   // variant id → {el, cell, framesKey}
    this.download = h('a', { id: 'bank-download', href: withToken('/api/bank/file'), download: 'studio.mienbank' }, 'Download bank');
    this.info = h('p', { class: 'bank-path hint' });
    this.body = h('div', { class: 'bank-body' });
    this.root.append(h('h2', {}, 'Bank ', this.download), this.info, this.body);
    this.loadedVersion = -1;
    this.loading = false;
  }

  refresh(force = false) { return refreshView(this, '/api/bank', 'bank', force); }

  render(bank) {
    const state = this.ctx.state() || {};
    const fps = (bank.timing && bank.timing.fps) || 24;
    this.info.textContent = `${bank.path || ''}${bank.exists ? '' : ' (no bank file yet)'}`;
    this.download.hidden = !bank.exists;
    this.root.dataset.exists = bank.exists ? '1' : '0';
    const seen = new Set();
    const sections = [];
    const emotions = bank.emotions || {};
    for (const [emotion, variants] of Object.entries(emotions)) {
      if (!variants || !variants.length) continue;
      const items = variants.map((v) => {
        seen.add(v.id);
        let entry = this.cells.get(v.id);
        if (!entry) {
          const view = h('div', { class: 'view', title: 'click to pause or play' });
          const meta = h('div', { class: 'meta' });
          const del = h('button', { type: 'button', class: 'delete', title: 'remove from the bank' }, 'Delete');
          del.addEventListener('click', () => this.remove(v.id));
          const el = h('div', { class: 'variant', dataset: { id: v.id } }, h('div', { class: 'cell-head' }, h('span', { class: 'vid' }, v.id)), view, meta, del);
          entry = { el, view, meta, cell: this.ctx.viewer.add(view), framesKey: null };
          // a click pauses or plays this variant (where motion is reduced they start paused)
          const showPlaying = () => { el.dataset.playing = entry.cell.playing ? '1' : '0'; };
          view.addEventListener('click', () => { entry.cell.setPlaying(!entry.cell.playing); showPlaying(); });
          showPlaying();
          this.cells.set(v.id, entry);
        }
        const framesKey = `${v.id}|${state.rig}|${JSON.stringify(v.frames ? v.frames.length : 0)}`;
        if (framesKey !== entry.framesKey) {
          entry.framesKey = framesKey;
          entry.cell.setFrames(v.frames, { fps, targets: state.targets, token: framesKey });
        }
        const p = v.provenance || {};
        entry.el.dataset.manual = p.manual ? '1' : '0';
        entry.el.dataset.strategy = p.strategy || '';
        const has = (x) => x !== undefined && x !== null && x !== '';
        // A hand-made variant has no rating and no surrogate score (the bank stores 0
        // and -1 for them): it shows what it has. A surrogate score < 0 means none.
        const name = p.manual && p.parameters && typeof p.parameters === 'object' ? p.parameters.name : '';
        entry.meta.replaceChildren(
          h('div', { class: 'figures' },
            p.manual ? '' : `rating ${fmt(v.rating, 1)} · `,
            `natural intensity ${fmt(v.natural_intensity)}`,
            !p.manual && v.surrogate_score >= 0 ? ` · surrogate ${fmt(v.surrogate_score)}` : ''),
          h('div', { class: 'provenance' },
            p.manual
              ? [h('span', { class: 'manual' }, 'manual'), has(name) ? ` "${name}"` : '']
              : ['strategy ', h('span', { class: 'strategy' }, p.strategy || '–')],
            has(p.run_id) ? ` · run ${p.run_id}` : '',
            has(p.generation) && !p.manual ? ` · generation ${p.generation}` : '',
            has(p.rater) && !p.manual ? ` · rater ${p.rater}` : '',
            has(p.seed) && !p.manual ? ` · seed ${p.seed}` : '',
            ' · ', h('span', { class: 'date' }, fmtDate(p.created_unix))));
        return entry.el;
      });
      sections.push(h('section', { class: 'bank-emotion', dataset: { emotion } },
        h('h3', {}, `${emotion} (${variants.length})`), h('div', { class: 'variants' }, items)));
    }
    for (const [id, entry] of this.cells) {
      if (!seen.has(id)) { entry.cell.dispose(); entry.el.remove(); this.cells.delete(id); }
    }
    if (!sections.length) sections.push(h('p', { class: 'hint' }, 'The bank is empty: a run ended "Satisfied" or an exported manual animation puts variants here.'));
    this.body.replaceChildren(...sections);
  }

  async remove(id) {
    if (!confirm(`Delete ${id} from the bank?`)) return;
    const answer = await act('POST', '/api/bank/delete', { id });
    if (answer && answer.emotions) this.render(answer);
    else this.refresh(true);
  }
}
