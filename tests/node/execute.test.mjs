// Executing plans through the Node build (docs/wasm-api.md, "Executing
// plans"): trajectory() samples under the plate limits as typed arrays,
// simulate() runs one trial of the disturbed plant; both agree bit for bit
// with the native CLI (`plateball trajectory`, `plateball simulate`), and a
// trial's commands replay, by the plant's exact rule written out here in
// JS, to its true_final.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { loadPkg, nativeExe, repo, IDENTITY, axisAngle, assertClose, assertSameRotation } from './helpers.mjs';

const { plan, trajectory, simulate } = await loadPkg();

const GOAL = { position: [1.2, -0.4], orientation: axisAngle([0.3, 1, -0.2], 1.1) };

/** The native CLI's output lines for `args` on `input`, or null without the binary. */
function cli(args, input) {
  if (!existsSync(nativeExe)) {
    if (process.env.CI) assert.fail(`${nativeExe} missing: run cargo build --release`);
    return null;
  }
  const r = spawnSync(nativeExe, args, { cwd: repo, input, timeout: 300_000, maxBuffer: 1 << 30 });
  if (r.error) throw r.error;
  assert.equal(r.status, 0, r.stderr.toString());
  return r.stdout.toString('utf8').split('\n').filter((l) => l !== '');
}

function qmul([w1, x1, y1, z1], [w2, x2, y2, z2]) {
  return [
    w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
    w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
    w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
    w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
  ];
}

/** docs/MATH.md §12(a): v = (1 − slip)·u/2, ω = e_z × v/r_true + spin·|v|/r_true·e_z, each piece exact. */
function replay(commands, start, radius, d) {
  const rt = radius * (1 + d.radius_error);
  const p = [...start.position];
  let q = [...start.orientation];
  for (let k = 0; k + 3 < commands.length; k += 3) {
    const dt = commands[k + 3] - commands[k];
    const vx = ((1 - d.slip) * commands[k + 1]) / 2;
    const vy = ((1 - d.slip) * commands[k + 2]) / 2;
    const w = [(-vy / rt) * dt, (vx / rt) * dt, ((d.spin * Math.hypot(vx, vy)) / rt) * dt];
    p[0] += vx * dt;
    p[1] += vy * dt;
    const th = Math.hypot(...w);
    if (th > 0) {
      const s = Math.sin(th / 2) / th;
      q = qmul([Math.cos(th / 2), w[0] * s, w[1] * s, w[2] * s], q);
    }
  }
  return { position: p, orientation: q };
}

test('trajectory() samples the plan under the limits, as the CLI does', () => {
  const m = plan({ start: IDENTITY, goal: GOAL, id: 'm' });
  const tr = trajectory(m, { rate: 50, speed: 0.8 });
  const n = tr.t.length;
  assert.ok(tr.t instanceof Float64Array && tr.segment instanceof Uint32Array);
  assert.equal(tr.position.length, 2 * n);
  assert.equal(tr.orientation.length, 4 * n);
  assert.equal(tr.upper_contact.length, 3 * n);
  assert.equal(tr.t[0], 0);
  assert.equal(tr.t[n - 1], tr.duration);
  assertClose(tr.position.slice(2 * n - 2), GOAL.position, 1e-9, 'end position');
  assertSameRotation(Array.from(tr.orientation.slice(4 * n - 4)), GOAL.orientation, 1e-9, 'end orientation');
  for (let i = 0; i < n; i++) {
    const speed = Math.hypot(tr.plate_velocity[2 * i], tr.plate_velocity[2 * i + 1]);
    assert.ok(speed <= 0.8 + 1e-12, `speed ${speed} at ${tr.t[i]}`);
  }
  // The upper plate's contact is one diameter above the lower one.
  assert.equal(tr.upper_contact[2], 2 * m.radius);
  assert.throws(() => trajectory(m, { rate: 0 }), /rate: must be in \(0, 10000\], got 0/);

  const lines = cli(['trajectory', '--rate', '50', '--speed', '0.8'], JSON.stringify(m) + '\n');
  if (!lines) return;
  assert.equal(lines.length, n);
  lines.forEach((line, i) => {
    const s = JSON.parse(line);
    assert.equal(s.id, 'm');
    assert.equal(s.t, tr.t[i], `t of sample ${i}`);
    assert.deepEqual(s.plate_velocity, Array.from(tr.plate_velocity.slice(2 * i, 2 * i + 2)), `sample ${i}`);
    assert.deepEqual(s.orientation, Array.from(tr.orientation.slice(4 * i, 4 * i + 4)), `sample ${i}`);
  });
});

