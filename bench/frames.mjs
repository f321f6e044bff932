// Frame times and main-thread load of the playground in Chromium (the e2e
// tests only check that frames keep coming; this measures how fast they
// come and what they cost), for this checkout's www/ and, with --compare,
// another checkout's in the same run (e.g. the code before a change).
//
//   node bench/frames.mjs [--seconds 5] [--runs 7] [--compare DIR] [--only a,b]
//
// DIR is another checkout's root (its www/ must have its www/pkg built;
// e.g. `git worktree add /tmp/before <commit>` and copy www/pkg into it).
// Each code version is served on a port of its own, with the three-instance
// host page tests/e2e/pages/three.html at /pages/. Scenarios (one JSON line
// each, per version):
//   first-frame  index.html in a fresh page, `runs` times: ms from
//                navigation to the first frame after the element's first
//                plan (its `ready`), median and max
//   play-1       index.html (full controls), its one instance playing
//   play-3       three.html (a 760 px column of text, as course notes are) in a
//                1280 × 2000 window, its three instances on screen and playing at once
//   idle-3       the same, nothing playing
//   drag         index.html, the ghost dragged in a circle, one move per
//                display frame (every move re-plans)
//   drag-shortest  the same with planner="shortest": the element re-plans
//                in its worker (www/js/plan-worker.js), the frames go on
//   drag-shortest-main  the same with the page's Worker removed, so the
//                element re-plans on the main thread (its fallback): what
//                the worker saves
// For each of play-1, play-3, idle-3, drag over `seconds`: frames,
// p50/p95/max gap between requestAnimationFrame callbacks, busy_s_per_s,
// the main thread's busy time per second (the DevTools protocol's
// Performance.getMetrics TaskDuration), and draws_per_s_per_instance, how
// often each view was redrawn (the element sheds load by letting instances
// take turns when frames are missed, see www/js/loop.js). The drag-shortest
// scenarios also report the re-plan times: replan_core_ms, the shortest
// planner's own solve time (the core's solve_time_us) of each plan made
// during the drag, and main_thread_replan_ms, the same goals planned again
// by plan() on the page's main thread, timed there (JS↔wasm conversion
// included): p50, p95 and max. Headless Chromium paces frames at
// 60 Hz, so 16.7 ms is the best a gap can be.

import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { dragInCircle, frameGaps, goalOnScreen, launchChromium, PAGES, percentile, recordFrames } from '../tests/e2e/helpers.mjs';
import { serveStatic } from '../tests/e2e/server.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const { values: args } = parseArgs({
  options: {
    seconds: { type: 'string', default: '5' },
    runs: { type: 'string', default: '7' },
    compare: { type: 'string' },
    only: { type: 'string' },
  },
});
const seconds = Number(args.seconds);
const runs = Number(args.runs);
if (!(seconds > 0)) throw new Error(`--seconds must be a positive number, got ${args.seconds}`);
const only = args.only ? args.only.split(',') : null;

const EL = 'plate-ball-playground';
/** A window tall enough for the three instances of three.html to be on screen at once. */
const TALL = { width: 1280, height: 2000 };
const round = (x) => Math.round(x * 10) / 10;

/** Busy time of the page's main thread (s) since it was opened. */
async function busy(cdp) {
  const { metrics } = await cdp.send('Performance.getMetrics');
  return metrics.find((m) => m.name === 'TaskDuration').value;
}

