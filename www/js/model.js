// The playground's model: how what the page or the user asks for becomes
// the shown plan, and what is analysed of the shown state. It works on one
// state object (state.js) and never touches the DOM.
//
// The planner is passed in: `api` is an object with the functions of
// docs/wasm-api.md (plan, sample, trace, shape_info, pose, lie). The page
// passes planner.js's `planner`; Node tests pass pkg/node/plateball.js.
//
// The checks are the core's: values are passed to the planner as given, and
// what it refuses is reported with its message (which names the field). Only
// attribute text that has no value to pass is refused here: JSON that does
// not parse, and a `segments` that is not a number.
//
// Flow: request(state, changes) records what is wanted; planWanted(state,
// api) plans it, as one transaction: every planner call is made first, and
// the shown request, body and plan change only if all of them succeed.
// Otherwise the last good plan stays, and the error to report is returned.
// (The shape editor's draft is the exception: it shows what was asked for,
// accepted or not, so that it can be fixed from there.)

import { compareError, isBall, parseCompare, plannerRefusal, SEGMENTED, SLOW } from './plans.js';
import { fromAxisAngle, multiply } from './quat.js';
import { PRESETS, presetGoal, randomGoal } from './presets.js';
import { refusalOf, sceneAttributeChanges, sceneRequestFields } from './scene-edit.js';
import { goalFree, settleScene, touchesScene } from './scene-model.js';
import {
  buildMesh,
  copyShape,
  DEFAULT_SHAPE,
  isEditable,
  lyingOrientation,
  profileFrom,
  restingPose,
  SHAPE_PRESETS,
  sphereInfo,
} from './shapes.js';
import {
  acceptedRequest,
  aimAtManeuver,
  clearPlans,
  PLAYBACK_RATE,
  setManeuver,
  setPlans,
  setShape,
  setTime,
  setUnplannable,
  TRACE_SAMPLES,
} from './state.js';

/**
 * Trace samples per segment of a body other than the ball: its trace costs
 * about 0.4 ms per sample (the ball's 0.3 µs), and it is redone on every
 * re-plan while the goal is dragged.
 */
export const BODY_TRACE_SAMPLES = 24;

const UNIT_BALL = Object.freeze({ kind: 'sphere', radius: 1 });
const DEFAULT_KEY = JSON.stringify(UNIT_BALL);

// ---- reading attributes and properties -----------------------------------

/**
 * A copy of a JSON-like value (arrays and plain objects copied, anything
 * else kept), so that a page changing its object later does not change the
 * request. Unlike a JSON round trip it keeps NaN, which the core then names.
 */
export function copyValue(value) {
  if (Array.isArray(value)) return value.map(copyValue);
  if (value && typeof value === 'object' && Object.getPrototypeOf(value) === Object.prototype) {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, copyValue(v)]));
  }
  return value;
}

/** A JSON string parsed (or an object copied); the error names `name`. */
function parseJson(value, name) {
  if (typeof value !== 'string') return copyValue(value);
  try {
    return JSON.parse(value);
  } catch (e) {
    throw new Error(`${name}: not valid JSON (${e.message})`);
  }
}

/** A configuration (start or goal) from JSON or an object, as given: the planner checks it. */
export function parseConfiguration(value, name) {
  return parseJson(value, name);
}

/** A shape from JSON or an object, as given: shape_info checks it. */
export function parseShape(value) {
  return parseJson(value, 'shape');
}

/**
 * The `segments` attribute: absent or empty, the planner chooses; a JSON
 * number is passed on as it is (the core accepts 5, 7 and 9 and names
 * anything else); other text is no number to pass, so it is refused here.
 */
export function parseSegments(value) {
  if (value === null || value === undefined || value.trim() === '') return null;
  let n;
  try {
    n = JSON.parse(value);
  } catch {
    n = undefined;
  }
  if (typeof n !== 'number') throw new Error(`segments: expected a whole number, got ${JSON.stringify(value)}`);
  return n;
}

