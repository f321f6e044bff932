// The only module that imports the wasm planner (docs/wasm-api.md).
//
// It loads the module and hands out its functions as one object, `planner`;
// model.js calls them through that object (and Node tests hand the model
// pkg/node's functions instead, which are the same). The wasm is found
// relative to this file, not to the page, so the custom element works from
// any page location. init() runs once per page: every playground instance
// awaits the same promise.

import init, * as wasm from '../pkg/plateball.js';

/**
 * The functions of docs/wasm-api.md. Read from the module namespace, so a
 * build without the body functions (shape_info, pose, lie) leaves those
 * undefined instead of failing to load; model.js checks for them.
 */
export const planner = Object.freeze({
  plan: wasm.plan,
  sample: wasm.sample,
  trace: wasm.trace,
  shape_info: wasm.shape_info,
  pose: wasm.pose,
  lie: wasm.lie,
  simulate: wasm.simulate,
  version: wasm.version,
});

let loading = null;

/** Resolves to `planner` once the wasm module is instantiated (shared by all callers). */
export function loadPlanner() {
  // With no argument, the generated init() fetches plateball_bg.wasm next to
  // plateball.js, wherever this page lives.
  loading ??= init().then(() => planner);
  return loading;
}

export function plannerVersion() {
  return planner.version();
}
