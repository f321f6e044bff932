// The "Execute with disturbances" panel's logic (www/js/disturb.js), without
// a browser: reading the `disturbance`, `controller` and `seed` settings,
// the simulate requests built from them, the hash entries, sampling two runs
// and the ghost on one clock, playback, and the words of the readout. The
// last tests run the Node build's simulate() through it.

import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { test } from 'node:test';
import {
  advanceExecution,
  CORE_DISTURBANCE,
  createExecution,
  defaultSettings,
  errorWords,
  executionFrame,
  executionFromHash,
  executionKey,
  executionRequests,
  executionState,
  executionToHash,
  figure,
  parseController,
  parseDisturbance,
  parseSeed,
  pauseExecution,
  playExecution,
  readExecutionState,
  runExecution,
  sampleTrack,
  seekExecution,
  setExecution,
  SLIDERS,
  sliderSetting,
  sliderValue,
  slerp,
  verdictOf,
} from '../../www/js/disturb.js';
import { hashToState, stateToHash } from '../../www/js/hash.js';
import { axisAngle, IDENTITY, repo } from './helpers.mjs';

const PLAN = {
  start: IDENTITY,
  goal: { position: [2, 1], orientation: axisAngle([0, 0, 1], Math.PI / 2) },
  shape: { kind: 'sphere', radius: 1 },
  planner: 'auto',
  segments: null,
};

test('disturbance: every field the core defaults is written out; types and names are checked', () => {
  assert.deepEqual(parseDisturbance('{"radius_error":0.1}'), { ...CORE_DISTURBANCE, radius_error: 0.1 });
  assert.deepEqual(parseDisturbance({ slip: { uniform: [0, 0.05] } }).slip, { uniform: [0, 0.05] });
  assert.deepEqual(parseDisturbance({ spin: null }), CORE_DISTURBANCE);
  for (const [value, message] of [
    ['{"radius_error":', /^disturbance: not valid JSON/],
    ['[1,2]', /^disturbance: expected an object/],
    ['{"jitter":1}', /^disturbance: unknown field "jitter", expected one of slip, spin, radius_error/],
    ['{"slip":"lots"}', /^disturbance\.slip: expected a number or \{"uniform": \[low, high\]\}, got "lots"/],
    ['{"slip":{"uniform":[0]}}', /^disturbance\.slip: expected a number or/],
    ['{"contact_rate":{"uniform":[1,2]}}', /^disturbance\.contact_rate: expected a number/],
    ['{"orientation_noise":"1°"}', /^disturbance\.orientation_noise: expected a number, got "1°"/],
  ]) {
    assert.throws(() => parseDisturbance(value), { message }, value);
  }
  // The name given is the one in the message (a state key, a hash entry).
  assert.throws(() => parseDisturbance('{', 'state.disturbance'), { message: /^state\.disturbance: not valid JSON/ });
});

test('controller: kind is required and one of the three; only given fields are kept', () => {
  assert.deepEqual(parseController('{"kind":"replan","rate":50}'), { kind: 'replan', rate: 50 });
  assert.deepEqual(parseController({ kind: 'contact-tracking', gain: 4, name: 'CT' }), { kind: 'contact-tracking', gain: 4, name: 'CT' });
  for (const [value, message] of [
    ['not json', /^controller: not valid JSON/],
    ['{"rate":10}', /^controller\.kind: missing field/],
    ['{"kind":"pid"}', /^controller\.kind: must be one of "open-loop", "contact-tracking", "replan", got "pid"/],
    ['{"kind":"replan","rate":"fast"}', /^controller\.rate: expected a number, got "fast"/],
    ['{"kind":"replan","max_corrections":1.5}', /^controller\.max_corrections: expected a whole number/],
    ['{"kind":"replan","horizon":3}', /^controller: unknown field "horizon"/],
  ]) {
    assert.throws(() => parseController(value), { message }, value);
  }
});

test('seed: a whole number from text or a number', () => {
  assert.equal(parseSeed('7'), 7);
  assert.equal(parseSeed(0), 0);
  for (const bad of ['', 'x', -1, 1.5, 2 ** 53]) assert.throws(() => parseSeed(bad), { message: /^seed: expected a whole number/ });
});

