// study_page.mjs — driving mien's participant page (the jsPsych study of
// evaluation_jspsych.cpp, exported or served by the studio's Study mode) in the browser
// tests: waiting for a trial, answering a 1-7 or choice radio group by keyboard, reading
// the page's text, checking it is blind, checking a trial fits the window, and a
// screenshot with the faces held at their peak.
import assert from 'node:assert/strict';

// Resolves once trial `position` of `task` ("rate" or "pair") is on show and drawn.
export const trialIs = (page, task, position) => page.waitForFunction(([t, k]) => {
  const m = window.mienTrial;
  return m && m.task === t && m.position === k && m.frames > 3;
}, [task, position]);

// (In the page.) Every face shows at least 80% of its animation's strongest weight.
export const atPeak = () => window.mienTrial.now.every((w, i) => w > 0.8 * window.mienTrial.strongest[i]);

// Checks radio `value` of group `name` by keyboard: focus the group's first radio, Space
// checks it, each ArrowRight checks the next one.
export async function radioByKeyboard(page, name, values, value) {
  await page.focus(`input[name="${name}"][value="${values[0]}"]`);
  await page.keyboard.press('Space');
  for (let i = 0; i < values.indexOf(value); i++) await page.keyboard.press('ArrowRight');
  assert.equal(await page.$eval(`input[name="${name}"]:checked`, (e) => e.value), String(value), `${name} checked by keyboard`);
}

export const pageText = (page) => page.evaluate(() => document.body.innerText);

// What a participant may never be shown: any of `forbidden` (variant ids, the token) or
// a source's name.
export function assertBlind(text, forbidden, where) {
  for (const w of forbidden) assert.ok(!text.toLowerCase().includes(w.toLowerCase()), `${where} carries "${w}"`);
  const m = /\b(evolved|manual|iga)\b/i.exec(text);
  assert.ok(!m, `${where} names a source: "${m && text.slice(Math.max(0, m.index - 60), m.index + 60)}"`);
}

// A screenshot to `file` with the faces held at their peak: once the faces shown are at
// their peak, performance.now() (the face player draws by it) is frozen at the clock they
// were drawn for (mienTrial.drawnAt) until the shot is taken, so every later frame is that
// one, however long a frame takes to draw.
export async function shotAtPeak(page, file) {
  await page.evaluate(`new Promise((resolve) => {
    const peak = ${atPeak};
    const check = () => {
      if (!peak()) { requestAnimationFrame(check); return; }
      const t = window.mienTrial.drawnAt;
      performance.now = () => t;
      resolve();
    };
    check();
  })`);
  await page.screenshot({ path: file });
  await page.evaluate(() => { delete performance.now; });
}

// The elements a participant needs on the trial on show — the face, the questions and
// Next (task "rate"), or the faces, the question and Left/Right (task "pair") — each lie
// wholly inside the window with the page unscrolled, and on a pair the question is above
// the buttons.
export async function assertTrialFits(page, task, where) {
  const need = task === 'rate'
    ? ['canvas.mien-face', '.mien-question', '#jspsych-survey-html-form-next']
    : ['canvas.mien-face', '.mien-pair-question', '#jspsych-html-button-response-btngroup button'];
  const got = await page.evaluate((selectors) => ({
    scrolled: [document.scrollingElement, document.querySelector('.jspsych-display-element')]
      .filter(Boolean).map((e) => e.scrollTop),
    boxes: selectors.map((s) => [...document.querySelectorAll(s)].map((e) => {
      const r = e.getBoundingClientRect();
      return { left: r.left, top: r.top, right: r.right, bottom: r.bottom };
    })),
    width: window.innerWidth, height: window.innerHeight,
  }), need);
  assert.deepEqual(got.scrolled.filter((y) => y !== 0), [], `${where}: the page is not scrolled`);
  need.forEach((s, i) => {
    assert.ok(got.boxes[i].length > 0, `${where}: ${s} is shown`);
    for (const b of got.boxes[i]) {
      assert.ok(b.left >= 0 && b.top >= 0 && b.right <= got.width && b.bottom <= got.height,
        `${where}: ${s} (${JSON.stringify(b)}) lies inside the ${got.width}×${got.height} window`);
    }
  });
  if (task === 'pair') {
    const question = got.boxes[1][0], buttons = got.boxes[2];
    assert.ok(buttons.every((b) => question.bottom <= b.top), `${where}: the question is above the Left/Right buttons`);
  }
}
