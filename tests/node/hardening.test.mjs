// No input can break the wasm instance: hostile values give an Error and
// the next valid call plans. The object API applies the same limits as
// text (nesting 64, 4,096 entries, 1 MiB of text, valid Unicode), checked
// before anything deep is walked. Also: trace().plate, sample(m, NaN).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadPkg, IDENTITY } from './helpers.mjs';

const { plan, plan_line, sample, trace, shape_info, lie, pose, PlanBatch } = await loadPkg();

const GOAL = { position: [2, 1], orientation: [Math.SQRT1_2, 0, 0, Math.SQRT1_2] };
const REQ = { start: IDENTITY, goal: GOAL };

function nested(depth) {
  let d = [];
  for (let i = 0; i < depth; i++) d = [d];
  return d;
}

function refusedThenPlans(label, call, message) {
  assert.throws(call, (e) => e instanceof Error && message.test(e.message), label);
  const m = plan(REQ);
  assert.equal(m.format, 'plateball-maneuver/1', `${label}: the next call plans`);
}

test('a 20,000-deep id, a 1M-element array and a 10 MB string are errors; the next call plans', () => {
  refusedThenPlans('deep id', () => plan({ ...REQ, id: nested(20_000) }), /^record: nested deeper than 64 levels$/);
  refusedThenPlans('deep goal', () => plan({ ...REQ, goal: nested(100_000) }), /nested deeper than 64/);
  const huge = new Array(1_000_000).fill(0);
  refusedThenPlans('1M position', () => plan({ ...REQ, goal: { position: huge, orientation: [1, 0, 0, 0] } }), /more than 4096 entries/);
  refusedThenPlans('1M id', () => plan({ ...REQ, id: huge }), /more than 4096 entries/);
  refusedThenPlans('10 MB id', () => plan({ ...REQ, id: 'x'.repeat(10_000_000) }), /longer than 1 MiB/);
  const wide = Object.fromEntries(Array.from({ length: 10_000 }, (_, i) => [`k${i}`, i]));
  refusedThenPlans('10k keys', () => plan({ ...REQ, id: wide }), /more than 4096 entries/);
  const cycle = { start: IDENTITY };
  cycle.goal = cycle;
  refusedThenPlans('a cycle', () => plan(cycle), /nested deeper than 64|goal/);
  refusedThenPlans('deep maneuver', () => sample({ format: 'plateball-maneuver/1', radius: 1, start: IDENTITY, segments: nested(5000) }, 0), /nested deeper than 64/);
  refusedThenPlans('deep shape', () => shape_info({ kind: 'profile', radii: nested(5000) }), /nested deeper than 64/);
  refusedThenPlans('deep orientation', () => lie({ kind: 'sphere', radius: 1 }, nested(5000)), /nested deeper than 64/);
  refusedThenPlans('deep pose', () => pose({ kind: 'spheroid', equatorial: 1, polar: 2 }, { position: nested(5000) }), /nested deeper than 64/);
  // The text entry points too.
  assert.match(plan_line(`{"start":1,"id":${'['.repeat(20_000)}${']'.repeat(20_000)}}`), /^\{"error":"record: nested deeper than 64 levels"/);
  assert.equal(JSON.parse(plan_line(JSON.stringify(REQ))).format, 'plateball-maneuver/1');
});

test('the object API applies the text rules that survive JSON.parse', () => {
  const cases = [
    [{ ...REQ, goal: { position: [2, 1, 7], orientation: [1, 0, 0, 0] } }, /^goal\.position: expected an array of 2 numbers, got 3 elements$/],
    [{ ...REQ, goal: { position: [2, 1], orientation: [1, 0, 0, 0, 'x'] } }, /^goal\.orientation: expected an array of 4 numbers, got 5 elements$/],
    [{ ...REQ, goal: { position: [2, 1], orientation: [2, 0, 0, 0] } }, /^goal\.orientation: quaternion norm 2 is not 1/],
    [{ ...REQ, seed: 2 ** 64 }, /^seed: expected a whole number in \[0, 2\^53 - 1\], got 1\.84467e19$/],
    [{ ...REQ, segments: 7.5 }, /^segments: expected a whole number/],
    [{ ...REQ, segments: '7' }, /^segments: expected a whole number, got "7"$/],
    [{ ...REQ, id: '\ud800' }, /^id: a string with a lone surrogate/],
    [{ ...REQ, id: NaN }, /^id: not a finite number/],
    [{ ...REQ, goal: { position: [Infinity, 0], orientation: [1, 0, 0, 0] } }, /^goal\.position\[0\]: not a finite number/],
    [{ ...REQ, id: 10n }, /^id: expected a JSON value, got a bigint$/],
    [{ ...REQ, id: () => 1 }, /^id: expected a JSON value, got a function$/],
    [[IDENTITY, GOAL], /^request: expected an object, got an array$/],
    [{ ...REQ, colour: 'red' }, /^request: unknown field "colour"/],
    [{ ...REQ, goal: { position: [100001, 0], orientation: [1, 0, 0, 0] } }, /^goal\.position: more than 100000 radii from the origin \(100001 radii\)$/],
    [{ ...REQ, radius: 1e-12 }, /^goal\.position: more than 100000 radii from the origin \(2e12 radii\)$/],
    [{ ...REQ, id: 'x'.repeat(5000) }, /^id: longer than 4096 bytes as JSON \(5002\)$/],
  ];
  for (const [request, message] of cases) {
    assert.throws(() => plan(request), (e) => message.test(e.message), `${message}`);
  }
  // Accepted: 7.0 is 7, undefined members are absent, an id keeps its key order.
  const m = plan({ ...REQ, segments: 7.0, radius: undefined, id: { b: 1, a: [2, 'x'] } });
  assert.deepEqual(Object.keys(m.id), ['b', 'a']);
});

test('PlanBatch writes the CLI lines for bytes, BOM and bad UTF-8 included', () => {
  const batch = new PlanBatch();
  const line = JSON.stringify({ ...REQ, id: 'a' });
  let out = batch.push(Buffer.from([0xef, 0xbb, 0xbf, ...Buffer.from(line.slice(0, 10))]));
  assert.equal(out, '', 'nothing before the line ends');
  out += batch.push(Buffer.from(line.slice(10) + '\n'));
  out += batch.push(Buffer.from([0x7b, 0xff, 0x7d, 0x0a]));
  out += batch.finish();
  const lines = out.trim().split('\n').map((l) => JSON.parse(l));
  assert.equal(lines[0].id, 'a');
  assert.deepEqual(lines[1], { error: 'record: not valid UTF-8 (at byte 1)', line: 2, id: null });
  assert.equal(batch.failed, true);
});

test('trace() returns the upper plate; sample(m, NaN) is an error', () => {
  const m = plan(REQ);
  const tr = trace(m, 8);
  assert.ok(tr.plate instanceof Float64Array, 'plate is a Float64Array');
  assert.equal(tr.plate.length, 2 * tr.t.length, 'one (x, y) per sample');
  // The ball's upper plate moves twice as far as the centre (docs/MATH.md §1).
  const n = tr.t.length - 1;
  for (const k of [0, 1]) {
    const plateMove = tr.plate[2 * n + k] - tr.plate[k];
    const centreMove = tr.position[2 * n + k] - tr.position[k];
    assert.ok(Math.abs(plateMove - 2 * centreMove) < 1e-9, `plate moves twice as far (${k})`);
  }
  assert.ok(Math.abs(tr.plate[2 * n] - sample(m, m.duration).plate[0]) < 1e-12, 'trace and sample agree');
  assert.throws(() => sample(m, NaN), (e) => e.message === 't: expected a finite number, got NaN');
  assert.throws(() => sample(m, Infinity), (e) => e.message.startsWith('t: expected a finite number'));
});