test('requests: open loop at the chosen rate first, then the chosen controller; a ball of radius 1 sends no radius', () => {
  const settings = { ...defaultSettings(), controller: { kind: 'replan', rate: 50 }, seed: 3 };
  const [open, closed] = executionRequests(PLAN, settings);
  assert.deepEqual(open.controller, { kind: 'open-loop', rate: 50 });
  assert.deepEqual(closed.controller, { kind: 'replan', rate: 50 });
  for (const r of [open, closed]) {
    assert.equal(r.seed, 3);
    assert.equal(r.planner, 'auto');
    assert.equal('radius' in r, false);
    assert.equal('segments' in r, false);
    assert.deepEqual(r.disturbance, settings.disturbance);
  }
  assert.equal(executionRequests({ ...PLAN, shape: { kind: 'sphere', radius: 2 } }, settings)[0].radius, 2);
  // Open loop chosen: one run. Another body: sent as a shape (the core refuses it by name).
  assert.equal(executionRequests(PLAN, { ...settings, controller: { kind: 'open-loop' } }).length, 1);
  assert.deepEqual(executionRequests({ ...PLAN, shape: { kind: 'spheroid', equatorial: 1, polar: 2 } }, settings)[0].shape.kind, 'spheroid');
  assert.notEqual(executionKey(PLAN, settings), executionKey(PLAN, { ...settings, seed: 4 }));
});

test('hash: the execution keys round-trip through stateToHash and hashToState', () => {
  const exec = {
    disturbance: parseDisturbance({ radius_error: 0.1, slip: { uniform: [0, 0.05] }, orientation_noise: Math.PI / 180, orientation_rate: 10 }),
    controller: { kind: 'contact-tracking', rate: 50, gain: 4, name: 'tracking, fast' },
    seed: 12,
  };
  const state = { start: IDENTITY, goal: PLAN.goal, shape: PLAN.shape, planner: 'auto', segments: null, camera: null, t: 0, ...exec };
  const hash = stateToHash(state);
  assert.match(hash, /disturbance=slip:0~0\.05,spin:0,radius_error:0\.1,/);
  assert.match(hash, /controller=contact-tracking,rate:50,gain:4,name:tracking%252C%2520fast/);
  assert.match(hash, /&seed=12/);
  const back = hashToState(hash);
  assert.deepEqual(back.problems, []);
  assert.deepEqual(back.state.controller, exec.controller);
  assert.equal(back.state.seed, 12);
  assert.deepEqual(back.state.disturbance.slip, { uniform: [0, 0.05] });
  assert.ok(Math.abs(back.state.disturbance.orientation_noise - Math.PI / 180) < 1e-7);
  // Written again, the same text (6 significant digits are a fixed point).
  assert.equal(stateToHash({ ...state, ...back.state }), hash);
  // Without an execution, no execution keys.
  assert.doesNotMatch(stateToHash({ ...state, disturbance: undefined, controller: undefined, seed: undefined }), /disturbance|controller|seed/);
  // Unreadable entries are reported, the rest used.
  const bad = new URLSearchParams('disturbance=slip:x&controller=pid&seed=-2');
  const out = {};
  const problems = [];
  executionFromHash(bad, out, problems);
  assert.deepEqual(problems, ['disturbance', 'controller', 'seed']);
  assert.deepEqual(out, {});
});

test('state: nothing reported before an execution; setState keys are read by name', () => {
  const ex = createExecution();
  assert.equal(executionState(ex), null);
  ex.active = true;
  const s = executionState(ex);
  assert.deepEqual(s, defaultSettings());
  s.disturbance.slip = 0.4; // a copy
  assert.equal(ex.settings.disturbance.slip, 0.02);
  assert.deepEqual(readExecutionState({ seed: '5' }), { seed: 5 });
  assert.throws(() => readExecutionState({ controller: '{}' }), { message: /^controller\.kind: missing field/ });
});

/** A track of constant angular velocity ω about z and velocity v, sampled every dt. */
function track(n, dt, v, omega, t0 = 0) {
  const times = new Float64Array(n);
  const position = new Float64Array(2 * n);
  const orientation = new Float64Array(4 * n);
  for (let i = 0; i < n; i++) {
    const t = i * dt;
    times[i] = t0 + t;
    position[2 * i] = v[0] * t;
    position[2 * i + 1] = v[1] * t;
    orientation.set(axisAngle([1, 2, 2], omega * t), 4 * i);
  }
  return { times, position, orientation, duration: t0 + (n - 1) * dt };
}

