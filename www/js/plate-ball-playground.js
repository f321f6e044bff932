// <plate-ball-playground>: the interactive plate-ball planner as a custom
// element. One <script type="module" src=".../js/plate-ball-playground.js">
// defines it; any number of instances may share a page.
//
// Attributes
//   start, goal   configuration JSON {"position":[x,y],"orientation":[w,x,y,z]}; for a
//                 body other than the ball, position is its contact point on the lower plate
//   shape         the rolling body as JSON (default {"kind":"sphere","radius":1}):
//                 {"kind":"spheroid","equatorial":a,"polar":c}, {"kind":"egg","equatorial":a,
//                 "polar":c,"taper":e}, {"kind":"cylinder","radius":r,"height":h},
//                 {"kind":"cone","radius":r,"height":h}, {"kind":"profile","radii":[r0,…,rN]}
//                 (radii at equal polar angles from the south tip to the north tip).
//                 Cylinders and cones cannot be steered: the element shows the body at
//                 the start, says why, and has no maneuver (playback is disabled).
//   planner       "auto" | "alternating"          segments  5 | 7 | 9 (default: per goal)
//   autoplay      play once the first plan is ready (not with prefers-reduced-motion)
//   controls      "full" (with the shape editor and the controllability panel)
//                 | "minimal" (default) | "none"
// Properties and methods
//   .goal (get/set a configuration), .shape (get/set a shape object), .maneuver
//   (null while the body cannot be steered), .camera (get/set),
//   .play(), .pause(), .seek(t), .ready (resolves when the wasm is loaded and
//   the first plan is made; setting .goal or .shape before that is fine)
// Events (bubbling, composed)
//   plateball-plan  detail: the maneuver          plateball-end  detail: {position, orientation}
//   plateball-error detail: {message}; a refused goal or shape: the element keeps its last
//                   good plan (and body). detail {message, unplannable: true}: the body was
//                   adopted, but it cannot be steered (cylinder, cone); message says why.
//
// Each instance has one state object (state.js) and one animation loop, which
// runs only while the element is connected and on screen. Input (input.js,
// controls.js) changes the state or asks this element to re-plan; planning
// goes through planner.js; the loop samples the maneuver (and, when the panel
// shows it, the controllability analysis of the sampled state, once per
// changed orientation) and draws (render/).

import { createControls } from './controls.js';
import { attachGoalBallInput, attachProfileInput, attachViewInput } from './input.js';
import {
  describeShape,
  hasLie,
  hasShapes,
  lieAt,
  loadPlanner,
  planManeuver,
  poseOf,
  sampleAt,
  sphereRadius,
  traceOf,
} from './planner.js';
import { PRESETS, presetGoal, randomGoal } from './presets.js';
import { multiply } from './quat.js';
import { createGoalBallRenderer } from './render/goal-ball.js';
import { createMeridianRenderer } from './render/meridian.js';
import { createProfileEditorRenderer } from './render/profile-editor.js';
import { createSceneRenderer } from './render/scene.js';
import {
  buildMesh,
  copyShape,
  lyingOrientation,
  parseShape,
  profileFrom,
  restingPose,
  SHAPE_PRESETS,
  sphereInfo,
} from './shapes.js';
import {
  aimAtManeuver,
  copyConfiguration,
  createState,
  parseConfiguration,
  PLAYBACK_RATE,
  setManeuver,
  setShape,
  setTime,
  setUnplannable,
  TRACE_SAMPLES,
} from './state.js';
import { clampCamera } from './views.js';

/**
 * Trace samples per segment of a body other than the ball: its trace costs
 * about 0.4 ms per sample (the ball's 0.3 µs), and it is redone on every
 * re-plan while the goal is dragged.
 */
const BODY_TRACE_SAMPLES = 24;

const STYLESHEET = new URL('../css/playground.css', import.meta.url);
const CONTROL_MODES = ['full', 'minimal', 'none'];

