// The playground's model (www/js/model.js) with the Node build of the planner
// passed in: the plan transaction, the controllability fallback, and the
// per-frame and control logic that needs no DOM.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { assertClose, axisAngle, loadPkg } from './helpers.mjs';
import {
  adoptManeuver,
  advance,
  glideCamera,
  msToEnd,
  pausePlayback,
  seekPlayback,
  setPlaybackSpeed,
  startPlayback,
  analyseShown,
  attributeChanges,
  BODY_TRACE_SAMPLES,
  goalMoved,
  goalTurned,
  nextSegmentTime,
  parsePlanner,
  parseSegments,
  planWanted,
  profileRadiusChange,
  request,
  requestOf,
  sampleShown,
  shapeParamChange,
} from '../../www/js/model.js';
import { createState, PLAYBACK_RATE, TRACE_SAMPLES } from '../../www/js/state.js';

const pkg = await loadPkg();

const PROLATE = { kind: 'spheroid', equatorial: 1, polar: 1.6 };
const CYLINDER = { kind: 'cylinder', radius: 1, height: 2 };
const GOAL = { position: [2, -1], orientation: axisAngle([1, 0.4, 0], 1.9) };

/** A state that has made its first plan (the default request), as the element does once loaded. */
function plannedState(api = pkg) {
  const state = createState();
  const first = planWanted(state, api, { frame: true });
  assert.ok(first.maneuver, 'the default request plans');
  return state;
}

test('plan transaction, good goal: the state adopts the maneuver, its trace and timing', () => {
  const state = plannedState();
  request(state, { goal: GOAL });
  const outcome = planWanted(state, pkg);
  const m = outcome.maneuver;
  assert.ok(m && !outcome.error);
  assert.equal(state.maneuver, m);
  assert.deepEqual(state.goal, GOAL);
  assert.deepEqual(m.goal.position, GOAL.position);
  assert.equal(state.trace.t.length, pkg.trace(m, TRACE_SAMPLES).t.length, 'traced at the ball rate');
  assert.ok(state.solveMs >= 0 && Number.isFinite(state.solveMs));
  assert.equal(state.segmentStarts.length, m.segments.length + 1);
  assert.ok(Math.abs(state.segmentStarts.at(-1) - m.duration) < 1e-9);
  assert.deepEqual(state.goalPose.centre, [2, -1, 1], 'the ball is posed without a call');
  assert.equal(state.error, null);
  // Shown after sampling: the end of the maneuver is the goal.
  state.t = m.duration;
  sampleShown(state, pkg);
  assertClose(state.current.position, GOAL.position, 1e-9, 'end position');
});

test('plan transaction, bad goal: the error is returned and the state is unchanged', () => {
  const state = plannedState();
  const before = { maneuver: state.maneuver, trace: state.trace, goal: state.goal, t: state.t, goalPose: state.goalPose };
  request(state, { goal: { position: [Number.NaN, 1], orientation: [1, 0, 0, 0] } });
  const outcome = planWanted(state, pkg);
  assert.deepEqual(outcome, { error: { message: 'goal.position[0]: not a finite number (NaN is not JSON)', kind: 'goal' } });
  assert.equal(state.maneuver, before.maneuver, 'the last good plan is kept');
  assert.equal(state.trace, before.trace);
  assert.equal(state.goal, before.goal);
  assert.equal(state.goalPose, before.goalPose);
  assert.equal(state.wanted.goal, before.goal, 'what is wanted is the last good request again');
  assert.equal(state.error, 'goal.position[0]: not a finite number (NaN is not JSON)');
  assert.equal(state.errorKind, 'goal');
  // The next good request plans and clears the error.
  request(state, { goal: GOAL });
  assert.ok(planWanted(state, pkg).maneuver);
  assert.equal(state.error, null);
});

