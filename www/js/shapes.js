// Body shapes on the page side: the presets of the shape selector, the
// editable parameters of each kind, and geometry derived from the core's
// meridian samples (shape_info: rho(v), h(v) over the profile range) for
// drawing: the surface-of-revolution mesh, normals at contact points, and
// the singular sets to mark. Pure functions: no wasm, no DOM.
//
// A body point at longitude u and profile parameter v is
// (rho(v)·cos u, rho(v)·sin u, h(v)) in body coordinates (symmetry axis = body z).

import { OCTANT_COLOURS } from './palette.js';
import { applyMatrix, cross3, fromAxisAngle, multiply, normalize, normalize3, toMatrix } from './quat.js';

export const DEFAULT_SHAPE = Object.freeze({ kind: 'sphere', radius: 1 });

/** The selector's entries. `shape` is what choosing the entry asks for (profile: derived from the current body). */
export const SHAPE_PRESETS = [
  { id: 'sphere', label: 'Ball', shape: { kind: 'sphere', radius: 1 } },
  { id: 'prolate', label: 'Prolate spheroid', shape: { kind: 'spheroid', equatorial: 1, polar: 1.6 } },
  { id: 'oblate', label: 'Oblate spheroid', shape: { kind: 'spheroid', equatorial: 1, polar: 0.6 } },
  { id: 'egg', label: 'Egg', shape: { kind: 'egg', equatorial: 1, polar: 1.3, taper: 0.2 } },
  { id: 'cylinder', label: 'Cylinder', shape: { kind: 'cylinder', radius: 1, height: 2 } },
  { id: 'cone', label: 'Cone', shape: { kind: 'cone', radius: 1, height: 2 } },
  { id: 'profile', label: 'Custom profile', shape: null },
];

/** Handles of a new custom profile. */
export const PROFILE_HANDLES = 9;
export const PROFILE_MIN = 0.1;
export const PROFILE_MAX = 5;

/** The numeric parameters of each kind: [key, label, step]. Profiles are edited by their radii. */
export const SHAPE_PARAMS = {
  sphere: [['radius', 'radius', 0.1]],
  spheroid: [
    ['equatorial', 'equatorial a', 0.1],
    ['polar', 'polar c', 0.1],
  ],
  egg: [
    ['equatorial', 'equatorial a', 0.1],
    ['polar', 'polar c', 0.1],
    ['taper', 'taper e', 0.05],
  ],
  cylinder: [
    ['radius', 'radius', 0.1],
    ['height', 'height', 0.1],
  ],
  cone: [
    ['radius', 'radius', 0.1],
    ['height', 'height', 0.1],
  ],
  profile: [],
};

/** The selector entry showing `shape`. */
export function presetIdOf(shape) {
  if (!shape) return 'sphere';
  if (shape.kind === 'spheroid') return shape.polar < shape.equatorial ? 'oblate' : 'prolate';
  return shape.kind;
}

export function copyShape(shape) {
  return shape.kind === 'profile' ? { kind: 'profile', radii: [...shape.radii] } : { ...shape };
}

/**
 * Whether the shape editor can show `shape`: an object of a known kind (a
 * profile with an array of radii). Its numbers may still be ones the core
 * refuses; the shapes themselves are checked by the core (shape_info).
 */
export function isEditable(shape) {
  if (!shape || typeof shape !== 'object' || !Object.hasOwn(SHAPE_PARAMS, shape.kind)) return false;
  return shape.kind !== 'profile' || Array.isArray(shape.radii);
}

/** The ball's shape_info, computed here (used before the module answers, and by tests of this file). */
export function sphereInfo(r = 1) {
  const n = 129;
  const rho = new Float64Array(n);
  const h = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    const v = -Math.PI / 2 + (Math.PI * i) / (n - 1);
    rho[i] = r * Math.cos(v);
    h[i] = r * Math.sin(v);
  }
  rho[0] = rho[n - 1] = 0;
  return { kind: 'sphere', size: r, closed: true, plannable: true, range: [-Math.PI / 2, Math.PI / 2], rho, h };
}

