// <plate-ball-playground>: the interactive plate-ball planner as a custom
// element. One <script type="module" src=".../js/plate-ball-playground.js">
// (or the classic loader, plate-ball-loader.js) defines it; any number of
// instances may share a page. README "Embedding in course notes" and
// docs/wasm-api.md "The element" are the reference; in short:
//
// Attributes
//   start, goal   configuration JSON {"position":[x,y],"orientation":[w,x,y,z]}; for a
//                 body other than the ball, position is its contact point on the lower plate
//   shape         the rolling body as JSON (default {"kind":"sphere","radius":1}); cylinders
//                 and cones are shown but cannot be steered (no maneuver, playback off)
//   planner       "auto" (default; also when empty) | "alternating" | "shortest" | "straight" |
//                 "li-canny" (the last two plan the ball only); under "shortest" the auto
//                 plan is drawn faintly behind it
//   compare       planner names, space-separated ("straight shortest"): their plans for the
//                 same goal on one plate, in styles of their own, played on one clock at one
//                 speed, with a table of their metrics (absent or empty: one plan)
//   segments      5 | 7 | 9, forced alternating segment count (absent or empty: per goal)
//   camera        JSON {"yaw":deg,"pitch":deg,"distance":body sizes,"target":[x,y,z]}
//   controls      "full" | "minimal" (default) | "none"
//   autoplay      play once the first plan is shown (not with prefers-reduced-motion)
//   poster        a maneuver time, "start" or "end": draw that, do not autoplay
//   exclusive     playing this instance pauses every other one on the page
//   locked        the goal cannot be moved (nor the scene edited) from the view or the panel
//   theme         "light" (default) | "dark" | "auto" (follows prefers-color-scheme)
//   heading-level level of the panel's headings (default 3)
//   aspect        the view's width/height ("16/9" or a number) when CSS sets no height
//   label         the instance's accessible name (default "Plate-ball playground", numbered)
//   see-through   draw the body translucent, its whole contact curve visible
//   speed         playback rate, maneuver time units per second (default 1)
//   workspace     JSON {"kind":"box","min":[x,y],"max":[x,y]} | {"kind":"disc","center":[x,y],"radius":R}
//   obstacles     JSON [{"kind":"disc","center":[x,y],"radius":R} | {"kind":"polygon","points":[[x,y],…]}, …]
//   margin        JSON number: kept from every obstacle (default the ball's radius)
//                 (the request's scene fields; with controls="full" they are drawn and
//                 edited in the view: scene-edit.js, scene-model.js, scene-input.js)
//   disturbance   JSON, the simulate request's {"slip","spin","radius_error","contact_noise",
//                 "contact_rate","orientation_noise","orientation_rate"}: execute the plan on
//                 a plate disturbed so (the "Execute with disturbances" panel, execution-panel.js)
//   controller    JSON {"kind": "open-loop" | "contact-tracking" | "replan", "rate", "replan_period", …}:
//                 the controller run beside open loop
//   seed          the execution's seed (noise, drawn values), a whole number
//   Values are checked by the planner core's rules (a quaternion's norm must be 1
//   within 1e-6; it is not normalised here). What is refused raises
//   plateball-error (the message names the attribute or field) and the last
//   good state stays.
// Properties and methods
//   start, goal, shape, workspace, obstacles, margin, maneuver (settable: a
//   plateball-maneuver/1 document), camera,
//   currentTime (settable), duration, playing, speed (settable), ready (a promise),
//   play(), pause(), seek(t), getState(), setState(partial), describe(),
//   toBlob(type?, quality?), toDataURL(type?, quality?), execute() (a promise of the
//   plateball-execute detail)
// Events (bubbling, composed)
//   plateball-ready (first plan shown), plateball-plan (detail: the maneuver; in a compare
//   view one per plan, in the list's order, detail.planner naming the planner that made it),
//   plateball-play, plateball-pause, plateball-timeupdate ({currentTime, duration}: at
//   most 4 per second while playing, and on every seek), plateball-end ({position,
//   orientation}), plateball-error ({message}; {message, reason, obstacle?} for a plan
//   refused in its scene; {message, unplannable: true} for a body that is shown but
//   cannot be steered), plateball-execute ({disturbance, controller, seed, duration,
//   runs: [{controller, position_error (radii), rotation_error (rad), rotation_error_deg,
//   …}]}: open loop first).
//
// This element only connects: attributes, properties and events ↔ the model
// (model.js: the plan transaction, playback and the analysis of the shown
// state, on one state object, state.js) ↔ the views (render/, drawn from the
// state; input.js and controls.js, which change the state or ask for a
// request). The wasm is reached through the functions planner.js hands the
// model. Every instance on a page is driven by one animation loop (loop.js),
// which sleeps while nothing changes. A re-plan the user asks for (a drag of
// the goal, the panel) with a slow planner (the shortest) is made in a
// worker (planner.js planInWorker), so that no frame waits for it.

