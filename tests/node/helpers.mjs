// Shared helpers for tests/node/*.test.mjs (this file holds no tests).
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';

export const repo = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
// The native CLI from `cargo build --release` (honours CARGO_TARGET_DIR like cargo).
export const nativeExe = join(process.env.CARGO_TARGET_DIR || join(repo, 'target'), 'release', 'plateball');

/** The Node build, with a hint instead of a bare ERR_MODULE_NOT_FOUND. */
export async function loadPkg() {
  const file = join(repo, 'pkg', 'node', 'plateball.js');
  if (!existsSync(file)) throw new Error(`${file} is missing: run bash scripts/build-wasm.sh first`);
  return import(file);
}

export const IDENTITY = { position: [0, 0], orientation: [1, 0, 0, 0] };

/** Unit quaternion [w, x, y, z] for a rotation of `angle` rad about `axis`. */
export function axisAngle(axis, angle) {
  const n = Math.hypot(...axis);
  const s = Math.sin(angle / 2) / n;
  return [Math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s];
}

/** Asserts |a - b| <= tol componentwise. */
export function assertClose(actual, expected, tol, what) {
  assert.equal(actual.length, expected.length, `${what}: length`);
  for (let i = 0; i < actual.length; i++) {
    assert.ok(
      Math.abs(actual[i] - expected[i]) <= tol,
      `${what}[${i}]: ${actual[i]} vs ${expected[i]} (tolerance ${tol}); got [${actual}], want [${expected}]`,
    );
  }
}

/** Asserts two unit quaternions are the same rotation (q and -q are). */
export function assertSameRotation(actual, expected, tol, what) {
  const dot = actual.reduce((s, a, i) => s + a * expected[i], 0);
  const signed = dot < 0 ? expected.map((x) => -x) : expected;
  assertClose(actual, signed, tol, what);
}

/** Runs a command with `input` on stdin; returns {status, stdout, stderr, lines}. */
export function run(cmd, args, input) {
  const r = spawnSync(cmd, args, { cwd: repo, input, encoding: 'utf8', timeout: 60_000 });
  if (r.error) throw r.error;
  const lines = r.stdout.split('\n').filter((l) => l !== '');
  return { status: r.status, stdout: r.stdout, stderr: r.stderr, lines };
}

/** Runs examples/plan.mjs on `input` and parses its JSON lines. */
export function runExample(input) {
  const r = run(process.execPath, [join(repo, 'examples', 'plan.mjs')], input);
  return { ...r, out: r.lines.map((l) => JSON.parse(l)) };
}
