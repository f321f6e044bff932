// Views: how the state maps to each canvas and back. Every mapping between
// world (or body-meridian) coordinates and CSS pixels lives here, so that the
// renderers (render/) and the input handlers (input.js) share one definition
// and what is drawn is always what a pointer hits. Pure: no DOM, no wasm.
//
// The orbit camera is {yaw, pitch, distance, target}: the eye sits `distance`
// away from `target`, `pitch` radians above the lower plate's plane, turned
// `yaw` radians counter-clockwise (seen from above) from the +x axis. World z is up.

import { cross3, dot3, normalize3, sub3 } from './quat.js';

/** Vertical field of view, on the canvas's shorter side. */
const FOV = (40 * Math.PI) / 180;

// The eye must stay above the lower plate (the scene is drawn back to front
// assuming it looks down on it) and never look exactly straight down, where
// "up on the screen" would be undefined.
const PITCH_MIN = (8 * Math.PI) / 180;
const PITCH_MAX = (88 * Math.PI) / 180;
const DISTANCE_MIN = 3;
const DISTANCE_MAX = 80;

/** Points closer to the eye than this (along the view axis) are clipped. */
export const NEAR = 0.05;

export function clampCamera(camera) {
  camera.pitch = Math.min(PITCH_MAX, Math.max(PITCH_MIN, camera.pitch));
  camera.distance = Math.min(DISTANCE_MAX, Math.max(DISTANCE_MIN, camera.distance));
  return camera;
}

/** The distance at which a sphere of `radius` around the target fills the view. */
export function distanceToFit(radius) {
  return Math.min(DISTANCE_MAX, Math.max(DISTANCE_MIN, radius / Math.sin(FOV / 2)));
}

// ---- the 3D view ---------------------------------------------------------

/**
 * A view of `camera` on a canvas of `width` × `height` CSS pixels.
 * project(p) gives [screenX, screenY, depth]; depth <= NEAR means "behind".
 */
export function makeView(camera, width, height) {
  const { yaw, pitch, distance, target } = camera;
  const cp = Math.cos(pitch);
  const eye = [
    target[0] + distance * cp * Math.cos(yaw),
    target[1] + distance * cp * Math.sin(yaw),
    target[2] + distance * Math.sin(pitch),
  ];
  const forward = normalize3(sub3(target, eye));
  const right = normalize3(cross3(forward, [0, 0, 1]));
  const up = cross3(right, forward);
  const focal = (0.5 * Math.min(width, height)) / Math.tan(FOV / 2);
  const cx = width / 2;
  const cy = height / 2;

  /** Camera coordinates of a world point: [right, up, depth]. */
  function toCamera(p) {
    const d = sub3(p, eye);
    return [dot3(d, right), dot3(d, up), dot3(d, forward)];
  }

  /** Screen position of a point given in camera coordinates. */
  function cameraToScreen(c) {
    return [cx + (focal * c[0]) / c[2], cy - (focal * c[1]) / c[2], c[2]];
  }

  function project(p) {
    return cameraToScreen(toCamera(p));
  }

  /** The world-space direction of the ray from the eye through a screen point. */
  function ray(sx, sy) {
    const a = (sx - cx) / focal;
    const b = -(sy - cy) / focal;
    return normalize3([
      forward[0] + a * right[0] + b * up[0],
      forward[1] + a * right[1] + b * up[1],
      forward[2] + a * right[2] + b * up[2],
    ]);
  }

  /** Where the ray through a screen point meets the horizontal plane z = h (or null). */
  function pointOnPlane(sx, sy, h) {
    const d = ray(sx, sy);
    if (Math.abs(d[2]) < 1e-9) return null;
    const s = (h - eye[2]) / d[2];
    if (s <= 0) return null;
    return [eye[0] + s * d[0], eye[1] + s * d[1], h];
  }

  /** Projected radius in pixels of a sphere of `radius` at camera depth `depth`. */
  function pixelRadius(radius, depth) {
    return (focal * radius) / depth;
  }

  return {
    eye, forward, right, up, focal, width, height,
    toCamera, cameraToScreen, project, ray, pointOnPlane, pixelRadius,
  };
}

/**
 * Whether screen point (x, y) is on a body around world point `centre`
 * whose bounding sphere has radius `bound` (with a 10% margin, so a body
 * is easy to grab).
 */
export function hitsBody(view, centre, bound, x, y) {
  const [sx, sy, depth] = view.project(centre);
  return depth > 0 && Math.hypot(x - sx, y - sy) <= 1.1 * view.pixelRadius(bound, depth);
}

/**
 * Unit directions on the plate that look "up" (away from the viewer) and
 * "right" on the screen: arrow keys move the goal along them.
 */