/** Meridian (rho, h) at fraction s ∈ [0, 1] of the profile range, linearly interpolated. */
function meridianAt(info, s) {
  const n = info.rho.length - 1;
  const x = Math.min(n, Math.max(0, s * n));
  const i = Math.min(n - 1, Math.floor(x));
  const f = x - i;
  return [info.rho[i] + f * (info.rho[i + 1] - info.rho[i]), info.h[i] + f * (info.h[i + 1] - info.h[i])];
}

/** Largest distance of a body point from the body origin. */
export function boundingRadius(info) {
  let r = 0;
  for (let i = 0; i < info.rho.length; i++) r = Math.max(r, Math.hypot(info.rho[i], info.h[i]));
  return r;
}

/**
 * Meridian curvature sign per sample (discrete ρ′h″ − h′ρ″), relative to the
 * body size: +1 convex, −1 concave, 0 flat (within `eps`). Endpoints copy their neighbour.
 */
export function curvatureSigns(info, eps = 1e-7) {
  const { rho, h } = info;
  const n = rho.length;
  const signs = new Int8Array(n);
  const scale = (info.size || 1) ** 2;
  for (let i = 1; i < n - 1; i++) {
    const a = [rho[i] - rho[i - 1], h[i] - h[i - 1]];
    const b = [rho[i + 1] - rho[i], h[i + 1] - h[i]];
    const cross = (a[0] * b[1] - a[1] * b[0]) / scale;
    const la = Math.hypot(...a) * Math.hypot(...b);
    const rel = la > 0 ? cross / la : 0;
    signs[i] = rel > eps ? 1 : rel < -eps ? -1 : 0;
  }
  signs[0] = signs[1];
  signs[n - 1] = signs[n - 2];
  return signs;
}

/**
 * Where the triangular fields are singular, as fractions of the profile
 * range: tips (rho → 0 at an end of a closed body) and the latitudes where
 * the meridian curvature changes sign (k = −h′κ = 0). A developable patch
 * (cylinder, cone: κ ≡ 0) is singular everywhere: {everywhere: true}.
 */
export function singularSets(info) {
  if (!info.closed) return { everywhere: true, tips: [], circles: [] };
  const n = info.rho.length;
  const signs = curvatureSigns(info);
  const circles = [];
  for (let i = 1; i < n - 1; i++) {
    if (signs[i] === 0 || (signs[i] !== signs[i + 1] && signs[i + 1] !== 0)) circles.push(i / (n - 1));
  }
  return { everywhere: false, tips: [0, 1], circles: dedupe(circles, 1.5 / (n - 1)) };
}

function dedupe(values, gap) {
  const out = [];
  for (const v of values) if (!out.length || v - out[out.length - 1] > gap) out.push(v);
  return out;
}

