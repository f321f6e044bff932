// The orbit camera: where the eye is, and how world points map to the canvas.
//
// A camera is {yaw, pitch, distance, target}: the eye sits `distance` away
// from `target`, `pitch` radians above the lower plate's plane, turned `yaw`
// radians counter-clockwise (seen from above) from the +x axis. World z is up.
// Rendering and input both build a View from it, so what is drawn and what a
// pointer hits always agree.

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