test('sampling: exact between samples of a constant motion, at rest before and after', () => {
  const tr = track(11, 0.1, [1, -0.5], 2);
  const mid = sampleTrack(tr, 0.25);
  assert.ok(Math.abs(mid.position[0] - 0.25) < 1e-12 && Math.abs(mid.position[1] + 0.125) < 1e-12);
  const want = axisAngle([1, 2, 2], 0.5);
  for (let k = 0; k < 4; k++) assert.ok(Math.abs(mid.orientation[k] - want[k]) < 1e-12, `q[${k}]`);
  assert.equal(mid.index, 2);
  assert.equal(mid.done, false);
  assert.deepEqual(sampleTrack(tr, -1).position.map(Math.abs), [0, 0]);
  const end = sampleTrack(tr, 5);
  assert.equal(end.done, true);
  assert.ok(Math.abs(end.position[0] - 1) < 1e-12);
  // slerp takes the short way: q and -q are one rotation.
  const q = axisAngle([0, 0, 1], 0.2);
  const r = slerp(q, q.map((x) => -x), 0.5);
  assert.ok(Math.abs(Math.abs(r[0]) - q[0]) < 1e-12);
});

/** An execution of two synthetic runs of different lengths and a ghost. */
function synthetic() {
  const ex = createExecution();
  const deg = Math.PI / 180;
  const runA = { ...track(21, 0.1, [1, 0], 1), kind: 'open-loop', positionError: 0.5, rotationError: 12 * deg };
  const runB = { ...track(31, 0.1, [0.6, 0.2], 0.5), kind: 'replan', positionError: 0.005, rotationError: 0.4 * deg };
  const ghost = track(21, 0.1, [1, 0.1], 1);
  setExecution(ex, { runs: [runA, runB], ghost, duration: 3 }, 'k');
  return ex;
}

test('two runs and the ghost play on one clock; the shorter rests at its end', () => {
  const ex = synthetic();
  assert.equal(ex.speed, 1); // 3 s plays in real time (never slower)
  const f = executionFrame(ex, 2.5);
  assert.equal(f.runs[0].done, true);
  assert.equal(f.runs[1].done, false);
  assert.equal(f.ghost.done, true);
  assert.ok(Math.abs(f.runs[1].position[0] - 1.5) < 1e-12);
  // Playback on the wall clock (ms).
  assert.equal(playExecution(ex, 1000), true);
  assert.equal(advanceExecution(ex, 2000), false);
  assert.ok(Math.abs(ex.t - 1) < 1e-12);
  pauseExecution(ex, 2500);
  assert.ok(Math.abs(ex.t - 1.5) < 1e-12);
  seekExecution(ex, 99, 3000);
  assert.equal(ex.t, 3);
  playExecution(ex, 4000); // from the start again
  assert.equal(ex.t, 0);
  assert.equal(advanceExecution(ex, 8000), true);
  assert.equal(ex.playing, false);
  assert.equal(ex.t, 3);
  // A long execution is played faster, in about PLAY_SECONDS.
  setExecution(ex, { runs: ex.runs, ghost: ex.ghost, duration: 40 }, 'k');
  assert.equal(ex.speed, 5);
});

test('words: errors in radii and degrees, the verdict compares the runs', () => {
  const [open, closed] = synthetic().runs;
  assert.equal(errorWords(open), '0.5 radii and 12° from the goal');
  assert.equal(errorWords(closed), '5.0·10⁻³ radii and 0.4° from the goal');
  assert.equal(verdictOf([open, closed]), "Re-planning ends 100× closer to the goal's position and 30× closer to its orientation than open loop.");
  assert.equal(
    verdictOf([open, { ...closed, positionError: 0.4, rotationError: 1 }]),
    "Re-planning ends about as close to the goal's position and farther to its orientation than open loop.",
  );
  // A radius error alone: open loop on the goal's position (to rounding), turned wrong.
  assert.match(verdictOf([{ ...open, positionError: 5e-15 }, closed]), /^Open loop reaches the goal's position .* turned 12° wrong; Re-planning ends 30× closer to the goal's orientation\.$/);
  assert.equal(errorWords({ positionError: 5e-15, rotationError: 2e-3 }), '0 radii and 0.115° from the goal');
  assert.equal(verdictOf([{ ...open, positionError: 0, rotationError: 0 }, closed]), 'Both end on the goal: nothing disturbs this plate.');
  assert.equal(figure(1234.5), '1235');
  assert.equal(figure(0), '0');
});

