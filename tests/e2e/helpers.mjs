// Shared setup of the browser tests: a static server for www/ on a free
// port, Debian's Chromium driven by playwright-core, and pages that record
// every console error, uncaught exception and failed request.
//
// The wasm must have been built first (scripts/build-wasm.sh → www/pkg/).

import assert from 'node:assert/strict';
import { after, before } from 'node:test';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { serveStatic } from './server.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
export const WWW = path.resolve(here, '../../www');
export const OUT = path.join(here, 'out');
export const PAGES = path.join(here, 'pages');

const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

/** Chromium's command line for the tests and benches (headless, software rendering). */
export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
];

/**
 * Debian's Chromium with a fresh profile (runs stay independent of each
 * other). Resolves to {context, close()}; `args` are added to CHROMIUM_ARGS.
 */
export async function launchChromium({ args = [], viewport = { width: 1280, height: 900 } } = {}) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'plateball-e2e-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport,
    args: [...CHROMIUM_ARGS, ...args],
  });
  return {
    context,
    async close() {
      await context.close();
      fs.rmSync(profile, { recursive: true, force: true });
    },
  };
}

/**
 * Start the server and the browser. Returns {baseUrl, context, close()}.
 * www/ is served at /, the test pages (tests/e2e/pages/) at /pages/.
 */
export async function startBrowser() {
  if (!fs.existsSync(path.join(WWW, 'pkg', 'plateball.js'))) {
    throw new Error('www/pkg/plateball.js is missing: run scripts/build-wasm.sh first');
  }
  fs.mkdirSync(OUT, { recursive: true });
  const server = await serveStatic({ '/': WWW, '/pages/': PAGES });
  const browser = await launchChromium();
  return {
    baseUrl: server.url('/'),
    context: browser.context,
    async close() {
      await browser.close();
      await server.close();
    },
  };
}

/**
 * Registers this test file's hooks: one browser (and server) started before
 * its tests and closed after them. The returned object is filled in by the
 * `before` hook with {baseUrl, context, close()}.
 */
export function useBrowser() {
  const browser = {};
  before(async () => {
    Object.assign(browser, await startBrowser());
  });
  after(async () => {
    await browser.close?.();
  });
  return browser;
}

/**
 * Open `url` in a new page. `problems` collects console errors, page errors
 * and failed requests; a test asserts it is empty at the end.
 */
export async function openPage(context, url, { viewport } = {}) {
  const page = await context.newPage();
  if (viewport) await page.setViewportSize(viewport);
  const problems = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') problems.push(`console error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} ${req.failure()?.errorText}`));
  page.on('response', (res) => {
    if (res.status() >= 400) problems.push(`HTTP ${res.status()}: ${res.url()}`);
  });
  await page.goto(url);
  return { page, problems };
}

/** Wait until every playground on the page has loaded the wasm and planned. */
export async function playgroundsReady(page) {
  await page.evaluate(async () => {
    await customElements.whenDefined('plate-ball-playground');
    await Promise.all([...document.querySelectorAll('plate-ball-playground')].map((el) => el.ready));
  });
}

/**
 * Start listening for the next `type` event of the playground matched by
 * `selector`; returns a handle whose detail() resolves with the event detail.
 * (The promise is parked on window: evaluating it directly would block until
 * the event fires, before the test could trigger it.)
 */
let listeners = 0;
export async function nextEvent(page, selector, type) {
  const key = `__nextEvent${++listeners}`;
  await page.evaluate(
    ([sel, t, k]) => {
      window[k] = new Promise((resolve) => {
        document.querySelector(sel).addEventListener(t, (e) => resolve(e.detail), { once: true });
      });
    },
    [selector, type, key],
  );
  return { detail: () => page.evaluate((k) => window[k], key) };
}

/** Resolves after the page has drawn two more frames (the controls update per frame). */
export function frames(page) {
  return page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
}

/** Screen position (page pixels) of the goal ball's centre in a playground's view. */
export async function goalOnScreen(page, selector) {
  return page.evaluate(async (sel) => {
    const { makeView } = await import('/js/views.js');
    const el = document.querySelector(sel);
    const canvas = el.shadowRoot.querySelector('canvas.view');
    const box = canvas.getBoundingClientRect();
    // The element's camera is in degrees and body sizes (an older element's,
    // which has no getState, in radians and world units); views.js works in radians.
    const c = el.camera;
    const unit = el.maneuver.radius;
    const camera =
      typeof el.getState === 'function'
        ? { yaw: (c.yaw * Math.PI) / 180, pitch: (c.pitch * Math.PI) / 180, distance: c.distance * unit, target: c.target }
        : c;
    const view = makeView(camera, canvas.clientWidth, canvas.clientHeight);
    const [x, y] = view.project([el.goal.position[0], el.goal.position[1], el.maneuver.radius]);
    return { x: box.left + x, y: box.top + y };
  }, selector);
}

