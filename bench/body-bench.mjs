// Benchmark of non-round bodies in the Node (wasm) build.
//
//   node bench/body-bench.mjs [--n N] [--seed S] [--shape JSON]
//
// 1. Plans the seeded body pairs of `plateball bench --shape` (same
//    generator, seed and draw order as the crate's body_bench_pairs) through
//    pkg/node and reports the core's solve time (`solve_time_us`, as the CLI
//    does) and the whole call as a JS caller pays it (request and maneuver
//    conversion, plate travel).
// 2. Times `lie(shape, orientation)` at the sampled orientations of one
//    maneuver, as the playground's panel calls it while playing: the first
//    call for the shape and the repeated calls.
import { performance } from 'node:perf_hooks';
import { parseArgs } from 'node:util';
import { percentile, splitmix64, uniformQuaternion } from './goals.mjs';
import { plan, lie } from '../pkg/node/plateball.js';

const { values: args } = parseArgs({
  options: {
    n: { type: 'string', default: '1000' },
    seed: { type: 'string', default: '1' },
    shape: { type: 'string', default: '{"kind":"spheroid","equatorial":1,"polar":2}' },
  },
});
const n = Number(args.n);
const shape = JSON.parse(args.shape);
if (!Number.isInteger(n) || n < 1) throw new Error(`--n must be a positive integer, got ${args.n}`);


// body_bench_pairs(n, seed, size): seed ^ 0x5EED_B0D1; start orientation,
// goal orientation, goal x, goal y (times the body size).
const size = { spheroid: shape.equatorial, sphere: shape.radius }[shape.kind];
if (size === undefined) throw new Error('this script benches spheres and spheroids (their size is known here)');
const rand = splitmix64(BigInt(args.seed) ^ 0x5eedb0d1n);
const requests = Array.from({ length: n }, () => {
  const start = { position: [0, 0], orientation: uniformQuaternion(rand) };
  const orientation = uniformQuaternion(rand);
  const position = [(10 * rand() - 5) * size, (10 * rand() - 5) * size];
  return { shape, start, goal: { position, orientation } };
});

// Warm-up: the surface build and the engine's tier-up, outside the figures.
for (const r of requests.slice(0, Math.min(200, n))) plan(r);

const solve = [];
const call = [];
let ok = 0;
let example = null;
for (const r of requests) {
  const t0 = performance.now();
  const m = plan(r);
  call.push((performance.now() - t0) * 1e3);
  solve.push(m.solve_time_us);
  if (m.end_error.position <= 1e-9 && m.end_error.rotation <= 1e-9) ok++;
  example ??= m;
}
solve.sort((a, b) => a - b);
call.sort((a, b) => a - b);

// lie(): a new shape first (a slightly different body), then the states of
// one maneuver.
// The very first call also pays V8's lazy compilation of the module's lie
// code (once per page); a new shape after that pays only the surface build.
const variant = (f) =>
  shape.kind === 'sphere' ? { ...shape, radius: shape.radius * f } : { ...shape, polar: shape.polar * f };
let t0 = performance.now();
lie(variant(1.0001), undefined);
const firstLie = (performance.now() - t0) * 1e3;
t0 = performance.now();
lie(variant(1.0002), undefined);
const newShapeLie = (performance.now() - t0) * 1e3;
const lieTimes = [];
for (let pass = 0; pass < 3; pass++) {
  for (let i = 0; i < 100; i++) {
    // Orientations turning away from the start's, as while playing.
    const q = example.start.orientation;
    const tilt = [Math.cos(0.01 * i), Math.sin(0.01 * i), 0, 0];
    const o = [
      tilt[0] * q[0] - tilt[1] * q[1],
      tilt[0] * q[1] + tilt[1] * q[0],
      tilt[0] * q[2] - tilt[1] * q[3],
      tilt[0] * q[3] + tilt[1] * q[2],
    ];
    t0 = performance.now();
    lie(shape, o);
    lieTimes.push((performance.now() - t0) * 1e3);
  }
}
lieTimes.sort((a, b) => a - b);
console.log(
  JSON.stringify({
    build: 'wasm (pkg/node)',
    shape,
    n,
    success_rate: ok / n,
    solve_median_us: +percentile(solve, 0.5).toFixed(1),
    solve_p95_us: +percentile(solve, 0.95).toFixed(1),
    solve_p99_us: +percentile(solve, 0.99).toFixed(1),
    call_median_us: +percentile(call, 0.5).toFixed(1),
    call_p95_us: +percentile(call, 0.95).toFixed(1),
    lie_first_call_us: +firstLie.toFixed(1),
    lie_new_shape_us: +newShapeLie.toFixed(1),
    lie_median_us: +percentile(lieTimes, 0.5).toFixed(1),
    lie_max_us: +percentile(lieTimes, 1).toFixed(1),
  }),
);
