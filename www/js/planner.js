// The only module that imports the wasm planner (docs/wasm-api.md), with
// the worker it starts (plan-worker.js), which loads a second instance.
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

// ---- planning in a worker ---------------------------------------------------

const WORKER_URL = new URL('./plan-worker.js', import.meta.url);

let worker; // undefined: not started; null: not available (plan on the main thread)

/**
 * The page's planner worker (started on first use), or null where workers
 * cannot run it: no module workers, a script from another origin whose
 * worker the page may not start, a worker that failed.
 */
function plannerWorker() {
  if (worker !== undefined) return worker;
  worker = null;
  let w = null;
  try {
    w = new Worker(WORKER_URL, { type: 'module', name: 'plateball planner' });
  } catch {
    // A worker's script must be of the page's origin: from another one (a
    // CDN with CORS), a same-origin blob imports it (CORS allows that).
    try {
      const blob = new Blob([`import ${JSON.stringify(WORKER_URL.href)};`], { type: 'text/javascript' });
      w = new Worker(URL.createObjectURL(blob), { type: 'module', name: 'plateball planner' });
    } catch {
      return null;
    }
  }
  const jobs = new Map();
  let next = 0;
  const fail = (message) => {
    worker = null;
    w.terminate();
    for (const job of jobs.values()) job.reject(new Error(message));
    jobs.clear();
  };
  w.addEventListener('message', (e) => {
    const { id, answers, fatal } = e.data;
    if (fatal) return fail(fatal);
    const job = jobs.get(id);
    jobs.delete(id);
    job?.resolve(answers);
  });
  w.addEventListener('error', (e) => {
    e.preventDefault();
    fail(e.message || 'the planner worker failed to start');
  });
  w.addEventListener('messageerror', () => fail('the planner worker sent an unreadable answer'));
  worker = {
    plan(requests) {
      return new Promise((resolve, reject) => {
        const id = ++next;
        jobs.set(id, { resolve, reject });
        w.postMessage({ id, requests });
      });
    },
  };
  return worker;
}

/**
 * Plan `requests` in the worker: resolves to one answer per request,
 * {maneuver, ms} or {error: message} (the core's); rejects when there is
 * no worker to plan them (the caller then plans on the main thread).
 * Jobs are answered in the order they were sent.
 */
export function planInWorker(requests) {
  const w = plannerWorker();
  return w ? w.plan(requests) : Promise.reject(new Error('no planner worker'));
}

/** Start the worker ahead of its first job (its module loads meanwhile); false when there is none. */
export function warmWorker() {
  return plannerWorker() !== null;
}
