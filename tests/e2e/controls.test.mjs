// The playground's controls by keyboard and touch, and their accessible names.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { configurationError, frames, goalOnScreen, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const EL = 'plate-ball-playground';
const browser = useBrowser();

async function openPlayground() {
  const opened = await openPage(browser.context, `${browser.baseUrl}index.html`);
  await playgroundsReady(opened.page);
  await opened.page.evaluate((sel) => document.querySelector(sel).pause(), EL);
  return opened;
}

const goalOf = (page) => page.evaluate((sel) => document.querySelector(sel).goal, EL);
const angle = (a, b) => 2 * Math.acos(Math.min(1, Math.abs(a.reduce((s, x, i) => s + x * b[i], 0))));

test('every control has an accessible name', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground();
  const unnamed = await page.evaluate((sel) => {
    const root = document.querySelector(sel).shadowRoot;
    const controls = root.querySelectorAll('button, select, input, [tabindex]');
    const named = (el) =>
      el.getAttribute('aria-label') || el.closest('label')?.textContent.trim() || el.textContent.trim();
    return [...controls].filter((el) => !named(el)).map((el) => el.outerHTML.slice(0, 80));
  }, EL);
  assert.deepEqual(unnamed, []);
  // Spot checks through the accessibility tree.
  await page.getByRole('button', { name: 'Play' }).waitFor();
  await page.getByRole('button', { name: 'Step to the next segment' }).waitFor();
  await page.getByRole('slider', { name: 'Maneuver time' }).waitFor();
  await page.getByRole('combobox', { name: 'Preset goal' }).waitFor();
  await page.getByRole('spinbutton', { name: 'Rotation angle in degrees' }).waitFor();
  assert.deepEqual(problems, []);
  await page.close();
});

test('keyboard: view, goal ball, fields, presets and timeline', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground();
  const view = page.locator(`${EL} canvas.view`);

  // Arrows move the goal a quarter radius; Shift+arrows orbit instead.
  let before = await goalOf(page);
  await view.focus();
  await page.keyboard.press('ArrowRight');
  let goal = await goalOf(page);
  assert.ok(Math.abs(configurationError(goal, before) - 0.25) < 1e-9, 'ArrowRight moved the goal 0.25');
  const yaw = await page.evaluate((sel) => document.querySelector(sel).camera.yaw, EL);
  await page.keyboard.press('Shift+ArrowRight');
  assert.notEqual(await page.evaluate((sel) => document.querySelector(sel).camera.yaw, EL), yaw);
  assert.deepEqual(await goalOf(page), goal, 'orbiting leaves the goal alone');

  // Space plays and pauses.
  await page.keyboard.press(' ');
  await page.getByRole('button', { name: 'Pause' }).waitFor();
  await page.keyboard.press(' ');
  await page.getByRole('button', { name: 'Play' }).waitFor();

  // The goal ball turns 15° per arrow key.
  before = await goalOf(page);
  await page.locator(`${EL} canvas.goal-ball`).focus();
  await page.keyboard.press('ArrowUp');
  goal = await goalOf(page);
  assert.ok(Math.abs(angle(goal.orientation, before.orientation) - Math.PI / 12) < 1e-9, 'turned 15°');
  assert.deepEqual(goal.position, before.position);

  // Typed position and axis-angle (applied on Enter).
  await page.fill(`${EL} input.goal-x`, '-1');
  await page.press(`${EL} input.goal-x`, 'Enter');
  for (const [field, value] of [['axis-x', '1'], ['axis-y', '0'], ['axis-z', '0'], ['angle', '90']]) {
    await page.fill(`${EL} input.${field}`, value);
    await page.press(`${EL} input.${field}`, 'Enter');
  }
  goal = await goalOf(page);
  assert.equal(goal.position[0], -1);
  assert.ok(angle(goal.orientation, [Math.SQRT1_2, Math.SQRT1_2, 0, 0]) < 1e-9, 'axis-angle typed');

  // A preset is relative to the start (the origin, unturned here).
  await page.selectOption(`${EL} select.preset`, 'sidestep');
  goal = await goalOf(page);
  assert.ok(configurationError(goal, { position: [0, 2], orientation: [1, 0, 0, 0] }) < 1e-12);
  await page.click(`${EL} button.random`);
  assert.ok(configurationError(await goalOf(page), goal) > 0, 'random goal');

  // Next segment jumps to the first knot; End on the slider to the end.
  await page.click(`${EL} button.next`);
  await frames(page);
  const knot = await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    return { t: Number(el.shadowRoot.querySelector('input.scrub').value), first: el.maneuver.segments[0].duration };
  }, EL);
  assert.ok(Math.abs(knot.t - knot.first) < 1e-9, `next segment: t ${knot.t}, first knot ${knot.first}`);
  await page.locator(`${EL} input.scrub`).focus();
  await page.keyboard.press('End');
  const end = await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    return { t: Number(el.shadowRoot.querySelector('input.scrub').value), duration: el.maneuver.duration };
  }, EL);
  assert.ok(Math.abs(end.t - end.duration) < 1e-9, 'End key scrubs to the end');
  assert.deepEqual(problems, []);
  await page.close();
});

test('touch: a finger drags the goal and two fingers zoom', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground();
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 2 });
  const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });

  const before = await goalOf(page);
  const from = await goalOnScreen(page, EL);
  await touch('touchStart', [{ x: from.x, y: from.y, id: 1 }]);
  for (let i = 1; i <= 10; i++) await touch('touchMove', [{ x: from.x + 8 * i, y: from.y + 3 * i, id: 1 }]);
  await touch('touchEnd', []);
  assert.ok(configurationError(await goalOf(page), before) > 0.3, 'the finger moved the goal');

  // Pinch out on empty plate (the top of the view): the camera comes closer.
  const box = await page.locator(`${EL} canvas.view`).boundingBox();
  const distance = () => page.evaluate((sel) => document.querySelector(sel).camera.distance, EL);
  const d0 = await distance();
  const cx = box.x + box.width / 2;
  const cy = box.y + 40;
  await touch('touchStart', [{ x: cx - 20, y: cy, id: 1 }, { x: cx + 20, y: cy, id: 2 }]);
  for (let i = 1; i <= 10; i++) {
    await touch('touchMove', [{ x: cx - 20 - 6 * i, y: cy, id: 1 }, { x: cx + 20 + 6 * i, y: cy, id: 2 }]);
  }
  await touch('touchEnd', []);
  assert.ok((await distance()) < d0, 'pinching out zooms in');
  assert.deepEqual(problems, []);
  await page.close();
});