async function open(context, url, viewport, { noWorker = false } = {}) {
  const page = await context.newPage();
  if (noWorker) await page.addInitScript(() => delete window.Worker);
  if (viewport) await page.setViewportSize(viewport);
  // Count the view's redraws: a full clear (or, in older code, a full fill)
  // of a canvas of class "view" starts one.
  await page.addInitScript(() => {
    window.__draws = 0;
    const P = CanvasRenderingContext2D.prototype;
    for (const name of ['clearRect', 'fillRect']) {
      const original = P[name];
      P[name] = function (x, y, ...rest) {
        if (x === 0 && y === 0 && this.canvas.classList?.contains('view')) window.__draws++;
        return original.call(this, x, y, ...rest);
      };
    }
  });
  const problems = [];
  page.on('pageerror', (e) => problems.push(e.message));
  page.on('console', (m) => m.type() === 'error' && problems.push(m.text()));
  await page.goto(url);
  await page.evaluate(async (sel) => {
    await customElements.whenDefined('plate-ball-playground');
    await Promise.all([...document.querySelectorAll(sel)].map((el) => el.ready));
    for (const el of document.querySelectorAll(sel)) el.pause();
  }, EL);
  const cdp = await context.newCDPSession(page);
  await cdp.send('Performance.enable');
  return { page, cdp, problems };
}

/** Record frames and busy time for `seconds` while `during` runs. */
async function measure(page, cdp, during) {
  await new Promise((resolve) => setTimeout(resolve, 300)); // settle
  const stop = await recordFrames(page);
  const d0 = await page.evaluate(() => window.__draws);
  const b0 = await busy(cdp);
  await during();
  const b1 = await busy(cdp);
  const recording = await stop();
  const draws = (await page.evaluate(() => window.__draws)) - d0;
  const instances = await page.evaluate((sel) => document.querySelectorAll(sel).length, EL);
  const gaps = frameGaps(recording).slice(1, -1);
  const elapsed = (recording.to - recording.from) / 1000;
  return {
    frames: recording.times.length,
    p50_ms: gaps.length ? round(percentile(gaps, 50)) : null,
    p95_ms: gaps.length ? round(percentile(gaps, 95)) : null,
    max_ms: gaps.length ? round(Math.max(...gaps)) : null,
    busy_s_per_s: Math.round((1000 * (b1 - b0)) / elapsed) / 1000,
    // How often each instance's view was redrawn (a missed or shed frame is not redrawn).
    draws_per_s_per_instance: round(draws / elapsed / instances),
  };
}

/** Play every instance for `seconds`, restarting each at its end. */
function playAll(page) {
  return page.evaluate(
    ([sel, ms]) => {
      for (const el of document.querySelectorAll(sel)) {
        el.addEventListener('plateball-end', () => {
          el.seek(0);
          el.play();
        });
        el.seek(0);
        el.play();
      }
      return new Promise((resolve) => setTimeout(resolve, ms));
    },
    [EL, 1000 * seconds],
  );
}

const SCENARIOS = {
  async 'first-frame'(context, base) {
    const times = [];
    for (let i = 0; i < runs; i++) {
      const page = await context.newPage();
      // From navigation (performance.now() = 0) to the frame after the first plan.
      await page.addInitScript(() => {
        window.__firstFrame = customElements
          .whenDefined('plate-ball-playground')
          .then(() => document.querySelector('plate-ball-playground').ready)
          .then(() => new Promise((resolve) => requestAnimationFrame(() => resolve(performance.now()))));
      });
      await page.goto(`${base}index.html`);
      times.push(await page.evaluate(() => window.__firstFrame));
      await page.close();
    }
    return { runs, median_ms: Math.round(percentile(times, 50)), max_ms: Math.round(Math.max(...times)) };
  },
  async 'play-1'(context, base) {
    const { page, cdp, problems } = await open(context, `${base}index.html`);
    const result = await measure(page, cdp, () => playAll(page));
    await page.close();
    return { ...result, problems };
  },
  async 'play-3'(context, base) {
    const { page, cdp, problems } = await open(context, `${base}pages/three.html`, TALL);
    const result = await measure(page, cdp, () => playAll(page));
    await page.close();
    return { ...result, problems };
  },
  async 'idle-3'(context, base) {
    const { page, cdp, problems } = await open(context, `${base}pages/three.html`, TALL);
    const result = await measure(page, cdp, () => new Promise((resolve) => setTimeout(resolve, 1000 * seconds)));
    await page.close();
    return { ...result, problems };
  },
  async drag(context, base) {
    const { page, cdp, problems } = await open(context, `${base}index.html`);
    const from = await goalOnScreen(page, EL);
    await page.evaluate((sel) => {
      window.plans = 0;
      document.querySelector(sel).addEventListener('plateball-plan', () => window.plans++);
    }, EL);
    let moves = 0;
    const result = await measure(page, cdp, async () => {
      moves = await dragInCircle(page, from, { ms: 1000 * seconds });
    });
    const plans = await page.evaluate(() => window.plans);
    await page.close();
    return { ...result, replans_per_s: round(plans / seconds), pointer_moves: moves, problems };
  },
  'drag-shortest': (context, base) => dragShortest(context, base, {}),
  'drag-shortest-main': (context, base) => dragShortest(context, base, { noWorker: true }),
};

