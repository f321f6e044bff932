// One playground's state, and the pure functions that read or update it.
//
// Everything the view shows is derived from this object: input handlers and
// controls change it or ask for a new plan (model.js turns `wanted` into the
// shown plan), and the renderers draw whatever it holds. `dirty` tells the
// animation loop that something changed and a frame must be drawn.

import { createExecution } from './disturb.js';
import { PLANNERS } from './plans.js';
import { IDENTITY } from './quat.js';
import { buildMesh, contactFrames, copyShape, DEFAULT_SHAPE, sphereInfo } from './shapes.js';
import { acceptedScene, createSceneState, extendToScene } from './scene-model.js';
import { distanceToFit } from './views.js';

const DEFAULT_START = Object.freeze({ position: [0, 0], orientation: IDENTITY });
const DEFAULT_GOAL = Object.freeze({
  position: [2.5, 1.5],
  orientation: [Math.SQRT1_2, 0, 0, Math.SQRT1_2], // 90° about the vertical
});

/** The planner menu: the core's planner names (plans.js says which a body can use). */
export { PLANNERS };
/** Alternating segment counts; null lets the planner choose per goal. */
export const SEGMENT_COUNTS = [null, 5, 7, 9];

/** Maneuver time per second of playback at speed 1×. */
export const PLAYBACK_RATE = 1;

/** Samples per segment for the drawn traces: smooth curves at any zoom. */
export const TRACE_SAMPLES = 48;

export function createState() {
  const state = {
    // The accepted request: what the shown plan was made for.
    start: copyConfiguration(DEFAULT_START),
    goal: copyConfiguration(DEFAULT_GOAL),
    planner: 'auto',
    segments: null,
    compare: null, // the compare view's planner names (plans.js parseCompare), or null
    // What the page or the user asked for (model.js request): it becomes the
    // accepted request above only when the planner accepts it, and is reset
    // to it when the planner refuses. Held as given, unchecked.
    wanted: null,
    shapeAsked: false, // a new shape was asked for: the shape editor shows it, accepted or not
    // The scene (workspace, obstacles, margin) and its editor: scene-model.js.
    ...createSceneState(),

    // The body (see setShape): its shape, the core's description of it
    // (shape_info), the drawing mesh, and the length unit (largest rho).
    shape: copyShape(DEFAULT_SHAPE),
    shapeInfo: sphereInfo(1),
    mesh: buildMesh(sphereInfo(1)),
    unit: 1,
    // Set when the body cannot be steered at all (cylinder, cone): why.
    // There is then no maneuver; the body is shown at the start.
    unplannable: null,
    // What the shape editor shows: the last shape asked for, which may be
    // one the planner refused ({shape, info (null if invalid), error}).
    draft: { shape: copyShape(DEFAULT_SHAPE), info: sphereInfo(1), error: null },
    // The profile editor's view: its scale is frozen while a handle is dragged.
    profileEditor: { scale: null, active: 0, dragging: false },

    // The last successful plan and what is derived from it.
    maneuver: null,
    trace: null,
    contactFrames: null, // contact points lifted off the body, and normals (shapes.js)
    segmentStarts: [0], // maneuver time at which each segment starts, plus the end
    stops: [], // segments that start after a plate stop (plateStops)
    duration: 0, // maneuver time of the end (the segments' durations added up; in a compare view the longest plan's)
    // The compare view: one entry per planner of `compare`, in its order, the
    // first being the maneuver above ({planner, maneuver, trace, contactFrames,
    // stops, duration, current}); [] without a compare view.
    plans: [],
    // Under the shortest planner: the auto (alternating) plan for the same
    // request, drawn faintly behind it ({planner, maneuver, trace, stops}), else null.
    reference: null,
    solveMs: 0,
    extent: { minX: -3, maxX: 3, minY: -3, maxY: 3 }, // plate area to draw
    plateHalfSize: 3, // the upper plate must cover the body all along the path
    topHeight: 2, // highest the upper plate gets

    // Poses for drawing ({centre, top_world, ...}: planner.js poseOf; with
    // `orientation` when the body is drawn otherwise turned than the goal's).
    goalPose: { centre: [2.5, 1.5, 1], top_world: [2.5, 1.5, 2] },

    // The controllability analysis at the shown state (planner.js lieAt),
    // and the shape and orientation it was made for.
    lie: null,
    lieFor: null,
    lieError: null, // why there is no analysis at all
    lieNote: null, // why the analysis is not of the shown state itself (then lieWhere says where)
    lieWhere: null,

    // Playback (model.js startPlayback …): t is maneuver time; while playing,
    // `clock` {wall, t} ties it to the wall clock.
    t: 0,
    playing: false,
    speed: 1,
    clock: null,
    current: null, // sample of the maneuver at t (filled in by the element)

    // The camera orbits `target`; `aim`, when set, is where it glides to.
    camera: { yaw: (-60 * Math.PI) / 180, pitch: (32 * Math.PI) / 180, distance: 12, target: [1, 0.5, 1] },
    aim: null,

    // The execution panel's settings, runs and playback (disturb.js).
    execution: createExecution(),

    goalGrabbed: false, // the goal ball is being dragged: draw it highlighted
    locked: false, // the page forbids moving the goal from the view and the panel
    seeThrough: false, // the body drawn translucent, the whole contact curve visible
    theme: 'light', // 'light' | 'dark': the colours the canvases use (the element resolves "auto")
    error: null, // message of the last failed plan, cleared by the next good one
    errorKind: null, // 'shape' | 'goal' | 'request' (start, planner, segments): what was refused
    dirty: true,
  };
  state.wanted = acceptedRequest(state);
  return state;
}

