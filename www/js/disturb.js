// Executing the shown plan on a disturbed plate: the logic of the element's
// "Execute with disturbances" panel and of its `disturbance`, `controller`
// and `seed` attributes. Pure: no DOM, no wasm, so Node tests import it.
//
// What it holds, on the playground's one state object (`state.execution`):
//   settings   {disturbance, controller, seed}: the simulate request's
//              fields (docs/wasm-api.md "simulate"), as the core reads them
//   runs       the last execution: open loop, and the chosen controller
//              beside it, each the true path the core simulated, with the
//              planned (nominal) path as the ghost, and the final errors
//   t, playing the playback of that execution, in seconds of plate motion;
//              both runs and the ghost share this one clock
//
// The plant and the controllers are the core's (docs/MATH.md §12): this
// module only builds requests, reads answers, and says what they mean.
// The core's `simulate` is handed in as `api.simulate`.

import { normalize } from './quat.js';

/** The fields of a simulate request's `disturbance`, in the core's order. */
export const DISTURBANCE_FIELDS = [
  'slip',
  'spin',
  'radius_error',
  'contact_noise',
  'contact_rate',
  'orientation_noise',
  'orientation_rate',
];

/** The plant's parameters: a number, or {"uniform": [low, high]} drawn per trial by the core. */
const DRAWN = ['slip', 'spin', 'radius_error'];

/** The fields of a simulate request's `controller`. */
export const CONTROLLER_FIELDS = [
  'kind',
  'rate',
  'replan_period',
  'gain',
  'settle',
  'dwell',
  'max_corrections',
  'position_threshold',
  'rotation_threshold',
  'name',
];

/** The core's controllers; the first is what every other is compared with. */
export const CONTROLLER_KINDS = ['open-loop', 'contact-tracking', 'replan'];

/** What each controller is called in the panel. */
export const CONTROLLER_NAMES = {
  'open-loop': 'Open loop',
  'contact-tracking': 'Contact tracking',
  replan: 'Re-planning',
};

/** The core's value of each disturbance field when the request leaves it out. */
export const CORE_DISTURBANCE = Object.freeze({
  slip: 0,
  spin: 0,
  radius_error: 0,
  contact_noise: 0,
  contact_rate: 100,
  orientation_noise: 0,
  orientation_rate: 0,
});

/** The core's control rate when the request leaves it out, Hz. */
export const DEFAULT_RATE = 100;

const DEG = Math.PI / 180;

/**
 * The panel's first settings: the disturbance the project's closed-loop
 * target is stated for (a ball 10 % larger than planned, 2 % slip, 1 %
 * spin, a tactile sensor good to 0.005 radii at 100 Hz, a camera good to
 * 1° at 10 Hz), executed by the re-planning controller at 100 Hz.
 */
export function defaultSettings() {
  return {
    disturbance: {
      slip: 0.02,
      spin: 0.01,
      radius_error: 0.1,
      contact_noise: 0.005,
      contact_rate: 100,
      orientation_noise: 1 * DEG,
      orientation_rate: 10,
    },
    controller: { kind: 'replan', rate: DEFAULT_RATE },
    seed: 1,
  };
}

/**
 * The panel's sliders: field, label, unit shown, the factor from the
 * request's value to the shown one (radii and degrees), range and step in
 * shown units. Within the core's limits (it checks them again).
 */
export const SLIDERS = [
  { field: 'radius_error', label: 'Radius error', unit: '%', scale: 100, min: -20, max: 20, step: 1 },
  { field: 'slip', label: 'Slip', unit: '%', scale: 100, min: 0, max: 20, step: 0.5 },
  { field: 'spin', label: 'Spin', unit: '%', scale: 100, min: -10, max: 10, step: 0.5 },
  { field: 'contact_noise', label: 'Contact noise', unit: 'radii', scale: 'radius', min: 0, max: 0.05, step: 0.001 },
  { field: 'contact_rate', label: 'Contact rate', unit: 'Hz', scale: 1, min: 1, max: 200, step: 1 },
  { field: 'orientation_noise', label: 'Camera noise', unit: '°', scale: 1 / DEG, min: 0, max: 10, step: 0.1 },
  { field: 'orientation_rate', label: 'Camera rate', unit: 'Hz', scale: 1, min: 0, max: 30, step: 1 },
];

