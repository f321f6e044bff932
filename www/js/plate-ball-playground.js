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
//   planner       "auto" (default; also when empty) | "alternating"
//   segments      5 | 7 | 9, forced alternating segment count (absent or empty: per goal)
//   autoplay      play once the first plan is ready (not with prefers-reduced-motion)
//   controls      "full" (with the shape editor and the controllability panel)
//                 | "minimal" (default) | "none"
//   Values are passed to the planner core as given and checked there, by its
//   rules (README: Command line); e.g. a quaternion's norm must be 1 within
//   1e-6 (it is not normalised here). What the core refuses, a JSON attribute
//   that is not JSON, or a `segments` that is not a number is reported by
//   plateball-error (the message names the field), and the last good plan stays.
// Properties and methods
//   .goal (get/set a configuration), .shape (get/set a shape object), .maneuver
//   (null while the body cannot be steered), .camera (get/set),
//   .play(), .pause(), .seek(t), .ready (resolves when the wasm is loaded and
//   the first plan is made; setting .goal or .shape before that is fine)
// Events (bubbling, composed)
//   plateball-plan  detail: the maneuver          plateball-end  detail: {position, orientation}
//   plateball-error detail: {message}; a refused request (message names the field): the
//                   element keeps its last good plan (and body). detail {message,
//                   unplannable: true}: the body was adopted, but it cannot be steered
//                   (cylinder, cone); message says why.
//
// This element only connects: attributes, properties and events ↔ the model
// (model.js: the plan transaction and the analysis of the shown state, on
// one state object, state.js) ↔ the views (render/, drawn from the state;
// input.js and controls.js, which change the state or ask for a request).
// The wasm is reached through the functions planner.js hands the model.
// One animation loop per instance, which runs only while the element is
// connected and on screen: it samples the maneuver (and, when the panel shows
// it, analyses the sampled state, once per changed orientation) and draws.

import { createControls } from './controls.js';
import { attachGoalBallInput, attachProfileInput, attachViewInput } from './input.js';
import {
  advance,
  analyseShown,
  attributeChanges,
  copyValue,
  errorKindOf,
  goalMoved,
  goalTurned,
  jumpToAim,
  nextSegmentTime,
  parseConfiguration,
  parseShape,
  planWanted,
  presetGoalChange,
  presetShapeChange,
  profileRadiusChange,
  randomGoalChange,
  request,
  sampleShown,
  setError,
  shapeParamChange,
} from './model.js';
import { loadPlanner } from './planner.js';
import { createGoalBallRenderer } from './render/goal-ball.js';
import { createMeridianRenderer } from './render/meridian.js';
import { createProfileEditorRenderer } from './render/profile-editor.js';
import { createSceneRenderer } from './render/scene.js';
import { createState, setTime } from './state.js';
import { clampCamera } from './views.js';

const STYLESHEET = new URL('../css/playground.css', import.meta.url);
const CONTROL_MODES = ['full', 'minimal', 'none'];

const VIEW_LABEL =
  '3D view of the ball between the plates. Drag the ghost ball to move the goal, drag elsewhere to orbit, ' +
  'use the wheel or a pinch to zoom. Keys: arrows move the goal (Shift+arrows orbit), + and − zoom, Space plays or pauses.';

class PlateBallPlayground extends HTMLElement {
  static observedAttributes = ['start', 'goal', 'shape', 'planner', 'segments', 'controls'];

