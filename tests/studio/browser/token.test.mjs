// The session token: every /api/ call without it or with a wrong one is refused (403)
// and changes nothing; static files need none; the page opened without ?token (or with
// a wrong one) says so in #message.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, stopStudio, launchBrowser, api, getState, startRunApi, TEST_TIMEOUT_MS } from './harness.mjs';

function assert403(r, what) {
  assert.equal(r.status, 403, `${what}: ${r.status} ${r.text.slice(0, 200)}`);
  assert.ok(r.json && typeof r.json.error === 'string' && r.json.error.length > 0, `${what}: a JSON error message (${r.text.slice(0, 200)})`);
}

test('token: 403 without or with a wrong token, nothing changes; the page says so', { timeout: TEST_TIMEOUT_MS }, async (t) => {
  const studio = await startStudio();
  t.after(() => studio.stop());
  const started = await startRunApi(studio);
  const id = started.run.candidates[0].id;
  const before = await getState(studio);

  assert403(await api(studio, 'GET', '/api/state', { token: null }), 'GET /api/state without a token');
  assert403(await api(studio, 'GET', '/api/state', { token: 'wrong' }), 'GET /api/state with a wrong token header');
  assert403(await api(studio, 'GET', '/api/state?token=wrong', { token: null }), 'GET /api/state with a wrong token parameter');
  assert403(await api(studio, 'GET', `/api/state?token=${studio.token}x`, { token: null }), 'GET /api/state with the token plus a character');
  assert403(await api(studio, 'GET', '/api/state', { token: studio.token.slice(0, -1) }), 'GET /api/state with a truncated token');
  assert403(await api(studio, 'POST', '/api/rate', { token: 'wrong', body: { id, rating: 7 } }), 'POST /api/rate with a wrong token');
  assert403(await api(studio, 'POST', '/api/rate', { token: null, body: { id, rating: 7 } }), 'POST /api/rate without a token');
  assert403(await api(studio, 'POST', '/api/abort', { token: 'wrong', body: {} }), 'POST /api/abort with a wrong token');
  assert403(await api(studio, 'GET', '/api/bank/file', { token: null }), 'GET /api/bank/file without a token');
  assert403(await api(studio, 'GET', '/api/rig.glb', { token: 'wrong' }), 'GET /api/rig.glb with a wrong token');

  const after = await getState(studio);
  assert.equal(after.version, before.version, 'the state version did not move');
  assert.ok(after.run, 'the run is still active');
  assert.equal(after.run.candidates[0].id, id);
  assert.equal(after.run.candidates[0].rating, null, 'the refused rating was not stored');
  assert.deepEqual(after.run.candidates.map((c) => c.rating), before.run.candidates.map((c) => c.rating));

  // the right token, as header and as query parameter
  assert.equal((await api(studio, 'GET', '/api/state')).status, 200);
  assert.equal((await api(studio, 'GET', `/api/state?token=${studio.token}`, { token: null })).status, 200);
  // static files need none
  for (const p of ['/', '/index.html', '/app/main.js', '/app/studio.css', '/vendor/three/three.module.js', '/vendor/three/addons/loaders/GLTFLoader.js']) {
    const r = await api(studio, 'GET', p, { token: null });
    assert.equal(r.status, 200, `GET ${p} without a token: ${r.status}`);
  }

  const browser = await launchBrowser({ reducedMotion: 'reduce' });   // not about the animations
  t.after(() => browser.close());
  for (const url of [studio.base + '/', `${studio.base}/?token=wrong`]) {
    const page = await browser.newPage(url);
    await page.waitForSelector('#message:not([hidden])');
    const text = await page.textContent('#message');
    assert.match(text, /token/i, `the page explains the token (${url}): ${text}`);
    assert.equal(await page.getAttribute('#message', 'role'), 'alert');
    await page.close();
  }
  const still = await getState(studio);
  assert.equal(still.version, before.version, 'the refused pages changed nothing');

  assert.deepEqual(browser.errors, [], 'no uncaught errors in the page');
  await browser.close();
  await stopStudio(studio);
});