test('plan transaction: a failure after the plan (trace) leaves nothing half adopted', () => {
  const state = plannedState();
  const before = state.maneuver;
  const api = { ...pkg, trace: () => { throw new Error('trace: broken'); } };
  request(state, { goal: GOAL });
  assert.equal(planWanted(state, api).error.message, 'trace: broken');
  assert.equal(state.maneuver, before);
  assert.notDeepEqual(state.goal, GOAL);
});

test('a body: sent as shape, traced at the body rate; a refused profile keeps the last body', () => {
  const state = plannedState();
  request(state, { shape: PROLATE, goal: GOAL });
  const m = planWanted(state, pkg).maneuver;
  assert.deepEqual(m.shape, PROLATE);
  assert.deepEqual(state.shape, PROLATE);
  assert.equal(state.trace.t.length, pkg.trace(m, BODY_TRACE_SAMPLES).t.length);
  assert.ok(state.aim, 'a new body is framed');
  assertClose(state.goalPose.centre, pkg.pose(PROLATE, GOAL).centre, 1e-12, 'goal pose from the core');

  const dented = { kind: 'profile', radii: [1, 1, 1, 1, 0.3, 1, 1, 1, 1] };
  request(state, { shape: dented });
  const outcome = planWanted(state, pkg);
  assert.equal(outcome.error.kind, 'shape');
  assert.match(outcome.error.message, /not strictly convex/);
  assert.deepEqual(state.shape, PROLATE, 'the body stays');
  assert.equal(state.maneuver, m);
  assert.deepEqual(state.draft.shape, dented, 'the editor shows what was asked for');
  assert.match(state.draft.error, /not strictly convex/);
});

test('a cylinder is adopted without a plan, lying on its side', () => {
  const state = plannedState();
  request(state, { shape: CYLINDER });
  const outcome = planWanted(state, pkg);
  assert.match(outcome.unplannable, /a cylinder cannot be steered/);
  assert.equal(state.maneuver, null);
  assert.equal(state.unplannable, outcome.unplannable);
  assert.deepEqual(state.shape, CYLINDER);
  // Lying: the body axis is horizontal, and the lowest point is on the plate.
  const q = state.current.orientation;
  const axisZ = 1 - 2 * (q[1] * q[1] + q[2] * q[2]); // z component of the body z axis in the world
  assert.ok(Math.abs(axisZ) < 1e-9, `axis z ${axisZ}`);
  assert.ok(Math.abs(state.current.centre[2] - 1) < 1e-9, 'centre one radius up');
});

test('requests: a ball is sent as radius, other bodies as shape', () => {
  const base = { start: 's', goal: 'g', planner: 'auto', segments: null };
  assert.deepEqual(requestOf({ ...base, shape: { kind: 'sphere', radius: 1 } }), { start: 's', goal: 'g', planner: 'auto' });
  assert.deepEqual(requestOf({ ...base, shape: { kind: 'sphere', radius: 2 }, segments: 7 }), {
    start: 's', goal: 'g', planner: 'auto', segments: 7, radius: 2,
  });
  assert.deepEqual(requestOf({ ...base, shape: PROLATE }), { start: 's', goal: 'g', planner: 'auto', shape: PROLATE });
});

// ---- attributes and properties follow the core's rules --------------------

test('attributes: JSON that does not parse and non-numeric segments are refused, naming the attribute', () => {
  for (const name of ['start', 'goal', 'shape']) {
    assert.throws(() => attributeChanges(name, '{"position":[0,'), (e) => e.message.startsWith(`${name}: not valid JSON (`));
  }
  assert.equal(attributeChanges('goal', null), null, 'removing start or goal keeps the last one');
  assert.deepEqual(attributeChanges('shape', null), { shape: { kind: 'sphere', radius: 1 } });
  for (const [text, value] of [[null, null], ['', null], ['  ', null], ['7', 7], [' 9 ', 9], ['4', 4], ['5.5', 5.5], ['1e1', 10]]) {
    assert.equal(parseSegments(text), value, `segments=${JSON.stringify(text)}`);
  }
  for (const text of ['abc', 'auto', '"7"', '[7]', 'null', 'NaN', '0x10']) {
    assert.throws(() => parseSegments(text), { message: `segments: expected a whole number, got ${JSON.stringify(text)}` });
  }
  assert.equal(parsePlanner(null), 'auto');
  assert.equal(parsePlanner(''), 'auto');
  assert.equal(parsePlanner('Alternating'), 'Alternating', 'passed on as given: the core judges it');
});

