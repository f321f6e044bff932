// Benchmark of the Node (wasm) build against the native binary.
//
//   node bench/wasm-bench.mjs [--n N] [--seed S] [--planner NAME]
//
// Plans N seeded goals (start: identity at the origin, radius 1; goal:
// orientation uniform on SO(3) by Shoemake's method, position uniform in
// [-5, 5]²) through pkg/node, timing each call *including* the JS <-> wasm
// conversion of the request and the maneuver, as a JS caller pays it.
// Then runs `target/release/plateball bench --n N --seed S` (built by
// `cargo build --release`; this script builds it if it is missing) and prints
// both results and the ratio of the medians (wasm / native).
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { performance } from 'node:perf_hooks';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { percentile, splitmix64, uniformQuaternion } from './goals.mjs';
import { plan } from '../pkg/node/plateball.js';

const repo = join(dirname(fileURLToPath(import.meta.url)), '..');
const { values: args } = parseArgs({
  options: {
    n: { type: 'string', default: '1000' },
    seed: { type: 'string', default: '1' },
    planner: { type: 'string', default: 'auto' },
  },
});
const n = Number(args.n);
const seed = BigInt(args.seed);
if (!Number.isInteger(n) || n < 1) throw new Error(`--n must be a positive integer, got ${args.n}`);



// Same generator, seed and draw order (orientation, then x, y) as the crate's
// bench_goals(), so both sides plan the same goals.
const rand = splitmix64(seed);
const requests = Array.from({ length: n }, () => {
  const orientation = uniformQuaternion(rand);
  const position = [10 * rand() - 5, 10 * rand() - 5];
  return {
    start: { position: [0, 0], orientation: [1, 0, 0, 0] },
    goal: { position, orientation },
    radius: 1,
    ...(args.planner === 'auto' ? {} : { planner: args.planner }),
  };
});

// Warm up the JIT and the wasm tier-up on a few requests before timing.
for (const r of requests.slice(0, Math.min(20, n))) plan(r);

const times = [];
let failures = 0;
for (const r of requests) {
  const t0 = performance.now();
  try {
    plan(r);
  } catch {
    failures++;
  }
  times.push((performance.now() - t0) * 1000);
}
times.sort((a, b) => a - b);
const round = (x, digits = 1) => Math.round(x * 10 ** digits) / 10 ** digits;
const wasm = {
  n,
  median_us: round(percentile(times, 0.5)),
  p95_us: round(percentile(times, 0.95)),
  p99_us: round(percentile(times, 0.99)),
  success_rate: (n - failures) / n,
  planner: args.planner,
};
console.log(JSON.stringify({ build: 'wasm', ...wasm }));

// The native benchmark, on the same n and seed (so the same goals).
const targetDir = process.env.CARGO_TARGET_DIR || join(repo, 'target');
const exe = join(targetDir, 'release', process.platform === 'win32' ? 'plateball.exe' : 'plateball');
if (!existsSync(exe)) {
  console.error('wasm-bench: building the native binary (cargo build --release)');
  execFileSync('cargo', ['build', '--release', '--bin', 'plateball'], { cwd: repo, stdio: 'inherit' });
}
// `plateball bench` exits 1 when a goal failed but still prints its report.
let report;
try {
  const planner = args.planner === 'auto' ? [] : ['--planner', args.planner];
  report = execFileSync(exe, ['bench', '--n', String(n), '--seed', String(seed), ...planner], {
    encoding: 'utf8',
  });
} catch (e) {
  if (!e.stdout) throw e;
  report = e.stdout;
}
const native = JSON.parse(report);
console.log(JSON.stringify({ build: 'native', ...native }));
console.log(JSON.stringify({ median_ratio_wasm_over_native: round(wasm.median_us / native.median_us, 2) }));
