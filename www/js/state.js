// One playground's state, and the pure functions that read or update it.
//
// Everything the view shows is derived from this object: input handlers and
// controls change it, the element asks the planner for a new maneuver when
// the goal changes, and the renderer draws whatever it holds. `dirty` tells
// the animation loop that something changed and a frame must be drawn.

import { distanceToFit } from './camera.js';
import { IDENTITY, normalize } from './quat.js';

const DEFAULT_START = Object.freeze({ position: [0, 0], orientation: IDENTITY });
const DEFAULT_GOAL = Object.freeze({
  position: [2.5, 1.5],
  orientation: [Math.SQRT1_2, 0, 0, Math.SQRT1_2], // 90° about the vertical
});

export const PLANNERS = ['auto', 'alternating'];
/** Alternating segment counts; null lets the planner choose per goal. */
export const SEGMENT_COUNTS = [null, 5, 7, 9];

/** Maneuver time per second of playback at speed 1×. */
export const PLAYBACK_RATE = 1;

/** Samples per segment for the drawn traces: smooth curves at any zoom. */
export const TRACE_SAMPLES = 48;

export function createState() {
  return {
    start: copyConfiguration(DEFAULT_START),
    goal: copyConfiguration(DEFAULT_GOAL),
    planner: 'auto',
    segments: null,

    // The last successful plan and what is derived from it.
    maneuver: null,
    trace: null,
    segmentStarts: [0], // maneuver time at which each segment starts, plus the end
    solveMs: 0,
    extent: { minX: -3, maxX: 3, minY: -3, maxY: 3 }, // plate area to draw
    plateHalfSize: 3, // the upper plate must cover the ball all along the path

    // Playback.
    t: 0,
    playing: false,
    speed: 1,
    current: null, // sample of the maneuver at t (filled in by the element)

    // The camera orbits `target`; `aim`, when set, is where it glides to.
    camera: { yaw: (-60 * Math.PI) / 180, pitch: (32 * Math.PI) / 180, distance: 12, target: [1, 0.5, 1] },
    aim: null,

    goalGrabbed: false, // the goal ball is being dragged: draw it highlighted
    error: null, // message of the last failed plan, cleared by the next good one
    dirty: true,
  };
}

export function copyConfiguration(c) {
  return { position: [c.position[0], c.position[1]], orientation: [...c.orientation] };
}

/**
 * A configuration from a JSON string or an object, checked for shape only:
 * the planner itself rejects values it cannot plan for (e.g. non-finite
 * numbers), with its own message. The quaternion is normalised so that
 * widgets and readouts can rely on unit length.
 */
export function parseConfiguration(value, what) {
  let c = value;
  if (typeof value === 'string') {
    try {
      c = JSON.parse(value);
    } catch (e) {
      throw new Error(`${what} is not valid JSON: ${e.message}`);
    }
  }
  const isNumbers = (a, n) => Array.isArray(a) && a.length === n && a.every((x) => typeof x === 'number');
  if (!c || !isNumbers(c.position, 2)) throw new Error(`${what}.position must be an array of 2 numbers`);
  if (!isNumbers(c.orientation, 4)) throw new Error(`${what}.orientation must be an array of 4 numbers [w,x,y,z]`);
  const norm = Math.hypot(...c.orientation);
  // A zero quaternion is no rotation at all; NaN norms are left for the planner to reject.
  if (norm === 0) throw new Error(`${what}.orientation must not be zero`);
  return {
    position: [c.position[0], c.position[1]],
    orientation: Number.isFinite(norm) ? normalize(c.orientation) : [...c.orientation],
  };
}

/** Adopt a freshly planned maneuver and derive what drawing needs from it. */
export function setManeuver(state, maneuver, trace, ms) {
  state.maneuver = maneuver;
  state.trace = trace;
  state.solveMs = ms;
  state.error = null;

  const starts = [0];
  for (const s of maneuver.segments) starts.push(starts[starts.length - 1] + s.duration);
  state.segmentStarts = starts;

  // Extent of everything on the lower plate: trace, start and goal.
  const p = trace.position;
  let minX = Math.min(state.start.position[0], state.goal.position[0]);
  let maxX = Math.max(state.start.position[0], state.goal.position[0]);
  let minY = Math.min(state.start.position[1], state.goal.position[1]);
  let maxY = Math.max(state.start.position[1], state.goal.position[1]);
  let farthest = 0; // largest distance of the centre from its start
  const [sx, sy] = maneuver.start.position;
  for (let i = 0; i < p.length; i += 2) {
    minX = Math.min(minX, p[i]);
    maxX = Math.max(maxX, p[i]);
    minY = Math.min(minY, p[i + 1]);
    maxY = Math.max(maxY, p[i + 1]);
    farthest = Math.max(farthest, Math.hypot(p[i] - sx, p[i + 1] - sy));
  }
  state.extent = { minX, maxX, minY, maxY };
  // The upper plate moves twice as far as the centre, so relative to the
  // ball it is displaced by (centre - start). Sized to keep the ball under it.
  const r = maneuver.radius;
  state.plateHalfSize = Math.max(3 * r, Math.ceil((farthest + 2 * r) / r) * r);

  state.t = Math.min(state.t, maneuver.duration);
  state.dirty = true;
}

/** Index of the segment playing at maneuver time t (the last one at the end). */
export function segmentAt(state, t) {
  const s = state.segmentStarts;
  let i = 0;
  while (i < s.length - 2 && t >= s[i + 1]) i++;
  return i;
}

export function setTime(state, t) {
  const end = state.maneuver ? state.maneuver.duration : 0;
  state.t = Math.min(end, Math.max(0, t));
  state.dirty = true;
}

/** Let the camera glide to frame the whole maneuver (keeping its direction). */
export function aimAtManeuver(state) {
  const { minX, maxX, minY, maxY } = state.extent;
  const r = state.maneuver ? state.maneuver.radius : 1;
  const half = Math.hypot(maxX - minX, maxY - minY) / 2 + r;
  state.aim = {
    target: [(minX + maxX) / 2, (minY + maxY) / 2, r],
    distance: distanceToFit(half),
  };
  state.dirty = true;
}
