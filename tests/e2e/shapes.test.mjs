// Bodies other than the ball: the shape selector, the controllability
// panel, a spheroid maneuver played to its end, a cylinder (which cannot be
// steered: the UI must say so and plan nothing), a non-convex custom
// profile (refused with the planner's message, the last good plan kept),
// and the shape in the element's attribute, property and embed.html's hash.

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import {
  assertFramesKeepComing,
  configurationError,
  frames,
  nextEvent,
  OUT,
  openPage,
  playgroundsReady,
  recordFrames,
  useBrowser,
} from './helpers.mjs';

const EL = 'plate-ball-playground';
const PROLATE = { kind: 'spheroid', equatorial: 1, polar: 1.6 };
const browser = useBrowser();

async function openPlayground(url = 'index.html', options) {
  const opened = await openPage(browser.context, browser.baseUrl + url, options);
  await playgroundsReady(opened.page);
  await opened.page.evaluate((sel) => document.querySelector(sel).pause(), EL);
  return opened;
}

/** Text of a part of the playground's shadow root (null if absent). */
const shadowText = (page, part) =>
  page.evaluate(([sel, p]) => document.querySelector(sel).shadowRoot.querySelector(p)?.textContent ?? null, [EL, part]);

/** Count the element's plan and error events from now on (window.seen). */
async function countEvents(page) {
  await page.evaluate((sel) => {
    window.seen = { plan: 0, error: [] };
    const el = document.querySelector(sel);
    el.addEventListener('plateball-plan', () => window.seen.plan++);
    el.addEventListener('plateball-error', (e) => window.seen.error.push(e.detail));
  }, EL);
  return () => page.evaluate(() => window.seen);
}