/** Control rates offered by the panel, Hz. */
export const RATES = [10, 20, 50, 100, 200];

/** The state.execution of a playground that has not executed anything. */
export function createExecution() {
  return {
    settings: defaultSettings(),
    // Set once something asked for an execution (the Run button, an
    // attribute, setState): from then on a change of the settings or of the
    // plan executes again, and getState() reports the settings.
    active: false,
    runs: null, // [open loop, chosen] (one run when the chosen is open loop)
    ghost: null, // the nominal track: {times, position, orientation, duration}
    key: null, // what `runs` were made for (executionKey)
    error: null, // why the last execution was refused
    good: null, // the settings of the last execution that ran
    pending: false, // an execution is asked for and not yet made
    t: 0,
    duration: 0,
    playing: false,
    clock: null,
    speed: 1,
  };
}

// ---- reading the settings ------------------------------------------------

const shown = (value) => (typeof value === 'string' ? JSON.stringify(value) : JSON.stringify(value) ?? String(value));

/** JSON text or an object; `name` is the attribute or key, named in every message. */
function objectOf(value, name, fields) {
  let v = value;
  if (typeof v === 'string') {
    try {
      v = JSON.parse(v);
    } catch (e) {
      throw new Error(`${name}: not valid JSON (${e.message})`);
    }
  }
  if (!v || typeof v !== 'object' || Array.isArray(v)) {
    throw new Error(`${name}: expected an object with some of the fields ${fields.join(', ')}, got ${shown(v)}`);
  }
  for (const key of Object.keys(v)) {
    if (!fields.includes(key)) throw new Error(`${name}: unknown field "${key}", expected one of ${fields.join(', ')}`);
  }
  return v;
}

function finite(x, path) {
  if (typeof x === 'number' && Number.isFinite(x)) return x;
  throw new Error(`${path}: expected a number, got ${shown(x)}`);
}

/**
 * A `disturbance` (JSON text or an object with the simulate request's
 * fields), with every field the core would default written out. Types and
 * names are checked here; ranges by the core when it runs (its message
 * names the field too). Throws an Error naming `name` or `name.field`.
 */
export function parseDisturbance(value, name = 'disturbance') {
  const v = objectOf(value, name, DISTURBANCE_FIELDS);
  const out = { ...CORE_DISTURBANCE };
  for (const field of DISTURBANCE_FIELDS) {
    const x = v[field];
    if (x === undefined || x === null) continue;
    const path = `${name}.${field}`;
    if (DRAWN.includes(field) && x && typeof x === 'object' && !Array.isArray(x)) {
      const keys = Object.keys(x);
      const ends = x.uniform;
      if (keys.length !== 1 || !Array.isArray(ends) || ends.length !== 2) {
        throw new Error(`${path}: expected a number or {"uniform": [low, high]}, got ${shown(x)}`);
      }
      out[field] = { uniform: [finite(ends[0], `${path}.uniform[0]`), finite(ends[1], `${path}.uniform[1]`)] };
    } else if (DRAWN.includes(field) && typeof x !== 'number') {
      throw new Error(`${path}: expected a number or {"uniform": [low, high]}, got ${shown(x)}`);
    } else {
      out[field] = finite(x, path);
    }
  }
  return out;
}

/**
 * A `controller` (JSON text or an object with the simulate request's
 * fields; `kind` is required, as the core has it). Only the fields given
 * are kept: the core's defaults depend on each other (replan_period is
 * one control period).
 */