/** The request the shown plan was made for, as a fresh `wanted`. */
export function acceptedRequest(state) {
  const { start, goal, shape, planner, segments, compare } = state;
  return { start, goal, shape, planner, segments, compare, ...acceptedScene(state) };
}

export function copyConfiguration(c) {
  return { position: [c.position[0], c.position[1]], orientation: [...c.orientation] };
}

/** Adopt a body: its shape, the core's shape_info and the mesh drawn for it. */
export function setShape(state, shape, info) {
  if (state.shapeInfo !== info) state.mesh = buildMesh(info);
  state.shape = copyShape(shape);
  state.shapeInfo = info;
  state.unit = info.size || 1;
  state.lie = null;
  state.lieFor = null;
  state.dirty = true;
}

/** Adopt a freshly planned maneuver and derive what drawing needs from it. */
export function setManeuver(state, maneuver, trace, ms) {
  state.maneuver = maneuver;
  state.trace = trace;
  state.solveMs = ms;
  state.error = null;
  state.errorKind = null;
  state.unplannable = null;
  state.contactFrames = contactFrames(state.shapeInfo, trace.contact);

  const starts = [0];
  for (const s of maneuver.segments) starts.push(starts[starts.length - 1] + s.duration);
  state.segmentStarts = starts;
  state.duration = starts[starts.length - 1];
  state.stops = plateStops(maneuver.segments);

  // Extent of everything on the lower plate: trace, body centres, start and goal.
  const { minX, maxX, minY, maxY, farthest } = traceExtent(trace, maneuver, state.start, state.goal);
  state.extent = extendToScene(state, { minX, maxX, minY, maxY });
  const r = state.unit;
  const bound = state.mesh.bound;
  // The ball: the upper plate moves twice as far as the centre, so relative
  // to the ball it is displaced by (centre - start centre); so it is for
  // any centrally symmetric body (spheroids), and nearly so for others
  // (within 5% for the egg): a 15% margin. Sized to keep the body under it.
  const reach = state.mesh.sphere ? farthest : 1.15 * farthest;
  state.plateHalfSize = Math.max(3 * r, Math.ceil((reach + 2 * bound) / r) * r);
  let top = 2 * r;
  if (trace.plate_height) {
    top = 0;
    for (const z of trace.plate_height) top = Math.max(top, z);
  }
  state.topHeight = top;

  state.t = Math.min(state.t, state.duration);
  state.dirty = true;
}

/**
 * The plate area a trace covers, with the start and goal, and the farthest
 * the body centre gets from where it started (for the upper plate's size).
 */
export function traceExtent(trace, maneuver, start, goal) {
  const p = trace.position;
  let minX = Math.min(start.position[0], goal.position[0]);
  let maxX = Math.max(start.position[0], goal.position[0]);
  let minY = Math.min(start.position[1], goal.position[1]);
  let maxY = Math.max(start.position[1], goal.position[1]);
  let farthest = 0; // largest distance of the body centre from where it started
  const c = trace.centre ?? null;
  const [sx, sy] = c ? [c[0], c[1]] : maneuver.start.position;
  for (let i = 0; i < p.length; i += 2) {
    minX = Math.min(minX, p[i]);
    maxX = Math.max(maxX, p[i]);
    minY = Math.min(minY, p[i + 1]);
    maxY = Math.max(maxY, p[i + 1]);
    if (!c) farthest = Math.max(farthest, Math.hypot(p[i] - sx, p[i + 1] - sy));
  }
  if (c) {
    for (let i = 0; i < c.length; i += 3) {
      minX = Math.min(minX, c[i]);
      maxX = Math.max(maxX, c[i]);
      minY = Math.min(minY, c[i + 1]);
      maxY = Math.max(maxY, c[i + 1]);
      farthest = Math.max(farthest, Math.hypot(c[i] - sx, c[i + 1] - sy));
    }
  }
  return { minX, maxX, minY, maxY, farthest };
}

/**
 * Adopt the other plans of a request, after setManeuver adopted the first
 * (planned: [{role, planner, maneuver, trace}], model.js planRequests): the
 * faint reference under the shortest planner, or the compare view's plans.
 * A compare view plays all of them on one clock: its duration is the
 * longest plan's, and the camera frames all of them.
 */
