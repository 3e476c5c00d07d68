// api.js — every call to the studio server goes through here: the session token
// (from this page's own URL, ?token=T) travels as the X-Mien-Token header, a non-2xx
// answer shows its `error` text in #message, and an answer that is a state is handed
// to onState so the page redraws from it. A refused token (401/403) says so once and
// disables the page's forms (deny).

export class ApiError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

export const token = new URLSearchParams(location.search).get('token') || '';

export const TOKEN_HELP =
  'The session token is missing or wrong: open the address that "mien-evolver studio" ' +
  'printed (http://127.0.0.1:PORT/?token=…).';

// A page whose token worked and is now refused: the server was restarted, and every
// start makes a new token.
export const RESTARTED_HELP =
  'The studio was restarted and has a new session token, so this tab\'s address no longer works: ' +
  'open the new address "mien-evolver studio" printed when it started (http://127.0.0.1:PORT/?token=…).';

let accepted = false;  // an answer with this page's token came back (the token worked)
let denied = false;

// The token is refused: says why once, and disables every form of the page (nothing it
// sends could be accepted); a page that never had a state (so its forms are empty) shows
// none. Idempotent.
export function deny(text = accepted ? RESTARTED_HELP : TOKEN_HELP) {
  if (!denied) showMessage(text);
  denied = true;
  document.body.dataset.denied = '1';
  const main = document.querySelector('main');
  if (main) {
    main.inert = true;
    if (!accepted) main.hidden = true;
    for (const el of main.querySelectorAll('button, input, select, textarea')) el.disabled = true;
  }
}
export const isDenied = () => denied;

let messageTimer = null;

// Error messages (role="alert", #message) stay until dismissed or replaced.
export function showMessage(text) {
  const box = document.getElementById('message');
  box.querySelector('.text').textContent = text;
  box.hidden = false;
  box.dataset.shown = String(Date.now());
}

export function clearMessage() {
  const box = document.getElementById('message');
  box.hidden = true;
  box.querySelector('.text').textContent = '';
}

// Short confirmations (#notice, role="status") fade by themselves.
export function showNotice(text) {
  const box = document.getElementById('notice');
  box.textContent = text;
  box.hidden = false;
  clearTimeout(messageTimer);
  messageTimer = setTimeout(() => { box.hidden = true; }, 6000);
}

export function isState(x) {
  return x && typeof x === 'object' && typeof x.version === 'number' && Array.isArray(x.controls);
}

export function withToken(path) {
  return path + (path.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token);
}

let onState = () => {};
export function setStateHandler(fn) { onState = fn; }

// request('POST', '/api/rate', {id, rating}) → parsed JSON answer; throws ApiError.
// opts.quiet: do not show the error; opts.raw: return the Response (for binary bodies);
// opts.signal: AbortSignal.
export async function request(method, path, body, opts = {}) {
  const headers = { 'X-Mien-Token': token };
  const init = { method, headers, signal: opts.signal, cache: 'no-store' };
  if (body !== undefined) {
    headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    if (e.name === 'AbortError') throw e;
    const err = new ApiError(0, `The studio server does not answer (${method} ${path}).`);
    if (!opts.quiet) showMessage(err.message);
    throw err;
  }
  if (!res.ok) {
    let text = '';
    try {
      const raw = await res.text();
      try {
        const j = JSON.parse(raw);
        text = j && j.error ? String(j.error) : raw;
      } catch { text = raw; }
    } catch { /* body unreadable */ }
    if (res.status === 401 || res.status === 403) {
      const help = accepted ? RESTARTED_HELP : TOKEN_HELP;
      deny(help);
      throw new ApiError(res.status, help);
    }
    if (!text) text = `${res.status} ${res.statusText}`;
    const err = new ApiError(res.status, text);
    if (!opts.quiet) showMessage(text);
    throw err;
  }
  accepted = true;
  if (opts.raw) return res;
  const ct = res.headers.get('Content-Type') || '';
  const answer = ct.includes('json') ? await res.json() : await res.text();
  if (isState(answer)) onState(answer, { fromPost: method !== 'GET' });
  else if (answer && isState(answer.state)) onState(answer.state, { fromPost: method !== 'GET' });
  return answer;
}

export const get = (path, opts) => request('GET', path, undefined, opts);
export const post = (path, body = {}, opts) => request('POST', path, body, opts);

// A user action: clears an old error first, and never throws (the error is shown).
export async function act(method, path, body) {
  try {
    const answer = await request(method, path, body);
    clearMessage();
    return answer;
  } catch (e) {
    if (!(e instanceof ApiError)) {
      showMessage(String(e && e.message ? e.message : e));
      console.error(e);
    }
    return null;
  }
}

// Loads `path` into view.render(answer) when the studio's state version has moved since
// the view's last load (or when forced), one request at a time; loads once more if the
// state moved on meanwhile and the view's tab is still shown. `view` has ctx, loading
// and loadedVersion.
export async function refreshView(view, path, tab, force = false) {
  const s = view.ctx.state();
  const v = s ? s.version : 0;
  if (view.loading || (!force && v === view.loadedVersion)) return;
  view.loading = true;
  try {
    const answer = await get(path);
    view.loadedVersion = v;
    view.render(answer);
  } catch { /* shown in #message */ } finally { view.loading = false; }
  const now = view.ctx.state();
  if (now && now.version !== view.loadedVersion && view.ctx.currentTab() === tab) refreshView(view, path, tab);
}