export function parseController(value, name = 'controller') {
  const v = objectOf(value, name, CONTROLLER_FIELDS);
  if (v.kind === undefined || v.kind === null) throw new Error(`${name}.kind: missing field`);
  if (!CONTROLLER_KINDS.includes(v.kind)) {
    throw new Error(`${name}.kind: must be one of ${CONTROLLER_KINDS.map((k) => `"${k}"`).join(', ')}, got ${shown(v.kind)}`);
  }
  const out = { kind: v.kind };
  for (const field of CONTROLLER_FIELDS.slice(1)) {
    const x = v[field];
    if (x === undefined || x === null) continue;
    const path = `${name}.${field}`;
    if (field === 'name') {
      if (typeof x !== 'string' || [...x].length > 64) throw new Error(`${path}: expected a string of at most 64 characters, got ${shown(x)}`);
      out.name = x;
    } else if (field === 'max_corrections') {
      if (!Number.isInteger(x) || x < 0) throw new Error(`${path}: expected a whole number, got ${shown(x)}`);
      out[field] = x;
    } else {
      out[field] = finite(x, path);
    }
  }
  return out;
}

/** The `seed` attribute or key: a whole number in [0, 2⁵³ − 1] (text or number). */
export function parseSeed(value, name = 'seed') {
  const x = typeof value === 'string' && value.trim() !== '' ? Number(value) : value;
  if (Number.isSafeInteger(x) && x >= 0) return x;
  throw new Error(`${name}: expected a whole number from 0 to ${Number.MAX_SAFE_INTEGER}, got ${shown(value)}`);
}

/**
 * The execution keys of a setState() object, read: {disturbance?,
 * controller?, seed?} (each only when given). Throws naming the key.
 */
export function readExecutionState(partial) {
  const out = {};
  if ('disturbance' in partial) out.disturbance = parseDisturbance(partial.disturbance);
  if ('controller' in partial) out.controller = parseController(partial.controller);
  if ('seed' in partial) out.seed = parseSeed(partial.seed);
  return out;
}

/** The settings as getState() gives them (copies; null before anything was executed). */
export function executionState(execution) {
  if (!execution.active) return null;
  const { disturbance, controller, seed } = execution.settings;
  return { disturbance: copySetting(disturbance), controller: copySetting(controller), seed };
}

function copySetting(x) {
  return JSON.parse(JSON.stringify(x));
}

// ---- the requests ----------------------------------------------------------

/**
 * The simulate requests for the plan request `plan` (start, goal, shape,
 * planner, segments and the scene: the element's accepted request) under `settings`:
 * open loop first, then the chosen controller (left out when it is open
 * loop too). The open loop runs at the chosen controller's rate, so the
 * two send commands on the same clock.
 */
export function executionRequests(plan, settings) {
  const base = { start: plan.start, goal: plan.goal, seed: settings.seed, disturbance: settings.disturbance };
  const shape = plan.shape;
  if (shape && shape.kind === 'sphere') {
    if (shape.radius !== 1) base.radius = shape.radius;
  } else if (shape) {
    base.shape = shape; // the core says why it cannot execute this body
  }
  if (plan.planner !== null && plan.planner !== undefined) base.planner = plan.planner;
  if (plan.segments !== null && plan.segments !== undefined) base.segments = plan.segments;
  // The scene (obstacles and workspace), as the plan has it: the core plans within it.
  for (const key of ['workspace', 'obstacles', 'margin']) {
    if (plan[key] !== null && plan[key] !== undefined) base[key] = plan[key];
  }
  const chosen = settings.controller;
  const open = { kind: 'open-loop', rate: chosen.rate ?? DEFAULT_RATE };
  const requests = [{ ...base, controller: open }];
  if (chosen.kind !== 'open-loop') requests.push({ ...base, controller: chosen });
  return requests;
}

/** What an execution depends on: equal keys, equal runs (the core is deterministic for a seed). */
export function executionKey(plan, settings) {
  return JSON.stringify(executionRequests(plan, settings));
}

