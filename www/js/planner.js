// The only module that talks to the wasm planner (docs/wasm-api.md).
//
// The wasm is found relative to this file, not to the page, so the custom
// element works from any page location. init() runs once per page: every
// playground instance awaits the same promise.

import init, * as wasm from '../pkg/plateball.js';

const { plan, sample, trace, version } = wasm;

let loading = null;

/** Resolves once the wasm module is instantiated (shared by all callers). */
export function loadPlanner() {
  // With no argument, the generated init() fetches plateball_bg.wasm next to
  // plateball.js, wherever this page lives.
  loading ??= init();
  return loading;
}

/** The sphere's radius if `shape` is a ball (or absent: the unit ball), else null. */
export function sphereRadius(shape) {
  if (!shape) return 1;
  return shape.kind === 'sphere' ? shape.radius : null;
}

/**
 * Plan a maneuver from `start` to `goal` ({position:[x,y], orientation:[w,x,y,z]}).
 * `options` may hold planner, segments (null: the planner chooses) and shape
 * (a shape object; a ball is sent as `radius`, the core's own fast path).
 * Returns {maneuver, ms}, where ms is the wall time of the call as the page
 * sees it (boundary crossing included).
 * Throws the core's Error when the goal cannot be planned.
 */
export function planManeuver(start, goal, options = {}) {
  const request = { start, goal };
  if (options.planner) request.planner = options.planner;
  if (options.segments) request.segments = options.segments;
  const r = sphereRadius(options.shape);
  if (r === null) request.shape = options.shape;
  else if (r !== 1) request.radius = r;
  const t0 = performance.now();
  const maneuver = plan(request);
  return { maneuver, ms: performance.now() - t0 };
}

/** The configuration, contact point, body centre and upper plate at maneuver time t. */
export function sampleAt(maneuver, t) {
  return sample(maneuver, t);
}

/** Dense samples of the whole maneuver (contact trace, contact curve, centre, plate height). */
export function traceOf(maneuver, samplesPerSegment) {
  return trace(maneuver, samplesPerSegment);
}

/**
 * What the core says about a shape: {kind, size, closed, plannable, error?,
 * range, rho, h} (meridian samples). Throws on invalid dimensions.
 */
export function describeShape(shape) {
  return wasm.shape_info(shape);
}

/**
 * Where a body of `shape` is at `configuration`: {centre, contact, top_world, chart}.
 * The ball's pose is computed here, without a call into the wasm.
 */
export function poseOf(shape, configuration) {
  const r = sphereRadius(shape);
  const [x, y] = configuration.position;
  if (r !== null) return { centre: [x, y, r], top_world: [x, y, 2 * r], contact: null, chart: null };
  return wasm.pose(shape, configuration);
}

/** The controllability analysis (growth vector, singular sets) at an orientation. */
export function lieAt(shape, orientation) {
  return wasm.lie(shape ?? { kind: 'sphere', radius: 1 }, orientation);
}

/** Whether the loaded module has the body functions shape_info and pose. */
export function hasShapes() {
  return typeof wasm.shape_info === 'function' && typeof wasm.pose === 'function';
}

/** Whether the loaded module has the controllability analysis, lie. */
export function hasLie() {
  return typeof wasm.lie === 'function';
}

export function plannerVersion() {
  return version();
}
