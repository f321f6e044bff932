// The Node build (pkg/node) against the JS contract in docs/wasm-api.md.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadPkg, IDENTITY, axisAngle, assertClose, assertSameRotation } from './helpers.mjs';

const { plan, sample, trace, version } = await loadPkg();

const TOL = 1e-9;

// A few goals of different kinds: turn in place, pure translation, both, a
// half turn about a horizontal axis, and a non-unit radius.
const GOALS = [
  { name: 'rotate about z in place', goal: { position: [0, 0], orientation: axisAngle([0, 0, 1], Math.PI / 2) } },
  { name: 'translate only', goal: { position: [2, -1], orientation: [1, 0, 0, 0] } },
  { name: 'doc example', goal: { position: [2, 1], orientation: [Math.SQRT1_2, 0, 0, Math.SQRT1_2] } },
  { name: 'half turn about x', goal: { position: [-3, 0.5], orientation: axisAngle([1, 0, 0], Math.PI) } },
  {
    name: 'radius 0.5, oblique axis',
    radius: 0.5,
    goal: { position: [1.5, 2.5], orientation: axisAngle([1, -2, 0.5], 2.2) },
  },
];

test('version() is the crate version', () => {
  assert.match(version(), /^\d+\.\d+\.\d+/);
});

for (const { name, goal, radius } of GOALS) {
  test(`plan reaches the goal: ${name}`, () => {
    const request = { start: IDENTITY, goal, ...(radius ? { radius } : {}) };
    const m = plan(request);
    assert.equal(m.format, 'plateball-maneuver/1');
    assert.equal(m.radius, radius ?? 1);
    assert.ok(Array.isArray(m.segments) && m.segments.length > 0, 'has segments');
    const total = m.segments.reduce((s, seg) => s + seg.duration, 0);
    assert.ok(Math.abs(total - m.duration) <= 1e-12 * Math.max(1, m.duration), 'durations add up');
    for (const seg of m.segments) assert.ok(['arc', 'line', 'transfer'].includes(seg.kind), `segment kind ${seg.kind}`);

    const end = sample(m, m.duration);
    assertClose(end.position, goal.position, TOL, 'end position');
    assertSameRotation(end.orientation, goal.orientation, TOL, 'end orientation');

    const begin = sample(m, 0);
    assertClose(begin.position, IDENTITY.position, TOL, 'start position');
    assertSameRotation(begin.orientation, IDENTITY.orientation, TOL, 'start orientation');
    // The contact point lies on the ball.
    assert.ok(Math.abs(Math.hypot(...end.contact) - m.radius) <= TOL, '|contact| = radius');
  });
}

for (const { name, goal, radius } of GOALS) {
  test(`the shortest planner reaches the goal without a corner: ${name}`, () => {
    const request = { start: IDENTITY, goal, planner: 'shortest', ...(radius ? { radius } : {}) };
    const m = plan(request);
    assert.equal(m.planner, 'shortest');
    assert.equal(m.smooth, true);
    assert.equal(m.plate_stops, 0);
    const o = m.optimality;
    assert.equal(o.family, 'g1-arcs');
    assert.equal(o.pieces, 16);
    assert.ok(o.kkt_residual <= 1e-6, `kkt ${o.kkt_residual}`);
    assert.ok(m.path_length <= o.reference_length * (1 + 1e-12), 'no longer than auto');
    const auto = plan({ start: IDENTITY, goal, ...(radius ? { radius } : {}) });
    assert.ok(Math.abs(o.reference_length - auto.path_length) <= 1e-12 * auto.path_length);
    const end = sample(m, m.duration);
    assertClose(end.position, goal.position, TOL, 'end position');
    assertSameRotation(end.orientation, goal.orientation, TOL, 'end orientation');
  });
}

test('the shortest planner refuses segments, naming it', () => {
  assert.throws(
    () => plan({ start: IDENTITY, goal: GOALS[2].goal, planner: 'shortest', segments: 7 }),
    /segments/,
  );
});