const DISTURBED = {
  slip: 0.02,
  spin: 0.01,
  radius_error: 0.1,
  contact_noise: 0.005,
  contact_rate: 100,
  orientation_noise: (1 * Math.PI) / 180,
  orientation_rate: 10,
};

test('with no disturbance every controller ends at the goal and its commands replay exactly', () => {
  for (const kind of ['open-loop', 'contact-tracking', 'replan']) {
    const r = simulate({ start: IDENTITY, goal: GOAL, radius: 0.7, controller: { kind } });
    assert.ok(r.position_error < 1e-9 && r.rotation_error < 1e-9, `${kind}: ${r.position_error} ${r.rotation_error}`);
    const end = replay(r.commands, IDENTITY, 0.7, r.disturbance);
    assert.deepEqual(end.position, r.true_final.position, kind);
    assertSameRotation(end.orientation, r.true_final.orientation, 1e-12, kind);
  }
});

test('simulate() returns the true, estimated and planned paths; commands replay to true_final', () => {
  const request = { id: 7, start: IDENTITY, goal: GOAL, seed: 5, trials: 2, disturbance: DISTURBED };
  const open = simulate({ ...request, controller: { kind: 'open-loop' } });
  const closed = simulate({ ...request, controller: { kind: 'replan' } }, { trial: 1 });
  for (const r of [open, closed]) {
    const n = r.t.length;
    assert.equal(r.commands.length, 3 * n);
    assert.equal(r.true_position.length, 2 * n);
    assert.equal(r.planned_orientation.length, 4 * n);
    assert.equal(r.commands[3 * n - 1], 0);
    assert.equal(r.t[n - 1], r.duration);
    assert.equal(r.maneuver.format, 'plateball-maneuver/1');
    const end = replay(r.commands, IDENTITY, 1, r.disturbance);
    assertClose(end.position, r.true_final.position, 1e-9, 'replayed position');
    assertSameRotation(end.orientation, r.true_final.orientation, 1e-9, 'replayed orientation');
    assertClose(r.true_position.slice(2 * n - 2), r.true_final.position, 0, 'last true state');
  }
  assert.equal(closed.trial, 1);
  assert.equal(closed.id, 7);
  assert.ok(closed.replans > 0);
  assert.ok(open.position_error > 10 * closed.position_error, `${open.position_error} vs ${closed.position_error}`);
  assert.ok(open.rotation_error > 10 * closed.rotation_error, `${open.rotation_error} vs ${closed.rotation_error}`);
  assert.throws(() => simulate({ ...request, controller: { kind: 'pid' } }), /controller\.kind: must be one of/);
  assert.throws(() => simulate(request, { trial: 2 }), /options\.trial/);

  // The CLI runs the same trial to the same bits.
  const lines = cli(['simulate', '--threads', '2'], JSON.stringify({ ...request, controller: { kind: 'replan' } }) + '\n');
  if (!lines) return;
  assert.equal(lines.length, 3, 'two trials and a summary');
  const line = JSON.parse(lines[1]);
  assert.deepEqual(line.commands.flat(), Array.from(closed.commands));
  assert.deepEqual(line.true_final, closed.true_final);
  assert.equal(line.rotation_error, closed.rotation_error);
  assert.equal(JSON.parse(lines[2]).summary, 'replan');
});
