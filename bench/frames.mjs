// Frame times of the playground in Chromium (the e2e tests only check that
// frames keep coming; this measures how fast they come).
//
//   node bench/frames.mjs [--seconds 5] [--shape JSON]
//
// Serves www/ and launches Debian's Chromium as tests/e2e/helpers.mjs does
// (the wasm must be built: scripts/build-wasm.sh). For the ball and for a
// body (--shape; default the prolate spheroid), each on a fresh index.html:
//   drag  the goal ghost is dragged in a smooth circle with the mouse, one
//         move per display frame: every move re-plans;
//   play  the maneuver plays at 1× (restarting at its end).
// requestAnimationFrame timestamps are recorded in the page, and one JSON
// line per scenario is printed: frames, p50_ms / p95_ms / max_ms of the gaps
// between frames, and for the drag the re-plans per second. Headless
// Chromium paces frames at 60 Hz, so 16.7 ms is the best a gap can be.

import { parseArgs } from 'node:util';
import {
  dragInCircle,
  frameGaps,
  goalOnScreen,
  openPage,
  percentile,
  playgroundsReady,
  recordFrames,
  startBrowser,
} from '../tests/e2e/helpers.mjs';

const { values: args } = parseArgs({
  options: {
    seconds: { type: 'string', default: '5' },
    shape: { type: 'string', default: '{"kind":"spheroid","equatorial":1,"polar":1.6}' },
  },
});
const seconds = Number(args.seconds);
if (!(seconds > 0)) throw new Error(`--seconds must be a positive number, got ${args.seconds}`);
const body = JSON.parse(args.shape);

const EL = 'plate-ball-playground';
const BALL = { kind: 'sphere', radius: 1 };

/** Open the playground with `shape`, planned and paused; resolves with the page and its time to first frame. */
async function openPlayground(context, baseUrl, shape) {
  const { page, problems } = await openPage(context, `${baseUrl}index.html`);
  // Time to the first frame that shows a plan: wasm load + first plan + draw.
  const firstFrame = await page.evaluate(
    (sel) =>
      new Promise((resolve) => {
        customElements.whenDefined('plate-ball-playground').then(() => {
          document.querySelector(sel).ready.then(() => requestAnimationFrame(() => resolve(performance.now())));
        });
      }),
    EL,
  );
  await playgroundsReady(page);
  await page.evaluate(
    ([sel, shape]) =>
      new Promise((resolve, reject) => {
        const el = document.querySelector(sel);
        el.pause();
        if (JSON.stringify(el.shape) === JSON.stringify(shape)) return resolve();
        el.addEventListener('plateball-plan', () => resolve(), { once: true });
        el.addEventListener('plateball-error', (e) => reject(new Error(e.detail.message)), { once: true });
        el.shape = shape;
      }),
    [EL, shape],
  );
  return { page, problems, firstFrame };
}

/** Frame-gap figures of a recording. */
function figures(recording) {
  const gaps = frameGaps(recording).slice(1, -1); // between frames only
  const round = (x) => Math.round(x * 10) / 10;
  return {
    frames: recording.times.length,
    p50_ms: round(percentile(gaps, 50)),
    p95_ms: round(percentile(gaps, 95)),
    max_ms: round(Math.max(...gaps)),
  };
}

async function drag(context, baseUrl, shape) {
  const { page, problems, firstFrame } = await openPlayground(context, baseUrl, shape);
  const from = await goalOnScreen(page, EL);
  await page.evaluate((sel) => {
    window.plans = 0;
    document.querySelector(sel).addEventListener('plateball-plan', () => window.plans++);
  }, EL);
  const stop = await recordFrames(page);
  const moves = await dragInCircle(page, from, { ms: 1000 * seconds });
  const recording = await stop();
  const plans = await page.evaluate(() => window.plans);
  await page.close();
  const elapsed = (recording.to - recording.from) / 1000;
  return {
    ...figures(recording),
    replans_per_s: Math.round((10 * plans) / elapsed) / 10,
    pointer_moves: moves,
    first_frame_ms: Math.round(firstFrame),
    problems,
  };
}

async function play(context, baseUrl, shape) {
  const { page, problems } = await openPlayground(context, baseUrl, shape);
  const stop = await recordFrames(page);
  await page.evaluate(
    ([sel, ms]) => {
      const el = document.querySelector(sel);
      // Keep playing for the whole measurement, however short the maneuver.
      el.addEventListener('plateball-end', () => {
        el.seek(0);
        el.play();
      });
      el.seek(0);
      el.play();
      return new Promise((resolve) => setTimeout(resolve, ms));
    },
    [EL, 1000 * seconds],
  );
  const recording = await stop();
  await page.close();
  return { ...figures(recording), problems };
}

const browser = await startBrowser();
try {
  const { context, baseUrl } = browser;
  const bodies = JSON.stringify(body) === JSON.stringify(BALL) ? [BALL] : [BALL, body];
  for (const shape of bodies) {
    for (const [scenario, run] of [['drag', drag], ['play', play]]) {
      const { problems, ...result } = await run(context, baseUrl, shape);
      if (problems.length) result.problems = problems;
      console.log(JSON.stringify({ scenario, shape, seconds, ...result }));
    }
  }
} finally {
  await browser.close();
}
