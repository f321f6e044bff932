// The planner in a worker: plans requests off the page's main thread, so
// that a slow re-plan (the shortest planner, while the goal is dragged)
// never holds up a frame. Started by planner.js (planInWorker), one per
// page; it loads its own instance of the wasm module, found relative to
// this file like the page's.
//
// Message in:  {id, requests: [plan request, …]}
// Message out: {id, answers: [{maneuver, ms} | {error: message, reason?, obstacle?}, …]}, one
//              answer per request, in order; or {id, fatal: message} when the
//              module cannot be loaded here (the page then plans itself).

import init, { plan } from '../pkg/plateball.js';

const ready = init();

self.addEventListener('message', async (event) => {
  const { id, requests } = event.data;
  try {
    await ready;
  } catch (e) {
    self.postMessage({ id, fatal: `the planner could not be loaded in a worker: ${e.message}` });
    return;
  }
  const answers = requests.map((request) => {
    const t0 = performance.now();
    try {
      const maneuver = plan(request);
      return { maneuver, ms: performance.now() - t0 };
    } catch (e) {
      // A refusal in a scene keeps its machine reason (an Error's own fields do not cross postMessage).
      return { error: e.message, ...(e.reason && { reason: e.reason, obstacle: e.obstacle }) };
    }
  });
  self.postMessage({ id, answers });
});