/** The ball's radius in the plan request (1 when it is not a ball: only the ball is executed). */
export function radiusOf(plan) {
  return plan.shape && plan.shape.kind === 'sphere' ? plan.shape.radius : 1;
}

/**
 * One run from the core's simulate() answer: its commands' times and the
 * true and estimated states at them (the last at the end), the final
 * errors (position in radii, rotation in rad and degrees).
 */
export function runOf(answer) {
  const times = answer.t;
  return {
    kind: answer.controller.kind,
    controller: answer.controller,
    disturbance: answer.disturbance,
    seed: answer.seed,
    times,
    position: answer.true_position,
    orientation: answer.true_orientation,
    estimatedPosition: answer.estimated_position,
    duration: answer.duration,
    positionError: answer.position_error,
    rotationError: answer.rotation_error,
    rotationErrorDeg: answer.rotation_error / DEG,
    replans: answer.replans,
    corrections: answer.corrections,
    pathLength: answer.path_length,
    trueFinal: answer.true_final,
    goal: answer.maneuver.goal.position,
    radius: answer.maneuver.radius,
    maneuver: answer.maneuver,
  };
}

/**
 * The ghost's track: the first plan's nominal schedule as simulate()
 * gives it beside the true states (`planned_*`, at the same instants; held
 * at its end once it is over). Every run executes the same first plan (one
 * request, one seed): the open-loop run's is taken.
 */
export function ghostOf(answer) {
  const times = answer.t;
  return {
    times,
    position: answer.planned_position,
    orientation: answer.planned_orientation,
    duration: times[times.length - 1],
  };
}

/**
 * Execute: the core's simulate() for each request; the ghost is the plan
 * they all start from. Returns {runs, ghost, duration}; throws the core's
 * Error (naming the field) when it refuses the request.
 */
export function execute(api, plan, settings) {
  const answers = executionRequests(plan, settings).map((r) => api.simulate(r));
  const runs = answers.map(runOf);
  const ghost = ghostOf(answers[0]);
  const duration = Math.max(ghost.duration, ...runs.map((r) => r.duration));
  return { runs, ghost, duration };
}

/**
 * Execute the plan request `plan` under execution.settings and adopt the
 * result: {detail} (the plateball-execute event's detail) on success; on a
 * refusal {error} (the core's message, naming the field), and the settings
 * go back to the last ones that executed (or the first ones), the runs
 * shown stay. The same settings and plan give the same runs: the core is
 * deterministic for a seed.
 */
export function runExecution(execution, api, plan) {
  const e = execution;
  e.active = true;
  e.pending = false;
  const key = executionKey(plan, e.settings);
  try {
    const result = execute(api, plan, e.settings);
    setExecution(e, result, key);
    e.good = copySetting(e.settings);
    return { detail: executionDetail(e) };
  } catch (err) {
    const message = err?.message ?? String(err);
    e.error = message;
    e.settings = e.good ? copySetting(e.good) : defaultSettings();
    return { error: message };
  }
}

/** The plateball-execute event's detail: the settings and each run's final errors. */
export function executionDetail(execution) {
  const { disturbance, controller, seed } = execution.settings;
  return {
    disturbance: copySetting(disturbance),
    controller: copySetting(controller),
    seed,
    duration: execution.duration,
    runs: execution.runs.map((run) => ({
      controller: run.kind,
      position_error: run.positionError,
      rotation_error: run.rotationError,
      rotation_error_deg: run.rotationErrorDeg,
      duration: run.duration,
      replans: run.replans,
      corrections: run.corrections,
      disturbance: copySetting(run.disturbance),
    })),
  };
}

// ---- sampling: the runs and the ghost on one clock ------------------------

