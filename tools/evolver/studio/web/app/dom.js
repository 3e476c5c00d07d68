// dom.js — tiny DOM helpers shared by the views.

// h('div', {class: 'x', onclick: f, dataset: {id: 1}}, child, 'text', [more])
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') el.className = v;
    else if (k === 'dataset') Object.assign(el.dataset, v);
    else if (k === 'style' && typeof v === 'object') Object.assign(el.style, v);
    else if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
    else if (k === 'value') el.value = v;
    else if (k === 'checked') el.checked = !!v;
    else if (v === true) el.setAttribute(k, '');
    else el.setAttribute(k, String(v));
  }
  append(el, children);
  return el;
}

function append(el, children) {
  for (const c of children) {
    if (c === undefined || c === null || c === false) continue;
    if (Array.isArray(c)) append(el, c);
    else el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

// Sets text only when it differs (keeps the DOM quiet during frequent redraws).
export function setText(el, text) {
  const t = String(text);
  if (el.textContent !== t) el.textContent = t;
}

export function setAttr(el, name, value) {
  const v = String(value);
  if (el.getAttribute(name) !== v) el.setAttribute(name, v);
}

export function fmt(x, digits = 2) {
  if (x === null || x === undefined || Number.isNaN(Number(x))) return '–';
  return Number(x).toFixed(digits);
}

export function fmtDate(unix) {
  if (!unix) return '–';
  const d = new Date(Number(unix) * 1000);
  if (Number.isNaN(d.getTime())) return '–';
  return d.toISOString().replace('T', ' ').slice(0, 16);
}

// Fills a <select> with options (strings or {value,label}) keeping the current choice if still offered.
export function fillSelect(sel, options, preferred) {
  const values = options.map((o) => (typeof o === 'string' ? o : o.value));
  const keep = preferred !== undefined && values.includes(preferred) ? preferred
    : values.includes(sel.value) ? sel.value : values[0];
  const same = sel.options.length === values.length &&
    values.every((v, i) => sel.options[i].value === v);
  if (!same) {
    sel.replaceChildren(...options.map((o) => {
      const value = typeof o === 'string' ? o : o.value;
      const label = typeof o === 'string' ? o : o.label;
      return h('option', { value }, label);
    }));
  }
  if (keep !== undefined && sel.value !== keep) sel.value = keep;
}

// True when a keyboard event goes to something the user types into.
export function isTyping(target) {
  if (!target || !(target instanceof Element)) return false;
  if (target.isContentEditable) return true;
  const tag = target.tagName;
  if (tag === 'TEXTAREA' || tag === 'SELECT') return true;
  if (tag === 'INPUT') {
    const type = (target.getAttribute('type') || 'text').toLowerCase();
    return !['checkbox', 'radio', 'button', 'submit', 'reset'].includes(type);
  }
  return false;
}

// A control as FACS names it: [code, name] children for h() — "AU12" + "lip corner
// puller"; a composite "Happiness" + "composite". `names` is state.facs_names (the
// server's table, mien::facs::kDefaultControls); a control it lacks shows its code only.
export function controlLabel(code, names) {
  let name = names && names[code] ? String(names[code]) : '';
  if (name.toLowerCase().startsWith(`${String(code).toLowerCase()} `)) name = name.slice(String(code).length + 1);
  return name
    ? [h('span', { class: 'code' }, code), ' ', h('span', { class: 'facs' }, name)]
    : [h('span', { class: 'code' }, code)];
}

// The same as one line of text: "AU12 lip corner puller".
export function controlText(code, names) {
  return controlLabel(code, names).map((n) => (typeof n === 'string' ? n : n.textContent)).join('');
}