/** Plan `changes` on a planned state; returns the outcome and whether the last plan was kept. */
function tryChanges(changes, state = plannedState()) {
  const before = state.maneuver;
  request(state, changes);
  const outcome = planWanted(state, pkg);
  return { outcome, kept: state.maneuver === before, state };
}

test('the core judges what is asked for: norms, segments, planner, shapes, unknown fields', () => {
  const refused = [
    [{ goal: { position: [1, 0], orientation: [2, 0, 0, 0] } }, 'goal', /^goal\.orientation: quaternion norm 2 is not 1 /],
    [{ goal: { position: [1, 0], orientation: [1e-300, 0, 0, 0] } }, 'goal', /^goal\.orientation: quaternion norm 0 is not 1 /],
    [{ start: { position: [0, 0], orientation: [0, 0, 0, 2] } }, 'request', /^start\.orientation: quaternion norm 2/],
    [{ goal: { position: [1, 0], orientation: [1, 0, 0, 0], spin: 1 } }, 'goal', /^goal: unknown field "spin"/],
    [{ goal: { position: [1, 0], orientation: [1, 0, 0] } }, 'goal', /^goal\.orientation: expected an array of 4 numbers/],
    [{ goal: 7 }, 'goal', /^goal: expected an object/],
    [{ segments: 4 }, 'request', /^segments: must be 5, 7 or 9, got 4/],
    [{ segments: 5.5 }, 'request', /^segments: expected a whole number/],
    [{ planner: 'fast' }, 'request', /^planner: must be one of "auto", "alternating", .*got "fast"/],
    [{ shape: { kind: 'sphere', radius: 1, polar: 2 } }, 'shape', /^shape: a sphere has no field `polar`/],
    [{ shape: { kind: 'torus' } }, 'shape', /^shape\.kind: must be one of "sphere", .*got "torus"/],
    [{ shape: 7 }, 'shape', /^shape: expected an object/],
  ];
  for (const [changes, kind, message] of refused) {
    const { outcome, kept, state } = tryChanges(changes);
    assert.ok(outcome.error, `${JSON.stringify(changes)} is refused`);
    assert.equal(outcome.error.kind, kind, JSON.stringify(changes));
    assert.match(outcome.error.message, message);
    assert.ok(kept, 'the last good plan is kept');
    assert.deepEqual(state.shape, { kind: 'sphere', radius: 1 });
    assert.ok(state.draft.shape && state.draft.shape.kind === 'sphere', 'the editor still shows a shape it can show');
  }
  // Not normalised here: a norm within the core's 1e-6 is accepted and kept as given.
  const q = [1 + 5e-7, 0, 0, 0];
  const { outcome, state } = tryChanges({ goal: { position: [1, 0], orientation: q }, segments: 7 });
  assert.ok(outcome.maneuver);
  assert.deepEqual(state.goal.orientation, q);
  assert.equal(outcome.maneuver.segments.filter((seg) => seg.kind !== 'transfer').length, 7);
});

test('a body that cannot be steered still has its request checked by the core', () => {
  const state = plannedState();
  const { outcome, kept } = tryChanges({ shape: CYLINDER, goal: { position: [1, 0], orientation: [2, 0, 0, 0] } }, state);
  assert.match(outcome.error.message, /^goal\.orientation: quaternion norm 2 is not 1/);
  assert.ok(kept);
  assert.deepEqual(state.shape, { kind: 'sphere', radius: 1 }, 'the cylinder is not adopted with that goal');
  assert.match(tryChanges({ shape: CYLINDER, planner: 'fast' }).outcome.error.message, /^planner: /);
});

