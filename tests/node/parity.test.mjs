// The CLI (`plateball plan`) and the Node build (`examples/plan.mjs`) read
// requests through the same core record reader: on a corpus of a few
// hundred adversarial raw lines they must write the same lines, byte for
// byte but for `solve_time_us`. Any difference fails. Plans are compared
// exactly too: the core takes its elementary functions from the same
// pure-Rust libm on both targets.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { nativeExe, repo } from './helpers.mjs';
import { corpus } from './corpus.mjs';

function run(cmd, args, input) {
  const r = spawnSync(cmd, args, { cwd: repo, input, timeout: 300_000, maxBuffer: 1 << 30 });
  if (r.error) throw r.error;
  return { status: r.status, lines: r.stdout.toString('utf8').split('\n').filter((l) => l !== '') };
}

const untimed = (line) => line.replace(/"solve_time_us":[-0-9.e+]+,/, '');

function compare(name, input) {
  if (!existsSync(nativeExe)) {
    if (process.env.CI) assert.fail(`${nativeExe} missing: run cargo build --release`);
    return 'skip';
  }
  const cli = run(nativeExe, ['plan'], input);
  const node = run(process.execPath, [join(repo, 'examples', 'plan.mjs')], input);
  assert.equal(node.status, cli.status, `${name}: exit status`);
  assert.equal(node.lines.length, cli.lines.length, `${name}: number of lines`);
  let errors = 0;
  cli.lines.forEach((line, i) => {
    assert.equal(untimed(node.lines[i]), untimed(line), `${name}: line ${i + 1} differs`);
    if (line.startsWith('{"error"')) errors++;
  });
  return { lines: cli.lines.length, errors };
}

test('CLI and examples/plan.mjs write the same lines on the adversarial corpus', (t) => {
  const { lines, expectErrors, expectPlans } = corpus();
  const input = Buffer.concat(lines.map((l) => Buffer.concat([l, Buffer.from('\n')])));
  const r = compare('corpus', input);
  if (r === 'skip') return t.skip('native binary missing');
  assert.ok(lines.length >= 200, `corpus has ${lines.length} lines`);
  // Every bad line an error line, every good line planned.
  assert.equal(r.errors, expectErrors, 'error lines');
  assert.equal(r.lines - r.errors, expectPlans, 'planned lines');
});

test('CLI and examples/plan.mjs agree on whole-input cases', (t) => {
  const req = '{"start":{"position":[0,0],"orientation":[1,0,0,0]},"goal":{"position":[1,2],"orientation":[0,0,0,1]},"id":"x"}';
  const cases = {
    bom: Buffer.concat([Buffer.from([0xef, 0xbb, 0xbf]), Buffer.from(req + '\n')]),
    pretty: Buffer.from(JSON.stringify(JSON.parse(req), null, 2) + '\n'),
    'pretty, broken': Buffer.from('{\n  "start": {\n'),
    'no final newline': Buffer.from(req),
    empty: Buffer.from(''),
    blank: Buffer.from('\n \n\t\n'),
    crlf: Buffer.from(req + '\r\n' + req + '\r\n'),
    'over-long line then a good one': Buffer.concat([Buffer.alloc((1 << 20) + 5, 0x20), Buffer.from('x\n' + req + '\n')]),
  };
  for (const [name, input] of Object.entries(cases)) {
    if (compare(name, input) === 'skip') return t.skip('native binary missing');
  }
});