const VIEW_LABEL =
  '3D view of the ball between the plates. Drag the ghost ball to move the goal, drag elsewhere to orbit, ' +
  'use the wheel or a pinch to zoom. Keys: arrows move the goal (Shift+arrows orbit), + and − zoom, Space plays or pauses.';

class PlateBallPlayground extends HTMLElement {
  static observedAttributes = ['start', 'goal', 'shape', 'planner', 'segments', 'controls'];

  #state = createState();
  // What the user or the page asked for. It becomes the state's start/goal/
  // shape/options only when the planner accepts it.
  #wanted = {
    start: this.#state.start,
    goal: this.#state.goal,
    shape: this.#state.shape,
    planner: this.#state.planner,
    segments: this.#state.segments,
  };
  #shapeAsked = false; // a new shape was asked for: the editor shows it, accepted or not
  #shapeInfos = new Map(); // shape JSON → shape_info, for the few shapes of a session
  #wasmLoaded = false;
  #ready;
  #canvas;
  #renderer;
  #goalBallRenderer = null;
  #profileRenderer = null;
  #meridianRenderer = null;
  #controls = null;
  #detach = []; // listener removers of the current controls
  #observers = [];
  #frame = 0;
  #lastTime = null;
  #onScreen = false;
  #announceEnd = false;

  constructor() {
    super();
    const shadow = this.attachShadow({ mode: 'open' });
    // The panel stays invisible until its stylesheet has loaded, so it never
    // flashes unstyled. The host is the size container of the layout rules.
    shadow.innerHTML = `
      <style>
        :host { display: block; container-type: inline-size; }
        .pb:not(.styled) { visibility: hidden; }
      </style>
      <link rel="stylesheet" href="${STYLESHEET}">
      <div class="pb">
        <div class="stage"><canvas class="view" tabindex="0" role="application"
          aria-roledescription="3D view" aria-label="${VIEW_LABEL}"></canvas></div>
        <div class="controls"></div>
      </div>`;
    const pb = shadow.querySelector('.pb');
    const link = shadow.querySelector('link');
    const styled = () => pb.classList.add('styled');
    link.addEventListener('load', styled);
    link.addEventListener('error', styled);

    this.#canvas = shadow.querySelector('canvas.view');
    this.#renderer = createSceneRenderer(this.#canvas);
    attachViewInput(this.#canvas, this.#state, {
      setGoalPosition: (x, y) => this.#setGoalPosition(x, y),
      grabGoal: (grabbed) => {
        this.#state.goalGrabbed = grabbed;
        this.#state.dirty = true;
      },
      togglePlay: () => (this.#state.playing ? this.pause() : this.play()),
    });
    this.#buildControls();

    this.#ready = loadPlanner().then(
      () => {
        this.#wasmLoaded = true;
        // If the page asked for something unplannable, #plan reported it and
        // fell back to the state's own (default) start and goal: plan those.
        if (!this.#plan({ frame: true })) this.#plan({ frame: true });
        this.#jumpToAim();
        // Autoplay, unless the user asked the system for less motion.
        const calm = globalThis.matchMedia?.('(prefers-reduced-motion: reduce)').matches;
        if (this.hasAttribute('autoplay') && !calm) this.play();
      },
      (e) => {
        this.#fail(`the planner could not be loaded (${e.message})`);
        throw e;
      },
    );
    // Reported above; a page that awaits .ready still sees the rejection.
    this.#ready.catch(() => {});

    // A page may have set .goal or .camera on the element before this class
    // was defined; those own properties would hide the setters: replay them.
    for (const name of ['goal', 'shape', 'camera']) {
      if (Object.hasOwn(this, name)) {
        const value = this[name];
        delete this[name];
        this[name] = value;
      }
    }
  }

  // ---- lifecycle ---------------------------------------------------------

  connectedCallback() {
    const resize = new ResizeObserver(() => this.#resize());
    resize.observe(this.#canvas);
    // Off screen, the loop stops: many instances on a long page cost nothing.
    const visibility = new IntersectionObserver((entries) => {
      this.#onScreen = entries[entries.length - 1].isIntersecting;
      this.#updateLoop();
    });
    visibility.observe(this);
    this.#observers = [resize, visibility];
    this.#resize();
  }

  disconnectedCallback() {
    for (const o of this.#observers) o.disconnect();
    this.#observers = [];
    this.#onScreen = false;
    this.#updateLoop();
  }

  attributeChangedCallback(name, _old, value) {
    try {
      if (name === 'start' || name === 'goal') {
        if (value === null) return;
        this.#request({ [name]: parseConfiguration(value, name) }, { frame: true });
      } else if (name === 'shape') {
        this.#request({ shape: value ? parseShape(value) : copyShape(SHAPE_PRESETS[0].shape) }, { frame: true });
      } else if (name === 'planner') {
        this.#request({ planner: value || 'auto' });
      } else if (name === 'segments') {
        this.#request({ segments: value ? Number(value) : null });
      } else if (name === 'controls') {
        this.#buildControls();
      }
    } catch (e) {
      this.#fail(e.message, name === 'shape' ? 'shape' : 'goal');
    }
  }

  // ---- public API --------------------------------------------------------

  /** Resolves once the wasm is loaded and the first plan is made. */
  get ready() {
    return this.#ready;
  }

  get goal() {
    return copyConfiguration(this.#wanted.goal);
  }

  set goal(value) {
    try {
      this.#request({ goal: parseConfiguration(value, 'goal') }, { frame: true });
    } catch (e) {
      this.#fail(e.message);
    }
  }

  /** The body (a shape object, see the header); setting it re-plans. */
  get shape() {
    return copyShape(this.#wanted.shape);
  }

  set shape(value) {
    try {
      this.#request({ shape: parseShape(value) }, { frame: true });
    } catch (e) {
      this.#fail(e.message, 'shape');
    }
  }

  get maneuver() {
    return this.#state.maneuver;
  }

  get camera() {
    const { yaw, pitch, distance, target } = this.#state.camera;
    return { yaw, pitch, distance, target: [...target] };
  }

  set camera({ yaw, pitch, distance, target }) {
    const c = this.#state.camera;
    if (Number.isFinite(yaw)) c.yaw = yaw;
    if (Number.isFinite(pitch)) c.pitch = pitch;
    if (Number.isFinite(distance)) c.distance = distance;
    if (Array.isArray(target) && target.length === 3 && target.every(Number.isFinite)) c.target = [...target];
    clampCamera(c);
    this.#state.aim = null;
    this.#state.dirty = true;
  }

  play() {
    const s = this.#state;
    if (!s.maneuver) return; // nothing to play (a body that cannot be steered)
    if (s.t >= s.maneuver.duration) s.t = 0;
    s.playing = true;
    s.dirty = true;
  }

  pause() {
    this.#state.playing = false;
    this.#state.dirty = true;
  }

  /** Show the maneuver at time t (clamped to [0, duration]). */
  seek(t) {
    if (Number.isFinite(t)) setTime(this.#state, t);
  }

  // ---- planning ----------------------------------------------------------

  /** Ask for new start/goal/shape/options; planned now, or as soon as the wasm is ready. */
  #request(changes, { frame = false } = {}) {
    this.#wanted = { ...this.#wanted, ...changes };
    if ('shape' in changes) this.#shapeAsked = true;
    if (this.#wasmLoaded) this.#plan({ frame });
  }

  /** The core's description of a shape (cached); throws its message for an invalid one. */
  #describe(shape) {
    const key = JSON.stringify(shape);
    let info = this.#shapeInfos.get(key);
    if (!info) {
      // The ball's meridian is known here; its size is checked by plan().
      const r = sphereRadius(shape);
      if (r !== null && Number.isFinite(r) && r > 0) info = sphereInfo(r);
      else if (hasShapes()) info = describeShape(shape);
      else throw new Error('this build of the planner has no body shapes (shape_info is missing)');
      if (this.#shapeInfos.size > 16) this.#shapeInfos.clear();
      this.#shapeInfos.set(key, info);
    }
    return info;
  }

  /**
   * Plan what is wanted. On failure keep the last good plan and report why.
   * A body that can never be steered (an open patch: cylinder, cone) is
   * adopted without a plan, and the reason is reported.
   */
  #plan({ frame }) {
    const s = this.#state;
    const w = this.#wanted;
    const shapeChanged = JSON.stringify(w.shape) !== JSON.stringify(s.shape);
    const asked = this.#shapeAsked;
    this.#shapeAsked = false;
    let info = null;
    let result = null;
    let startPose = null;
    let goalPose;
    try {
      info = this.#describe(w.shape);
      if (asked) s.draft = { shape: copyShape(w.shape), info, error: null };
      if (!info.closed) {
        // No plan, and the core has no pose for an open patch: it is shown
        // laid on its side (its model's only contact), resting on the plate.
        const mesh = buildMesh(info);
        const lying = (c) => ({ position: c.position, orientation: lyingOrientation(info, c.orientation) });
        startPose = restingPose(mesh, lying(w.start));
        goalPose = restingPose(mesh, lying(w.goal));
      } else if (!info.plannable) {
        throw new Error(info.error || 'this shape cannot be planned for');
      } else {
        result = planManeuver(w.start, w.goal, { planner: w.planner, segments: w.segments, shape: w.shape });
        goalPose = poseOf(w.shape, w.goal);
      }
    } catch (e) {
      const kind = shapeChanged ? 'shape' : 'goal';
      if (asked) s.draft = { shape: copyShape(w.shape), info, error: e.message };
      this.#wanted = { start: s.start, goal: s.goal, shape: s.shape, planner: s.planner, segments: s.segments };
      this.#fail(e.message, kind);
      return false;
    }
    const previous = s.maneuver;
    // A finished playback would hide the ghost under the ball: show the start.
    // Otherwise keep the same fraction of the (new) maneuver.
    const finished = previous && !s.playing && s.t >= previous.duration;
    const fraction = previous ? s.t / previous.duration : 0;
    Object.assign(s, { start: w.start, goal: w.goal, planner: w.planner, segments: w.segments });
    if (shapeChanged) setShape(s, w.shape, info);
    s.goalPose = goalPose;
    if (!result) {
      setUnplannable(s, info.error || `a ${info.kind} cannot be steered`, startPose);
      s.error = null;
      s.errorKind = null;
      if (frame || shapeChanged) aimAtManeuver(s);
      this.#emit('plateball-error', { message: s.unplannable, unplannable: true });
      return true;
    }
    const samples = sphereRadius(s.shape) === null ? BODY_TRACE_SAMPLES : TRACE_SAMPLES;
    setManeuver(s, result.maneuver, traceOf(result.maneuver, samples), result.ms);
    s.t = finished ? 0 : fraction * result.maneuver.duration;
    if (frame || shapeChanged) aimAtManeuver(s);
    this.#emit('plateball-plan', result.maneuver);
    return true;
  }

  #fail(message, kind = 'goal') {
    this.#state.error = message;
    this.#state.errorKind = kind;
    this.#state.dirty = true;
    this.#emit('plateball-error', { message });
  }

  #setGoalPosition(x, y, { frame = false } = {}) {
    const orientation = this.#wanted.goal.orientation;
    this.#request({ goal: { position: [x, y], orientation } }, { frame });
  }

  #setGoalOrientation(q) {
    this.#request({ goal: { position: this.#wanted.goal.position, orientation: q } });
  }

  /** A shape from the selector: a preset, or a custom profile shaped like the current body. */
  #chooseShape(id) {
    const preset = SHAPE_PRESETS.find((p) => p.id === id);
    if (!preset) return;
    const s = this.#state;
    const shape = preset.shape ? copyShape(preset.shape) : profileFrom(s.draft.info ?? s.shapeInfo);
    this.#request({ shape }, { frame: true });
  }

  /** One number of the shape being edited (the draft, which may be one the planner refused). */
  #setShapeParam(key, value) {
    const shape = { ...copyShape(this.#state.draft.shape), [key]: value };
    this.#request({ shape }, { frame: true });
  }

  #setProfileRadius(i, r) {
    const draft = this.#state.draft.shape;
    if (draft.kind !== 'profile' || !(i >= 0 && i < draft.radii.length)) return;
    const radii = [...draft.radii];
    radii[i] = r;
    this.#request({ shape: { kind: 'profile', radii } });
  }

  #emit(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail, bubbles: true, composed: true }));
  }

  // ---- controls ----------------------------------------------------------

  #buildControls() {
    for (const detach of this.#detach) detach();
    this.#detach = [];
    const attr = this.getAttribute('controls');
    const mode = CONTROL_MODES.includes(attr) ? attr : 'minimal';
    const container = this.shadowRoot.querySelector('.controls');
    container.dataset.mode = mode;
    this.shadowRoot.querySelector('.pb').dataset.controls = mode;
    const s = this.#state;
    this.#controls = createControls(container, mode, {
      togglePlay: () => (s.playing ? this.pause() : this.play()),
      nextSegment: () => this.#nextSegment(),
      seek: (t) => {
        this.pause();
        this.seek(t);
      },
      setSpeed: (x) => (s.speed = x),
      setGoalPosition: (x, y, opts) => this.#setGoalPosition(x, y, opts),
      setGoalOrientation: (q) => this.#setGoalOrientation(q),
      setPlanner: (planner) => this.#request({ planner }),
      setSegments: (segments) => this.#request({ segments }),
      presetGoal: (id) => {
        const preset = PRESETS.find((p) => p.id === id);
        this.#request({ goal: presetGoal(preset, s.start, s.unit) }, { frame: true });
      },
      randomGoal: () => this.#request({ goal: randomGoal(s.start, s.unit) }, { frame: true }),
      chooseShape: (id) => this.#chooseShape(id),
      setShapeParam: (key, value) => this.#setShapeParam(key, value),
      setProfileRadius: (i, r) => this.#setProfileRadius(i, r),
    });
    const { goalBall, profileEditor, meridian } = this.#controls;
    this.#goalBallRenderer = goalBall ? createGoalBallRenderer(goalBall) : null;
    this.#profileRenderer = profileEditor ? createProfileEditorRenderer(profileEditor) : null;
    this.#meridianRenderer = meridian ? createMeridianRenderer(meridian) : null;
    if (goalBall) {
      this.#detach.push(attachGoalBallInput(goalBall, s, { setGoalOrientation: (q) => this.#setGoalOrientation(q) }));
    }
    if (profileEditor) {
      this.#detach.push(attachProfileInput(profileEditor, s, { setProfileRadius: (i, r) => this.#setProfileRadius(i, r) }));
    }
    for (const widget of [goalBall, profileEditor, meridian]) {
      if (!widget) continue;
      const observer = new ResizeObserver(() => this.#resize());
      observer.observe(widget);
      this.#detach.push(() => observer.disconnect());
    }
    this.#resize();
  }

  #nextSegment() {
    const s = this.#state;
    if (!s.maneuver) return;
    this.pause();
    const next = s.segmentStarts.find((start) => start > s.t + 1e-9);
    setTime(s, next ?? 0);
  }

  // ---- animation loop ----------------------------------------------------

  #resize() {
    const dpr = globalThis.devicePixelRatio || 1;
    this.#renderer.resize(this.#canvas.clientWidth, this.#canvas.clientHeight, dpr);
    const { goalBall, profileEditor, meridian } = this.#controls ?? {};
    if (goalBall && this.#goalBallRenderer) this.#goalBallRenderer.resize(goalBall.clientWidth, dpr);
    if (profileEditor && this.#profileRenderer) {
      this.#profileRenderer.resize(profileEditor.clientWidth, profileEditor.clientHeight, dpr);
    }
    if (meridian && this.#meridianRenderer) this.#meridianRenderer.resize(meridian.clientWidth, meridian.clientHeight, dpr);
    this.#state.dirty = true;
  }

  #updateLoop() {
    const run = this.isConnected && this.#onScreen;
    if (run && !this.#frame) {
      this.#lastTime = null;
      this.#frame = requestAnimationFrame(this.#tick);
    } else if (!run && this.#frame) {
      cancelAnimationFrame(this.#frame);
      this.#frame = 0;
    }
  }

  /** Move the camera straight to where it is gliding (used for the first view). */
  #jumpToAim() {
    const s = this.#state;
    if (!s.aim) return;
    s.camera.target = s.aim.target;
    s.camera.distance = s.aim.distance;
    s.aim = null;
  }

  #tick = (now) => {
    this.#frame = requestAnimationFrame(this.#tick);
    const dt = this.#lastTime === null ? 0 : Math.min(0.1, (now - this.#lastTime) / 1000);
    this.#lastTime = now;
    const s = this.#state;

    if (s.playing && s.maneuver) {
      s.t += dt * s.speed * PLAYBACK_RATE;
      if (s.t >= s.maneuver.duration) {
        s.t = s.maneuver.duration;
        s.playing = false;
        this.#announceEnd = true;
      }
      s.dirty = true;
    }
    if (s.aim) this.#glideCamera(dt);
    if (!s.dirty) return;
    s.dirty = false;

    if (s.maneuver) s.current = sampleAt(s.maneuver, s.t);
    if (this.#controls.wantsLie) this.#updateLie();
    this.#renderer.render(s);
    this.#goalBallRenderer?.render(s);
    this.#profileRenderer?.render(s);
    this.#meridianRenderer?.render(s);
    this.#controls.update(s);

    if (this.#announceEnd) {
      this.#announceEnd = false;
      const { position, orientation } = s.current;
      this.#emit('plateball-end', { position: [...position], orientation: [...orientation] });
    }
  };

  /**
   * The controllability analysis of the shown state, redone only when the
   * body or its orientation changed. Where the core cannot analyse the
   * orientation itself (the contact at a tip of a non-round body, where the
   * chart is singular; a cylinder standing on a cap), the analysis is made
   * at a nearby orientation, or at a generic state, and `lieNote` says why.
   */
  #updateLie() {
    const s = this.#state;
    if (!s.current) return;
    const q = s.current.orientation;
    const f = s.lieFor;
    if (f && f.shape === s.shape && f.orientation.every((x, i) => x === q[i])) return;
    s.lieFor = { shape: s.shape, orientation: [...q] };
    s.lie = null;
    s.lieNote = null;
    s.lieError = null;
    if (!hasLie()) {
      s.lieError = 'not available in this build of the planner';
      return;
    }
    try {
      s.lie = lieAt(s.shape, q);
      return;
    } catch (e) {
      s.lieNote = e.message;
    }
    // 1 mrad about a horizontal axis moves the contact off a tip.
    const tilted = multiply([Math.cos(5e-4), Math.sin(5e-4), 0, 0], q);
    for (const [orientation, where] of [
      [tilted, 'at an orientation 1 mrad away'],
      [undefined, 'at a generic state of the body'],
    ]) {
      try {
        s.lie = lieAt(s.shape, orientation);
        s.lieWhere = where;
        return;
      } catch (e) {
        s.lieError = e.message;
      }
    }
  }

  /** Ease the camera towards its aim; about 90% of the way in a quarter second. */
  #glideCamera(dt) {
    const s = this.#state;
    const k = 1 - Math.exp(-9 * dt);
    const c = s.camera;
    c.target = c.target.map((x, i) => x + k * (s.aim.target[i] - x));
    c.distance += k * (s.aim.distance - c.distance);
    if (Math.abs(c.distance - s.aim.distance) < 1e-3 && c.target.every((x, i) => Math.abs(x - s.aim.target[i]) < 1e-3)) {
      s.aim = null;
    }
    s.dirty = true;
  }
}

if (!customElements.get('plate-ball-playground')) {
  customElements.define('plate-ball-playground', PlateBallPlayground);
}
