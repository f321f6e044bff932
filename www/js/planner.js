// The only module that talks to the wasm planner (docs/wasm-api.md).
//
// The wasm is found relative to this file, not to the page, so the custom
// element works from any page location. init() runs once per page: every
// playground instance awaits the same promise.

import init, { plan, sample, trace, version } from '../pkg/plateball.js';

let loading = null;

/** Resolves once the wasm module is instantiated (shared by all callers). */
export function loadPlanner() {
  // With no argument, the generated init() fetches plateball_bg.wasm next to
  // plateball.js, wherever this page lives.
  loading ??= init();
  return loading;
}

/**
 * Plan a maneuver from `start` to `goal` ({position:[x,y], orientation:[w,x,y,z]}).
 * `options` may hold planner and segments (null: the planner chooses).
 * Returns {maneuver, ms}, where ms is the wall time of the call as the page
 * sees it (boundary crossing included).
 * Throws the core's Error when the goal cannot be planned.
 */
export function planManeuver(start, goal, options = {}) {
  const request = { start, goal };
  if (options.planner) request.planner = options.planner;
  if (options.segments) request.segments = options.segments;
  const t0 = performance.now();
  const maneuver = plan(request);
  return { maneuver, ms: performance.now() - t0 };
}

/** The configuration, contact point and plate position at maneuver time t. */
export function sampleAt(maneuver, t) {
  return sample(maneuver, t);
}

/** Dense samples of the whole maneuver (centre trace, contact curve). */
export function traceOf(maneuver, samplesPerSegment) {
  return trace(maneuver, samplesPerSegment);
}

export function plannerVersion() {
  return version();
}
