// svg.js — small hand-written SVG charts: a line plot per run (ratings and surrogate on
// their own axes: dualPlot), a ROC curve per emotion.
const NS = 'http://www.w3.org/2000/svg';

function s(tag, attrs = {}, ...children) {
  const el = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) if (v !== undefined && v !== null) el.setAttribute(k, String(v));
  for (const c of children.flat()) if (c !== null && c !== undefined) el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return el;
}

const r2 = (x) => Math.round(x * 100) / 100;

// A chart frame: returns {svg, x(v), y(v), plot} with axes and ticks drawn.
function frame({ cls, width, height, xMin, xMax, yMin, yMax, xTicks, yTicks, xLabel, yLabel, title, extraBottom = 0 }) {
  const m = { l: 34, r: 8, t: title ? 18 : 8, b: 30 + extraBottom };
  const W = width - m.l - m.r;
  const H = height - m.t - m.b;
  const x = (v) => r2(m.l + (xMax === xMin ? W / 2 : ((v - xMin) / (xMax - xMin)) * W));
  const y = (v) => r2(m.t + H - (yMax === yMin ? H / 2 : ((v - yMin) / (yMax - yMin)) * H));
  const svg = s('svg', { class: cls, width, height, viewBox: `0 0 ${width} ${height}`, role: 'img' });
  if (title) svg.append(s('title', {}, title), s('text', { x: m.l, y: 12, class: 'chart-title' }, title));
  svg.append(s('rect', { x: m.l, y: m.t, width: W, height: H, class: 'plot-bg' }));
  for (const t of yTicks) {
    svg.append(s('line', { x1: m.l, x2: m.l + W, y1: y(t), y2: y(t), class: 'grid' }),
      s('text', { x: m.l - 4, y: y(t) + 3, class: 'tick', 'text-anchor': 'end' }, String(t)));
  }
  for (const t of xTicks) {
    svg.append(s('text', { x: x(t), y: m.t + H + 12, class: 'tick', 'text-anchor': 'middle' }, String(t)));
  }
  if (xLabel) svg.append(s('text', { x: m.l + W / 2, y: m.t + H + 26, class: 'axis-label', 'text-anchor': 'middle' }, xLabel));
  if (yLabel) svg.append(s('text', { x: 10, y: m.t + H / 2, class: 'axis-label', 'text-anchor': 'middle', transform: `rotate(-90 10 ${m.t + H / 2})` }, yLabel));
  return { svg, x, y };
}

function niceTicks(min, max, count) {
  if (max <= min) return [min];
  const step0 = (max - min) / count;
  const p = 10 ** Math.floor(Math.log10(step0));
  const step = [1, 2, 5, 10].map((k) => k * p).find((k) => k >= step0) || step0;
  const out = [];
  for (let v = Math.ceil(min / step) * step; v <= max + 1e-9; v += step) out.push(Math.round(v * 1e6) / 1e6);
  return out;
}