test('sample clamps t to [0, duration]', () => {
  const m = plan({ start: IDENTITY, goal: GOALS[2].goal });
  assert.equal(sample(m, -5).t, 0);
  assert.equal(sample(m, m.duration + 5).t, m.duration);
});

test('id is copied into the maneuver', () => {
  const id = { run: 'x', n: [1, 2] };
  const m = plan({ start: IDENTITY, goal: GOALS[1].goal, id });
  assert.deepEqual(m.id, id);
});

test('trace returns typed arrays of consistent lengths', () => {
  const m = plan({ start: IDENTITY, goal: GOALS[3].goal });
  const per = 8;
  const tr = trace(m, per);
  assert.ok(tr.t instanceof Float64Array, 't is a Float64Array');
  assert.ok(tr.position instanceof Float64Array, 'position is a Float64Array');
  assert.ok(tr.contact instanceof Float64Array, 'contact is a Float64Array');
  assert.ok(tr.segment instanceof Uint32Array, 'segment is a Uint32Array');
  const n = tr.t.length;
  assert.ok(n >= per * m.segments.length, `at least ${per} samples per segment, got ${n}`);
  assert.equal(tr.position.length, 2 * n);
  assert.equal(tr.contact.length, 3 * n);
  assert.equal(tr.segment.length, n);
  assert.equal(tr.t[0], 0);
  assertClose([tr.t[n - 1]], [m.duration], 1e-12, 'last t');
  for (let i = 1; i < n; i++) assert.ok(tr.t[i] >= tr.t[i - 1], 't is non-decreasing');
  for (let i = 0; i < n; i++) {
    assert.ok(tr.segment[i] < m.segments.length, 'segment index in range');
    const c = tr.contact.subarray(3 * i, 3 * i + 3);
    assert.ok(Math.abs(Math.hypot(...c) - m.radius) <= TOL, '|contact| = radius');
  }
  // The trace agrees with sample() at its own times (the centre is continuous,
  // so this holds at segment boundaries too).
  for (const i of [0, Math.floor(n / 3), Math.floor(n / 2), n - 1]) {
    const s = sample(m, tr.t[i]);
    assertClose(Array.from(tr.position.subarray(2 * i, 2 * i + 2)), s.position, TOL, `trace position ${i}`);
  }
  assertClose(Array.from(tr.position.subarray(2 * n - 2)), GOALS[3].goal.position, TOL, 'trace ends at the goal');
});

// Bad input: every function throws an Error with a message (no panic, no
// non-Error throw, no silent default).
const BAD = [
  { name: 'missing goal', request: { start: IDENTITY }, mentions: /goal/ },
  { name: 'NaN in goal position', request: { start: IDENTITY, goal: { position: [NaN, 0], orientation: [1, 0, 0, 0] } }, mentions: /goal/ },
  { name: 'unknown field', request: { start: IDENTITY, goal: IDENTITY, colour: 'red' }, mentions: /colour/ },
  { name: 'radius 0', request: { start: IDENTITY, goal: IDENTITY, radius: 0 }, mentions: /radius/ },
  { name: 'negative radius', request: { start: IDENTITY, goal: IDENTITY, radius: -1 }, mentions: /radius/ },
  { name: 'not an object', request: 42, mentions: /./ },
];

for (const { name, request, mentions } of BAD) {
  test(`plan throws an Error on bad input: ${name}`, () => {
    assert.throws(
      () => plan(request),
      (e) => {
        assert.ok(e instanceof Error, `threw ${Object.prototype.toString.call(e)}, not an Error`);
        assert.ok(e.message.length > 0, 'has a message');
        assert.match(e.message, mentions);
        return true;
      },
    );
  });
}

test('sample and trace throw an Error on a bad maneuver', () => {
  for (const fn of [() => sample({}, 0), () => trace({ nonsense: true }, 4), () => sample(null, 0)]) {
    assert.throws(fn, (e) => e instanceof Error && e.message.length > 0);
  }
});
