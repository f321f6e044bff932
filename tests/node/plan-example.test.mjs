// examples/plan.mjs (JSON Lines in, maneuvers out) and its agreement with
// the native CLI `plateball plan`.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { spawn } from 'node:child_process';
import { join } from 'node:path';
import { createInterface } from 'node:readline';
import { runExample, run, nativeExe, assertClose, repo } from './helpers.mjs';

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

test('examples/plan.mjs and `plateball plan` write the same lines (but for solve_time_us)', (t) => {
  if (!existsSync(nativeExe)) {
    // test-all.sh builds it before these tests; in CI a missing binary is a failure.
    if (process.env.CI) assert.fail(`${nativeExe} missing: run cargo build --release`);
    t.skip(`${nativeExe} missing: run cargo build --release`);
    return;
  }
  const untimed = (line) => line.replace(/"solve_time_us":[-0-9.e+]+,/, '');
  const node = runExample(INPUT);
  const cli = run(nativeExe, ['plan'], INPUT);
  assert.equal(cli.status, node.status, `exit status (native stderr: ${cli.stderr})`);
  assert.deepEqual(node.lines.map(untimed), cli.lines.map(untimed));
});

// Both answer each line as it arrives: a caller can hold the pipe open,
// write a request, and read its maneuver before writing the next.
for (const [name, cmd, args] of [
  ['plateball plan', nativeExe, ['plan']],
  ['examples/plan.mjs', process.execPath, [join(repo, 'examples', 'plan.mjs')]],
]) {
  test(`${name} answers each line before the input ends`, async (t) => {
    if (!existsSync(cmd)) return t.skip(`${cmd} missing`);
    const child = spawn(cmd, args, { cwd: repo, stdio: ['pipe', 'pipe', 'inherit'] });
    const reader = createInterface({ input: child.stdout });
    const lines = reader[Symbol.asyncIterator]();
    for (const [i, goal] of [[1, [1, 2]], [2, [-3, 0.5]]]) {
      child.stdin.write(req({ position: goal, orientation: I }, { id: i }) + '\n');
      const { value } = await lines.next();
      assert.equal(JSON.parse(value).id, i, 'the answer to the line just written');
    }
    child.stdin.end();
    const code = await new Promise((resolve) => child.on('close', resolve));
    assert.equal(code, 0);
  });
}
