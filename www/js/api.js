// The element's public values that are not requests to the planner: the
// camera in the units of the API and the URL hash (degrees, body sizes),
// the presentation attributes, and getState()'s object. Each reader throws
// an Error whose message names the attribute or field, as the core's
// request reader does, so that the element reports it by plateball-error
// and keeps its last good state. Pure: no DOM, no wasm.

import { parseCompare } from './plans.js';
import { clampCamera } from './views.js';

const DEG = Math.PI / 180;

export const CONTROL_MODES = ['full', 'minimal', 'none'];
export const THEMES = ['light', 'dark', 'auto'];
/** Largest playback rate: faster, a maneuver is over before it is seen. */
export const MAX_SPEED = 64;

const CAMERA_FIELDS = ['yaw', 'pitch', 'distance', 'target'];
export const STATE_KEYS = [
  'start', 'goal', 'shape', 'planner', 'segments', 'compare', 'workspace', 'obstacles', 'margin', 'camera', 't',
  'disturbance', 'controller', 'seed',
];

const shown = (value) => (typeof value === 'string' ? JSON.stringify(value) : String(value));

/** One of `choices`, or the message the core would give ("must be one of …, got …"). */
function oneOf(name, value, choices) {
  if (choices.includes(value)) return value;
  throw new Error(`${name}: must be one of ${choices.map((c) => `"${c}"`).join(', ')}, got ${shown(value)}`);
}

/** The `controls` attribute: absent or empty means "minimal". */
export function parseControls(value) {
  return value === null || value === undefined || value === '' ? 'minimal' : oneOf('controls', value, CONTROL_MODES);
}

/** The `theme` attribute: absent or empty means "light". */
export function parseTheme(value) {
  return value === null || value === undefined || value === '' ? 'light' : oneOf('theme', value, THEMES);
}

/** The `heading-level` attribute: the level of the panel's headings, 1 to 6 (default 3). */
export function parseHeadingLevel(value) {
  if (value === null || value === undefined || value === '') return 3;
  const n = Number(value);
  if (/^\s*[1-6]\s*$/.test(String(value)) && Number.isInteger(n)) return n;
  throw new Error(`heading-level: must be a whole number from 1 to 6, got ${shown(value)}`);
}

/**
 * The `aspect` attribute: the view's width over its height, "16/9" or a
 * number, in [1/4, 4]; absent or empty: null (the element's default).
 */
export function parseAspect(value) {
  if (value === null || value === undefined || value.trim() === '') return null;
  const m = /^\s*([0-9]*\.?[0-9]+(?:e[-+]?\d+)?)\s*(?:\/\s*([0-9]*\.?[0-9]+(?:e[-+]?\d+)?)\s*)?$/i.exec(value);
  const ratio = m ? Number(m[1]) / (m[2] === undefined ? 1 : Number(m[2])) : NaN;
  if (!(ratio >= 0.25 && ratio <= 4)) {
    throw new Error(`aspect: expected a width/height ratio from 1/4 to 4 such as "16/9" or "1.5", got ${shown(value)}`);
  }
  return ratio;
}

/**
 * The `poster` attribute: a maneuver time to draw instead of animating
 * ("3.5"), "start" or "end"; absent: null. Times past the end show the end.
 */
export function parsePoster(value) {
  if (value === null || value === undefined) return null;
  const v = value.trim();
  if (v === 'end' || v === 'start') return v;
  const t = v === '' ? NaN : Number(v);
  if (Number.isFinite(t) && t >= 0) return t;
  throw new Error(`poster: expected a time ≥ 0, "start" or "end", got ${shown(value)}`);
}

/** The maneuver time a poster value stands for. */
export function posterTime(poster, duration) {
  if (poster === 'end') return duration;
  if (poster === 'start' || poster === null) return 0;
  return Math.min(poster, duration);
}

/** A playback rate: a finite number in (0, MAX_SPEED]. */
export function parseSpeed(value) {
  if (typeof value === 'number' && value > 0 && value <= MAX_SPEED) return value;
  throw new Error(`speed: must be a number in (0, ${MAX_SPEED}], got ${shown(value)}`);
}

/** A maneuver time to seek to. */
export function parseTime(value, name = 'currentTime') {
  if (typeof value === 'number' && Number.isFinite(value)) return value;
  throw new Error(`${name}: expected a finite number, got ${shown(value)}`);
}

// ---- the camera -----------------------------------------------------------

/** The camera's limits in API units for a body of size `unit` (views.js clamps in world units). */
export function cameraLimits(unit = 1) {
  const probe = (field, x) => clampCamera({ yaw: 0, pitch: field === 'pitch' ? x : 0.5, distance: field === 'distance' ? x : 10 })[field];
  return {
    pitch: [probe('pitch', -Infinity) / DEG, probe('pitch', Infinity) / DEG],
    distance: [probe('distance', 0) / unit, probe('distance', Infinity) / unit],
  };
}

