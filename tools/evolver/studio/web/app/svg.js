// svg.js — small hand-written SVG charts: a line plot per run, a ROC curve per emotion.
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

// series: [{label, cls, values: [[x, y], ...]}]; marks: x values to flag (retrained).
export function linePlot({ series, marks = [], width = 360, height = 170, xLabel = 'generation', yLabel = '', title = '', cls = 'run-plot' }) {
  const pts = series.flatMap((se) => se.values).filter(([, v]) => Number.isFinite(v));
  const xs = pts.map(([x]) => x);
  const xMin = xs.length ? Math.min(...xs) : 1;
  const xMax = xs.length ? Math.max(...xs, xMin + 1) : 2;
  const yMax = Math.max(10, ...pts.map(([, v]) => Math.ceil(v)));
  const legendRows = Math.ceil(series.length / 2);
  const f = frame({ cls, width, height, xMin, xMax, yMin: 0, yMax, xTicks: niceTicks(xMin, xMax, 6).filter((t) => Number.isInteger(t)), yTicks: niceTicks(0, yMax, 5), xLabel, yLabel, title, extraBottom: legendRows * 12 });
  for (const mk of marks) {
    f.svg.append(s('line', { x1: f.x(mk), x2: f.x(mk), y1: f.y(0), y2: f.y(yMax), class: 'mark' }, s('title', {}, `retrained at generation ${mk}`)));
  }
  series.forEach((se, i) => {
    const v = se.values.filter(([, y]) => Number.isFinite(y));
    if (!v.length) return;
    const d = v.map(([x, y], j) => `${j ? 'L' : 'M'}${f.x(x)},${f.y(y)}`).join(' ');
    f.svg.append(s('path', { d, class: `series s${i} ${se.cls || ''}`, fill: 'none' }, s('title', {}, se.label)));
    if (v.length === 1) f.svg.append(s('circle', { cx: f.x(v[0][0]), cy: f.y(v[0][1]), r: 2.5, class: `dot s${i}` }));
  });
  // legend, two entries a row under the x axis
  const lg = s('g', { class: 'legend' });
  series.forEach((se, i) => {
    const lx = 34 + (i % 2) * ((width - 40) / 2);
    const ly = height - legendRows * 12 + Math.floor(i / 2) * 12 + 6;
    lg.append(s('line', { x1: lx, x2: lx + 14, y1: ly, y2: ly, class: `series s${i} ${se.cls || ''}` }),
      s('text', { x: lx + 18, y: ly + 3, class: 'legend-text' }, se.label));
  });
  f.svg.append(lg);
  return f.svg;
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