test('prolate spheroid: plan, play to the end, end = goal, plate height follows the body', { timeout: 120_000 }, async () => {
  const { page, problems } = await openPlayground();
  const planned = await nextEvent(page, EL, 'plateball-plan');
  await page.selectOption(`${EL} select.shape`, 'prolate');
  const maneuver = await planned.detail();
  assert.deepEqual(maneuver.shape, PROLATE, 'the plan is for the prolate spheroid');
  assert.deepEqual(await page.evaluate((sel) => document.querySelector(sel).shape, EL), PROLATE);

  // The upper plate rides on the body: its height (what the view draws) changes.
  const heights = await page.evaluate(async (sel) => {
    const { planner } = await import('/js/planner.js');
    const m = document.querySelector(sel).maneuver;
    return Array.from({ length: 41 }, (_, i) => planner.sample(m, (m.duration * i) / 40).plate_height);
  }, EL);
  const range = Math.max(...heights) - Math.min(...heights);
  assert.ok(range > 0.2, `plate height range ${range.toFixed(3)} (${Math.min(...heights).toFixed(3)} … ${Math.max(...heights).toFixed(3)})`);
  assert.ok(heights.every((z) => z >= 2 - 1e-9 && z <= 3.2 + 1e-9), 'between the spheroid\'s two diameters');

  // Mid-maneuver: the body is tilted; the panel analyses the shown state.
  await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    el.seek(el.maneuver.duration * 0.45);
  }, EL);
  await frames(page);
  assert.equal(await shadowText(page, '.growth'), '[2, 3, 5]');
  assert.equal(await shadowText(page, '.verdict'), 'controllable');
  await page.locator(EL).screenshot({ path: path.join(OUT, 'shapes-prolate-mid.png') });

  // Play from the start at 1× for 3 s: frames must keep coming (a hang
  // detector; bench/frames.mjs measures frame times). Then at 4× to the end.
  const goal = await page.evaluate((sel) => document.querySelector(sel).goal, EL);
  const stop = await recordFrames(page);
  await page.evaluate(async (sel) => {
    const el = document.querySelector(sel);
    el.seek(0);
    el.play();
    await new Promise((resolve) => setTimeout(resolve, 3000));
  }, EL);
  assertFramesKeepComing(await stop(), 'playing the prolate spheroid');
  const t = await page.evaluate((sel) => Number(document.querySelector(sel).shadowRoot.querySelector('input.scrub').value), EL);
  assert.ok(t > 2 && t < 4, `playback advanced with the clock: t = ${t.toFixed(2)} after 3 s at 1×`);

  await page.selectOption(`${EL} select.speed`, '4');
  const end = await nextEvent(page, EL, 'plateball-end');
  const shown = await end.detail();
  assert.ok(configurationError(shown, goal) < 1e-6, `end ${JSON.stringify(shown)} vs goal ${JSON.stringify(goal)}`);
  await frames(page);
  assert.equal(await shadowText(page, '.growth'), '[2, 3, 5]', 'growth vector at the end');
  await page.locator(EL).screenshot({ path: path.join(OUT, 'shapes-prolate-end.png') });
  await page.locator(`${EL} canvas.view`).screenshot({ path: path.join(OUT, 'shapes-prolate-end-view.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('prolate spheroid at 360 px: readable, nothing sticks out', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground('index.html', { viewport: { width: 360, height: 760 } });
  const planned = await nextEvent(page, EL, 'plateball-plan');
  await page.selectOption(`${EL} select.shape`, 'prolate');
  await planned.detail();
  await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    el.seek(el.maneuver.duration * 0.45);
  }, EL);
  await page.locator(EL).scrollIntoViewIfNeeded();
  await frames(page);
  const scrollWidth = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(scrollWidth <= 360, `page scrolls sideways: ${scrollWidth}`);
  await page.screenshot({ path: path.join(OUT, 'shapes-prolate-narrow.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('cylinder: not controllable [2, 2], the UI says why, and nothing is planned', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground();
  const events = await countEvents(page);
  await page.selectOption(`${EL} select.shape`, 'cylinder');
  await frames(page);
  const seen = await events();
  assert.equal(seen.plan, 0, 'no plan for a cylinder');
  assert.equal(seen.error.length, 1, 'one error event, not a silent failure');
  assert.equal(seen.error[0].unplannable, true);
  assert.match(seen.error[0].message, /cylinder cannot be steered/);

  const ui = await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    const root = el.shadowRoot;
    const visible = (p) => {
      const e = root.querySelector(p);
      return Boolean(e && !e.hidden && e.getClientRects().length);
    };
    return {
      maneuver: el.maneuver,
      shape: el.shape,
      growth: root.querySelector('.growth').textContent,
      verdict: root.querySelector('.verdict').textContent,
      impossible: visible('.impossible') ? root.querySelector('.impossible').textContent : null,
      reason: root.querySelector('.reason').hidden ? null : root.querySelector('.reason').textContent,
      headline: root.querySelector('.headline').textContent,
      status: visible('.status') ? root.querySelector('.status').textContent : null,
      playDisabled: root.querySelector('button.play').disabled,
      nextDisabled: root.querySelector('button.next').disabled,
      scrubDisabled: root.querySelector('input.scrub').disabled,
      readoutHidden: root.querySelector('.readout').hidden,
    };
  }, EL);
  assert.equal(ui.maneuver, null);
  assert.deepEqual(ui.shape, { kind: 'cylinder', radius: 1, height: 2 });
  assert.equal(ui.growth, '[2, 2]');
  assert.equal(ui.verdict, 'not controllable');
  assert.match(ui.impossible ?? '', /^Planning is impossible: a cylinder cannot be steered\. It is shown laid on its side/);
  assert.match(ui.status ?? '', /^No plan: a cylinder cannot be steered \(see Controllability for why\)\.$/);
  // The core's reason once, behind "details", in the page's notation.
  assert.match(ui.reason ?? '', /^A cylinder is developable \(κ = 0 along its generators\): its curvature form K is singular, so .*\(both need K⁻¹\)/);
  assert.match(ui.headline, /can only reach a two-dimensional set of positions and orientations/);
  assert.ok(ui.playDisabled && ui.nextDisabled && ui.scrubDisabled, 'the play controls are disabled');
  assert.ok(ui.readoutHidden, 'no readouts of a plan that does not exist');

  // play() does nothing; the button cannot be pressed.
  await page.evaluate((sel) => document.querySelector(sel).play(), EL);
  await frames(page);
  assert.equal(await shadowText(page, 'button.play'), 'Play');
  await page.locator(EL).screenshot({ path: path.join(OUT, 'shapes-cylinder.png') });

  // The cone says the same; back to a spheroid, planning works again.
  await page.selectOption(`${EL} select.shape`, 'cone');
  await frames(page);
  assert.equal(await shadowText(page, '.growth'), '[2, 2]');
  assert.match((await shadowText(page, '.impossible')) ?? '', /cone cannot be steered/);
  const planned = await nextEvent(page, EL, 'plateball-plan');
  await page.selectOption(`${EL} select.shape`, 'oblate');
  const m = await planned.detail();
  assert.deepEqual(m.shape, { kind: 'spheroid', equatorial: 1, polar: 0.6 });
  await frames(page);
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('button.play').disabled, EL), false);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a non-convex custom profile shows the planner\'s error and keeps the last good plan', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground();
  // "Custom profile" starts from the current body (here the egg): convex, planned.
  let planned = await nextEvent(page, EL, 'plateball-plan');
  await page.selectOption(`${EL} select.shape`, 'egg');
  await planned.detail();
  planned = await nextEvent(page, EL, 'plateball-plan');
  await page.selectOption(`${EL} select.shape`, 'profile');
  const good = await planned.detail();
  assert.equal(good.shape.kind, 'profile');
  assert.equal(good.shape.radii.length, 9);
  await frames(page);
  assert.equal(await page.locator(`${EL} canvas.profile-editor`).isVisible(), true, 'the profile editor is shown');

  // Keyboard: Up moves to the next handle north, Left shrinks its radius,
  // re-planning at every step, until the dent makes the body non-convex.
  const events = await countEvents(page);
  await page.locator(`${EL} canvas.profile-editor`).focus();
  for (let i = 0; i < 4; i++) await page.keyboard.press('ArrowUp'); // the equator's handle
  for (let i = 0; i < 12; i++) await page.keyboard.press('ArrowLeft'); // 0.6 smaller: a dent
  await frames(page);
  const seen = await events();
  assert.ok(seen.error.length > 0, 'the dented profile is refused');
  assert.ok(seen.error.every((e) => /not strictly convex near latitude/.test(e.message)), JSON.stringify(seen.error.at(-1)));
  const after = await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    return { shape: el.shape, maneuver: el.maneuver };
  }, EL);
  assert.equal(seen.plan + seen.error.length, 12, 'every key press asked for a plan');
  assert.ok(after.shape.radii[4] > good.shape.radii[4] - 0.6 + 1e-9, 'the element keeps the last good (convex) shape');
  assert.deepEqual(after.maneuver.shape, after.shape, 'and its plan');
  const shapeError = await shadowText(page, '.shape-error');
  assert.match(shapeError, /^Not planned: the meridian is not strictly convex near latitude -?\d/);
  assert.match(await shadowText(page, '.status'), /Cannot plan for this shape: the meridian is not strictly convex/);
  // The editor keeps what the user made (the dent), to be fixed from there.
  const radius = await page.evaluate((sel) => Number(document.querySelector(sel).shadowRoot.querySelectorAll('.radii input')[4].value), EL);
  assert.ok(Math.abs(radius - (good.shape.radii[4] - 0.6)) < 1e-9, `the equator's radius in the editor: ${radius}`);
  await page.locator(EL).screenshot({ path: path.join(OUT, 'shapes-profile-refused.png') });

  // The same through the property: refused with the same message.
  const error = await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    let detail = null;
    el.addEventListener('plateball-error', (e) => (detail = e.detail), { once: true });
    el.shape = { kind: 'profile', radii: [1, 1, 1, 1, 0.3, 1, 1, 1, 1] };
    return detail;
  }, EL);
  assert.match(error.message, /not strictly convex/);
  // The editor now shows that profile; typing a good radius for its dent plans again.
  planned = await nextEvent(page, EL, 'plateball-plan');
  await page.locator(`${EL} .profile-side summary`).click();
  await page.fill(`${EL} .radii input >> nth=4`, '1');
  await page.press(`${EL} .radii input >> nth=4`, 'Enter');
  const again = await planned.detail();
  assert.deepEqual(again.shape.radii, [1, 1, 1, 1, 1, 1, 1, 1, 1]);
  await frames(page);
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.shape-error').hidden, EL), true);
  assert.deepEqual(problems, []);
  await page.close();
});