/** The `planner` attribute: absent or empty means "auto"; any other value is the core's to judge. */
export function parsePlanner(value) {
  return value === null || value === undefined || value === '' ? 'auto' : value;
}

/**
 * The request changes an attribute asks for (null: none). Throws an Error
 * naming the attribute when its value cannot even be read.
 */
export function attributeChanges(name, value) {
  switch (name) {
    case 'start':
    case 'goal':
      // Removing the attribute keeps the configuration it gave.
      return value === null ? null : { [name]: parseConfiguration(value, name) };
    case 'shape':
      return { shape: value ? parseShape(value) : copyShape(DEFAULT_SHAPE) };
    case 'planner':
      return { planner: parsePlanner(value) };
    case 'segments':
      return { segments: parseSegments(value) };
    case 'compare':
      return { compare: parseCompare(value) };
    default:
      // workspace, obstacles, margin (scene-edit.js)
      return sceneAttributeChanges(name, value);
  }
}

/** What an attribute (or property) is about, for the status line: 'shape', 'goal' or 'request'. */
export function errorKindOf(name) {
  return name === 'shape' || name === 'goal' ? name : 'request';
}

// ---- the plan transaction ------------------------------------------------

/** Ask for new start/goal/shape/planner/segments; planWanted() plans them. */
export function request(state, changes) {
  state.wanted = { ...state.wanted, ...changes };
  if ('shape' in changes) state.shapeAsked = true;
  if (touchesScene(changes)) state.sceneAsked = true;
}

/** The sphere's radius if `shape` is a ball (or absent: the unit ball), else null. */
export function sphereRadius(shape) {
  if (!shape) return 1;
  return shape.kind === 'sphere' ? shape.radius : null;
}

/**
 * The plan() request for `wanted`. A ball is sent as `radius` (omitted for
 * 1), the core's own fast path; any other body as `shape`. Options are sent
 * as given when set (null: the planner's default); `extra` fields are added.
 */
export function requestOf(wanted, extra = {}) {
  const req = { start: wanted.start, goal: wanted.goal };
  if (wanted.planner !== null && wanted.planner !== undefined) req.planner = wanted.planner;
  if (wanted.segments !== null && wanted.segments !== undefined) req.segments = wanted.segments;
  const r = sphereRadius(wanted.shape);
  if (r === null) req.shape = wanted.shape;
  else if (r !== 1) req.radius = r;
  return Object.assign(req, sceneRequestFields(wanted), extra);
}

/**
 * The plans `wanted` needs, in order: [{role, planner, request}]. One plan
 * ('main'); under the shortest planner also the auto plan for the same
 * request ('reference', drawn faintly behind it; its length is the core's
 * optimality.reference_length); in a compare view one plan per planner of
 * the list ('compare'), each timed at unit speed (`timing: "length"`), so
 * that they play on one clock at one speed, and with `segments` only for
 * the planners that take it.
 */
export function planRequests(wanted) {
  if (wanted.compare) {
    return wanted.compare.map((planner) => ({
      role: 'compare',
      planner,
      request: requestOf({ ...wanted, planner, segments: SEGMENTED.includes(planner) ? wanted.segments : null }, { timing: 'length' }),
    }));
  }
  const main = { role: 'main', planner: wanted.planner, request: requestOf(wanted) };
  if (wanted.planner !== 'shortest') return [main];
  return [main, { role: 'reference', planner: 'auto', request: requestOf({ ...wanted, planner: 'auto', segments: null }) }];
}

/**
 * Whether `wanted` needs a planner slow enough (plans.js SLOW) that a
 * re-plan asked for by the user is better made off the main thread.
 */
export function plansSlowly(wanted) {
  return planRequests(wanted).some((r) => SLOW.includes(r.planner));
}

// shape_info answers per planner, per shape JSON: a session sees few shapes,
// and instances on one page share them.
const INFOS = new WeakMap();