export function setPlans(state, planned) {
  state.plans = [];
  state.reference = null;
  const ref = planned.find((p) => p.role === 'reference');
  if (ref) state.reference = { planner: ref.planner, maneuver: ref.maneuver, trace: ref.trace, stops: plateStops(ref.maneuver.segments) };
  if (planned[0]?.role !== 'compare') return;
  state.plans = planned.map((p, i) => ({
    planner: p.planner,
    maneuver: p.maneuver,
    trace: p.trace,
    contactFrames: i === 0 ? state.contactFrames : contactFrames(state.shapeInfo, p.trace.contact),
    stops: i === 0 ? state.stops : plateStops(p.maneuver.segments),
    duration: p.maneuver.segments.reduce((sum, seg) => sum + seg.duration, 0),
    current: null,
  }));
  state.duration = Math.max(...state.plans.map((p) => p.duration));
  const e = state.extent;
  for (const p of state.plans.slice(1)) {
    const x = traceExtent(p.trace, p.maneuver, state.start, state.goal);
    e.minX = Math.min(e.minX, x.minX);
    e.maxX = Math.max(e.maxX, x.maxX);
    e.minY = Math.min(e.minY, x.minY);
    e.maxY = Math.max(e.maxY, x.maxY);
  }
  state.dirty = true;
}

/** No other plans (a maneuver shown alone, or no maneuver). */
export function clearPlans(state) {
  state.plans = [];
  state.reference = null;
}

/**
 * The segment boundaries where the plate must stop: where the heading of
 * the motion jumps (by more than 1e-6 rad, the core's threshold). An
 * alternating plan stops at every switch; a smooth one (G1 arcs) nowhere.
 * Returns the indices i of the segments that start after a stop.
 */
export function plateStops(segments) {
  const stops = [];
  const heading = (v) => Math.atan2(v[1], v[0]);
  for (let i = 1; i < segments.length; i++) {
    const a = segments[i - 1];
    const b = segments[i];
    let jump = heading(b.velocity) - (heading(a.velocity) + a.turn_rate * a.duration);
    jump -= 2 * Math.PI * Math.round(jump / (2 * Math.PI));
    if (Math.abs(jump) > 1e-6) stops.push(i);
  }
  return stops;
}

/**
 * No maneuver: the body cannot be steered (`reason`). It is shown at the
 * start, `startPose` ({centre, top_world}), and playback is off.
 */
export function setUnplannable(state, reason, startPose) {
  clearPlans(state);
  state.maneuver = null;
  state.trace = null;
  state.contactFrames = null;
  state.unplannable = reason;
  state.playing = false;
  state.clock = null;
  state.t = 0;
  state.segmentStarts = [0];
  state.stops = [];
  state.duration = 0;
  state.current = {
    t: 0,
    segment: 0,
    position: [...state.start.position],
    orientation: [...(startPose.orientation ?? state.start.orientation)],
    centre: [...startPose.centre],
    contact: startPose.contact ? [...startPose.contact] : null,
    plate: [startPose.top_world[0], startPose.top_world[1]],
    plate_height: startPose.top_world[2],
  };
  const xs = [state.start.position[0], state.goal.position[0], startPose.centre[0], state.goalPose.centre[0]];
  const ys = [state.start.position[1], state.goal.position[1], startPose.centre[1], state.goalPose.centre[1]];
  state.extent = { minX: Math.min(...xs), maxX: Math.max(...xs), minY: Math.min(...ys), maxY: Math.max(...ys) };
  const r = state.unit;
  const apart = Math.hypot(startPose.top_world[0] - startPose.centre[0], startPose.top_world[1] - startPose.centre[1]);
  state.plateHalfSize = Math.max(3 * r, Math.ceil((apart + 2 * state.mesh.bound) / r) * r);
  state.topHeight = Math.max(startPose.top_world[2], state.goalPose.top_world[2]);
  state.dirty = true;
}

/**
 * Call `wake` whenever something sets `state.dirty = true`: the element's
 * animation loop sleeps while nothing changed, and every change (input,
 * controls, planning) wakes it without knowing about it.
 */
export function watchDirty(state, wake) {
  let dirty = state.dirty;
  Object.defineProperty(state, 'dirty', {
    get: () => dirty,
    set(value) {
      dirty = value;
      if (value) wake();
    },
    enumerable: true,
  });
  if (dirty) wake();
}

/** Index of the segment playing at maneuver time t (the last one at the end). */
export function segmentAt(state, t) {
  const s = state.segmentStarts;
  let i = 0;
  while (i < s.length - 2 && t >= s[i + 1]) i++;
  return i;
}

export function setTime(state, t) {
  const end = state.maneuver ? state.duration : 0;
  state.t = Math.min(end, Math.max(0, t));
  state.dirty = true;
}

/**
 * Let the camera glide to frame the whole maneuver (keeping its direction):
 * the plate area it covers with a body's size around it, and never less
 * than a few body sizes, so that a goal in place still shows the plates.
 */
export function aimAtManeuver(state) {
  const { minX, maxX, minY, maxY } = state.extent;
  const r = state.mesh.bound;
  const half = Math.max(Math.hypot(maxX - minX, maxY - minY) / 2 + 1.5 * r, 3 * r, state.topHeight);
  state.aim = {
    target: [(minX + maxX) / 2, (minY + maxY) / 2, state.topHeight / 2],
    distance: distanceToFit(half),
  };
  state.dirty = true;
}