import { createControls } from './controls.js';
import { readExecutionState } from './disturb.js';
import { createExecutionPanel } from './execution-panel.js';
import {
  applyCamera,
  createCameraMemo,
  parseAspect,
  parseCamera,
  parseControls,
  parseHeadingLevel,
  parsePoster,
  parseSpeed,
  parseTheme,
  parseTime,
  posterTime,
  splitState,
} from './api.js';
import { attachGoalBallInput, attachProfileInput, attachViewInput } from './input.js';
import { createLoop } from './loop.js';
import {
  adoptManeuver,
  advance,
  analyseShown,
  attributeChanges,
  copyValue,
  errorKindOf,
  glideCamera,
  goalMoved,
  goalTurned,
  jumpToAim,
  msToEnd,
  nextSegmentTime,
  parseConfiguration,
  parseShape,
  pausePlayback,
  compareChange,
  plannerChange,
  planRequests,
  plansSlowly,
  planWanted,
  presetGoalChange,
  presetShapeChange,
  profileRadiusChange,
  randomGoalChange,
  request,
  sampleShown,
  seekPlayback,
  setError,
  setPlaybackSpeed,
  shapeParamChange,
  startPlayback,
} from './model.js';
import { kindColour, OCTANT_COLOURS, planStyle } from './palette.js';
import { loadPlanner, planInWorker, warmWorker } from './planner.js';
import { createGoalBallRenderer } from './render/goal-ball.js';
import { createMeridianRenderer } from './render/meridian.js';
import { createProfileEditorRenderer } from './render/profile-editor.js';
import { createSceneRenderer } from './render/scene.js';
import { createToolbar, sceneKeyMarkup } from './scene-controls.js';
import { parseSceneField, SCENE_KEYS } from './scene-edit.js';
import { attachSceneInput } from './scene-input.js';
import {
  clearObstaclesChange,
  deleteObstacleChange,
  goalMayGo,
  marginChange,
  presetSceneChange,
  releaseGoal,
  replaceObstacleChange,
  selectObstacle,
  setEditable,
  setTool,
  workspaceChange,
  workspaceKindChange,
} from './scene-model.js';
import { acceptedRequest, createState, watchDirty } from './state.js';
import { describeState, verdictWords } from './words.js';

const STYLESHEET = new URL('../css/playground.css', import.meta.url);
const EXECUTION_STYLESHEET = new URL('../css/execution.css', import.meta.url);

/** Pixels per CSS pixel at most: a phone's 3× would triple the fill cost for little gain. */
const MAX_DPR = 2;
/** Pixels per CSS pixel of the stills drawn for print. */
const PRINT_DPR = 2;
/** Timeupdate events while playing: at most one per this many ms. */
const TIMEUPDATE_MS = 250;
/**
 * While playing, the panel's text, timeline and the controllability
 * analysis it shows are brought up to date at most this often (as a media
 * player's do): a text change relays out and repaints the panel, which cost
 * more than the 3D view's frame.
 */
const PANEL_MS = 250;

const VIEW_LABEL =
  '3D view of the body between the plates. Drag the ghost ball to move the goal, drag elsewhere to orbit, ' +
  'use the wheel or a pinch to zoom. Keys: arrows move the goal (Shift+arrows orbit), + and − zoom, ' +
  'Space plays or pauses, D describes the view in words. With the drawing tools under the view: ' +
  'drag or click on the plate to draw, Delete removes the selected obstacle, Enter closes a polygon, Escape cancels.';

const loop = createLoop({
  request: (fn) => requestAnimationFrame(fn),
  cancel: (id) => cancelAnimationFrame(id),
});

// Frames stop in a hidden tab; when it is shown again, bring every playing
// instance to the wall clock at once (ends are reported then at the latest).
document.addEventListener('visibilitychange', () => {
  if (document.visibilityState === 'visible') loop.runNow(performance.now());
});
// Print: every instance draws a still first (one never scrolled into view
// too); print emulation (matchMedia) gets the same.
const printStills = (printing) => {
  for (const instance of loop.instances()) instance.still(printing);
};
globalThis.addEventListener?.('beforeprint', () => printStills(true));
globalThis.addEventListener?.('afterprint', () => printStills(false));
globalThis.matchMedia?.('print').addEventListener?.('change', (e) => printStills(e.matches));

/** Swatch markup of the key (the view's marks); colours from palette.js. */
function keyMarkup() {
  const octants = OCTANT_COLOURS.map((c, i) => {
    const sign = (bit) => (i & bit ? '+' : '−');
    return `<span class="oct" style="background:${c}" title="${sign(1)}x ${sign(2)}y ${sign(4)}z"></span>`;
  }).join('');
  const line = (colour, dash = '') =>
    `<svg viewBox="0 0 24 10" width="24" height="10" aria-hidden="true"><path d="M1 5h22" stroke="${colour}" stroke-width="3" ${dash} fill="none"/></svg>`;
  const shades = (kind) =>
    `<span class="pair"><span style="background:${kindColour(kind)}"></span><span style="background:${
      { arc: '#f08c00', line: '#4c9be8', transfer: '#9775fa' }[kind]
    }"></span></span>`;
  return `
    <ul>
      <li><span class="sym ghost" aria-hidden="true"></span><span><b>Ghost</b> (translucent, dashed outline): the goal, where the body must end up. Drag it.</span></li>
      <li><span class="sym ring" aria-hidden="true"></span><span><b>Ring</b> on the lower plate: where the body started.</span></li>
      <li><span class="sym cross" aria-hidden="true"></span><span><b>Crosshair</b>: the goal's point on the lower plate.</span></li>
      <li><span class="sym disc" aria-hidden="true"></span><span><b>Blue disc</b> on the upper plate: the plate point that was above the body at the start; the dashed line joins it to where the body touches the plate now. The plate moves twice as far as the ball.</span></li>
      <li><span class="octs" aria-hidden="true">${octants}</span><span><b>Eight colours</b>: the body's octants (signs of its x, y, z); the dark cap marks its +z end. No turn maps the painting onto itself, so every orientation looks different.</span></li>
      <li>${line('#e8590c')}<span><b>Contact curve</b> on the body and <b>path</b> on the plate: thick where the body has been, thin ahead; white dots are where the plate must stop (where the direction of rolling jumps).</span></li>
      <li>${shades('arc')}<span><b>Arcs</b> (warm) and ${shades('line')} <b>lines</b> (cool); ${shades('transfer')} a straight <b>transfer</b> roll. Neighbouring segments of one kind alternate in shade.</span></li>
      <li>${line('#c2255c', 'stroke-dasharray="4 3"')}<span><b>Dashed lines on the body</b> (a goal in place): the goal orientation's octant borders; <b>faint lines</b>: the start orientation's.</span></li>
      ${sceneKeyMarkup()}
      <li>${line('#495057', 'stroke-dasharray="6 4" opacity="0.6"')}<span><b>Faint dashed path</b> (planner "shortest"): the alternating plan for the same goal, for comparison.</span></li>
      <li>${line(planStyle('shortest').light)}${line(planStyle('straight').light, `stroke-dasharray="${planStyle('straight').dash.join(' ')}"`)}<span><b>Compare view</b>: each plan in a colour and a dash of its own, its body ringed alike and numbered as in the table; all roll at the same speed. The upper plate is not drawn there (each plan moves it otherwise).</span></li>
    </ul>`;
}

