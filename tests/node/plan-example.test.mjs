// examples/plan.mjs (JSON Lines in, maneuvers out) and its agreement with
// the native CLI `plateball plan`.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { runExample, run, nativeExe, assertClose } from './helpers.mjs';

const I = [1, 0, 0, 0];
const req = (goal, extra = {}) => JSON.stringify({ start: { position: [0, 0], orientation: I }, goal, ...extra });

// Good lines, a blank line, bad JSON, an unknown field, a bad radius, a
// non-object, and a good line after the errors (it must still be planned).
const INPUT = [
  req({ position: [1, 2], orientation: [Math.SQRT1_2, 0, 0, Math.SQRT1_2] }, { id: 'a' }), // 1
  '', //                                                                                       2 (skipped)
  '{"start": {', //                                                                            3 bad JSON
  req({ position: [0, 0], orientation: I }, { id: 7, colour: 'red' }), //                      4 unknown field
  '   ', //                                                                                    5 (skipped)
  req({ position: [-2, 0.5], orientation: [0, 1, 0, 0] }, { id: 'b', segments: 7 }), //        6
  req({ position: [0, 1], orientation: I }, { id: { k: 1 }, radius: -1 }), //                  7 bad radius
  '[1, 2, 3]', //                                                                              8 not an object
  req({ position: [3, -1], orientation: [0.5, 0.5, 0.5, 0.5] }, { radius: 0.5 }), //           9 (no id)
].join('\n') + '\n';

const EXPECTED = [
  { line: 1, ok: true, id: 'a' },
  { line: 3, ok: false, id: null },
  { line: 4, ok: false, id: 7 },
  { line: 6, ok: true, id: 'b' },
  { line: 7, ok: false, id: { k: 1 } },
  { line: 8, ok: false, id: null },
  { line: 9, ok: true },
];

test('examples/plan.mjs: one output per non-blank line, errors inline, exit 1', () => {
  const r = runExample(INPUT);
  assert.equal(r.status, 1, `exit status (stderr: ${r.stderr})`);
  assert.equal(r.out.length, EXPECTED.length, `outputs:\n${r.stdout}`);
  r.out.forEach((o, i) => {
    const want = EXPECTED[i];
    if (want.ok) {
      assert.equal(o.error, undefined, `output ${i}: unexpected error ${o.error}`);
      assert.equal(o.format, 'plateball-maneuver/1');
    } else {
      assert.equal(typeof o.error, 'string', `output ${i} is an error`);
      assert.ok(o.error.length > 0);
      assert.equal(o.line, want.line, `output ${i}: line`);
    }
    // Maneuvers carry an id only when the request had one; errors always do.
    assert.deepEqual(o.id, want.id, `output ${i}: id`);
  });
});

test('examples/plan.mjs: all good lines exit 0; empty input writes nothing', () => {
  const good = runExample(req({ position: [1, 0], orientation: I }) + '\n\n' + req({ position: [0, 1], orientation: I }));
  assert.equal(good.status, 0, good.stderr);
  assert.equal(good.out.length, 2);
  const empty = runExample('\n  \n');
  assert.equal(empty.status, 0, empty.stderr);
  assert.equal(empty.stdout, '');
});

test('examples/plan.mjs: a pretty-printed request spanning lines is one request', () => {
  const pretty = JSON.stringify(JSON.parse(req({ position: [1, 1], orientation: I }, { id: 'p' })), null, 2);
  const r = runExample(pretty + '\n');
  assert.equal(r.status, 0, r.stderr);
  assert.equal(r.out.length, 1);
  assert.equal(r.out[0].id, 'p');
  assertClose(r.out[0].goal.position, [1, 1], 1e-12, 'goal');
});

// Fields that legitimately differ between the two builds: wall time, and the
// solver's iteration count (wasm's libm rounds sin/cos differently from the
// native one in the last bit, which can change how many Levenberg-Marquardt
// steps a solve takes; the solution itself agrees to ~1e-10).
const IGNORED = new Set(['solve_time_us', 'iterations']);

// Compares numbers to 1e-9 (relative above 1) and everything else exactly.
function assertSameJson(a, b, path) {
  if (typeof a === 'number' && typeof b === 'number') {
    const tol = 1e-9 * Math.max(1, Math.abs(a), Math.abs(b));
    assert.ok(Math.abs(a - b) <= tol, `${path}: ${a} vs ${b}`);
  } else if (Array.isArray(a) && Array.isArray(b)) {
    assert.equal(a.length, b.length, `${path}: length`);
    a.forEach((x, i) => assertSameJson(x, b[i], `${path}[${i}]`));
  } else if (a && b && typeof a === 'object' && typeof b === 'object') {
    const keys = (o) => Object.keys(o).filter((k) => !IGNORED.has(k)).sort();
    assert.deepEqual(keys(a), keys(b), `${path}: keys`);
    for (const k of keys(a)) assertSameJson(a[k], b[k], `${path}.${k}`);
  } else {
    assert.deepEqual(a, b, path);
  }
}

test('examples/plan.mjs and `plateball plan` give the same outputs', (t) => {
  if (!existsSync(nativeExe)) {
    // test-all.sh builds it before these tests; in CI a missing binary is a failure.
    if (process.env.CI) assert.fail(`${nativeExe} missing: run cargo build --release`);
    t.skip(`${nativeExe} missing: run cargo build --release`);
    return;
  }
  const node = runExample(INPUT);
  const cli = run(nativeExe, ['plan'], INPUT);
  const native = cli.lines.map((l) => JSON.parse(l));
  assert.equal(cli.status, node.status, `exit status (native stderr: ${cli.stderr})`);
  assert.equal(native.length, node.out.length, `native output:\n${cli.stdout}`);
  node.out.forEach((o, i) => {
    const n = native[i];
    if ('error' in o || 'error' in n) {
      // Messages may be worded differently (JSON.parse vs serde_json), so
      // compare where the error was and what it was attached to.
      assert.equal(typeof n.error, 'string', `native output ${i} should be an error: ${JSON.stringify(n)}`);
      assert.equal(typeof o.error, 'string', `node output ${i} should be an error: ${JSON.stringify(o)}`);
      assert.equal(n.line, o.line, `output ${i}: line`);
      assert.deepEqual(n.id, o.id, `output ${i}: id`);
    } else {
      assertSameJson(o, n, `output ${i}`);
    }
  });
});
