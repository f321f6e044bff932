// <plate-ball-playground>: the interactive plate-ball planner as a custom
// element. One <script type="module" src=".../js/plate-ball-playground.js">
// defines it; any number of instances may share a page.
//
// Attributes
//   start, goal   configuration JSON {"position":[x,y],"orientation":[w,x,y,z]}
//   planner       "auto" | "alternating"          segments  5 | 7 | 9 (default: per goal)
//   autoplay      play once the first plan is ready (not with prefers-reduced-motion)
//   controls      "full" | "minimal" (default) | "none"
// Properties and methods
//   .goal (get/set a configuration), .maneuver, .camera (get/set),
//   .play(), .pause(), .seek(t), .ready (resolves when the wasm is loaded and
//   the first plan is made; setting .goal before that is fine)
// Events (bubbling, composed)
//   plateball-plan  detail: the maneuver          plateball-end  detail: {position, orientation}
//   plateball-error detail: {message}; the element keeps its last good plan
//
// Each instance has one state object (state.js) and one animation loop, which
// runs only while the element is connected and on screen. Input (input.js,
// controls.js) changes the state or asks this element to re-plan; planning
// goes through planner.js; the loop samples the maneuver and draws (render.js).

import { clampCamera } from './camera.js';
import { createControls } from './controls.js';
import { attachGoalBallInput, attachViewInput } from './input.js';
import { loadPlanner, planManeuver, sampleAt, traceOf } from './planner.js';
import { PRESETS, presetGoal, randomGoal } from './presets.js';
import { createGoalBallRenderer, createRenderer } from './render.js';
import {
  aimAtManeuver,
  copyConfiguration,
  createState,
  parseConfiguration,
  PLAYBACK_RATE,
  setManeuver,
  setTime,
  TRACE_SAMPLES,
} from './state.js';

const STYLESHEET = new URL('../css/playground.css', import.meta.url);
const CONTROL_MODES = ['full', 'minimal', 'none'];

const VIEW_LABEL =
  '3D view of the ball between the plates. Drag the ghost ball to move the goal, drag elsewhere to orbit, ' +
  'use the wheel or a pinch to zoom. Keys: arrows move the goal (Shift+arrows orbit), + and − zoom, Space plays or pauses.';

class PlateBallPlayground extends HTMLElement {
  static observedAttributes = ['start', 'goal', 'planner', 'segments', 'controls'];

  #state = createState();
  // What the user or the page asked for. It becomes the state's start/goal/
  // options only when the planner accepts it.
  #wanted = {
    start: this.#state.start,
    goal: this.#state.goal,
    planner: this.#state.planner,
    segments: this.#state.segments,
  };
  #wasmLoaded = false;
  #ready;
  #canvas;
  #renderer;
  #goalBallRenderer = null;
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
    this.#renderer = createRenderer(this.#canvas);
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
    for (const name of ['goal', 'camera']) {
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
      } else if (name === 'planner') {
        this.#request({ planner: value || 'auto' });
      } else if (name === 'segments') {
        this.#request({ segments: value ? Number(value) : null });
      } else if (name === 'controls') {
        this.#buildControls();
      }
    } catch (e) {
      this.#fail(e.message);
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
    if (s.maneuver && s.t >= s.maneuver.duration) s.t = 0;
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

  /** Ask for new start/goal/options; planned now, or as soon as the wasm is ready. */
  #request(changes, { frame = false } = {}) {
    this.#wanted = { ...this.#wanted, ...changes };
    if (this.#wasmLoaded) this.#plan({ frame });
  }

  /** Plan what is wanted. On failure keep the last good plan and report why. */
  #plan({ frame }) {
    const s = this.#state;
    const w = this.#wanted;
    let result;
    try {
      result = planManeuver(w.start, w.goal, { planner: w.planner, segments: w.segments });
    } catch (e) {
      this.#wanted = { start: s.start, goal: s.goal, planner: s.planner, segments: s.segments };
      this.#fail(e.message);
      return false;
    }
    const previous = s.maneuver;
    // A finished playback would hide the ghost under the ball: show the start.
    // Otherwise keep the same fraction of the (new) maneuver.
    const finished = previous && !s.playing && s.t >= previous.duration;
    const fraction = previous ? s.t / previous.duration : 0;
    Object.assign(s, { start: w.start, goal: w.goal, planner: w.planner, segments: w.segments });
    setManeuver(s, result.maneuver, traceOf(result.maneuver, TRACE_SAMPLES), result.ms);
    s.t = finished ? 0 : fraction * result.maneuver.duration;
    if (frame) aimAtManeuver(s);
    this.#emit('plateball-plan', result.maneuver);
    return true;
  }

  #fail(message) {
    this.#state.error = message;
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
        this.#request({ goal: presetGoal(preset, s.start, s.maneuver?.radius) }, { frame: true });
      },
      randomGoal: () => this.#request({ goal: randomGoal(s.start, s.maneuver?.radius) }, { frame: true }),
    });
    const widget = this.#controls.goalBall;
    this.#goalBallRenderer = widget ? createGoalBallRenderer(widget) : null;
    if (widget) {
      this.#detach.push(attachGoalBallInput(widget, s, { setGoalOrientation: (q) => this.#setGoalOrientation(q) }));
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
    const widget = this.#controls?.goalBall;
    if (widget && this.#goalBallRenderer) this.#goalBallRenderer.resize(widget.clientWidth, dpr);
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
    this.#renderer.render(s);
    this.#goalBallRenderer?.render(s);
    this.#controls.update(s);

    if (this.#announceEnd) {
      this.#announceEnd = false;
      const { position, orientation } = s.current;
      this.#emit('plateball-end', { position: [...position], orientation: [...orientation] });
    }
  };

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
