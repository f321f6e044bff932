// The first plan of a fresh process or page: performance.now() around the
// first plan() after the module is loaded (init() for the page).
//
//   node bench/first-plan.mjs [--runs 10]
//
// Node: each run is a new `node` process importing pkg/node. Browser: each
// run is a fresh page in Debian's Chromium (as tests/e2e do) that imports
// www/pkg, awaits init() and times plan(). Prints one JSON line per
// target with the median and max over the runs, and the second plan's time
// for comparison. Build first: bash scripts/build-wasm.sh.
import { execFileSync } from 'node:child_process';
import { parseArgs } from 'node:util';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { openPage, percentile, startBrowser } from '../tests/e2e/helpers.mjs';

const repo = join(dirname(fileURLToPath(import.meta.url)), '..');
const { values: args } = parseArgs({ options: { runs: { type: 'string', default: '10' } } });
const runs = Number(args.runs);
const REQUEST = {
  start: { position: [0, 0], orientation: [1, 0, 0, 0] },
  goal: { position: [2, 1], orientation: [Math.SQRT1_2, 0, 0, Math.SQRT1_2] },
};

function summary(target, firsts, seconds) {
  const sorted = (xs) => [...xs].sort((a, b) => a - b);
  return JSON.stringify({
    target,
    runs: firsts.length,
    first_plan_median_ms: +percentile(sorted(firsts), 50).toFixed(3),
    first_plan_max_ms: +Math.max(...firsts).toFixed(3),
    second_plan_median_ms: +percentile(sorted(seconds), 50).toFixed(3),
  });
}

// Node: a fresh process per run.
const script = `
const { plan } = require(${JSON.stringify(join(repo, 'pkg', 'node', 'plateball.js'))});
const r = ${JSON.stringify(REQUEST)};
const a = performance.now(); plan(r); const b = performance.now(); plan(r); const c = performance.now();
console.log(JSON.stringify([b - a, c - b]));`;
const node = { firsts: [], seconds: [] };
for (let i = 0; i < runs; i++) {
  const [first, second] = JSON.parse(execFileSync(process.execPath, ['-e', script], { encoding: 'utf8' }));
  node.firsts.push(first);
  node.seconds.push(second);
}
console.log(summary('node', node.firsts, node.seconds));

// Browser: a fresh page per run.
const browser = await startBrowser();
const page = { firsts: [], seconds: [] };
try {
  for (let i = 0; i < runs; i++) {
    // A page that loads nothing of plateball: the module is fresh.
    const { page: p } = await openPage(browser.context, `${browser.baseUrl}pkg/plateball.js`);
    const [first, second] = await p.evaluate(async (request) => {
      const wasm = await import('/pkg/plateball.js');
      await wasm.default();
      const a = performance.now();
      wasm.plan(request);
      const b = performance.now();
      wasm.plan(request);
      return [b - a, performance.now() - b];
    }, REQUEST);
    page.firsts.push(first);
    page.seconds.push(second);
    await p.close();
  }
} finally {
  await browser.close();
}
console.log(summary('chromium', page.firsts, page.seconds));
