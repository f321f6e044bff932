// What a drag of the goal costs in wasm (Node), planner by planner.
//
//   node bench/drag-replan.mjs [--goals N] [--steps S] [--seed K] [--planners a,b]
//
// A drag is S goals along a circle of radius 1 about a goal, 2π/S apart
// (S = 120: 0.05 radii per step, about what a hand moves the ghost between
// two display frames), the goal's orientation held, as the playground asks
// while its ghost is dragged. N such drags about seeded goals (orientation
// uniform on SO(3), position uniform in [-3, 3]², start the identity at the
// origin). Every step is timed as the page pays it, plan() with the JS <->
// wasm conversion of the request and the maneuver. Under "shortest" the
// playground also plans the auto plan for the faint reference: the
// `shortest+auto` line times the two together.
//
// The core has no warm-start entry point: every step is a full plan of a
// goal a little off the last one. Prints one JSON line per planner:
// {planner, plans, failures, p50_ms, p95_ms, p99_ms, max_ms, over_8ms} of
// the wall time, and cpu_p50_ms, cpu_p95_ms of the process's CPU time per
// step (process.cpuUsage, in µs: the time the planner ran, which other
// processes on a shared machine do not add to).
import { performance } from 'node:perf_hooks';
import { parseArgs } from 'node:util';
import { percentile, splitmix64, uniformQuaternion } from './goals.mjs';
import { plan } from '../pkg/node/plateball.js';

const { values: args } = parseArgs({
  options: {
    goals: { type: 'string', default: '20' },
    steps: { type: 'string', default: '120' },
    seed: { type: 'string', default: '7' },
    planners: { type: 'string', default: 'shortest,shortest+auto,auto,straight,li-canny' },
  },
});
const goals = Number(args.goals);
const steps = Number(args.steps);
if (!Number.isInteger(goals) || goals < 1) throw new Error(`--goals must be a positive integer, got ${args.goals}`);
if (!Number.isInteger(steps) || steps < 2) throw new Error(`--steps must be an integer of at least 2, got ${args.steps}`);

const start = { position: [0, 0], orientation: [1, 0, 0, 0] };
const rand = splitmix64(BigInt(args.seed));
const drags = Array.from({ length: goals }, () => {
  const orientation = uniformQuaternion(rand);
  const [cx, cy] = [6 * rand() - 3, 6 * rand() - 3];
  return Array.from({ length: steps }, (_, i) => {
    const a = (2 * Math.PI * i) / steps;
    return { position: [cx + Math.cos(a) - 1, cy + Math.sin(a)], orientation };
  });
});

// Warm the module up (first calls compile and fill caches).
for (let i = 0; i < 20; i++) plan({ start, goal: drags[0][i % steps], planner: 'shortest' });

const round = (x) => Math.round(x * 1000) / 1000;
for (const name of args.planners.split(',')) {
  const planners = name.split('+');
  const times = [];
  const cpu = [];
  let failures = 0;
  for (const drag of drags) {
    for (const goal of drag) {
      const t0 = performance.now();
      const c0 = process.cpuUsage();
      try {
        for (const planner of planners) plan({ start, goal, planner });
      } catch {
        failures++;
      }
      const c = process.cpuUsage(c0);
      times.push(performance.now() - t0);
      cpu.push((c.user + c.system) / 1000);
    }
  }
  times.sort((a, b) => a - b);
  cpu.sort((a, b) => a - b);
  console.log(
    JSON.stringify({
      planner: name,
      plans: times.length,
      failures,
      p50_ms: round(percentile(times, 0.5)),
      p95_ms: round(percentile(times, 0.95)),
      p99_ms: round(percentile(times, 0.99)),
      max_ms: round(times.at(-1)),
      over_8ms: times.filter((t) => t > 8).length,
      cpu_p50_ms: round(percentile(cpu, 0.5)),
      cpu_p95_ms: round(percentile(cpu, 0.95)),
    }),
  );
}