/** Index i with times[i] <= t < times[i + 1] (clamped to the ends). */
function bracket(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  if (t <= times[0]) return 0;
  if (t >= times[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

/** Spherical interpolation of unit quaternions (the shorter way). */
export function slerp(a, b, s) {
  let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const sign = d < 0 ? -1 : 1;
  d = Math.min(1, Math.abs(d));
  const angle = Math.acos(d);
  if (angle < 1e-9) return normalize(a.map((x, k) => x + s * (sign * b[k] - x)));
  const wa = Math.sin((1 - s) * angle) / Math.sin(angle);
  const wb = (sign * Math.sin(s * angle)) / Math.sin(angle);
  return [0, 1, 2, 3].map((k) => wa * a[k] + wb * b[k]);
}

/**
 * The pose of a track ({times, position (x, y pairs), orientation (w, x,
 * y, z)}) at time t: before the start its first pose, after the end its
 * last (the ball is at rest). Between two samples the true motion has a
 * constant velocity and angular velocity (the command is held), so linear
 * position and slerp are exact there for a run (docs/MATH.md §12).
 * Returns {position, orientation, index, done}.
 */
export function sampleTrack(track, t) {
  const { times, position: p, orientation: q } = track;
  const i = bracket(times, t);
  const last = times.length - 1;
  const done = t >= times[last];
  if (i >= last || t <= times[0]) {
    return { position: [p[2 * i], p[2 * i + 1]], orientation: [q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]], index: i, done };
  }
  const s = (t - times[i]) / (times[i + 1] - times[i]);
  const qa = [q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]];
  const qb = [q[4 * i + 4], q[4 * i + 5], q[4 * i + 6], q[4 * i + 7]];
  return {
    position: [p[2 * i] + s * (p[2 * i + 2] - p[2 * i]), p[2 * i + 1] + s * (p[2 * i + 3] - p[2 * i + 1])],
    orientation: slerp(qa, qb, s),
    index: i,
    done,
  };
}

/**
 * What is shown at playback time t: the ghost and every run sampled on the
 * one clock (a run that ended earlier rests at its end).
 */
export function executionFrame(execution, t = execution.t) {
  if (!execution.runs) return null;
  return {
    t,
    ghost: sampleTrack(execution.ghost, t),
    runs: execution.runs.map((run) => sampleTrack(run, t)),
  };
}

// ---- playback --------------------------------------------------------------

/** A whole execution plays in about this many seconds of wall time (never slower than real time). */
export const PLAY_SECONDS = 8;

/** Adopt an execution's result (execute()) for `key`; playback from the start. */
export function setExecution(execution, result, key) {
  execution.runs = result.runs;
  execution.ghost = result.ghost;
  execution.duration = result.duration;
  execution.key = key;
  execution.error = null;
  execution.t = 0;
  execution.playing = false;
  execution.clock = null;
  execution.speed = Math.max(1, result.duration / PLAY_SECONDS);
}

/** Start playing at wall time `now` (ms; from the start when at the end). */
export function playExecution(execution, now) {
  if (!execution.runs) return false;
  if (execution.t >= execution.duration) execution.t = 0;
  execution.playing = true;
  execution.clock = { wall: now, t: execution.t };
  return true;
}

export function pauseExecution(execution, now) {
  if (execution.playing) advanceExecution(execution, now);
  execution.playing = false;
  execution.clock = null;
}

/** Show time t (clamped); playing goes on from there. */
export function seekExecution(execution, t, now) {
  execution.t = Math.min(execution.duration, Math.max(0, t));
  if (execution.playing) execution.clock = { wall: now, t: execution.t };
}

/** Bring playback to wall time `now`; true when it reached the end in this step. */
export function advanceExecution(execution, now) {
  const e = execution;
  if (!e.playing || !e.clock) return false;
  const t = e.clock.t + ((now - e.clock.wall) / 1000) * e.speed;
  if (t >= e.duration) {
    e.t = e.duration;
    e.playing = false;
    e.clock = null;
    return true;
  }
  e.t = Math.max(0, t);
  return false;
}

// ---- words -----------------------------------------------------------------

/** One sentence on why closing the loop matters, for the panel. */
export const WHY_FEEDBACK =
  'A plan is open loop: it assumes the ball is exactly as planned, so a slightly larger ball or a little slip ' +
  'makes it roll short and turn wrong with nothing to bring it back, while a controller that measures where the ' +
  'ball is and re-plans from there still ends on the goal.';

/** Errors below this (radii, rad) are rounding: the core reaches a goal to 1e-9. */
export const EXACT = 1e-9;

/** A number with about three significant digits (small errors stay readable). */
export function figure(x) {
  if (!Number.isFinite(x)) return '—';
  const a = Math.abs(x);
  if (a === 0) return '0';
  if (a >= 100) return x.toFixed(0);
  if (a >= 0.01) return String(+x.toPrecision(3));
  const digits = (d) => [...d].map((c) => '⁰¹²³⁴⁵⁶⁷⁸⁹'[c]).join('');
  return x.toExponential(1).replace(/e-(\d+)$/, (_, d) => `·10⁻${digits(d)}`);
}

/** A final error: 0 below EXACT (radii or rad; `scale` converts rad to degrees). */
function errorFigure(x, scale = 1) {
  return Math.abs(x) < EXACT ? '0' : figure(x * scale);
}

/** The final errors of a run in words: "0.836 radii and 12.4° from the goal". */
export function errorWords(run) {
  return `${errorFigure(run.positionError)} radii and ${errorFigure(run.rotationError, 1 / DEG)}° from the goal`;
}

/** How a run's controller is named. */
export function runName(run) {
  return run.controller?.name ?? CONTROLLER_NAMES[run.kind] ?? run.kind;
}

/** "170× closer", "about as close", "farther": a closed-loop error `c` against open loop's `o`. */
function closer(o, c) {
  const ratio = o / Math.max(c, EXACT * 1e-3);
  if (ratio >= 10000) return 'over 10,000× closer';
  if (ratio >= 2) return `${ratio >= 10 ? Math.round(ratio).toLocaleString('en') : ratio.toFixed(1)}× closer`;
  if (ratio > 0.5) return 'about as close';
  return 'farther';
}

/**
 * The comparison of an execution's runs in one sentence (the panel's
 * verdict): how much closer the chosen controller ends than open loop, in
 * position and in orientation. A radius error alone leaves open loop on
 * the goal's position (the centre moves half the plate's motion whatever
 * the radius, docs/MATH.md §12) but turned wrong: the sentence says so.
 */
export function verdictOf(runs) {
  if (!runs) return '';
  if (runs.length < 2) return `${runName(runs[0])} ends ${errorWords(runs[0])}.`;
  const [open, closed] = runs;
  const name = runName(closed);
  const onPosition = open.positionError < EXACT;
  const onRotation = open.rotationError < EXACT;
  if (onPosition && onRotation) return 'Both end on the goal: nothing disturbs this plate.';
  if (onPosition) {
    return (
      `Open loop reaches the goal's position (the centre goes where the plate sends it, whatever the ball's size) ` +
      `but ends turned ${errorFigure(open.rotationError, 1 / DEG)}° wrong; ${name} ends ${closer(open.rotationError, closed.rotationError)} to the goal's orientation.`
    );
  }
  if (onRotation) return `${name} ends ${closer(open.positionError, closed.positionError)} to the goal's position than open loop.`;
  const p = closer(open.positionError, closed.positionError);
  const r = closer(open.rotationError, closed.rotationError);
  return `${name} ends ${p} to the goal's position and ${r === p ? 'as much' : r} to its orientation than open loop.`;
}

/** The setting of a slider as shown (radii for the contact noise of a ball of radius r). */
export function sliderValue(slider, disturbance, radius = 1) {
  const x = disturbance[slider.field];
  const value = x && typeof x === 'object' ? (x.uniform[0] + x.uniform[1]) / 2 : x;
  return slider.scale === 'radius' ? value / radius : value * slider.scale;
}

/** A slider's shown value back in the request's units. */
export function sliderSetting(slider, shownValue, radius = 1) {
  return slider.scale === 'radius' ? shownValue * radius : shownValue / slider.scale;
}

// ---- the URL hash ----------------------------------------------------------

/** Numbers in the hash: 6 significant digits, as hash.js writes them. */
const num = (x) => String(Number(x.toPrecision(6)));

/**
 * The hash entries [key, text] of getState()'s execution keys (none when
 * nothing was executed): disturbance as field:value pairs (every field;
 * a drawn one as field:low~high), the controller as its kind then
 * field:value pairs, the seed as a number. Example:
 *   disturbance=slip:0.02,spin:0.01,radius_error:0.1,contact_noise:0.005,contact_rate:100,
 *               orientation_noise:0.0174533,orientation_rate:10
 *   controller=replan,rate:100&seed=1
 */
export function executionToHash(state) {
  const out = [];
  if (state.disturbance) {
    const d = state.disturbance;
    const pairs = DISTURBANCE_FIELDS.filter((f) => d[f] !== undefined).map((f) => {
      const x = d[f];
      return `${f}:${typeof x === 'object' ? `${num(x.uniform[0])}~${num(x.uniform[1])}` : num(x)}`;
    });
    out.push(['disturbance', pairs.join(',')]);
  }
  if (state.controller) {
    const c = state.controller;
    const pairs = [c.kind];
    for (const f of CONTROLLER_FIELDS.slice(1)) {
      if (c[f] === undefined) continue;
      // The name is encoded twice: the hash is decoded once before it is split at commas.
      pairs.push(`${f}:${f === 'name' ? encodeURIComponent(encodeURIComponent(c[f])) : num(c[f])}`);
    }
    out.push(['controller', pairs.join(',')]);
  }
  if (state.seed !== undefined && state.seed !== null) out.push(['seed', String(state.seed)]);
  return out;
}

/** Pairs "a:1,b:2" (the first element may be a bare word); null if malformed. */
function pairsOf(text) {
  const out = [];
  for (const piece of text.split(',')) {
    const at = piece.indexOf(':');
    if (at < 0) out.push([piece, null]);
    else out.push([piece.slice(0, at), piece.slice(at + 1)]);
  }
  return out;
}

const hashNumber = (text) => (text !== null && text.trim() !== '' && Number.isFinite(Number(text)) ? Number(text) : NaN);

/**
 * Read the execution keys of a hash (URLSearchParams) into `state` (a
 * setState() object); the keys that cannot be read go to `problems`.
 */
export function executionFromHash(params, state, problems) {
  if (params.has('disturbance')) {
    try {
      const d = {};
      for (const [field, text] of pairsOf(params.get('disturbance'))) {
        if (field === '' && text === null) continue;
        if (!DISTURBANCE_FIELDS.includes(field) || text === null) throw new Error(field);
        const range = text.split('~');
        if (range.length === 2 && DRAWN.includes(field)) d[field] = { uniform: range.map(hashNumber) };
        else d[field] = hashNumber(text);
      }
      state.disturbance = parseDisturbance(d);
    } catch {
      problems.push('disturbance');
    }
  }
  if (params.has('controller')) {
    try {
      const [[kind, bare], ...rest] = pairsOf(params.get('controller'));
      const c = { kind: bare === null ? kind : bare };
      if (bare !== null && kind !== 'kind') throw new Error(kind);
      for (const [field, text] of rest) {
        if (text === null) throw new Error(field);
        c[field] = field === 'name' ? decodeURIComponent(text) : hashNumber(text);
      }
      state.controller = parseController(c);
    } catch {
      problems.push('controller');
    }
  }
  if (params.has('seed')) {
    try {
      state.seed = parseSeed(params.get('seed'));
    } catch {
      problems.push('seed');
    }
  }
}