let created = 0;

class PlateBallPlayground extends HTMLElement {
  static observedAttributes = [
    'start', 'goal', 'shape', 'planner', 'segments', 'compare', 'controls', 'camera', 'locked', 'theme',
    'heading-level', 'aspect', 'poster', 'label', 'see-through', 'speed', ...SCENE_KEYS, 'disturbance', 'controller', 'seed',
  ];

  #state = createState();
  #api = null; // the planner's functions (planner.js), once the wasm is loaded
  #ready;
  #stage;
  #canvas;
  #renderer;
  #goalBallRenderer = null;
  #profileRenderer = null;
  #meridianRenderer = null;
  #controls = null;
  #execution = null; // the "Execute with disturbances" panel (execution-panel.js)
  #toolbar;
  #controlsStale = false;
  #mode = 'minimal';
  #headingLevel = 3;
  #themeSetting = 'light';
  #poster = null;
  #pendingCamera = null; // a camera set before the first plan (its fields win over the first framing)
  #cameraMemo = createCameraMemo();
  #detach = []; // listener removers of the current controls
  #observers = [];
  #loop;
  #lastFrame = null;
  #lastTimeupdate = -Infinity;
  #endTimer = 0;
  #onScreen = false;
  #shown = false; // the first plan has been drawn
  #touched = false; // the user has played or moved something: the hint goes
  #printing = false;
  #verdict = null; // the verdict last announced
  #size = { width: 0, height: 0, dpr: 1 };
  #panelAt = -Infinity; // when the panel was last brought up to date
  #generation = 0; // plans made on the main thread: a worker's answer older than the last one is dropped
  #inWorker = null; // the worker's job in flight (a promise), if any
  #later = null; // {frame}: a re-plan for the worker, sent when the job in flight is answered
  #darkQuery = globalThis.matchMedia?.('(prefers-color-scheme: dark)');
  #number = ++created;