/**
 * A camera from JSON text or an object, in API units: {yaw, pitch} in
 * degrees, distance in body sizes, target [x, y, z] in world units. Any of
 * the fields may be left out (they keep their value). Out-of-range values
 * are refused, not clamped, so that what is set is what getState returns.
 */
export function parseCamera(value, unit = 1, name = 'camera') {
  let v = value;
  if (typeof v === 'string') {
    try {
      v = JSON.parse(v);
    } catch (e) {
      throw new Error(`${name}: not valid JSON (${e.message})`);
    }
  }
  if (!v || typeof v !== 'object' || Array.isArray(v)) throw new Error(`${name}: expected an object {"yaw","pitch","distance","target"}`);
  const out = {};
  for (const key of Object.keys(v)) {
    if (!CAMERA_FIELDS.includes(key)) {
      throw new Error(`${name}: unknown field \`${key}\`, expected one of ${CAMERA_FIELDS.map((f) => `\`${f}\``).join(', ')}`);
    }
  }
  const limits = cameraLimits(unit);
  const number = (key) => {
    const x = v[key];
    if (typeof x !== 'number' || !Number.isFinite(x)) throw new Error(`${name}.${key}: expected a finite number, got ${JSON.stringify(x) ?? String(x)}`);
    return x;
  };
  if ('yaw' in v && v.yaw !== null) out.yaw = number('yaw');
  for (const key of ['pitch', 'distance']) {
    if (!(key in v) || v[key] === null) continue;
    const x = number(key);
    const [lo, hi] = limits[key];
    if (x < lo - 1e-9 || x > hi + 1e-9) {
      throw new Error(`${name}.${key}: must be in [${+lo.toPrecision(6)}, ${+hi.toPrecision(6)}]${key === 'pitch' ? ' degrees' : ' body sizes'}, got ${x}`);
    }
    out[key] = x;
  }
  if ('target' in v && v.target !== null) {
    const t = v.target;
    if (!Array.isArray(t) || t.length !== 3 || !t.every((x) => typeof x === 'number' && Number.isFinite(x))) {
      throw new Error(`${name}.target: expected 3 finite numbers [x, y, z]`);
    }
    out.target = [...t];
  }
  return out;
}

/** The internal camera (radians, world units) with an API camera's fields applied. */
export function applyCamera(internal, api, unit = 1) {
  const c = { ...internal, target: [...internal.target] };
  if ('yaw' in api) c.yaw = api.yaw * DEG;
  if ('pitch' in api) c.pitch = api.pitch * DEG;
  if ('distance' in api) c.distance = api.distance * unit;
  if ('target' in api) c.target = [...api.target];
  return clampCamera(c);
}

/** The internal camera in API units. */
export function cameraToApi(internal, unit = 1) {
  return {
    yaw: internal.yaw / DEG,
    pitch: internal.pitch / DEG,
    distance: internal.distance / unit,
    target: [...internal.target],
  };
}

/**
 * Remembers the last API camera set, so that reading the camera back gives
 * exactly what was set (degrees → radians → degrees may differ in the last
 * bit) for as long as the camera has not moved since.
 */
export function createCameraMemo() {
  let memo = null; // {key, api}
  const keyOf = (c, unit) => [c.yaw, c.pitch, c.distance, ...c.target, unit].join();
  return {
    remember(internal, api, unit) {
      memo = { key: keyOf(internal, unit), api: { ...api, target: [...api.target] } };
    },
    read(internal, unit) {
      if (memo && memo.key === keyOf(internal, unit)) return { ...memo.api, target: [...memo.api.target] };
      return cameraToApi(internal, unit);
    },
  };
}

// ---- getState / setState -------------------------------------------------

/**
 * Split a setState() object into planner request changes, a camera and a
 * time; unknown keys are refused (naming the key and the known ones).
 */
export function splitState(partial) {
  if (!partial || typeof partial !== 'object' || Array.isArray(partial)) {
    throw new Error('state: expected an object with some of the keys ' + STATE_KEYS.join(', '));
  }
  for (const key of Object.keys(partial)) {
    if (!STATE_KEYS.includes(key)) {
      throw new Error(`state: unknown key \`${key}\`, expected one of ${STATE_KEYS.map((k) => `\`${k}\``).join(', ')}`);
    }
  }
  const request = {};
  for (const key of ['start', 'goal', 'shape', 'planner', 'segments', 'workspace', 'obstacles', 'margin']) {
    if (key in partial) request[key] = partial[key];
  }
  if ('compare' in partial) request.compare = parseCompare(partial.compare);
  // The scene's "none": no workspace, no obstacles, the default margin.
  if ('obstacles' in request && request.obstacles === null) request.obstacles = [];
  if ('planner' in request && (request.planner === null || request.planner === '')) request.planner = 'auto';
  if ('segments' in request && request.segments !== null && typeof request.segments !== 'number') {
    throw new Error(`segments: expected a whole number or null, got ${shown(request.segments)}`);
  }
  const t = 't' in partial ? parseTime(partial.t, 't') : null;
  return { request, camera: 'camera' in partial ? partial.camera : null, t };
}