export function plateDirections(view) {
  return {
    ahead: normalize3([view.forward[0], view.forward[1], 0]),
    side: normalize3([view.right[0], view.right[1], 0]),
  };
}

// ---- the goal-ball widget ------------------------------------------------

/** Eye distance that makes a unit ball (any body scaled to fit one) fill most of the goal-ball widget. */
const GOAL_BALL_DISTANCE = 3.4;

/**
 * The goal-ball widget's view: a unit ball at the origin seen from the main
 * camera's direction, so turning it there matches what the 3D view shows.
 */
export function goalBallView(camera, size) {
  return makeView({ yaw: camera.yaw, pitch: camera.pitch, distance: GOAL_BALL_DISTANCE, target: [0, 0, 0] }, size, size);
}

/**
 * The arcball mapping: the world direction of the unit ball's point under
 * screen point (x, y) of a goal-ball view; off the ball, the nearest rim point.
 */
export function goalBallPoint(view, x, y) {
  const [cx, cy, depth] = view.project([0, 0, 0]);
  const rho = view.pixelRadius(1, depth);
  let a = (x - cx) / rho;
  let b = -(y - cy) / rho;
  const d2 = a * a + b * b;
  let c = 0;
  if (d2 <= 1) c = Math.sqrt(1 - d2);
  else [a, b] = [a / Math.sqrt(d2), b / Math.sqrt(d2)];
  // Screen right, screen up and towards the viewer, in world coordinates.
  return normalize3([
    a * view.right[0] + b * view.up[0] - c * view.forward[0],
    a * view.right[1] + b * view.up[1] - c * view.forward[1],
    a * view.right[2] + b * view.up[2] - c * view.forward[2],
  ]);
}

// ---- meridian diagrams (the profile editor, the controllability panel) ----

/** The radius the profile editor's frame shows: the largest radius with a margin, in steps of 0.25. */
export function profileScale(radii) {
  return Math.max(1, Math.ceil((Math.max(...radii) * 1.2) / 0.25) * 0.25);
}

/**
 * The mapping between body meridian coordinates (rho to the right, h up;
 * the symmetry axis is the vertical through the middle) and canvas CSS
 * pixels, for a frame of radius `scale` (a view also carries its `scale`
 * and `k`, pixels per length unit).
 */
export function profileView(scale, width, height, { half = false } = {}) {
  const pad = 12;
  // A half view shows the right half (rho ≥ 0) large and a strip of the mirror image.
  const left = half ? 0.35 : 1;
  const k = Math.min((width - 2 * pad) / ((1 + left) * scale), (height - 2 * pad) / (2 * scale));
  const cx = pad + (width - 2 * pad - (1 + left) * scale * k) / 2 + left * scale * k;
  const cy = height / 2;
  return {
    k,
    scale,
    toScreen: (rho, h) => [cx + k * rho, cy - k * h],
    fromScreen: (x, y) => [(x - cx) / k, (cy - y) / k],
  };
}

/** The profile editor's view of `radii` (its scale frozen to `scale` while a handle is dragged). */
export function profileEditorView(radii, scale, width, height) {
  return profileView(scale ?? profileScale(radii), width, height, { half: true });
}

/** Polar angle of handle i of n (−90° … 90°). */
export function handleAngle(i, n) {
  return -Math.PI / 2 + (Math.PI * i) / (n - 1);
}

/** Screen position of handle i of a profile with `radii`. */
export function handleScreen(view, radii, i) {
  const a = handleAngle(i, radii.length);
  return view.toScreen(radii[i] * Math.cos(a), radii[i] * Math.sin(a));
}

/** The handle nearest to screen point (x, y): {index, distance} (pixels). */
export function nearestHandle(view, radii, x, y) {
  let index = 0;
  let distance = Infinity;
  for (let i = 0; i < radii.length; i++) {
    const [hx, hy] = handleScreen(view, radii, i);
    const d = Math.hypot(hx - x, hy - y);
    if (d < distance) [index, distance] = [i, d];
  }
  return { index, distance };
}

/** Radius of handle i of n under screen point (x, y): the point projected on the handle's ray. */
export function handleRadiusAt(view, i, n, x, y) {
  const [rho, h] = view.fromScreen(x, y);
  const a = handleAngle(i, n);
  return rho * Math.cos(a) + h * Math.sin(a);
}

/** The controllability panel's view: the whole meridian of shape_info `info`, with a 10% margin. */
export function meridianView(info, width, height) {
  let scale = 0;
  for (let i = 0; i < info.rho.length; i++) scale = Math.max(scale, Math.abs(info.rho[i]), Math.abs(info.h[i]));
  return profileView(1.1 * scale, width, height);
}