// ---- the controllability fallback ---------------------------------------

/** A state showing `shape` at orientation q (what the loop analyses). */
function shownState(shape, q) {
  const state = createState();
  state.shape = shape;
  state.current = { orientation: q };
  return state;
}

/** Rotation angle between two unit quaternions. */
const angleBetween = (a, b) => 2 * Math.acos(Math.min(1, Math.abs(a.reduce((s, x, i) => s + x * b[i], 0))));

test('controllability at a spheroid tip: the core analyses beside the tip itself', () => {
  // Identity: the body's south tip touches the plate.
  const state = shownState(PROLATE, [1, 0, 0, 0]);
  analyseShown(state, pkg);
  assert.deepEqual(state.lie.growth_vector, [2, 3, 5]);
  assert.equal(state.lie.singular.pole, true);
  assert.equal(state.lieNote, null, 'no fallback needed');
});

test('controllability fallback: a tip refused by lie() is analysed 1 mrad away', () => {
  // A planner whose lie() refuses the exact tip, as a singular chart would.
  const asked = [];
  const api = {
    ...pkg,
    lie(shape, q) {
      asked.push(q);
      const atTip = q && Math.abs(1 - 2 * (q[1] * q[1] + q[2] * q[2])) > 1 - 1e-12; // body z vertical
      if (atTip) throw new Error('orientation: the contact is at a tip, where the chart is singular');
      return pkg.lie(shape, q);
    },
  };
  const q = [1, 0, 0, 0];
  const state = shownState(PROLATE, q);
  analyseShown(state, api);
  assert.equal(asked.length, 2);
  assert.ok(Math.abs(angleBetween(asked[1], q) - 1e-3) < 1e-12, 'turned 1 mrad');
  assert.ok(Math.abs(asked[1][1]) > 0 && asked[1][2] === 0 && asked[1][3] === 0, 'about world x');
  assert.equal(state.lieNote, 'orientation: the contact is at a tip, where the chart is singular');
  assert.equal(state.lieWhere, 'at an orientation 1 mrad away');
  assert.deepEqual(state.lie.growth_vector, [2, 3, 5]);
  assert.equal(state.lie.singular.pole, false, 'beside the tip');
  assert.equal(state.lieError, null);

  // Analysed once per orientation: the same frame again makes no call.
  analyseShown(state, api);
  assert.equal(asked.length, 2);
  state.current = { orientation: axisAngle([1, 0, 0], 0.5) };
  analyseShown(state, api);
  assert.equal(asked.length, 3);
  assert.equal(state.lieNote, null);
});

test('controllability fallback: a cylinder on its cap is analysed at a generic state', () => {
  const state = shownState(CYLINDER, [1, 0, 0, 0]);
  analyseShown(state, pkg);
  assert.match(state.lieNote, /^orientation: the cylinder would rest on an end cap/);
  assert.equal(state.lieWhere, 'at a generic state of the body');
  assert.deepEqual(state.lie.growth_vector, [2, 2]);
  assert.equal(state.lie.controllable, false);
});

test('controllability: no lie() in the planner is said, not thrown', () => {
  const state = shownState(PROLATE, [1, 0, 0, 0]);
  analyseShown(state, { ...pkg, lie: undefined });
  assert.equal(state.lie, null);
  assert.match(state.lieError, /not available/);
});

// ---- each frame, and the controls' changes -------------------------------

