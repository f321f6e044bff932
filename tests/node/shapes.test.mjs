// The shape API of the Node build: plans for non-round bodies,
// samples with the body's pose, shape_info, pose and lie.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadPkg, IDENTITY, axisAngle, assertClose, assertSameRotation } from './helpers.mjs';

const { plan, sample, trace, shape_info, pose, lie } = await loadPkg();

const PROLATE = { kind: 'spheroid', equatorial: 1, polar: 2 };
const EGG = { kind: 'egg', equatorial: 1, polar: 1.3, taper: 0.2 };
const CYLINDER = { kind: 'cylinder', radius: 1, height: 2 };
const GOAL = { position: [2.5, -1], orientation: axisAngle([1, 0.4, 0], 1.9) };
const LYING = { position: [0, 0], orientation: axisAngle([0, 1, 0], Math.PI / 2) };

for (const shape of [PROLATE, EGG]) {
  test(`a ${shape.kind} plan reaches its goal and carries its shape`, () => {
    const m = plan({ shape, start: LYING, goal: GOAL });
    assert.deepEqual(m.shape, shape);
    assert.ok(m.end_error.position <= 1e-9 && m.end_error.rotation <= 1e-9, JSON.stringify(m.end_error));
    const end = sample(m, m.duration);
    assertClose(end.position, GOAL.position, 1e-9, 'end contact point');
    assertSameRotation(end.orientation, GOAL.orientation, 1e-9, 'end orientation');
    // The contact point is on the plate below the body: centre + R·contact.
    const p = pose(shape, { position: end.position, orientation: end.orientation });
    assertClose(end.centre, p.centre, 1e-9, 'centre from sample and from pose');
    assert.ok(Math.abs(end.plate_height - p.top_world[2]) <= 1e-9, 'plate height is the top contact height');
  });
}

test('the upper plate follows an egg up and down along a trace', () => {
  const m = plan({ shape: EGG, start: LYING, goal: GOAL });
  const tr = trace(m, 10);
  const n = tr.t.length;
  assert.equal(tr.centre.length, 3 * n);
  assert.equal(tr.plate_height.length, n);
  const lo = Math.min(...tr.plate_height);
  const hi = Math.max(...tr.plate_height);
  assert.ok(hi - lo > 1e-3, `plate height varies: ${lo}..${hi}`);
  assert.ok(lo > 1.5 && hi < 3.2, `plate height within the egg's widths: ${lo}..${hi}`);
});

test('shape_info samples the meridian and says what can be planned', () => {
  const info = shape_info(PROLATE);
  assert.equal(info.kind, 'spheroid');
  assert.equal(info.size, 1);
  assert.ok(info.closed && info.plannable);
  assert.equal(info.rho.length, info.h.length);
  // Tips on the axis, widest at the equator, height ±c.
  assertClose([info.rho[0], info.h[0]], [0, -2], 1e-12, 'south tip');
  const mid = (info.rho.length - 1) / 2;
  assertClose([info.rho[mid], info.h[mid]], [1, 0], 1e-12, 'equator');
  const cyl = shape_info(CYLINDER);
  assert.equal(cyl.plannable, false);
  assert.match(cyl.error, /cannot be steered/);
});

test('lie gives [2,3,5] for a spheroid and [2,2] with a reason for a cylinder', () => {
  const a = lie(PROLATE, axisAngle([1, 0, 0], 1.0));
  assert.deepEqual(a.growth_vector, [2, 3, 5]);
  assert.equal(a.controllable, true);
  assert.equal(typeof a.explanation, 'string');
  const c = lie(CYLINDER, undefined);
  assert.deepEqual(c.growth_vector, [2, 2]);
  assert.equal(c.controllable, false);
  assert.match(c.reason, /developable|involutive/);
});

test('bad shapes are errors that name the field, and nothing panics', () => {
  const bad = [
    [CYLINDER, /cannot be steered/],
    [{ kind: 'sphere', radius: 1, polar: 2 }, /^shape: .*polar/],
    [{ kind: 'blob' }, /^shape\.kind: must be one of/],
    [{ kind: 'spheroid', equatorial: 1, polar: -2 }, /^shape\.polar/],
    [{ kind: 'profile', radii: [1, 1, 0.5, 1, 1] }, /not strictly convex/],
    [7, /^shape: expected an object/],
  ];
  // assert.throws tests a RegExp against String(error) ("Error: …"): match
  // the message itself, so that ^ means the field name comes first.
  const says = (pattern) => (e) => e instanceof Error && pattern.test(e.message);
  for (const [shape, message] of bad) {
    assert.throws(() => plan({ shape, start: IDENTITY, goal: GOAL }), says(message), JSON.stringify(shape));
  }
  const both = { shape: { kind: 'sphere', radius: 2 }, radius: 1, start: IDENTITY, goal: GOAL };
  assert.throws(() => plan(both), says(/^radius/));
  assert.throws(() => shape_info({ kind: 'egg' }), says(/^shape: /));
  assert.throws(() => lie(PROLATE, [1, 0, 0]), says(/^orientation/));
  // The module still works after the errors.
  assert.ok(plan({ shape: PROLATE, start: LYING, goal: GOAL }).segments.length > 0);
});