/** The core's description of a shape (cached); throws its message for an invalid one. */
export function describeShape(api, shape) {
  if (!INFOS.has(api)) INFOS.set(api, new Map());
  const cache = INFOS.get(api);
  const key = JSON.stringify(shape);
  let info = cache.get(key);
  // The default body needs no check, and its description is known here: the
  // first page load does not wait for the core to compile shape_info.
  if (!info && key === DEFAULT_KEY) info = sphereInfo(1);
  if (!info) {
    if (typeof api.shape_info === 'function') {
      // The ball too: it is sent to plan() as a radius, so this is where the
      // core checks its fields.
      info = api.shape_info(shape);
    } else {
      // A build without bodies: only the ball, whose meridian is known here.
      const r = sphereRadius(shape);
      if (!(shape?.kind === 'sphere' && Number.isFinite(r) && r > 0)) {
        throw new Error('this build of the planner has no body shapes (shape_info is missing)');
      }
      info = sphereInfo(r);
    }
    if (cache.size > 16) cache.clear();
    cache.set(key, info);
  }
  return info;
}

/**
 * Where a body of `shape` is at `configuration`: {centre, contact, top_world, chart}.
 * The ball's pose is computed here, without a call into the planner.
 */
export function poseOf(api, shape, configuration) {
  const r = sphereRadius(shape);
  const [x, y] = configuration.position;
  if (r !== null) return { centre: [x, y, r], top_world: [x, y, 2 * r], contact: null, chart: null };
  return api.pose(shape, configuration);
}

/**
 * The core's checks of a request that is not planned (a body that cannot be
 * steered): it has no check-only call, so the unit ball is planned with the
 * same start, goal and options (~0.1 ms). Throws the core's message.
 */
function checkRequest(api, wanted) {
  api.plan(requestOf({ ...wanted, shape: UNIT_BALL }));
}

/**
 * Plan what is wanted (state.wanted), as one transaction. On success the
 * state adopts the request, the body, the maneuver (the first of
 * planRequests), its trace and timing, and the other plans (setPlans), and
 * the result is {maneuver, plans: every maneuver made, in order}. A body
 * that can never be steered (an open patch: cylinder, cone) is adopted
 * without a plan: {unplannable: reason}. On failure the last good plan and
 * body stay, `wanted` is reset to them, the state records the error, and
 * the result is {error: {message, kind}}.
 * `frame`: glide the camera to frame the new plan (the body changing always does);
 * `now`: the wall time (ms), from which playback goes on if it is on;
 * `wanted`: what to plan (default state.wanted);
 * `answers`: the plans already made elsewhere (a worker), one per
 * planRequests(wanted) in order, each {maneuver, ms} or {error: message}:
 * adopted as if api.plan had given them.
 */