test('shape attribute and embed.html hash; two bodies on one page', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground('embed.html#shape=spheroid,1,0.6&controls=full');
  const oblate = { kind: 'spheroid', equatorial: 1, polar: 0.6 };
  assert.deepEqual(await page.evaluate((sel) => document.querySelector(sel).maneuver.shape, EL), oblate);
  await page.selectOption(`${EL} select.shape`, 'egg');
  await page.click('#share');
  assert.match(await page.evaluate(() => location.href), /shape=egg,1,1\.3,0\.2/);

  // A second instance with its own body, created from markup.
  const result = await page.evaluate(async (sel) => {
    const other = document.createElement('plate-ball-playground');
    other.setAttribute('shape', JSON.stringify({ kind: 'spheroid', equatorial: 1, polar: 1.6 }));
    other.setAttribute('goal', JSON.stringify({ position: [1, 1], orientation: [1, 0, 0, 0] }));
    other.setAttribute('controls', 'minimal');
    document.body.append(other);
    other.scrollIntoView();
    await other.ready;
    const ended = new Promise((resolve) => other.addEventListener('plateball-end', (e) => resolve(e.detail), { once: true }));
    other.seek(other.maneuver.duration - 0.05);
    other.play();
    const end = await ended;
    return { end, first: document.querySelector(sel).maneuver.shape, second: other.maneuver.shape };
  }, EL);
  assert.deepEqual(result.first, { kind: 'egg', equatorial: 1, polar: 1.3, taper: 0.2 });
  assert.deepEqual(result.second, { kind: 'spheroid', equatorial: 1, polar: 1.6 });
  assert.ok(configurationError(result.end, { position: [1, 1], orientation: [1, 0, 0, 0] }) < 1e-6);

  // A malformed shape attribute is reported, not thrown, with the core's message.
  const message = await page.evaluate(() => {
    const el = document.querySelectorAll('plate-ball-playground')[1];
    let detail = null;
    el.addEventListener('plateball-error', (e) => (detail = e.detail), { once: true });
    el.setAttribute('shape', '{"kind":"torus"}');
    return detail?.message;
  });
  assert.match(message, /^shape\.kind: must be one of "sphere", "spheroid", .*got "torus"/);
  assert.deepEqual(problems, []);
  await page.close();
});