export function hexToRgb(colour) {
  const n = parseInt(colour.slice(1), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

const POLE_CAP = '#2b2d42'; // marks the body +z tip (or end)
const SECTORS = 24; // 15°: octant borders (multiples of 90°) fall on patch edges

/**
 * The body as a mesh of quads (rings × longitudes) in body coordinates:
 * {vertices: [[x,y,z]], patches: [{corners, normal, anchor, rgb}], convex,
 *  sphere, bound}. Closed bodies get 12 bands of 15° of the profile
 * parameter (the ball's look: the equator, v = 0, is a ring, so octant
 * colours split on patch edges) and a dark cap at the +z tip. Open patches
 * (cylinder, cone) get end caps, so that they read as solids.
 */
export function buildMesh(info) {
  const closed = info.closed;
  const bands = closed ? bandsFor(info) : 4;
  const rings = [];
  for (let i = 0; i <= bands; i++) rings.push(meridianAt(info, i / bands));
  if (closed) {
    rings[0][0] = 0;
    rings[bands][0] = 0;
  }
  const vertices = [];
  for (const [rho, h] of rings) {
    for (let j = 0; j < SECTORS; j++) {
      const u = (2 * Math.PI * j) / SECTORS;
      vertices.push([rho * Math.cos(u), rho * Math.sin(u), h]);
    }
  }
  const colour = (x, y, z) => OCTANT_COLOURS[(x > 0 ? 1 : 0) + (y > 0 ? 2 : 0) + (z > 0 ? 4 : 0)];
  const patches = [];
  // The +z end: the last band of a closed body. The cap band is chosen by
  // height, so that a body whose parameter runs north to south is still marked at +z.
  const topBand = rings[bands][1] >= rings[0][1] ? bands - 1 : 0;
  for (let i = 0; i < bands; i++) {
    const [r0, h0] = rings[i];
    const [r1, h1] = rings[i + 1];
    const dr = r1 - r0;
    const dh = h1 - h0;
    const len = Math.hypot(dr, dh) || 1;
    const mid = meridianAt(info, (i + 0.5) / bands);
    for (let j = 0; j < SECTORS; j++) {
      const u = (2 * Math.PI * (j + 0.5)) / SECTORS;
      const [cu, su] = [Math.cos(u), Math.sin(u)];
      const normal = [(dh / len) * cu, (dh / len) * su, -dr / len];
      const anchor = [mid[0] * cu, mid[0] * su, mid[1]];
      const j1 = (j + 1) % SECTORS;
      const cap = closed && i === topBand;
      patches.push({
        corners: [i * SECTORS + j, i * SECTORS + j1, (i + 1) * SECTORS + j1, (i + 1) * SECTORS + j],
        normal,
        anchor,
        rgb: hexToRgb(cap ? POLE_CAP : colour(anchor[0], anchor[1], anchor[2])),
      });
    }
  }
  if (!closed) {
    // End caps where the patch has a rim (rho > 0): 24 sector triangles each, coloured like octants.
    const size = info.size || 1;
    for (const end of [0, bands]) {
      const [rho, h] = rings[end];
      if (rho <= 1e-9 * size) continue;
      const inward = end === 0 ? rings[1][1] - h : rings[bands - 1][1] - h; // towards the body
      const nz = inward > 0 ? -1 : 1;
      const centre = vertices.length;
      vertices.push([0, 0, h]);
      const top = nz > 0 && h >= Math.max(rings[0][1], rings[bands][1]);
      for (let j = 0; j < SECTORS; j++) {
        const u = (2 * Math.PI * (j + 0.5)) / SECTORS;
        const anchor = [0.5 * rho * Math.cos(u), 0.5 * rho * Math.sin(u), h];
        const j1 = (j + 1) % SECTORS;
        patches.push({
          corners: [centre, end * SECTORS + j, end * SECTORS + j1],
          normal: [0, 0, nz],
          anchor,
          rgb: hexToRgb(top ? POLE_CAP : colour(anchor[0], anchor[1], nz)),
        });
      }
    }
  }
  const signs = closed ? curvatureSigns(info) : null;
  return {
    vertices,
    patches,
    convex: !signs || signs.every((s) => s >= 0),
    sphere: info.kind === 'sphere',
    bound: boundingRadius(info),
    size: info.size,
  };
}

/** Bands of a closed body: 12 (15°) for the ball, more for elongated or flattened bodies. */
function bandsFor(info) {
  if (info.kind === 'sphere') return 12;
  // Meridian length relative to a half circle of the body's size.
  let length = 0;
  for (let i = 1; i < info.rho.length; i++) {
    length += Math.hypot(info.rho[i] - info.rho[i - 1], info.h[i] - info.h[i - 1]);
  }
  const ratio = length / (Math.PI * (info.size || 1));
  return Math.min(36, Math.max(12, 2 * Math.ceil(6 * ratio)));
}

/**
 * Normals (outward, body coordinates) at the trace's contact points, and
 * the points lifted off the surface by 1% of the body size, so that the
 * contact curve is drawn just above the patches: {points, normals}, both
 * Float64Array triples. The nearest meridian sample is found by a local
 * search from the previous point's (contact curves are continuous).
 */
export function contactFrames(info, contact) {
  const n = contact.length / 3;
  const points = new Float64Array(3 * n);
  const normals = new Float64Array(3 * n);
  const { rho, h } = info;
  const m = rho.length;
  const lift = 0.01 * (info.size || 1);
  const dist = (j, pr, pz) => (rho[j] - pr) ** 2 + (h[j] - pz) ** 2;
  let j = -1;
  for (let i = 0; i < n; i++) {
    const x = contact[3 * i];
    const y = contact[3 * i + 1];
    const z = contact[3 * i + 2];
    const pr = Math.hypot(x, y);
    if (j < 0 || i % 64 === 0) {
      // A full search now and then keeps the local one from drifting.
      j = 0;
      for (let k = 1; k < m; k++) if (dist(k, pr, z) < dist(j, pr, z)) j = k;
    } else {
      while (j > 0 && dist(j - 1, pr, z) < dist(j, pr, z)) j--;
      while (j < m - 1 && dist(j + 1, pr, z) < dist(j, pr, z)) j++;
    }
    const a = Math.max(0, j - 1);
    const b = Math.min(m - 1, j + 1);
    const dr = rho[b] - rho[a];
    const dh = h[b] - h[a];
    const len = Math.hypot(dr, dh) || 1;
    const [cu, su] = pr > 1e-12 ? [x / pr, y / pr] : [1, 0];
    const nx = (dh / len) * cu;
    const ny = (dh / len) * su;
    const nz = -dr / len;
    normals[3 * i] = nx;
    normals[3 * i + 1] = ny;
    normals[3 * i + 2] = nz;
    points[3 * i] = x + lift * nx;
    points[3 * i + 1] = y + lift * ny;
    points[3 * i + 2] = z + lift * nz;
  }
  return { points, normals };
}

/** Polar radius of the meridian at polar angle theta (−π/2 … π/2), from the samples. */
function polarRadiusAt(info, theta) {
  const { rho, h } = info;
  let best = 0;
  let bestErr = Infinity;
  for (let i = 0; i < rho.length - 1; i++) {
    const a0 = Math.atan2(h[i], rho[i]);
    const a1 = Math.atan2(h[i + 1], rho[i + 1]);
    if ((a0 - theta) * (a1 - theta) <= 0 && a0 !== a1) {
      const f = (theta - a0) / (a1 - a0);
      return Math.hypot(rho[i] + f * (rho[i + 1] - rho[i]), h[i] + f * (h[i + 1] - h[i]));
    }
    const err = Math.abs(a0 - theta);
    if (err < bestErr) [best, bestErr] = [Math.hypot(rho[i], h[i]), err];
  }
  return best;
}

/**
 * A custom profile that looks like the body of `info`: its distance from
 * the origin at `count` equally spaced polar angles (rounded to 0.01).
 * Open patches (cylinder, cone) have no closed meridian: a ball of their size.
 */
export function profileFrom(info, count = PROFILE_HANDLES) {
  const radii = [];
  for (let i = 0; i < count; i++) {
    const theta = -Math.PI / 2 + (Math.PI * i) / (count - 1);
    const r = info && info.closed ? polarRadiusAt(info, theta) : (info?.size ?? 1);
    radii.push(Math.min(PROFILE_MAX, Math.max(PROFILE_MIN, Math.round(r * 100) / 100)));
  }
  return { kind: 'profile', radii };
}

/**
 * Where a body of `mesh` rests on the lower plate at `configuration`, for
 * bodies the core has no pose for (cylinder, cone: they touch along a
 * generator or a face, not at one point). The body is lowered onto the
 * plate, and `position` is the middle of its lowest mesh points (of its
 * highest ones for the upper plate): {centre, contact (body), top_world,
 * orientation (the one drawn)}.
 */
export function restingPose(mesh, configuration) {
  const m = toMatrix(configuration.orientation);
  const z = mesh.vertices.map((v) => applyMatrix(m, v)[2]);
  const lo = Math.min(...z);
  const hi = Math.max(...z);
  const eps = 1e-6 * (mesh.size || 1);
  const mean = (pick) => {
    const sum = [0, 0, 0];
    let n = 0;
    const seen = new Set(); // a tip is one vertex per longitude: count it once
    mesh.vertices.forEach((v, k) => {
      const key = v.map((x) => x.toFixed(9)).join();
      if (!pick(z[k]) || seen.has(key)) return;
      seen.add(key);
      sum[0] += v[0];
      sum[1] += v[1];
      sum[2] += v[2];
      n++;
    });
    return sum.map((x) => x / n);
  };
  const contact = mean((zk) => zk < lo + eps);
  const top = mean((zk) => zk > hi - eps);
  const c = applyMatrix(m, contact);
  const [x, y] = configuration.position;
  const centre = [x - c[0], y - c[1], -c[2]];
  const t = applyMatrix(m, top);
  return {
    centre,
    contact,
    top_world: [centre[0] + t[0], centre[1] + t[1], centre[2] + t[2]],
    chart: null,
    orientation: [...configuration.orientation],
  };
}

/**
 * The orientation nearest to q (a tilt about a horizontal axis) in which an
 * open patch (cylinder, cone) lies on its side, a generator on the plate:
 * the only contact its model has. Closed bodies: q itself.
 */
export function lyingOrientation(info, q) {
  if (info.closed) return q;
  const n = info.rho.length - 1;
  const dr = info.rho[n] - info.rho[0];
  const dh = info.h[n] - info.h[0];
  // The lateral normal makes angle acos(nz) with the body axis; lying, that
  // normal points straight down, so the axis makes that angle with −e_z.
  const nz = -dr / Math.hypot(dr, dh);
  const want = Math.acos(Math.min(1, Math.max(-1, nz)));
  const axis = applyMatrix(toMatrix(q), [0, 0, 1]);
  const now = Math.acos(Math.min(1, Math.max(-1, -axis[2])));
  if (Math.abs(now - want) < 1e-9) return q;
  // Tilt in the vertical plane through the axis (any plane if it is vertical).
  let hinge = cross3(axis, [0, 0, -1]);
  if (Math.hypot(...hinge) < 1e-9) hinge = [1, 0, 0];
  hinge = normalize3(hinge);
  // Turning about hinge = axis × (−e_z) by a positive angle brings the axis towards −e_z.
  return normalize(multiply(fromAxisAngle(hinge, now - want), q));
}

/**
 * The octant borders of a closed body, where its painting changes colour:
 * the meridians in the planes x = 0 and y = 0 and the ring z = 0 (the ball's
 * three great circles), as contact-curve-like frames (contactFrames), so
 * that an orientation can be drawn as lines on the body. Null for an open
 * patch or a body without a ring at z = 0.
 */
export function octantBorders(info) {
  if (!info.closed) return null;
  const { rho, h } = info;
  const n = rho.length;
  const lines = [];
  for (const u of [0, Math.PI / 2]) {
    // One full loop: down one side of the axis and up the other.
    const pts = [];
    const [c, s] = [Math.cos(u), Math.sin(u)];
    for (let i = 0; i < n; i++) pts.push(rho[i] * c, rho[i] * s, h[i]);
    for (let i = n - 1; i >= 0; i--) pts.push(-rho[i] * c, -rho[i] * s, h[i]);
    lines.push(contactFrames(info, pts));
  }
  let ring = null;
  for (let i = 0; i < n - 1; i++) {
    if ((h[i] <= 0 && h[i + 1] > 0) || (h[i] >= 0 && h[i + 1] < 0)) {
      const f = h[i] / (h[i] - h[i + 1]);
      ring = rho[i] + f * (rho[i + 1] - rho[i]);
      break;
    }
  }
  if (ring) {
    const pts = [];
    for (let k = 0; k <= 72; k++) {
      const a = (2 * Math.PI * k) / 72;
      pts.push(ring * Math.cos(a), ring * Math.sin(a), 0);
    }
    lines.push(contactFrames(info, pts));
  }
  return lines;
}