export function planWanted(state, api, { frame = false, now = performance.now(), wanted = state.wanted, answers = null } = {}) {
  const s = state;
  const w = wanted;
  const shapeChanged = JSON.stringify(w.shape) !== JSON.stringify(s.shape);
  const asked = s.shapeAsked;
  s.shapeAsked = false;
  let info = null;
  let planned = null; // [{role, planner, maneuver, trace, ms}]
  let startPose = null;
  let goalPose;
  try {
    info = describeShape(api, w.shape);
    if (asked) s.draft = { shape: copyShape(w.shape), info, error: null };
    if (!info.closed) {
      // No plan, and the core has no pose for an open patch: it is shown
      // laid on its side (its model's only contact), resting on the plate.
      checkRequest(api, w);
      const mesh = buildMesh(info);
      const lying = (c) => ({ position: c.position, orientation: lyingOrientation(info, c.orientation) });
      startPose = restingPose(mesh, lying(w.start));
      goalPose = restingPose(mesh, lying(w.goal));
    } else if (!info.plannable) {
      throw new Error(info.error || 'this shape cannot be planned for');
    } else {
      const samples = sphereRadius(w.shape) === null ? BODY_TRACE_SAMPLES : TRACE_SAMPLES;
      planned = planRequests(w).map((r, i) => {
        let maneuver;
        let ms;
        try {
          if (answers) {
            const answer = answers[i];
            if (!answer || answer.error !== undefined) {
              throw Object.assign(new Error(answer?.error ?? 'no answer'), { reason: answer?.reason, obstacle: answer?.obstacle });
            }
            ({ maneuver, ms } = answer);
          } else {
            const t0 = performance.now();
            maneuver = api.plan(r.request);
            ms = performance.now() - t0;
          }
        } catch (e) {
          // The main plan's error as it is (a scene's refusal keeps its reason).
          throw r.role === 'compare' ? new Error(compareError(r.planner, e.message)) : e;
        }
        return { ...r, maneuver, ms, trace: api.trace(maneuver, samples) };
      });
      goalPose = poseOf(api, w.shape, w.goal);
    }
  } catch (e) {
    const goalChanged = JSON.stringify(w.goal) !== JSON.stringify(s.goal);
    const kind = shapeChanged ? 'shape' : goalChanged ? 'goal' : 'request';
    // The shape editor keeps what was asked for, to be fixed from there (if it can show it).
    if (asked) {
      s.draft = isEditable(w.shape) ? { shape: copyShape(w.shape), info, error: e.message } : { ...s.draft, error: e.message };
    }
    s.wanted = acceptedRequest(s);
    setError(s, e.message, kind);
    settleScene(s, w, e);
    // The core's reason, and its obstacle index, for the error event.
    const refusal = refusalOf(e);
    return { error: { message: e.message, kind, ...refusal } };
  }

  const previous = s.maneuver;
  // A finished playback would hide the ghost under the ball: show the start.
  // Otherwise keep the same fraction of the (new) maneuver.
  const finished = previous && !s.playing && s.t >= s.duration;
  const fraction = previous && s.duration > 0 ? s.t / s.duration : 0;
  Object.assign(s, { start: w.start, goal: w.goal, planner: w.planner, segments: w.segments, compare: w.compare ?? null });
  Object.assign(s, { workspace: w.workspace ?? null, obstacles: w.obstacles ?? [], margin: w.margin ?? null });
  settleScene(s, w, null);
  if (shapeChanged) setShape(s, w.shape, info);
  s.goalPose = goalPose;
  s.error = null;
  s.errorKind = null;
  if (!planned) {
    const reason = info.error || `a ${info.kind} cannot be steered`;
    setUnplannable(s, reason, startPose);
    if (frame || shapeChanged) aimAtManeuver(s);
    return { unplannable: reason };
  }
  const [first] = planned;
  setManeuver(s, first.maneuver, first.trace, first.ms);
  setPlans(s, planned);
  s.t = finished ? 0 : fraction * s.duration;
  // Playing on: the new maneuver plays on from the same fraction.
  if (s.playing) s.clock = { wall: now, t: s.t };
  if (frame || shapeChanged) aimAtManeuver(s);
  return { maneuver: first.maneuver, plans: planned.filter((p) => p.role !== 'reference').map((p) => p.maneuver) };
}