test('playback runs on the wall clock, reaches the end once; the camera glides to its aim', () => {
  const state = plannedState();
  const d = state.duration;
  assert.ok(startPlayback(state, 1000));
  assert.equal(advance(state, 1500), false);
  assert.equal(state.t, 0.5 * PLAYBACK_RATE, 'half a second of playback');
  // Frames skipped (off screen) or stopped (hidden tab): the clock goes on.
  setPlaybackSpeed(state, 2, 2000);
  assert.equal(state.t, 1 * PLAYBACK_RATE);
  assert.ok(Math.abs(msToEnd(state, 2000) - (1000 * (d - state.t)) / (2 * PLAYBACK_RATE)) < 1e-9);
  let ends = 0;
  for (let now = 2000; now < 2000 + 1000 * d && state.playing; now += 50) ends += advance(state, now) ? 1 : 0;
  assert.equal(ends, 1);
  assert.equal(state.t, d);
  assert.equal(state.playing, false);
  assert.equal(advance(state, 1e9), false, 'stopped at the end');
  // Playing again from the end starts over; a seek while playing goes on from there.
  startPlayback(state, 0);
  assert.equal(state.t, 0);
  seekPlayback(state, 1, 100);
  advance(state, 600);
  assert.equal(state.t, 1 + 0.5 * 2 * PLAYBACK_RATE);
  pausePlayback(state, 1100);
  assert.equal(state.t, 1 + 1 * 2 * PLAYBACK_RATE);
  assert.equal(state.playing, false);
  state.aim = { target: [3, 2, 1], distance: 20 };
  for (let i = 0; i < 200 && state.aim; i++) glideCamera(state, 1 / 60);
  assert.equal(state.aim, null, 'arrived');
  assertClose(state.camera.target, [3, 2, 1], 1e-12, 'camera target');
});

test('a maneuver from the CLI is adopted with its start, body and goal; a bad one is refused naming the field', () => {
  const state = plannedState();
  const m = pkg.plan({ start: { position: [1, 1], orientation: [1, 0, 0, 0] }, goal: GOAL, shape: PROLATE });
  const doc = JSON.parse(JSON.stringify(m)); // as a line of `plateball plan` reads
  const outcome = adoptManeuver(state, pkg, doc);
  assert.ok(outcome.maneuver && !outcome.error);
  assert.deepEqual(state.start.position, [1, 1]);
  assert.deepEqual(state.goal, doc.goal, "the document's goal");
  assert.deepEqual(state.shape, PROLATE);
  assert.equal(state.solveMs, null, 'not planned here');
  assert.ok(Math.abs(state.duration - m.duration) < 1e-12);
  const before = state.maneuver;
  for (const [bad, message] of [
    [{ ...doc, segments: 'abc' }, /^maneuver\.segments: expected an array/],
    [{ ...doc, format: 'x' }, /^maneuver\.format: expected "plateball-maneuver\/1"/],
    [{ ...doc, goal: { position: [9, 9], orientation: [1, 0, 0, 0] } }, /^maneuver\.goal: the segments end/],
    [[1, 2], /^maneuver: expected a plateball-maneuver\/1 object, got an array/],
  ]) {
    const refused = adoptManeuver(state, pkg, bad);
    assert.match(refused.error?.message ?? '', message);
    assert.equal(state.maneuver, before, 'the last good maneuver is kept');
  }
});

test('control changes: goal moves keep the orientation, turns keep the position', () => {
  const state = plannedState();
  assert.deepEqual(goalMoved(state, 1, 2).goal, { position: [1, 2], orientation: state.goal.orientation });
  const q = axisAngle([0, 1, 0], 1);
  assert.deepEqual(goalTurned(state, q).goal, { position: state.goal.position, orientation: q });
  assert.equal(profileRadiusChange(state, 0, 1.2), null, 'the ball has no radii to edit');
  assert.deepEqual(shapeParamChange(state, 'radius', 2).shape, { kind: 'sphere', radius: 2 });
  state.draft = { shape: { kind: 'profile', radii: [1, 1, 1] }, info: null, error: null };
  assert.deepEqual(profileRadiusChange(state, 1, 1.5).shape.radii, [1, 1.5, 1]);
  assert.equal(profileRadiusChange(state, 3, 1.5), null, 'no such handle');
  state.t = 0;
  assert.equal(nextSegmentTime(state), state.segmentStarts[1]);
  state.t = state.maneuver.duration;
  assert.equal(nextSegmentTime(state), 0, 'after the last segment: back to the start');
});