/** Largest difference between two configurations; orientations up to sign. */
export function configurationError(a, b) {
  const dp = Math.hypot(a.position[0] - b.position[0], a.position[1] - b.position[1]);
  const dot = a.orientation.reduce((s, x, i) => s + x * b.orientation[i], 0);
  const sign = dot < 0 ? -1 : 1;
  const dq = Math.max(...a.orientation.map((x, i) => Math.abs(x - sign * b.orientation[i])));
  return Math.max(dp, dq);
}

export function percentile(values, p) {
  const sorted = [...values].sort((x, y) => x - y);
  return sorted[Math.min(sorted.length - 1, Math.floor((p / 100) * sorted.length))];
}

// ---- frames: recorded in the page, checked for hangs ----------------------

/**
 * Start recording requestAnimationFrame timestamps in the page (its own
 * clock, performance.now()). Returns stop(), which resolves with
 * {times, from, to}: the frame times and the recording's start and end.
 */
export async function recordFrames(page) {
  await page.evaluate(() => {
    const rec = { times: [], from: performance.now(), on: true };
    window.__frameRecorder = rec;
    const tick = (t) => {
      if (!rec.on) return;
      rec.times.push(t);
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  return () =>
    page.evaluate(() => {
      const rec = window.__frameRecorder;
      rec.on = false;
      return { times: rec.times, from: rec.from, to: performance.now() };
    });
}

/** The gaps between frames, counting from the recording's start and up to its end. */
export function frameGaps({ times, from, to }) {
  const edges = [from, ...times.filter((t) => t >= from && t <= to), to];
  return edges.slice(1).map((t, i) => t - edges[i]);
}

/** Longest time without a frame that a test accepts: a hang, not a slow frame. */
export const HANG_MS = 250;

/**
 * Assert that frames kept coming during a recording: at least one frame in
 * every HANG_MS window, i.e. no gap (from the start, between frames, up to
 * the end) longer than HANG_MS. Not a speed target: bench/frames.mjs measures speed.
 */
export function assertFramesKeepComing(recording, what) {
  const gaps = frameGaps(recording);
  const worst = Math.max(...gaps);
  const windows = Math.floor((recording.to - recording.from) / HANG_MS);
  assert.ok(recording.times.length >= windows, `${what}: ${recording.times.length} frames in ${windows} windows of ${HANG_MS} ms`);
  assert.ok(worst <= HANG_MS, `${what}: no frame for ${worst.toFixed(0)} ms (at most ${HANG_MS} ms allowed)`);
}

/**
 * Drag the mouse in a smooth circle of `radius` px starting at `from`
 * ({x, y}, page pixels), for `ms` milliseconds, aiming at one move per
 * display frame (60 Hz): a move waits only while it is ahead of that
 * schedule, since each one already waits for the page to handle it (a
 * re-plan). The button is pressed at `from` and released at the end.
 * Returns the number of moves.
 */
export async function dragInCircle(page, from, { ms, radius = 60, turnMs = 2000 }) {
  const FRAME_MS = 1000 / 60;
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  const started = Date.now();
  let moves = 0;
  for (let elapsed = 0; elapsed < ms; elapsed = Date.now() - started) {
    // The circle's centre is `radius` below the start, so the drag begins where it grabbed.
    const a = (2 * Math.PI * elapsed) / turnMs;
    await page.mouse.move(from.x + radius * Math.sin(a), from.y + radius * (1 - Math.cos(a)));
    moves++;
    const ahead = started + moves * FRAME_MS - Date.now();
    if (ahead > 0) await new Promise((resolve) => setTimeout(resolve, ahead));
  }
  await page.mouse.up();
  return moves;
}

// ---- accessibility ----------------------------------------------------------

const AXE = path.resolve(here, '../../node_modules/axe-core/axe.min.js');

/**
 * Run axe-core (its default rule set, best-practice rules included) on the
 * page, shadow roots included. Resolves to its violations, each as
 * {id, impact, help, nodes: [target selectors and failure summaries]}.
 */
export async function axeViolations(page, context = null) {
  if (!(await page.evaluate(() => Boolean(window.axe)))) await page.addScriptTag({ path: AXE });
  const violations = await page.evaluate(async (ctx) => {
    const result = await window.axe.run(ctx ?? document, { resultTypes: ['violations'] });
    return result.violations.map((v) => ({
      id: v.id,
      impact: v.impact,
      help: v.help,
      nodes: v.nodes.slice(0, 5).map((n) => `${JSON.stringify(n.target)}: ${n.failureSummary?.split('\n').slice(0, 3).join(' ')}`),
    }));
  }, context);
  return violations;
}

/** The axe-core version that runs (pinned by package-lock.json). */
export async function axeVersion(page) {
  return page.evaluate(() => window.axe?.version ?? null);
}
