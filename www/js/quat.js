// Quaternions and the few 3-vector helpers the playground needs.
//
// Conventions (shared/MATH.md §1): a quaternion is [w, x, y, z] (Hamilton
// product), it rotates body coordinates into world coordinates, and q and -q
// are the same rotation. Vectors are plain [x, y, z] arrays.

export const IDENTITY = Object.freeze([1, 0, 0, 0]);

export function dot3(a, b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

export function cross3(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

export function sub3(a, b) {
  return [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
}

export function normalize3(a) {
  const n = Math.hypot(a[0], a[1], a[2]);
  return n > 0 ? [a[0] / n, a[1] / n, a[2] / n] : [0, 0, 0];
}

/** Hamilton product a ⊗ b: first rotate by b, then by a. */
export function multiply(a, b) {
  const [aw, ax, ay, az] = a;
  const [bw, bx, by, bz] = b;
  return [
    aw * bw - ax * bx - ay * by - az * bz,
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
  ];
}

export function normalize(q) {
  const n = Math.hypot(q[0], q[1], q[2], q[3]);
  return [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
}

/** Rotation by `angle` radians about `axis` (any non-zero length). */
export function fromAxisAngle(axis, angle) {
  const a = normalize3(axis);
  const s = Math.sin(angle / 2);
  return [Math.cos(angle / 2), a[0] * s, a[1] * s, a[2] * s];
}

/**
 * Axis and angle of q, with the angle in [0, π] (q and -q give the same
 * answer). The identity has no axis; it reports the vertical.
 */
export function toAxisAngle(q) {
  const [w, x, y, z] = w0(q);
  const s = Math.hypot(x, y, z);
  if (s < 1e-12) return { axis: [0, 0, 1], angle: 0 };
  return { axis: [x / s, y / s, z / s], angle: 2 * Math.atan2(s, w) };
}

/** The representative of ±q with w >= 0. */
function w0(q) {
  return q[0] < 0 ? [-q[0], -q[1], -q[2], -q[3]] : q;
}

/**
 * Rotation matrix of a unit quaternion as 9 numbers, row-major, so that
 * world = M · body. Rotating many points (a ball mesh) is cheaper this way.
 */
export function toMatrix(q) {
  const [w, x, y, z] = q;
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
    2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
    2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
  ];
}

/** M · v for a row-major 3×3 matrix from toMatrix(). */
export function applyMatrix(m, v) {
  return [
    m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
    m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
    m[6] * v[0] + m[7] * v[1] + m[8] * v[2],
  ];
}

/**
 * The shortest rotation taking unit vector a to unit vector b. Used by the
 * arcball: the point of the ball under the pointer follows the pointer.
 */
export function fromTwoVectors(a, b) {
  const c = cross3(a, b);
  const w = 1 + dot3(a, b);
  if (w < 1e-9) {
    // Opposite vectors: any half turn about an axis perpendicular to a.
    const p = Math.abs(a[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
    return fromAxisAngle(cross3(a, p), Math.PI);
  }
  return normalize([w, c[0], c[1], c[2]]);
}

/** A uniformly distributed random rotation (Shoemake's method). */
export function random(rand = Math.random) {
  const u1 = rand();
  const u2 = 2 * Math.PI * rand();
  const u3 = 2 * Math.PI * rand();
  const a = Math.sqrt(1 - u1);
  const b = Math.sqrt(u1);
  return [a * Math.sin(u2), a * Math.cos(u2), b * Math.sin(u3), b * Math.cos(u3)];
}