test('sliders: shown in percent, radii and degrees, set back exactly in request units', () => {
  const d = defaultSettings().disturbance;
  const by = Object.fromEntries(SLIDERS.map((s) => [s.field, s]));
  assert.ok(Math.abs(sliderValue(by.radius_error, d) - 10) < 1e-12);
  assert.ok(Math.abs(sliderValue(by.orientation_noise, d) - 1) < 1e-12);
  assert.equal(sliderValue(by.contact_noise, d, 2), 0.0025);
  assert.equal(sliderSetting(by.contact_noise, 0.0025, 2), 0.005);
  assert.ok(Math.abs(sliderSetting(by.radius_error, 10) - 0.1) < 1e-15);
  assert.equal(sliderValue(by.slip, { slip: { uniform: [0, 0.04] } }), 2);
});

const pkgFile = join(repo, 'pkg', 'node', 'plateball.js');
const pkg = existsSync(pkgFile) ? await import(pkgFile) : null;
const withSimulate = pkg?.simulate ? {} : { skip: 'the Node build has no simulate() (run scripts/build-wasm.sh)' };

test('with the core: a 10 % radius error turns open loop wrong, re-planning with a camera ends on the goal', withSimulate, () => {
  const ex = createExecution();
  ex.settings.disturbance = parseDisturbance({ radius_error: 0.1, orientation_rate: 10 });
  const out = runExecution(ex, pkg, PLAN);
  assert.equal(out.error, undefined, out.error);
  const [open, replan] = out.detail.runs;
  assert.equal(open.controller, 'open-loop');
  assert.equal(replan.controller, 'replan');
  // The centre moves u/2 whatever the radius: open loop is on the goal's
  // position, but a larger ball turns less (by L/(1.1 r) instead of L/r).
  assert.ok(open.position_error < 1e-9, `open loop ends ${open.position_error} radii off`);
  assert.ok(open.rotation_error_deg > 5, `open loop ends ${open.rotation_error_deg}° off`);
  assert.ok(replan.rotation_error_deg < open.rotation_error_deg / 100, `replan ${replan.rotation_error_deg}° vs open ${open.rotation_error_deg}°`);
  assert.ok(replan.position_error < 1e-6, `replan ${replan.position_error} radii`);
  assert.match(verdictOf(ex.runs), /^Open loop reaches the goal's position/);
  // Slip moves the centre too: then open loop is off the goal's position.
  ex.settings.disturbance = parseDisturbance({ slip: 0.05, orientation_rate: 10 });
  const slipped = runExecution(ex, pkg, PLAN).detail.runs;
  assert.ok(slipped[0].position_error > 0.05 && slipped[1].position_error < slipped[0].position_error / 10, JSON.stringify(slipped));
  // The ghost follows the plan: at the end it is on the goal.
  const end = executionFrame(ex, ex.duration).ghost.position;
  assert.ok(Math.hypot(end[0] - 2, end[1] - 1) < 1e-6, `ghost ends at ${end}`);
  // The runs' last states are the core's true finals.
  for (const run of ex.runs) {
    const last = sampleTrack(run, run.duration).position;
    assert.deepEqual(last, run.trueFinal.position);
  }
});

test('with the core: the same seed gives the same runs; a refused setting names its field and keeps the last good one', withSimulate, () => {
  const a = createExecution();
  const b = createExecution();
  const first = runExecution(a, pkg, PLAN).detail;
  assert.deepEqual(runExecution(b, pkg, PLAN).detail, first);
  b.settings.seed = 2;
  assert.notDeepEqual(runExecution(b, pkg, PLAN).detail.runs[1].position_error, first.runs[1].position_error);
  b.settings.disturbance = parseDisturbance({ slip: 0.9 });
  const refused = runExecution(b, pkg, PLAN);
  assert.match(refused.error, /^disturbance\.slip: must be in \[-0\.5, 0\.5\], got 0\.9/);
  assert.equal(b.settings.seed, 2);
  assert.equal(b.settings.disturbance.slip, 0.02);
  const spheroid = runExecution(b, pkg, { ...PLAN, shape: { kind: 'spheroid', equatorial: 1, polar: 2 } });
  assert.match(spheroid.error, /^shape: the disturbed plant is defined for the ball only/);
});
