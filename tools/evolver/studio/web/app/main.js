// main.js — the studio page: holds the latest state the server sent (nothing
// authoritative lives here), follows it with a long poll, and redraws every view from
// each answer. Page-local: which tab, the selected cell and key, the editor's draft.
import { Viewer } from './viewer.js';
import { token, request, get, showMessage, clearMessage, setStateHandler, withToken, deny, ApiError } from './api.js';
import { StartView } from './start.js';
import { GenerationView } from './generation.js';
import { BankView } from './bank.js';
import { StatsView } from './stats.js';
import { EditorView } from './editor.js';
import { StudyView } from './study.js';

const TABS = ['start', 'generation', 'bank', 'stats', 'editor', 'study'];

let state = null;
let tab = null;
let lastRunId = null;

const viewer = new Viewer(document.getElementById('gl'));
window.mienViewer = viewer;  // for debugging
viewer.onError = (text) => showMessage(text);

const ctx = {
  viewer,
  state: () => state,
  currentTab: () => tab,
  showTab,
};

const views = {
  start: new StartView(ctx),
  generation: new GenerationView(ctx),
  bank: new BankView(ctx),
  stats: new StatsView(ctx),
  editor: new EditorView(ctx),
  study: new StudyView(ctx),
};

document.querySelector('#message .close').addEventListener('click', clearMessage);
for (const id of TABS) {
  document.getElementById(`tab-${id}`).addEventListener('click', (e) => { e.currentTarget.blur(); showTab(id); });
}
window.addEventListener('hashchange', () => {
  const t = location.hash.slice(1);
  if (TABS.includes(t) && t !== tab) showTab(t);
});

function showTab(name) {
  if (!TABS.includes(name)) name = 'start';
  tab = name;
  for (const t of TABS) {
    const on = t === name;
    document.getElementById(t).hidden = !on;
    const btn = document.getElementById(`tab-${t}`);
    btn.classList.toggle('active', on);
    btn.setAttribute('aria-selected', on ? 'true' : 'false');
  }
  document.body.dataset.tab = name;
  if (location.hash !== `#${name}`) history.replaceState(null, '', `${location.pathname}${location.search}#${name}`);
  if (name === 'bank') views.bank.refresh(true);
  if (name === 'stats') views.stats.refresh(true);
  if (name === 'editor') views.editor.refreshList(true);
  if (name === 'study') views.study.refresh(true);
}

// Every state the server sends (POST answers and the long poll) comes here.
function applyState(s) {
  const prev = state;
  state = s;
  window.mienState = s;  // for debugging and tests
  document.body.dataset.version = String(s.version);
  const err = document.getElementById('server-error');
  err.hidden = !s.error;
  err.textContent = s.error ? `server: ${s.error}` : '';
  document.getElementById('status-line').title = s.error ? `server: ${s.error}` : '';
  if (s.rig && (viewer.rigKey !== rigKeyOf(s))) loadRig(s);
  for (const v of Object.values(views)) {
    try { v.update ? v.update(s, prev) : null; } catch (e) { console.error(e); }
  }
  const runId = s.run ? s.run.id : null;
  if (runId && runId !== lastRunId && tab === 'start') showTab('generation');
  lastRunId = runId;
  if (tab === 'bank') views.bank.refresh();
  if (tab === 'stats') views.stats.refresh();
  if (tab === 'editor') views.editor.refreshList();
}
setStateHandler((s) => { if (!state || s.version >= state.version || s.project !== state.project) applyState(s); });

function rigKeyOf(s) { return `${s.rig}`; }

async function loadRig(s) {
  const key = rigKeyOf(s);
  try {
    await viewer.loadRig(key, async () => {
      const res = await request('GET', withToken('/api/rig.glb'), undefined, { raw: true });
      return res.arrayBuffer();
    }, s.eyes || null);
  } catch (e) {
    if (!(e instanceof ApiError)) showMessage(`The rig could not be loaded: ${e.message || e}`);
  }
}

function setConn(kind, text) {
  const el = document.getElementById('conn');
  el.dataset.conn = kind;
  el.textContent = text;
}

// GET /api/state, then GET /api/state?since=V forever (the server waits ≤ 20 s).
async function follow() {
  let failures = 0;
  for (;;) {
    const since = state ? state.version : null;
    try {
      const s = await get(since === null ? '/api/state' : `/api/state?since=${since}`, { quiet: true });
      if (failures >= 3) clearMessage();
      failures = 0;
      setConn('ok', 'connected');
      if (s && typeof s.version === 'number' && !state) applyState(s);
      // (answers that are states went through the handler already)
    } catch (e) {
      if (e instanceof ApiError && (e.status === 401 || e.status === 403)) {
        setConn('denied', 'no access');
        return;  // the message says what to do; a wrong token stays wrong
      }
      failures++;
      setConn('lost', 'server not answering, retrying…');
      if (failures === 3) showMessage(e.message || 'The studio server does not answer.');
      await new Promise((r) => setTimeout(r, Math.min(5000, 500 * failures)));
    }
  }
}

if (viewer.error) showMessage(viewer.error);
const initial = location.hash.slice(1);
showTab(TABS.includes(initial) ? initial : 'start');
if (!token) {
  setConn('denied', 'no token');
  deny();
} else {
  (async () => {
    try {
      const s = await get('/api/state');
      if (!state) applyState(s);
      if (s.run && !TABS.includes(initial)) showTab('generation');
      else if (s.run && initial === 'start') showTab('generation');
      setConn('ok', 'connected');
    } catch (e) {
      if (e instanceof ApiError && (e.status === 401 || e.status === 403)) { setConn('denied', 'no access'); return; }
    }
    follow();
  })();
}