  constructor() {
    super();
    const shadow = this.attachShadow({ mode: 'open' });
    // The panel stays invisible until its stylesheet has loaded, so it never
    // flashes unstyled. Children of the tag (fallback text for a browser that
    // never runs this module) have no slot, so they are hidden now; only
    // slot="notes" content is shown, under the view.
    shadow.innerHTML = `
      <style>
        :host { display: block; container-type: inline-size; overflow: clip; }
        :host([hidden]) { display: none; }
        .pb:not(.styled) { visibility: hidden; }
        .execution { display: none; }
      </style>
      <link rel="stylesheet" href="${STYLESHEET}">
      <link rel="stylesheet" href="${EXECUTION_STYLESHEET}">
      <div class="pb" role="region">
        <div class="stage" part="view">
          <canvas class="back" aria-hidden="true"></canvas>
          <canvas class="view" tabindex="0" role="application" aria-roledescription="3D view"
            aria-label="${VIEW_LABEL}"></canvas>
          <p class="view-hint" aria-hidden="true" hidden></p>
          <div class="view-tools">
            <button type="button" class="describe" title="Describe the view in words (key D)">Describe</button>
            <button type="button" class="see-through" aria-pressed="false" title="See through the body">See through</button>
            <button type="button" class="key-toggle" aria-expanded="false" aria-controls="key">Key</button>
          </div>
          <div class="key" id="key" role="group" aria-label="Key to the view" tabindex="0" hidden>${keyMarkup()}</div>
        </div>
        <slot name="notes"></slot>
        <div class="controls" part="controls"></div>
        <section class="execution" part="execution" hidden></section>
        <p class="announce" aria-live="polite"></p>
      </div>`;
    const pb = shadow.querySelector('.pb');
    const link = shadow.querySelector('link');
    const styled = () => {
      pb.classList.add('styled');
      this.#resize();
    };
    link.addEventListener('load', styled);
    link.addEventListener('error', styled);

    this.#stage = shadow.querySelector('.stage');
    this.#toolbar = createToolbar(document, (tool) => {
      setTool(this.#state, tool);
      this.#canvas.focus({ preventScroll: true });
    });
    this.#stage.append(this.#toolbar.element);
    this.#canvas = shadow.querySelector('canvas.view');
    this.#renderer = createSceneRenderer(shadow.querySelector('canvas.back'), this.#canvas);
    this.#execution = createExecutionPanel(shadow.querySelector('.execution'), {
      state: this.#state,
      api: () => this.#api,
      ready: () => this.#ready,
      plan: () => acceptedRequest(this.#state),
      emit: (type, detail) => this.#emit(type, detail),
      wake: () => this.#loop.wake(),
      hasAttribute: (name) => this.hasAttribute(name),
      announce: (text) => this.#announce(text),
    });
    this.#register();
    watchDirty(this.#state, () => this.#loop.wake());
    // The scene editor's gestures come first (capture phase): scene-input.js.
    attachSceneInput(this.#canvas, this.#state, {
      request: (changes) => {
        this.#touch();
        this.#request(changes, { user: true });
      },
      enabled: () => this.#state.sceneEdit.editable,
    });
    attachViewInput(this.#canvas, this.#state, {
      setGoalPosition: (x, y) => {
        this.#touch();
        // Not into an obstacle (nor nearer than the margin) or out of the workspace: the goal stays.
        if (!goalMayGo(this.#state, x, y)) {
          if (!this.#state.goalGrabbed) this.#announce('The goal cannot go there: it would be inside an obstacle or its margin, or outside the workspace.');
          return;
        }
        this.#request(goalMoved(this.#state, x, y), { user: true });
      },
      grabGoal: (grabbed) => {
        this.#state.goalGrabbed = grabbed;
        if (!grabbed) releaseGoal(this.#state);
        this.#state.dirty = true;
      },
      togglePlay: () => this.#togglePlay(),
      describe: () => this.#announce(this.describe()),
    });
    this.#canvas.addEventListener('pointerdown', () => this.#touch());
    shadow.querySelector('.describe').addEventListener('click', () => this.#announce(this.describe()));
    shadow.querySelector('.see-through').addEventListener('click', () => this.toggleAttribute('see-through'));
    const keyToggle = shadow.querySelector('.key-toggle');
    const key = shadow.querySelector('.key');
    keyToggle.addEventListener('click', () => {
      key.hidden = !key.hidden;
      keyToggle.setAttribute('aria-expanded', String(!key.hidden));
    });
    this.#darkQuery?.addEventListener?.('change', () => this.#applyTheme());
    this.#controlsLater();
    this.#updateName();

    this.#ready = loadPlanner().then(
      (api) => {
        this.#api = api;
        // If the page asked for something the planner refuses, #plan reported
        // it and fell back to the state's own (default) request: plan that.
        // Framed on the first plan; the fields of a camera set before it win
        // (a camera that gives only yaw and pitch keeps the framing's distance and target).
        const camera = this.#pendingCamera;
        if (this.#plan({ frame: true }).error) this.#plan({ frame: true });
        jumpToAim(this.#state);
        if (camera) this.#setCamera(camera);
        if (this.#poster !== null) this.#seekTo(posterTime(this.#poster, this.#state.duration), { event: false });
        this.#draw(); // shown now, on screen or not (print, stills)
        this.#shown = true;
        this.#state.dirty = true; // the panel's analysis, in the next frame
        this.#updateHint();
        this.#emit('plateball-ready', { maneuver: this.#state.maneuver });
        // Autoplay, unless the user asked the system for less motion, or a poster is wanted.
        const calm = globalThis.matchMedia?.('(prefers-reduced-motion: reduce)').matches;
        if (this.hasAttribute('autoplay') && this.#poster === null && !calm) this.play();
      },
      (e) => {
        const where = location.protocol === 'file:' ? ' (pages opened from file:// cannot load it: serve them over http)' : '';
        this.#fail(`the planner could not be loaded: ${e.message}${where}. If the module is on another site, that site must send Access-Control-Allow-Origin (README, Hosting).`);
        throw e;
      },
    );
    // Reported above; a page that awaits .ready still sees the rejection.
    this.#ready.catch(() => {});

    // A page may have set properties on the element before this class was
    // defined; those own properties would hide the setters: replay them,
    // after the upgrade has read the markup's attributes (a script's value
    // is newer than the markup's).
    const early = [];
    for (const name of ['start', 'goal', 'shape', ...SCENE_KEYS, 'camera', 'maneuver', 'speed', 'currentTime']) {
      if (Object.hasOwn(this, name)) {
        early.push([name, this[name]]);
        delete this[name];
      }
    }
    if (early.length) queueMicrotask(() => early.forEach(([name, value]) => (this[name] = value)));
  }

  // ---- lifecycle ---------------------------------------------------------

  connectedCallback() {
    this.#ensureControls();
    const resize = new ResizeObserver(() => this.#resize());
    resize.observe(this.#stage);
    // Off screen, nothing is drawn, but a playing instance keeps its clock.
    const visibility = new IntersectionObserver((entries) => {
      this.#onScreen = entries[entries.length - 1].isIntersecting;
      if (this.#onScreen) this.#loop.wake();
    });
    visibility.observe(this);
    this.#observers = [resize, visibility];
    if (!loop.instances().some((i) => i.element === this)) this.#register();
    for (const instance of loop.instances()) instance.updateName();
    this.#resize();
    this.#loop.wake();
  }

  disconnectedCallback() {
    for (const o of this.#observers) o.disconnect();
    this.#observers = [];
    this.#onScreen = false;
    clearTimeout(this.#endTimer);
    this.#loop.unregister();
    for (const instance of loop.instances()) instance.updateName();
  }

  attributeChangedCallback(name, _old, value) {
    try {
      this.#attribute(name, value);
    } catch (e) {
      const request = ['start', 'goal', 'shape', 'segments', 'planner', 'compare'].includes(name);
      this.#fail(e.message, request ? errorKindOf(name) : 'attribute');
    }
  }

  #attribute(name, value) {
    const s = this.#state;
    switch (name) {
      case 'controls': {
        const mode = parseControls(value);
        if (mode !== this.#mode) {
          this.#mode = mode;
          this.#controlsLater();
        }
        return;
      }
      case 'heading-level': {
        const level = parseHeadingLevel(value);
        if (level !== this.#headingLevel) {
          this.#headingLevel = level;
          this.#controlsLater();
        }
        return;
      }
      case 'camera':
        if (value !== null) this.camera = parseCamera(value, s.unit);
        return;
      case 'locked':
        s.locked = value !== null;
        this.#updateHint();
        s.dirty = true;
        return;
      case 'see-through':
        s.seeThrough = value !== null;
        this.shadowRoot.querySelector('.see-through').setAttribute('aria-pressed', String(s.seeThrough));
        s.dirty = true;
        return;
      case 'theme':
        this.#themeSetting = parseTheme(value);
        this.#applyTheme();
        return;
      case 'aspect': {
        const ratio = parseAspect(value);
        const pb = this.shadowRoot.querySelector('.pb');
        if (ratio === null) pb.style.removeProperty('--pb-aspect');
        else pb.style.setProperty('--pb-aspect', String(ratio));
        return;
      }
      case 'poster':
        this.#poster = parsePoster(value);
        if (this.#poster !== null && this.#api) {
          this.pause();
          this.#seekTo(posterTime(this.#poster, s.duration));
        }
        this.#updateHint();
        return;
      case 'label':
        this.#updateName();
        return;
      case 'disturbance':
      case 'controller':
      case 'seed':
        this.#execution.attribute(name, value);
        return;
      case 'speed': {
        // Absent or empty: 1 (the default); text that is no number is refused as it is.
        const x = value === null || value.trim() === '' ? 1 : Number(value);
        this.speed = Number.isFinite(x) ? x : value;
        return;
      }
      default: {
        const changes = attributeChanges(name, value);
        // A new start, goal, body, compare view or scene is framed by the camera; an option is not.
        if (changes) this.#request(changes, { frame: ['start', 'goal', 'shape', 'compare', ...SCENE_KEYS].includes(name) });
      }
    }
  }

  // ---- public API --------------------------------------------------------

  /** Resolves once the wasm is loaded and the first plan is shown. */
  get ready() {
    return this.#ready;
  }

  get start() {
    return copyValue(this.#state.wanted.start);
  }

  set start(value) {
    this.#property('start', () => ({ start: parseConfiguration(value, 'start') }));
  }

  get goal() {
    return copyValue(this.#state.wanted.goal);
  }

  set goal(value) {
    this.#property('goal', () => ({ goal: parseConfiguration(value, 'goal') }));
  }

  /** The body (a shape object, see the header); setting it re-plans. */
  get shape() {
    return copyValue(this.#state.wanted.shape);
  }

  set shape(value) {
    this.#property('shape', () => ({ shape: parseShape(value) }));
  }

  /** The workspace (request JSON, or null): the contact point stays inside it. Setting it re-plans. */
  get workspace() {
    return copyValue(this.#state.wanted.workspace);
  }

  set workspace(value) {
    this.#property('workspace', () => ({ workspace: parseSceneField('workspace', value) }));
  }

  /** The obstacles (request JSON: discs and polygons). Setting them re-plans. */
  get obstacles() {
    return copyValue(this.#state.wanted.obstacles);
  }

  set obstacles(value) {
    this.#property('obstacles', () => ({ obstacles: parseSceneField('obstacles', value) }));
  }

  /** The margin kept from every obstacle (null: the body's default). Setting it re-plans. */
  get margin() {
    return copyValue(this.#state.wanted.margin);
  }

  set margin(value) {
    this.#property('margin', () => ({ margin: parseSceneField('margin', value) }));
  }

  /** The shown maneuver (null while the body cannot be steered). */
  get maneuver() {
    return this.#state.maneuver;
  }

  /** Show a plateball-maneuver/1 document (from `plateball plan`), checked by the core. */
  set maneuver(document) {
    const run = () => {
      const outcome = adoptManeuver(this.#state, this.#api, document);
      if (outcome.error) this.#emit('plateball-error', { message: outcome.error.message });
      else this.#emit('plateball-plan', outcome.maneuver);
    };
    if (this.#api) run();
    else this.#ready.then(run, () => {});
  }

  /** The camera: {yaw, pitch} in degrees, distance in body sizes, target [x, y, z]. */
  get camera() {
    return this.#cameraMemo.read(this.#state.camera, this.#state.unit);
  }

  set camera(value) {
    try {
      const api = parseCamera(value, this.#state.unit);
      if (!this.#shown) this.#pendingCamera = { ...this.#pendingCamera, ...api };
      this.#setCamera(api);
    } catch (e) {
      this.#fail(e.message, 'attribute');
    }
  }

  /** Maneuver time shown (settable, like a media element's). */
  get currentTime() {
    return this.#state.t;
  }

  set currentTime(t) {
    try {
      this.#seekTo(parseTime(t));
    } catch (e) {
      this.#fail(e.message, 'attribute');
    }
  }

  /** Maneuver time of the end (0 when there is no maneuver). */
  get duration() {
    return this.#state.duration;
  }

  get playing() {
    return this.#state.playing;
  }

  /** Playback rate: maneuver time units per second. */
  get speed() {
    return this.#state.speed;
  }

  set speed(x) {
    try {
      setPlaybackSpeed(this.#state, parseSpeed(x), performance.now());
      this.#scheduleEnd();
    } catch (e) {
      this.#fail(e.message, 'attribute');
    }
  }

  play() {
    const s = this.#state;
    if (s.playing) return;
    if (this.hasAttribute('exclusive')) {
      for (const other of loop.instances()) if (other.element !== this) other.element.pause();
    }
    if (!startPlayback(s, performance.now())) return; // nothing to play (a body that cannot be steered)
    this.#touch();
    this.#emit('plateball-play', this.#timeDetail());
    this.#scheduleEnd();
  }

  pause() {
    const s = this.#state;
    if (!s.playing) return;
    pausePlayback(s, performance.now());
    clearTimeout(this.#endTimer);
    this.#emit('plateball-pause', this.#timeDetail());
  }

  /** Show the maneuver at time t (clamped to [0, duration]). */
  seek(t) {
    this.currentTime = t;
  }

  /**
   * The state as one JSON-serialisable object: the URL hash's keys (start,
   * goal, shape, planner, segments, compare, camera, t). setState(getState()) gives
   * back exactly the same state.
   */
  getState() {
    const s = this.#state;
    return {
      start: copyValue(s.start),
      goal: copyValue(s.goal),
      shape: copyValue(s.shape),
      planner: s.planner,
      segments: s.segments,
      compare: s.compare ? [...s.compare] : null,
      workspace: copyValue(s.workspace),
      obstacles: copyValue(s.obstacles),
      margin: s.margin,
      camera: this.camera,
      t: s.t,
      ...this.#execution.getState(), // disturbance, controller, seed: once executed
    };
  }

  /**
   * Merge some of getState()'s keys into the state, as one change: the
   * request is planned once; if anything is refused, nothing changes and
   * plateball-error says why.
   */
  setState(partial) {
    let parts;
    let camera = null;
    let execution;
    try {
      parts = splitState(partial);
      execution = readExecutionState(partial);
      if (parts.camera !== null) camera = parseCamera(parts.camera, this.#state.unit, 'state.camera');
    } catch (e) {
      this.#fail(e.message, 'attribute');
      return;
    }
    const apply = () => {
      const { request: changes, t } = parts;
      if (Object.keys(changes).length) {
        request(this.#state, changes);
        const outcome = this.#plan({ frame: !camera });
        if (outcome.error) return;
        jumpToAim(this.#state);
      }
      if (camera) this.#setCamera(parseCamera(parts.camera, this.#state.unit, 'state.camera'));
      if (t !== null) this.#seekTo(t);
      this.#execution.setState(execution);
    };
    if (this.#api) apply();
    else {
      if (camera) this.#pendingCamera = camera;
      this.#ready.then(apply, () => {});
    }
  }

  /**
   * Execute the shown plan on the disturbed plate of the execution
   * settings (the disturbance, controller and seed attributes or the
   * panel's): resolves to the plateball-execute detail, rejects with the
   * core's message.
   */
  execute() {
    return this.#execution.execute();
  }

  /** A description in words of what the view shows (the same text the D key announces). */
  describe() {
    if (this.#api) sampleShown(this.#state, this.#api);
    return describeState(this.#state);
  }

  /** The view as an image (a Promise of a Blob); `type` as for a canvas, default PNG. */
  async toBlob(type = 'image/png', quality) {
    await this.#ready;
    return this.#still().convertToBlob({ type, quality });
  }

  /** The view as a data: URL (drawn now; before the first plan, the empty view). */
  toDataURL(type = 'image/png', quality) {
    const still = this.#still();
    const canvas = document.createElement('canvas');
    canvas.width = still.width;
    canvas.height = still.height;
    canvas.getContext('2d').drawImage(still, 0, 0);
    return canvas.toDataURL(type, quality);
  }

  // ---- the shared loop -----------------------------------------------------

  /** Join the page's loop: what it calls on this instance (kept off the element's public API). */
  #register() {
    this.#loop = loop.register({
      element: this,
      frame: (now, mayDraw) => this.#frame(now, mayDraw),
      still: (printing) => this.#stillForPrint(printing),
      updateName: () => this.#updateName(),
    });
  }

  /**
   * One frame of the shared loop; returns whether another is wanted.
   * `mayDraw` false: the loop sheds load (loop.js), draw in a later frame.
   */
  #frame(now, mayDraw = true) {
    const s = this.#state;
    const dt = this.#lastFrame === null ? 0 : Math.min(0.1, (now - this.#lastFrame) / 1000);
    this.#lastFrame = now;
    const ended = advance(s, now);
    glideCamera(s, dt);
    // Spaced by the clock at dispatch (a frame's time stamp is its start).
    if (ended || (s.playing && performance.now() - this.#lastTimeupdate >= TIMEUPDATE_MS)) this.#timeupdate();
    if (s.dirty && mayDraw && (this.#onScreen || this.#printing)) this.#draw();
    if (ended) {
      clearTimeout(this.#endTimer);
      if (this.#api) sampleShown(s, this.#api);
      const { position, orientation } = s.current;
      this.#emit('plateball-pause', this.#timeDetail());
      this.#emit('plateball-end', { position: [...position], orientation: [...orientation] });
    }
    const visible = this.#onScreen || this.#printing;
    const executing = this.#execution.frame(now, mayDraw && visible, visible);
    const more = s.playing || Boolean(s.aim) || (s.dirty && this.#onScreen) || executing;
    if (!more) this.#lastFrame = null;
    return more;
  }

  /** Draw a still now (print), at print resolution while `printing`. */
  #stillForPrint(printing) {
    this.#printing = printing;
    this.#resize();
  }

  // ---- planning (model.js) -----------------------------------------------

  /** A property's change: read by `read` (which throws with a message naming it), then planned. */
  #property(name, read) {
    try {
      this.#request(read(), { frame: true });
    } catch (e) {
      this.#fail(e.message, errorKindOf(name));
    }
  }

  /**
   * Ask for changes of the request (null: none); planned now, or as soon as
   * the wasm is ready. `user`: the user asked for it (a drag, the panel):
   * with a slow planner it is planned in the worker, the frames going on
   * meanwhile; a page's attributes, properties and setState plan at once.
   */
  #request(changes, { frame = false, user = false } = {}) {
    if (!changes) return;
    request(this.#state, changes);
    if (!this.#api) return;
    if (user && plansSlowly(this.#state.wanted) && warmWorker()) this.#planInWorker({ frame });
    else this.#plan({ frame });
  }

  /** Plan what is wanted and say how it went. */
  #plan({ frame }) {
    this.#generation++;
    const outcome = planWanted(this.#state, this.#api, { frame, now: performance.now() });
    this.#report(outcome);
    return outcome;
  }

  /**
   * Plan what is wanted in the worker. One job at a time: what is wanted
   * while one is out is sent when it is answered (the latest wins), so a
   * drag re-plans as fast as the worker plans, and no answer is older than
   * one job.
   */
  #planInWorker({ frame }) {
    this.#later = { frame: frame || Boolean(this.#later?.frame) };
    if (!this.#inWorker) this.#sendToWorker();
  }

  #sendToWorker() {
    const { frame } = this.#later;
    this.#later = null;
    const s = this.#state;
    const wanted = s.wanted;
    const generation = this.#generation;
    const done = () => {
      this.#inWorker = null;
      if (this.#later) this.#sendToWorker();
    };
    this.#inWorker = planInWorker(planRequests(wanted).map((r) => r.request)).then(
      (answers) => {
        // A plan made here since (an attribute, setState) is newer: drop this one.
        if (generation === this.#generation && this.#api) {
          const latest = s.wanted;
          const outcome = planWanted(s, this.#api, { frame, wanted, answers, now: performance.now() });
          // What was asked for meanwhile stays wanted (it is sent next).
          if (latest !== wanted) s.wanted = latest;
          this.#report(outcome);
        }
        done();
      },
      () => {
        // No worker after all: plan here, now and from now on (warmWorker() is false).
        this.#later = null;
        this.#inWorker = null;
        this.#plan({ frame });
      },
    );
  }

  /** Events for a plan transaction's outcome. */
  #report(outcome) {
    if (outcome.error) {
      // A plan refused in its scene says why for programs too: the core's reason and obstacle index.
      const { message, reason, obstacle } = outcome.error;
      this.#emit('plateball-error', reason ? { message, reason, ...(Number.isInteger(obstacle) && { obstacle }) } : { message });
    } else if (outcome.unplannable) this.#emit('plateball-error', { message: outcome.unplannable, unplannable: true });
    else for (const maneuver of outcome.plans) this.#emit('plateball-plan', maneuver);
    if (!outcome.error) this.#scheduleEnd();
    // A slow planner chosen: the worker loads its module before the first drag.
    if (!outcome.error && plansSlowly(this.#state.wanted)) warmWorker();
    this.#execution.planChanged();
    return outcome;
  }

  /** A value that could not even be read (or no planner): reported like a refused one. */
  #fail(message, kind = 'request') {
    setError(this.#state, message, kind);
    this.#emit('plateball-error', { message });
  }

  #emit(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail, bubbles: true, composed: true }));
  }

  #timeDetail() {
    return { currentTime: this.#state.t, duration: this.#state.duration };
  }

  #timeupdate() {
    this.#lastTimeupdate = performance.now();
    this.#emit('plateball-timeupdate', this.#timeDetail());
  }

  #seekTo(t, { event = true } = {}) {
    const now = performance.now();
    seekPlayback(this.#state, t, now);
    this.#scheduleEnd();
    if (event) this.#timeupdate();
  }

  #setCamera(api) {
    const s = this.#state;
    s.camera = applyCamera(s.camera, api, s.unit);
    this.#cameraMemo.remember(s.camera, { ...this.#cameraMemo.read(s.camera, s.unit), ...api }, s.unit);
    s.aim = null;
    s.dirty = true;
  }

  /**
   * Frames stop in a hidden tab: a timer at the expected end (timers still
   * run there, throttled) reports the end on time all the same.
   */
  #scheduleEnd() {
    clearTimeout(this.#endTimer);
    const ms = msToEnd(this.#state, performance.now());
    if (Number.isFinite(ms)) this.#endTimer = setTimeout(() => this.#state.playing && this.#frame(performance.now()), ms + 30);
  }

  #togglePlay() {
    if (this.#state.playing) this.pause();
    else this.play();
  }

  /** The user did something: the hint in the view has done its job. */
  #touch() {
    if (this.#touched) return;
    this.#touched = true;
    this.#updateHint();
  }

  #updateHint() {
    const hint = this.shadowRoot.querySelector('.view-hint');
    const show = this.#shown && !this.#touched && this.#poster === null && this.#mode !== 'none' && Boolean(this.#state.maneuver);
    hint.textContent = this.#state.locked ? 'Press Play to watch the maneuver' : 'Press Play, then drag the ghost ball';
    hint.hidden = !show;
  }

  #updateName() {
    const label = this.getAttribute('label');
    const all = loop.instances().map((i) => i.element).filter((el) => el.isConnected);
    const name = label || (all.length > 1 ? `Plate-ball playground ${all.indexOf(this) + 1 || this.#number}` : 'Plate-ball playground');
    this.shadowRoot.querySelector('.pb').setAttribute('aria-label', name);
  }

  #announce(text) {
    const live = this.shadowRoot.querySelector('.announce');
    // Cleared first, so that the same text is announced again.
    live.textContent = '';
    setTimeout(() => (live.textContent = text), 50);
  }

  #applyTheme() {
    const theme = this.#themeSetting === 'auto' ? (this.#darkQuery?.matches ? 'dark' : 'light') : this.#themeSetting;
    this.shadowRoot.querySelector('.pb').dataset.theme = theme;
    if (this.#state.theme !== theme) {
      this.#state.theme = theme;
      this.#state.dirty = true;
      this.#execution?.redraw();
    }
  }

  // ---- controls ----------------------------------------------------------

  /**
   * Build the controls after the current task's attribute changes (an
   * upgrade sets controls and heading-level one by one: built once), or
   * as soon as something needs them.
   */
  #controlsLater() {
    if (this.#controlsStale) return;
    this.#controlsStale = true;
    queueMicrotask(() => this.#ensureControls());
  }

  #ensureControls() {
    if (this.#controlsStale) this.#buildControls();
  }

  #buildControls() {
    this.#controlsStale = false;
    for (const detach of this.#detach) detach();
    this.#detach = [];
    const mode = this.#mode;
    const container = this.shadowRoot.querySelector('.controls');
    container.dataset.mode = mode;
    this.shadowRoot.querySelector('.pb').dataset.controls = mode;
    const s = this.#state;
    this.#controls = createControls(
      container,
      mode,
      {
        togglePlay: () => this.#togglePlay(),
        nextSegment: () => this.#nextSegment(),
        seek: (t) => {
          this.pause();
          this.#seekTo(t);
        },
        setSpeed: (x) => (this.speed = x),
        setGoalPosition: (x, y, { frame } = {}) => this.#request(goalMoved(s, x, y), { frame, user: true }),
        setGoalOrientation: (q) => this.#request(goalTurned(s, q), { user: true }),
        setPlanner: (planner) => this.#request(plannerChange(s, planner), { user: true }),
        setSegments: (segments) => this.#request({ segments }, { user: true }),
        setCompare: (names) => this.#request(compareChange(names), { frame: true, user: true }),
        presetGoal: (id) => this.#request(presetGoalChange(s, id), { frame: true, user: true }),
        randomGoal: () => this.#request(randomGoalChange(s), { frame: true, user: true }),
        chooseShape: (id) => this.#request(presetShapeChange(s, id), { frame: true, user: true }),
        setShapeParam: (key, value) => this.#request(shapeParamChange(s, key, value), { frame: true, user: true }),
        setProfileRadius: (i, r) => this.#request(profileRadiusChange(s, i, r), { user: true }),
        scene: this.#sceneActions(),
      },
      { headingLevel: this.#headingLevel },
    );
    const { goalBall, profileEditor, meridian } = this.#controls;
    this.#goalBallRenderer = goalBall ? createGoalBallRenderer(goalBall) : null;
    this.#profileRenderer = profileEditor ? createProfileEditorRenderer(profileEditor) : null;
    this.#meridianRenderer = meridian ? createMeridianRenderer(meridian) : null;
    if (goalBall) {
      const setGoalOrientation = (q) => !s.locked && this.#request(goalTurned(s, q), { user: true });
      this.#detach.push(attachGoalBallInput(goalBall, s, { setGoalOrientation }));
    }
    if (profileEditor) {
      const setProfileRadius = (i, r) => this.#request(profileRadiusChange(s, i, r), { user: true });
      this.#detach.push(attachProfileInput(profileEditor, s, { setProfileRadius }));
    }
    for (const widget of [goalBall, profileEditor, meridian]) {
      if (!widget) continue;
      const observer = new ResizeObserver(() => this.#resize());
      observer.observe(widget);
      this.#detach.push(() => observer.disconnect());
    }
    this.shadowRoot.querySelector('.view-tools').hidden = mode === 'none';
    this.#execution.build(mode, this.#headingLevel);
    this.#updateHint();
    this.#resize();
  }

  /** The panel's scene section (scene-controls.js) → scene-model.js's changes. */
  #sceneActions() {
    const s = this.#state;
    const ask = (changes) => {
      this.#touch();
      this.#request(changes, { user: true });
    };
    return {
      selectObstacle: (i) => selectObstacle(s, i),
      deleteObstacle: (i) => ask(deleteObstacleChange(s, i)),
      replaceObstacle: (i, o) => ask(replaceObstacleChange(s, i, o)),
      clearObstacles: () => ask(clearObstaclesChange(s)),
      presetScene: (id) => {
        this.#touch();
        this.#request(presetSceneChange(s, id), { frame: true, user: true });
      },
      setWorkspaceKind: (kind) => ask(workspaceKindChange(s, kind)),
      setWorkspace: (w) => ask(workspaceChange(s, w)),
      setMargin: (m) => ask(marginChange(s, m)),
      applyScene: (text) => {
        let value;
        try {
          value = JSON.parse(text);
          if (!value || typeof value !== 'object' || Array.isArray(value)) throw new Error('expected an object with workspace, obstacles, margin');
          const unknown = Object.keys(value).filter((k) => !SCENE_KEYS.includes(k));
          if (unknown.length) throw new Error(`unknown field \`${unknown[0]}\`, expected one of \`workspace\`, \`obstacles\`, \`margin\``);
        } catch (e) {
          this.#fail(`scene: ${e.message.replace(/^JSON\.parse: /, '')}`, 'attribute');
          return;
        }
        ask({ workspace: value.workspace ?? null, obstacles: value.obstacles ?? [], margin: value.margin ?? null });
      },
    };
  }


  #nextSegment() {
    if (!this.#state.maneuver) return;
    this.pause();
    this.#seekTo(nextSegmentTime(this.#state));
  }

  // ---- drawing -----------------------------------------------------------

  /** Fit the canvases to their boxes, and draw at once (a resized canvas is blank until drawn). */
  #resize() {
    const dpr = this.#printing ? PRINT_DPR : Math.min(MAX_DPR, globalThis.devicePixelRatio || 1);
    const width = this.#canvas.clientWidth;
    const height = this.#canvas.clientHeight;
    const size = this.#size;
    const changed = size.width !== width || size.height !== height || size.dpr !== dpr;
    if (changed) {
      this.#size = { width, height, dpr };
      this.#renderer.resize(width, height, dpr);
    }
    const { goalBall, profileEditor, meridian } = this.#controls ?? {};
    if (goalBall && this.#goalBallRenderer) this.#goalBallRenderer.resize(goalBall.clientWidth, dpr);
    if (profileEditor && this.#profileRenderer) {
      this.#profileRenderer.resize(profileEditor.clientWidth, profileEditor.clientHeight, dpr);
    }
    if (meridian && this.#meridianRenderer) this.#meridianRenderer.resize(meridian.clientWidth, meridian.clientHeight, dpr);
    this.#execution.resize(dpr);
    this.#state.dirty = true;
    if (this.#shown && (this.#onScreen || this.#printing || changed)) this.#draw();
  }

  /** Draw everything the state shows (renderers and controls). */
  #draw() {
    this.#ensureControls();
    const s = this.#state;
    // The view edits the scene with the full panel, unless the page locks it.
    setEditable(s, this.#mode === 'full' && !s.locked);
    s.dirty = false;
    const now = performance.now();
    // The panel: every frame when something is being changed, at PANEL_MS while playing.
    const panel = !s.playing || now - this.#panelAt >= PANEL_MS;
    if (panel) this.#panelAt = now;
    if (this.#api) {
      sampleShown(s, this.#api);
      // Not in the very first drawing: the view is shown first, the analysis a frame later.
      if (panel && this.#controls.wantsLie && this.#shown) analyseShown(s, this.#api);
    }
    this.#renderer.render(s);
    this.#toolbar.update(s, s.sceneEdit.editable);
    this.#goalBallRenderer?.render(s);
    this.#profileRenderer?.render(s);
    if (!panel) return;
    this.#meridianRenderer?.render(s);
    this.#controls.update(s);
    if (this.#controls.wantsLie && s.lie) {
      // Announce the verdict only when it changes (a new body), never the numbers.
      const { headline } = verdictWords(s);
      if (this.#verdict !== null && headline !== this.#verdict) this.#announce(headline);
      this.#verdict = headline;
    }
  }

  /** The whole view drawn now, as one canvas. */
  #still() {
    const s = this.#state;
    if (this.#api) sampleShown(s, this.#api);
    return this.#renderer.snapshot(s);
  }
}

if (!customElements.get('plate-ball-playground')) {
  customElements.define('plate-ball-playground', PlateBallPlayground);
}
