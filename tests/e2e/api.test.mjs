// The element's JS API from a page script: properties set before the wasm
// (or even the element's class) has loaded, seek/play, and composed events.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { configurationError, openPage, useBrowser } from './helpers.mjs';

const browser = useBrowser();

test('goal set before loading, seek, play, and events seen by the document', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}embed.html`);
  const goal = { position: [1, -2], orientation: [0.5, 0.5, 0.5, 0.5] };
  const result = await page.evaluate(async (g) => {
    const seen = [];
    for (const type of ['plateball-plan', 'plateball-end']) {
      document.addEventListener(type, (e) => seen.push({ type, tag: e.target.tagName }));
    }
    // An element that is not upgraded yet: its class is defined only after the
    // property was set (created in a fresh document, adopted afterwards).
    const other = document.implementation.createHTMLDocument('');
    const el = other.createElement('plate-ball-playground');
    el.goal = g;
    el.setAttribute('controls', 'none');
    document.body.append(el);
    el.scrollIntoView(); // an instance animates only while on screen
    await el.ready;
    const planned = el.maneuver.goal;
    const ended = new Promise((resolve) => el.addEventListener('plateball-end', (e) => resolve(e.detail), { once: true }));
    el.seek(el.maneuver.duration - 0.05);
    el.play();
    const end = await ended;
    el.remove(); // must stop its loop quietly
    return { planned, end, seen, goalAfter: el.goal };
  }, goal);
  assert.ok(configurationError(result.planned, goal) < 1e-12, 'planned the goal set before loading');
  assert.ok(configurationError(result.end, goal) < 1e-6, 'played to the goal');
  assert.ok(configurationError(result.goalAfter, goal) < 1e-12);
  assert.ok(result.seen.some((e) => e.type === 'plateball-plan' && e.tag === 'PLATE-BALL-PLAYGROUND'));
  assert.ok(result.seen.some((e) => e.type === 'plateball-end'));
  assert.deepEqual(problems, []);
  await page.close();
});

test('orientations compare up to sign: -q plans the same goal as q', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}embed.html`);
  const q = [Math.SQRT1_2, 0, Math.SQRT1_2, 0];
  const ends = await page.evaluate(async (q) => {
    const el = document.querySelector('plate-ball-playground');
    await el.ready;
    const out = [];
    for (const orientation of [q, q.map((x) => -x)]) {
      el.goal = { position: [2, 0], orientation };
      const ended = new Promise((resolve) => el.addEventListener('plateball-end', (e) => resolve(e.detail), { once: true }));
      el.seek(el.maneuver.duration);
      el.play();
      out.push(await ended);
    }
    return out;
  }, q);
  for (const end of ends) assert.ok(configurationError(end, { position: [2, 0], orientation: q }) < 1e-6);
  assert.deepEqual(problems, []);
  await page.close();
});