/** A core message about part of a document, prefixed with the document's name: "maneuver.segments[0]…". */
function within(name, message) {
  return /^[A-Za-z_]\w*[.[:]/.test(message) ? `${name}.${message}` : `${name}: ${message}`;
}

/**
 * Show a given `plateball-maneuver/1` document (e.g. a line of `plateball
 * plan`) instead of a plan of the element's own: checked by the core
 * (sample() reads it with the CLI's rules), traced, and adopted with its
 * start, its body and its goal (the document's `goal` when it has one,
 * which must be where the segments end; else that end). The same
 * transaction as planWanted: on any error nothing changes and
 * {error: {message, kind: 'maneuver'}} is returned; else {maneuver}.
 */
export function adoptManeuver(state, api, document, { frame = true, now = performance.now() } = {}) {
  const s = state;
  let doc;
  let info;
  let trace;
  let goal;
  let shape;
  let goalPose;
  try {
    if (!document || typeof document !== 'object' || Array.isArray(document)) {
      throw new Error(`expected a plateball-maneuver/1 object, got ${document === null ? 'null' : Array.isArray(document) ? 'an array' : typeof document}`);
    }
    doc = copyValue(document);
    api.sample(doc, 0);
    shape = doc.shape ?? { kind: 'sphere', radius: doc.radius };
    info = describeShape(api, shape);
    if (!info.closed || !info.plannable) throw new Error(`shape: ${info.error || `a ${info.kind} cannot be steered`}`);
    const samples = sphereRadius(shape) === null ? BODY_TRACE_SAMPLES : TRACE_SAMPLES;
    trace = api.trace(doc, samples);
    const duration = doc.segments.reduce((sum, seg) => sum + seg.duration, 0);
    const end = api.sample(doc, duration);
    const reached = { position: [...end.position], orientation: [...end.orientation] };
    if (doc.goal !== undefined && doc.goal !== null) {
      const g = doc.goal;
      const ok =
        g && Array.isArray(g.position) && Array.isArray(g.orientation) && g.position.length === 2 && g.orientation.length === 4;
      if (!ok) throw new Error('goal: expected {"position":[x,y],"orientation":[w,x,y,z]}');
      const dp = Math.hypot(g.position[0] - reached.position[0], g.position[1] - reached.position[1]);
      const dot = Math.abs(g.orientation.reduce((sum, x, i) => sum + x * reached.orientation[i], 0));
      const tol = 1e-6 * (info.size || 1);
      if (!(dp <= tol && 1 - dot <= 1e-9)) {
        throw new Error(`goal: the segments end ${dp.toPrecision(3)} away from it (or turned otherwise); it is not this maneuver's goal`);
      }
      goal = { position: [...g.position], orientation: [...g.orientation] };
    } else {
      goal = reached;
    }
    goalPose = poseOf(api, shape, goal);
  } catch (e) {
    const message = within('maneuver', e.message);
    setError(s, message, 'maneuver');
    s.wanted = acceptedRequest(s);
    return { error: { message, kind: 'maneuver' } };
  }
  const shapeChanged = JSON.stringify(shape) !== JSON.stringify(s.shape);
  s.start = { position: [...doc.start.position], orientation: [...doc.start.orientation] };
  s.goal = goal;
  // Its scene, as the document echoes it (the margin in force).
  Object.assign(s, { workspace: doc.workspace ?? null, obstacles: doc.obstacles ?? [], margin: doc.margin ?? null });
  if (shapeChanged) setShape(s, shape, info);
  s.draft = { shape: copyShape(shape), info, error: null };
  s.goalPose = goalPose;
  setManeuver(s, doc, trace, null);
  // Shown alone: no reference behind it, no compare view.
  clearPlans(s);
  s.compare = null;
  s.wanted = acceptedRequest(s);
  s.sceneAsked = false;
  settleScene(s, s.wanted, null);
  s.t = 0;
  if (s.playing) s.clock = { wall: now, t: 0 };
  if (frame || shapeChanged) aimAtManeuver(s);
  return { maneuver: doc };
}

/** Record a refused request (shown in the status line); the last good plan stays. */
export function setError(state, message, kind) {
  state.error = message;
  state.errorKind = kind;
  state.dirty = true;
}

// ---- changes asked for by the controls -----------------------------------

/** The goal moved to (x, y), turned as wanted. */
export function goalMoved(state, x, y) {
  return { goal: { position: [x, y], orientation: state.wanted.goal?.orientation } };
}

/** The goal turned to q, where it is wanted. */
export function goalTurned(state, q) {
  return { goal: { position: state.wanted.goal?.position, orientation: q } };
}

/** A preset goal (presets.js), relative to the start, or null for an unknown id. */
export function presetGoalChange(state, id) {
  const preset = PRESETS.find((p) => p.id === id);
  return preset ? { goal: presetGoal(preset, state.start, state.unit) } : null;
}

export function randomGoalChange(state, rand = Math.random) {
  // In a scene, a goal where it may be (a few tries; else the core says why not).
  let goal = randomGoal(state.start, state.unit, rand);
  for (let i = 0; i < 64 && !goalFree(state, goal.position); i++) goal = randomGoal(state.start, state.unit, rand);
  return { goal };
}

/** A shape from the selector: a preset, or a custom profile shaped like the body shown in the editor. */
export function presetShapeChange(state, id) {
  const preset = SHAPE_PRESETS.find((p) => p.id === id);
  if (!preset) return null;
  const shape = preset.shape ? copyShape(preset.shape) : profileFrom(state.draft.info ?? state.shapeInfo);
  return { shape, ...plannersForBody(state, shape) };
}

/**
 * What the panel changes besides the body when the user picks one that is
 * not the ball: a planner that plans the ball only becomes auto, and such
 * planners leave the compare list (no compare view when fewer than two
 * are left). The attributes and the API keep the core's rule instead (an
 * error naming `planner`).
 */
export function plannersForBody(state, shape) {
  if (isBall(shape)) return {};
  const changes = {};
  const w = state.wanted;
  if (plannerRefusal(w.planner, shape)) changes.planner = 'auto';
  if (w.compare) {
    const kept = w.compare.filter((p) => !plannerRefusal(p, shape));
    if (kept.length !== w.compare.length) changes.compare = kept.length >= 2 ? kept : null;
  }
  return changes;
}

/** A planner from the menu; one that chooses its own segment count drops `segments`. */
export function plannerChange(state, planner) {
  return { planner, segments: SEGMENTED.includes(planner) ? state.wanted.segments : null };
}

/**
 * The planners ticked in the compare picker: a compare view of two or
 * more, or none (null).
 */
export function compareChange(names) {
  return { compare: names.length >= 2 ? [...names] : null };
}

/** One number of the shape being edited (the draft, which may be one the planner refused). */
export function shapeParamChange(state, key, value) {
  return { shape: { ...copyShape(state.draft.shape), [key]: value } };
}

/** Radius i of the custom profile being edited, or null when the draft is no profile. */
export function profileRadiusChange(state, i, r) {
  const draft = state.draft.shape;
  if (draft.kind !== 'profile' || !(i >= 0 && i < draft.radii.length)) return null;
  const radii = [...draft.radii];
  radii[i] = r;
  return { shape: { kind: 'profile', radii } };
}

/** Maneuver time of the next segment's start after t (wrapping to 0 after the last). */
export function nextSegmentTime(state) {
  return state.segmentStarts.find((start) => start > state.t + 1e-9) ?? 0;
}

// ---- each frame ----------------------------------------------------------

// Playback runs on the wall clock: t = clock.t + (now − clock.wall)·speed·rate,
// `now` in milliseconds (performance.now()). An instance whose frames are
// skipped (off screen) or stop (a hidden tab) is where it should be when
// they resume, and its end is reported then at the latest.

/** Start playing at wall time `now` (from the start if at the end). False when there is nothing to play. */
export function startPlayback(state, now) {
  const s = state;
  if (!s.maneuver) return false;
  if (s.t >= s.duration) s.t = 0;
  s.playing = true;
  s.clock = { wall: now, t: s.t };
  s.dirty = true;
  return true;
}

/** Pause at wall time `now`, keeping the time reached. */
export function pausePlayback(state, now) {
  if (state.playing) advance(state, now);
  state.playing = false;
  state.clock = null;
  state.dirty = true;
}

/** Show maneuver time t (clamped); playback, if on, goes on from there. */
export function seekPlayback(state, t, now) {
  setTime(state, t);
  if (state.playing) state.clock = { wall: now, t: state.t };
}

/** A new playback rate (maneuver time units per second at PLAYBACK_RATE 1); playback goes on from where it is. */
export function setPlaybackSpeed(state, speed, now) {
  if (state.playing) advance(state, now);
  state.speed = speed;
  if (state.playing) state.clock = { wall: now, t: state.t };
}

/**
 * Bring playback to wall time `now`. Returns true when it reached the end
 * in this step (it then stops there).
 */
export function advance(state, now) {
  const s = state;
  if (!s.playing || !s.maneuver || !s.clock) return false;
  const t = s.clock.t + ((now - s.clock.wall) / 1000) * s.speed * PLAYBACK_RATE;
  s.dirty = true;
  if (t >= s.duration) {
    s.t = s.duration;
    s.playing = false;
    s.clock = null;
    return true;
  }
  s.t = Math.max(0, t);
  return false;
}

/** Wall-clock milliseconds from `now` until playback reaches the end (Infinity when not playing). */
export function msToEnd(state, now) {
  const s = state;
  if (!s.playing || !s.clock || !(s.speed > 0)) return Infinity;
  const endWall = s.clock.wall + (1000 * (s.duration - s.clock.t)) / (s.speed * PLAYBACK_RATE);
  return Math.max(0, endWall - now);
}

/** Ease the camera towards its aim by dt seconds; about 90% of the way in a quarter second. */
export function glideCamera(state, dt) {
  if (!state.aim) return;
  const k = 1 - Math.exp(-9 * dt);
  const c = state.camera;
  const aim = state.aim;
  c.target = c.target.map((x, i) => x + k * (aim.target[i] - x));
  c.distance += k * (aim.distance - c.distance);
  if (Math.abs(c.distance - aim.distance) < 1e-3 && c.target.every((x, i) => Math.abs(x - aim.target[i]) < 1e-3)) {
    c.target = [...aim.target];
    c.distance = aim.distance;
    state.aim = null;
  }
  state.dirty = true;
}

/** Move the camera straight to where it is gliding (used for the first view). */
export function jumpToAim(state) {
  if (!state.aim) return;
  state.camera.target = state.aim.target;
  state.camera.distance = state.aim.distance;
  state.aim = null;
}

/** Sample the maneuver at the shown time into state.current (a body that cannot be steered keeps its pose). */
export function sampleShown(state, api) {
  if (state.maneuver) state.current = api.sample(state.maneuver, state.t);
  state.plans.forEach((p, i) => (p.current = i === 0 ? state.current : api.sample(p.maneuver, state.t)));
}

/**
 * The controllability analysis of the shown state, redone only when the
 * body or its orientation changed. Where the core cannot analyse the
 * orientation itself (a cylinder standing on a cap; the contact at a tip of
 * a non-round body, when the core refuses a singular chart), the analysis
 * is made at the orientation turned 1 mrad about world x, else at a generic
 * state of the body; `lieNote` says why and `lieWhere` where.
 */
export function analyseShown(state, api) {
  const s = state;
  if (!s.current) return;
  const q = s.current.orientation;
  const f = s.lieFor;
  if (f && f.shape === s.shape && f.orientation.every((x, i) => x === q[i])) return;
  s.lieFor = { shape: s.shape, orientation: [...q] };
  s.lie = null;
  s.lieNote = null;
  s.lieError = null;
  s.lieWhere = null;
  if (typeof api.lie !== 'function') {
    s.lieError = 'not available in this build of the planner';
    return;
  }
  const shape = s.shape ?? UNIT_BALL;
  try {
    s.lie = api.lie(shape, q);
    return;
  } catch (e) {
    s.lieNote = e.message;
  }
  // 1 mrad about a horizontal axis moves the contact off a tip.
  const tilted = multiply(fromAxisAngle([1, 0, 0], 1e-3), q);
  for (const [orientation, where] of [
    [tilted, 'at an orientation 1 mrad away'],
    [undefined, 'at a generic state of the body'],
  ]) {
    try {
      s.lie = api.lie(shape, orientation);
      s.lieWhere = where;
      s.lieError = null;
      return;
    } catch (e) {
      s.lieError = e.message;
    }
  }
}