// Two scales on one x axis: `left` {label, min, max, series} on the left axis, `right`
// likewise on the right (e.g. ratings 1–10 and the surrogate 0–genes). Every value is a
// dot (a one-generation run shows its points), joined by a line where there are several.
// series: [{label, cls, values: [[x, y], ...]}]; marks: x values to flag (retrained).
export function dualPlot({ left, right, marks = [], width = 380, height = 180, xLabel = 'generation', title = '', cls = 'run-plot' }) {
  const all = [...left.series, ...right.series];
  const xs = all.flatMap((se) => se.values).filter(([, v]) => Number.isFinite(v)).map(([x]) => x);
  const xMin = xs.length ? Math.min(...xs) : 1;
  const xMax = xs.length ? Math.max(...xs) : 1;
  const legendRows = Math.ceil(all.length / 2);
  const m = { l: 34, r: 34, t: title ? 18 : 8, b: 30 + legendRows * 12 };
  const W = width - m.l - m.r, H = height - m.t - m.b;
  // one generation: the point in the middle; else a small pad so end dots are not cut
  const x = (v) => r2(m.l + (xMax === xMin ? W / 2 : 6 + ((v - xMin) / (xMax - xMin)) * (W - 12)));
  const yOf = (ax) => (v) => r2(m.t + H - ((v - ax.min) / (ax.max - ax.min || 1)) * H);
  const yl = yOf(left), yr = yOf(right);
  const svg = s('svg', { class: `${cls} dual`, width, height, viewBox: `0 0 ${width} ${height}`, role: 'img' });
  if (title) svg.append(s('title', {}, title), s('text', { x: m.l, y: 12, class: 'chart-title' }, title));
  svg.append(s('rect', { x: m.l, y: m.t, width: W, height: H, class: 'plot-bg' }));
  for (const t of niceTicks(left.min, left.max, 5)) {
    svg.append(s('line', { x1: m.l, x2: m.l + W, y1: yl(t), y2: yl(t), class: 'grid' }),
      s('text', { x: m.l - 4, y: yl(t) + 3, class: 'tick left', 'text-anchor': 'end' }, String(t)));
  }
  for (const t of niceTicks(right.min, right.max, 5)) {
    svg.append(s('text', { x: m.l + W + 4, y: yr(t) + 3, class: 'tick right', 'text-anchor': 'start' }, String(t)));
  }
  const xt = xMax === xMin ? [xMin] : niceTicks(xMin, xMax, 6).filter((t) => Number.isInteger(t));
  for (const t of xt) svg.append(s('text', { x: x(t), y: m.t + H + 12, class: 'tick', 'text-anchor': 'middle' }, String(t)));
  svg.append(s('text', { x: m.l + W / 2, y: m.t + H + 26, class: 'axis-label', 'text-anchor': 'middle' }, xLabel));
  svg.append(s('text', { x: 10, y: m.t + H / 2, class: 'axis-label left', 'text-anchor': 'middle', transform: `rotate(-90 10 ${m.t + H / 2})` }, left.label));
  svg.append(s('text', { x: width - 8, y: m.t + H / 2, class: 'axis-label right', 'text-anchor': 'middle', transform: `rotate(90 ${width - 8} ${m.t + H / 2})` }, right.label));
  for (const mk of marks) {
    svg.append(s('line', { x1: x(mk), x2: x(mk), y1: m.t, y2: m.t + H, class: 'mark' }, s('title', {}, `retrained at generation ${mk}`)));
  }
  let i = 0;
  for (const [ax, y] of [[left, yl], [right, yr]]) {
    for (const se of ax.series) {
      const v = se.values.filter(([, val]) => Number.isFinite(val));
      const k = i++;
      if (!v.length) continue;
      if (v.length > 1) {
        const d = v.map(([gx, gy], j) => `${j ? 'L' : 'M'}${x(gx)},${y(gy)}`).join(' ');
        svg.append(s('path', { d, class: `series s${k} ${se.cls || ''}`, fill: 'none' }, s('title', {}, se.label)));
      }
      for (const [gx, gy] of v) {
        svg.append(s('circle', { cx: x(gx), cy: y(gy), r: 2.5, class: `dot s${k} ${se.cls || ''}` },
          s('title', {}, `${se.label}, generation ${gx}: ${Math.round(gy * 100) / 100}`)));
      }
    }
  }
  const lg = s('g', { class: 'legend' });
  all.forEach((se, j) => {
    const lx = m.l + (j % 2) * ((width - m.l - 8) / 2);
    const ly = height - legendRows * 12 + Math.floor(j / 2) * 12 + 6;
    lg.append(s('line', { x1: lx, x2: lx + 14, y1: ly, y2: ly, class: `series s${j} ${se.cls || ''}` }),
      s('text', { x: lx + 18, y: ly + 3, class: 'legend-text' }, se.label));
  });
  svg.append(lg);
  return svg;
}

// roc: [{threshold, tpr, fpr}]; the curve from (0,0) to (1,1) with the diagonal.
export function rocPlot({ roc = [], auc, tpr, fpr, title = '', width = 230, height = 230 }) {
  const f = frame({ cls: 'roc', width, height, xMin: 0, xMax: 1, yMin: 0, yMax: 1, xTicks: [0, 0.5, 1], yTicks: [0, 0.5, 1], xLabel: 'false positive rate', yLabel: 'true positive rate', title });
  f.svg.append(s('line', { x1: f.x(0), y1: f.y(0), x2: f.x(1), y2: f.y(1), class: 'diagonal' }));
  const pts = roc.filter((p) => Number.isFinite(p.fpr) && Number.isFinite(p.tpr)).map((p) => [p.fpr, p.tpr]);
  pts.push([0, 0], [1, 1]);
  pts.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  const d = pts.map(([x, y], i) => `${i ? 'L' : 'M'}${f.x(x)},${f.y(y)}`).join(' ');
  f.svg.append(s('path', { d, class: 'series s0 roc-curve', fill: 'none' }));
  if (Number.isFinite(fpr) && Number.isFinite(tpr)) {
    f.svg.append(s('circle', { cx: f.x(fpr), cy: f.y(tpr), r: 3, class: 'operating' }, s('title', {}, `operating point: TPR ${tpr.toFixed(2)}, FPR ${fpr.toFixed(2)}`)));
  }
  if (Number.isFinite(auc)) f.svg.append(s('text', { x: f.x(0.97), y: f.y(0.06), class: 'auc', 'text-anchor': 'end' }, `AUC ${auc.toFixed(3)}`));
  return f.svg;
}