const stats = (xs) =>
  xs.length ? { n: xs.length, p50: round(percentile(xs, 50)), p95: round(percentile(xs, 95)), max: round(Math.max(...xs)) } : null;

/**
 * Drag the ghost with the shortest planner. The worker (when there is one)
 * gets a second of dragging to load its module first; then `seconds` are
 * measured. The goals planned during the drag are planned again on the
 * main thread afterwards, to time what a re-plan there would cost.
 */
async function dragShortest(context, base, { noWorker }) {
  const { page, cdp, problems } = await open(context, `${base}index.html`, null, { noWorker });
  await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    el.setAttribute('planner', 'shortest');
    window.shortest = [];
    el.addEventListener('plateball-plan', (e) => {
      if (e.detail.planner === 'shortest') window.shortest.push({ goal: e.detail.goal, us: e.detail.solve_time_us });
    });
  }, EL);
  let from = await goalOnScreen(page, EL);
  await dragInCircle(page, from, { ms: 1000 }); // the worker loads its module meanwhile
  await page.evaluate(() => (window.shortest = []));
  from = await goalOnScreen(page, EL);
  let moves = 0;
  const result = await measure(page, cdp, async () => {
    moves = await dragInCircle(page, from, { ms: 1000 * seconds });
  });
  const plans = await page.evaluate(() => window.shortest);
  // The same goals, planned on the main thread one by one.
  const main = await page.evaluate(async (goals) => {
    const { loadPlanner } = await import('/js/planner.js');
    const { plan } = await loadPlanner();
    const start = { position: [0, 0], orientation: [1, 0, 0, 0] };
    const times = [];
    for (const goal of goals) {
      const t0 = performance.now();
      plan({ start, goal, planner: 'shortest' });
      times.push(performance.now() - t0);
    }
    return times;
  }, plans.map((p) => p.goal));
  await page.close();
  return {
    ...result,
    worker: !noWorker,
    replans_per_s: round(plans.length / seconds),
    pointer_moves: moves,
    replan_core_ms: stats(plans.map((p) => p.us / 1000)),
    main_thread_replan_ms: stats(main),
    problems,
  };
}

const versions = [['this', path.join(repo, 'www')]];
if (args.compare) versions.unshift(['compare', path.join(path.resolve(args.compare), 'www')]);
const servers = [];
for (const [name, www] of versions) servers.push([name, www, await serveStatic({ '/': www, '/pages/': PAGES })]);
const browser = await launchChromium();
try {
  for (const scenario of Object.keys(SCENARIOS)) {
    if (only && !only.includes(scenario)) continue;
    // Versions alternate within a scenario, so that a slow spell of the machine hits both.
    for (const [code, www, server] of servers) {
      const { problems = [], ...result } = await SCENARIOS[scenario](browser.context, server.url('/'));
      const line = { scenario, code, www: path.relative(process.cwd(), www) || '.', seconds, ...result };
      if (problems.length) line.problems = problems;
      console.log(JSON.stringify(line));
    }
  }
} finally {
  await browser.close();
  for (const [, , server] of servers) await server.close();
}
