// The playground page (index.html) in a real browser: drag the goal with the
// mouse, play the maneuver to its end, and check the ball lands on the goal.
// Also checks that frames keep coming during a live re-planning drag (a hang
// detector; bench/frames.mjs measures frame times).

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import {
  assertFramesKeepComing,
  configurationError,
  dragInCircle,
  frames,
  goalOnScreen,
  nextEvent,
  OUT,
  openPage,
  playgroundsReady,
  recordFrames,
  useBrowser,
} from './helpers.mjs';

const EL = 'plate-ball-playground';
const browser = useBrowser();

/** Make sure playback is paused, whatever autoplay did. */
async function pause(page) {
  await page.evaluate((sel) => document.querySelector(sel).pause(), EL);
}

test('drag the goal, play, and end exactly on the goal', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}index.html`);
  await playgroundsReady(page);
  await pause(page);
  const before = await page.evaluate((sel) => document.querySelector(sel).goal, EL);

  // Drag the ghost ball with real mouse events, in small steps like a hand.
  const from = await goalOnScreen(page, EL);
  await page.evaluate((sel) => {
    window.planCount = 0;
    document.querySelector(sel).addEventListener('plateball-plan', () => window.planCount++);
  }, EL);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(from.x + 40, from.y + 120, { steps: 15 });
  await page.mouse.up();

  const goal = await page.evaluate((sel) => document.querySelector(sel).goal, EL);
  const planCount = await page.evaluate(() => window.planCount);
  assert.ok(configurationError(goal, before) > 0.5, 'the drag moved the goal');
  assert.deepEqual(goal.orientation, before.orientation, 'dragging moves the goal, it does not turn it');
  assert.ok(planCount >= 10, `re-planned live during the drag (${planCount} plans)`);

  // Play at 4× and wait for the end of the maneuver.
  await page.selectOption(`${EL} select.speed`, '4');
  const end = await nextEvent(page, EL, 'plateball-end');
  const play = page.locator(`${EL} button.play`);
  assert.equal((await play.textContent()).trim(), 'Play');
  await play.click();
  const shown = await end.detail();
  assert.ok(configurationError(shown, goal) < 1e-6, `end ${JSON.stringify(shown)} vs goal ${JSON.stringify(goal)}`);

  await page.screenshot({ path: path.join(OUT, 'index-end.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

for (const shape of [null, { kind: 'spheroid', equatorial: 1, polar: 1.6 }]) {
  const label = shape ? ` (${shape.kind})` : '';
  test(`frames keep coming while dragging with live re-planning${label}`, { timeout: 60_000 }, async () => {
    const { page, problems } = await openPage(browser.context, `${browser.baseUrl}index.html`);
    await playgroundsReady(page);
    if (shape) {
      // A non-round body: wait for its first plan before dragging.
      await page.evaluate(
        ([sel, shape]) =>
          new Promise((resolve) => {
            const el = document.querySelector(sel);
            el.addEventListener('plateball-plan', () => resolve(), { once: true });
            el.shape = shape;
          }),
        [EL, shape],
      );
    }
    await pause(page);

    const from = await goalOnScreen(page, EL);
    await page.evaluate((sel) => {
      window.plans = 0;
      document.querySelector(sel).addEventListener('plateball-plan', () => window.plans++);
    }, EL);
    // About two seconds of dragging in a circle, one move per display frame.
    const stop = await recordFrames(page);
    const moves = await dragInCircle(page, from, { ms: 2000 });
    const recording = await stop();
    const plans = await page.evaluate(() => window.plans);

    assertFramesKeepComing(recording, `a 2 s drag${label}`);
    assert.ok(plans > 20, `re-planned during the drag (${plans} plans in ${moves} moves)`);
    assert.deepEqual(problems, []);
    await page.close();
  });
}

test('a non-finite goal is reported and the element keeps working', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}index.html`);
  await playgroundsReady(page);
  await pause(page);

  const result = await page.evaluate(async (sel) => {
    const el = document.querySelector(sel);
    const before = { goal: el.goal, maneuver: el.maneuver };
    let error = null;
    el.addEventListener('plateball-error', (e) => (error = e.detail), { once: true });
    el.goal = { position: [Number.NaN, 1], orientation: [1, 0, 0, 0] };
    return {
      error,
      keptGoal: JSON.stringify(el.goal) === JSON.stringify(before.goal),
      keptPlan: el.maneuver === before.maneuver,
    };
  }, EL);
  await frames(page); // the status line is updated with the next frame
  const status = await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.status').textContent, EL);
  assert.ok(result.error && typeof result.error.message === 'string' && result.error.message.length > 0, 'error event');
  assert.ok(result.keptGoal, 'the goal is the last good one');
  assert.ok(result.keptPlan, 'the last good plan is kept');
  assert.match(status, /Cannot plan/);

  // Still works: a good goal plans and plays to its end.
  const goal = { position: [-1.5, 2], orientation: [Math.SQRT1_2, Math.SQRT1_2, 0, 0] };
  const end = await nextEvent(page, EL, 'plateball-end');
  await page.evaluate(
    ([sel, g]) => {
      const el = document.querySelector(sel);
      el.goal = g;
      el.seek(el.maneuver.duration * 0.9);
      el.play();
    },
    [EL, goal],
  );
  const shown = await end.detail();
  assert.ok(configurationError(shown, goal) < 1e-6);
  await frames(page);
  const hidden = await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.status').hidden, EL);
  assert.ok(hidden, 'the error message is gone after a good plan');
  assert.deepEqual(problems, []);
  await page.close();
});