  #state = createState();
  #api = null; // the planner's functions (planner.js), once the wasm is loaded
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
      setGoalPosition: (x, y) => this.#request(goalMoved(this.#state, x, y)),
      grabGoal: (grabbed) => {
        this.#state.goalGrabbed = grabbed;
        this.#state.dirty = true;
      },
      togglePlay: () => (this.#state.playing ? this.pause() : this.play()),
    });
    this.#buildControls();

    this.#ready = loadPlanner().then(
      (api) => {
        this.#api = api;
        // If the page asked for something the planner refuses, #plan reported
        // it and fell back to the state's own (default) request: plan that.
        if (this.#plan({ frame: true }).error) this.#plan({ frame: true });
        jumpToAim(this.#state);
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
    if (name === 'controls') {
      this.#buildControls();
      return;
    }
    let changes;
    try {
      changes = attributeChanges(name, value);
    } catch (e) {
      this.#fail(e.message, errorKindOf(name));
      return;
    }
    // A new start, goal or body is framed by the camera; an option is not.
    if (changes) this.#request(changes, { frame: name === 'start' || name === 'goal' || name === 'shape' });
  }

  // ---- public API --------------------------------------------------------

  /** Resolves once the wasm is loaded and the first plan is made. */
  get ready() {
    return this.#ready;
  }

  get goal() {
    return copyValue(this.#state.wanted.goal);
  }

  set goal(value) {
    try {
      this.#request({ goal: parseConfiguration(value, 'goal') }, { frame: true });
    } catch (e) {
      this.#fail(e.message, 'goal');
    }
  }

  /** The body (a shape object, see the header); setting it re-plans. */
  get shape() {
    return copyValue(this.#state.wanted.shape);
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

  // ---- planning (model.js) -----------------------------------------------

  /** Ask for changes of the request (null: none); planned now, or as soon as the wasm is ready. */
  #request(changes, { frame = false } = {}) {
    if (!changes) return;
    request(this.#state, changes);
    if (this.#api) this.#plan({ frame });
  }

  /** Plan what is wanted and say how it went. */
  #plan({ frame }) {
    const outcome = planWanted(this.#state, this.#api, { frame });
    if (outcome.error) this.#emit('plateball-error', { message: outcome.error.message });
    else if (outcome.unplannable) this.#emit('plateball-error', { message: outcome.unplannable, unplannable: true });
    else this.#emit('plateball-plan', outcome.maneuver);
    return outcome;
  }

  /** A request that could not even be read (or no planner): reported like a refused one. */
  #fail(message, kind = 'request') {
    setError(this.#state, message, kind);
    this.#emit('plateball-error', { message });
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
      setGoalPosition: (x, y, { frame } = {}) => this.#request(goalMoved(s, x, y), { frame }),
      setGoalOrientation: (q) => this.#request(goalTurned(s, q)),
      setPlanner: (planner) => this.#request({ planner }),
      setSegments: (segments) => this.#request({ segments }),
      presetGoal: (id) => this.#request(presetGoalChange(s, id), { frame: true }),
      randomGoal: () => this.#request(randomGoalChange(s), { frame: true }),
      chooseShape: (id) => this.#request(presetShapeChange(s, id), { frame: true }),
      setShapeParam: (key, value) => this.#request(shapeParamChange(s, key, value), { frame: true }),
      setProfileRadius: (i, r) => this.#request(profileRadiusChange(s, i, r)),
    });
    const { goalBall, profileEditor, meridian } = this.#controls;
    this.#goalBallRenderer = goalBall ? createGoalBallRenderer(goalBall) : null;
    this.#profileRenderer = profileEditor ? createProfileEditorRenderer(profileEditor) : null;
    this.#meridianRenderer = meridian ? createMeridianRenderer(meridian) : null;
    if (goalBall) {
      this.#detach.push(attachGoalBallInput(goalBall, s, { setGoalOrientation: (q) => this.#request(goalTurned(s, q)) }));
    }
    if (profileEditor) {
      const setProfileRadius = (i, r) => this.#request(profileRadiusChange(s, i, r));
      this.#detach.push(attachProfileInput(profileEditor, s, { setProfileRadius }));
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
    if (!this.#state.maneuver) return;
    this.pause();
    setTime(this.#state, nextSegmentTime(this.#state));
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

  #tick = (now) => {
    this.#frame = requestAnimationFrame(this.#tick);
    const dt = this.#lastTime === null ? 0 : Math.min(0.1, (now - this.#lastTime) / 1000);
    this.#lastTime = now;
    const s = this.#state;
    if (advance(s, dt)) this.#announceEnd = true;
    if (!s.dirty) return;
    s.dirty = false;

    if (this.#api) {
      sampleShown(s, this.#api);
      if (this.#controls.wantsLie) analyseShown(s, this.#api);
    }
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
}

if (!customElements.get('plate-ball-playground')) {
  customElements.define('plate-ball-playground', PlateBallPlayground);
}
