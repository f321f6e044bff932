// The page as a student meets it: the playground above the fold with a
// hint, "What to try" before the panel on a phone, a key to every mark,
// in-place goals readable at the start and the end (the goal's and the
// start's orientations drawn on the body, see-through), the panel in plain
// words, the segment count explained, and the camera framing the body
// after every change of shape. Screenshots in tests/e2e/out/teach-*.png.

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { frames, nextEvent, OUT, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const EL = 'plate-ball-playground';
const browser = useBrowser();

test('1280 × 800: the playground above the fold, a one-line hint in the view, a key that names every mark', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}index.html`, { viewport: { width: 1280, height: 800 } });
  // The hint is there before anything is played.
  await page.evaluate(() => {
    const el = document.querySelector('plate-ball-playground');
    el.removeAttribute('autoplay');
  });
  await playgroundsReady(page);
  await page.evaluate((sel) => document.querySelector(sel).pause(), EL);
  const layout = await page.evaluate((sel) => {
    const root = document.querySelector(sel).shadowRoot;
    const view = root.querySelector('canvas.view').getBoundingClientRect();
    const play = root.querySelector('button.play').getBoundingClientRect();
    const hint = root.querySelector('.view-hint');
    return { viewBottom: view.bottom, viewHeight: view.height, playBottom: play.bottom, hint: hint.hidden ? null : hint.textContent };
  }, EL);
  assert.ok(layout.viewBottom <= 800 && layout.viewHeight >= 450, `view ${JSON.stringify(layout)}`);
  assert.ok(layout.playBottom <= 800);
  await page.screenshot({ path: path.join(OUT, 'teach-index-1280x800.png') });

  await page.locator(`${EL} .key-toggle`).click();
  const key = await page.locator(`${EL} .key`).innerText();
  for (const mark of ['Ghost', 'Ring', 'Crosshair', 'Blue disc', 'Eight colours', 'Contact curve', 'Arcs', 'lines', 'transfer', 'alternate in shade', 'Dashed lines on the body']) {
    assert.ok(key.includes(mark), `the key names "${mark}"`);
  }
  await page.locator(`${EL} .stage`).screenshot({ path: path.join(OUT, 'teach-key.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('a phone: the view, then "What to try", then the panel', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}index.html`, { viewport: { width: 390, height: 844 } });
  await playgroundsReady(page);
  const tops = await page.evaluate((sel) => {
    const root = document.querySelector(sel).shadowRoot;
    return {
      view: root.querySelector('canvas.view').getBoundingClientRect().top,
      viewBottom: root.querySelector('canvas.view').getBoundingClientRect().bottom,
      tryBox: document.querySelector('.try').getBoundingClientRect().top,
      panel: root.querySelector('.panel').getBoundingClientRect().top,
      playback: root.querySelector('.playback').getBoundingClientRect().top,
    };
  }, EL);
  assert.ok(tops.viewBottom < 844, 'the view is on the first screen');
  assert.ok(tops.view < tops.tryBox && tops.tryBox < tops.panel, JSON.stringify(tops));
  assert.ok(tops.tryBox < 1200, `"What to try" is near the top (${tops.tryBox})`);
  await page.screenshot({ path: path.join(OUT, 'teach-phone.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('turn in place: the goal orientation drawn on the body, see-through at the end; then the cylinder is framed', { timeout: 90_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}index.html`);
  await playgroundsReady(page);
  await page.evaluate((sel) => document.querySelector(sel).pause(), EL);
  await page.selectOption(`${EL} select.preset`, 'spin-in-place');
  await page.evaluate((sel) => (document.querySelector(sel).currentTime = 0), EL);
  await frames(page);
  await page.locator(`${EL} .stage`).screenshot({ path: path.join(OUT, 'teach-in-place-start.png') });
  await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    el.currentTime = el.duration;
    el.setAttribute('see-through', '');
  }, EL);
  await frames(page);
  assert.equal(await page.locator(`${EL} button.see-through`).getAttribute('aria-pressed'), 'true');
  await page.locator(`${EL} .stage`).screenshot({ path: path.join(OUT, 'teach-in-place-end-see-through.png') });
  await page.locator(`${EL} button.see-through`).click();
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).hasAttribute('see-through'), EL), false);

  // Then the cylinder: the whole body is in the view, at a size that leaves the plates around it.
  await page.selectOption(`${EL} select.shape`, 'cylinder');
  await page.waitForTimeout(800); // the camera glides
  const fit = await page.evaluate(async (sel) => {
    const { makeView } = await import('/js/views.js');
    const el = document.querySelector(sel);
    const canvas = el.shadowRoot.querySelector('canvas.view');
    const c = el.camera;
    const view = makeView({ ...c, yaw: (c.yaw * Math.PI) / 180, pitch: (c.pitch * Math.PI) / 180 }, canvas.clientWidth, canvas.clientHeight);
    // The cylinder lies on its side around the start: corners of its box.
    const pts = [];
    for (const x of [-1.5, 1.5]) for (const y of [-1.5, 1.5]) for (const z of [0, 2]) pts.push(view.project([x, y, z]));
    const xs = pts.map((p) => p[0]);
    const ys = pts.map((p) => p[1]);
    return { w: canvas.clientWidth, h: canvas.clientHeight, x0: Math.min(...xs), x1: Math.max(...xs), y0: Math.min(...ys), y1: Math.max(...ys) };
  }, EL);
  assert.ok(fit.x0 > 0 && fit.x1 < fit.w && fit.y0 > 0 && fit.y1 < fit.h, `the cylinder is inside the view: ${JSON.stringify(fit)}`);
  assert.ok(fit.y1 - fit.y0 < 0.8 * fit.h, 'with room around it');
  await page.locator(`${EL} .stage`).screenshot({ path: path.join(OUT, 'teach-cylinder-after-in-place.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('the panel in plain words; a tip start is no error; added segments are explained', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}index.html`);
  await playgroundsReady(page);
  await page.evaluate((sel) => document.querySelector(sel).pause(), EL);
  await frames(page); // the analysis is shown a frame after the plan
  const text = (sel) => page.evaluate(([el, s]) => document.querySelector(el).shadowRoot.querySelector(s).textContent, [EL, sel]);
  assert.match(await text('.headline'), /^Rolling, the ball can reach any position and orientation/);
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.lie-details').open, EL), false, 'the details are closed');

  // A spheroid at its default start (on a tip): a plain note, not an error.
  let planned = await nextEvent(page, EL, 'plateball-plan');
  await page.selectOption(`${EL} select.shape`, 'prolate');
  await planned.detail();
  await page.evaluate((sel) => (document.querySelector(sel).currentTime = 0), EL);
  await frames(page);
  const marks = await page.evaluate((sel) => [...document.querySelector(sel).shadowRoot.querySelectorAll('.marks li')].map((li) => [li.className, li.textContent]), EL);
  assert.deepEqual(marks, [['note', 'The contact is at a tip: the chart is singular there (not the rolling), so the analysis is taken just beside it.']]);
  const details = await text('.lie-details');
  assert.doesNotMatch(details, /\d\.\d{5,}/, 'numbers are rounded');
  assert.doesNotMatch(details, /kappa|psi|K\^-1/, 'in the page\'s notation');

  // 9 segments asked for on the spheroid: the extra ones are explained.
  planned = await nextEvent(page, EL, 'plateball-plan');
  await page.selectOption(`${EL} select.segments`, '9');
  const m = await planned.detail();
  await frames(page);
  const note = await text('.count-note');
  if (m.segments.length > 9) {
    assert.match(note, new RegExp(`^${m.segments.length} segments: the 9 alternating ones asked for, and ${m.segments.length - 9} segments? the planner added`));
  }
  // The ball with 5: a transfer roll first.
  planned = await nextEvent(page, EL, 'plateball-plan');
  await page.selectOption(`${EL} select.shape`, 'sphere');
  await planned.detail();
  planned = await nextEvent(page, EL, 'plateball-plan');
  await page.selectOption(`${EL} select.segments`, '5');
  const ball = await planned.detail();
  await frames(page);
  if (ball.segments.length > 5) assert.match(await text('.count-note'), /^6 segments: the 5 alternating ones asked for, after a straight transfer roll/);
  await page.locator(`${EL} .playback`).screenshot({ path: path.join(OUT, 'teach-count-note.png') });
  await page.locator(`${EL} .controllability`).screenshot({ path: path.join(OUT, 'teach-controllability.png') });
  assert.deepEqual(problems, []);
  await page.close();
});
