// The "Execute with disturbances" panel of <plate-ball-playground>: the
// settings of a disturbed execution (disturbance, controller, seed), the
// Run button, one execution view per run (open loop, and the chosen
// controller beside it: render/execution.js) played in sync with the
// planned ghost, and the final errors. The logic is disturb.js's (pure);
// this module builds the DOM inside the element's shadow root, turns its
// events into changes of state.execution, asks the core through the
// element (host.api()), and writes the state back into the DOM.
//
// The element hands in `host`: {state, api() (the planner's functions or
// null before the wasm is loaded), ready() (a promise: the first plan is shown), plan() (the
// accepted plan request), emit(type, detail), wake() (the shared loop),
// announce(text) (the element's live region), hasAttribute(name)}.

import {
  advanceExecution,
  CONTROLLER_KINDS,
  CONTROLLER_NAMES,
  errorWords,
  executionDetail,
  executionKey,
  executionState,
  figure,
  parseController,
  parseDisturbance,
  parseSeed,
  pauseExecution,
  playExecution,
  radiusOf,
  RATES,
  runExecution,
  runName,
  seekExecution,
  sliderSetting,
  SLIDERS,
  sliderValue,
  verdictOf,
  WHY_FEEDBACK,
} from './disturb.js';
import { createExecutionRenderer, RUN_COLOURS } from './render/execution.js';

/** A change of a setting executes again after this pause (ms), so a burst of changes executes once. */
const SETTLE_MS = 200;
/**
 * A new plan (the goal dragged) executes again after this pause (ms): an
 * execution takes a few hundred ms (every re-plan of 100 Hz), which would
 * stall a drag.
 */
const PLAN_SETTLE_MS = 600;
/** While playing, the panel's text is brought up to date at most this often (ms). */
const TEXT_MS = 250;

const ATTRIBUTES = ['disturbance', 'controller', 'seed'];

function builder(doc) {
  return function h(tag, attrs = {}, ...children) {
    const el = doc.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (k === 'class') el.className = v;
      else if (k.startsWith('on')) el.addEventListener(k.slice(2), v);
      else el.setAttribute(k, v);
    }
    el.append(...children);
    return el;
  };
}

/** A slider's shown number, to its step's decimals ("10", "2.5", "0.005"). */
function stepped(slider, x) {
  const decimals = slider.step < 1 ? Math.ceil(-Math.log10(slider.step) - 1e-9) : 0;
  return String(+x.toFixed(decimals));
}

/** How a slider's value reads: "10 %", "0.005 radii", "1°", "drawn in 0–5 %". */
function sliderText(slider, disturbance, radius) {
  const x = disturbance[slider.field];
  const unit = slider.unit === '°' ? '°' : ` ${slider.unit}`;
  if (x && typeof x === 'object') {
    const [a, b] = x.uniform.map((v) => (slider.scale === 'radius' ? v / radius : v * slider.scale));
    return `drawn in ${figure(a)}–${figure(b)}${unit}`;
  }
  if (slider.field === 'orientation_rate' && x === 0) return 'no camera';
  return `${stepped(slider, sliderValue(slider, disturbance, radius))}${unit}`;
}

/**
 * Build the panel into `section` (an element of the shadow root) and
 * return its interface to the element (see the header).
 */
export function createExecutionPanel(section, host) {
  const { state } = host;
  const ex = state.execution;
  const h0 = builder(section.ownerDocument);
  let level = 3;
  const h = (tag, attrs = {}, ...rest) => {
    if (tag === 'h3') return h0(`h${level}`, { ...attrs, class: 'panel-heading' }, ...rest);
    return h0(tag, attrs, ...rest);
  };
  let refs = {};
  let renderers = [];
  let mode = 'minimal';
  let asked = false; // an attribute asks for an execution: the panel is shown in minimal mode too
  let timer = 0;
  let playAfter = false;
  let waiters = [];
  let dirty = true;
  let textAt = -Infinity;
  let dpr = 1;
  let built = null;
  let drawnYaw = null; // the main camera's direction the views were drawn for

  const reducedMotion = () => Boolean(globalThis.matchMedia?.('(prefers-reduced-motion: reduce)').matches);

  let observer = null; // the views' sizes

  function build() {
    observer?.disconnect();
    observer = null;
    section.replaceChildren();
    refs = {};
    renderers = [];
    const shown = mode === 'full' || (mode === 'minimal' && (asked || ex.active));
    section.hidden = !shown;
    built = shown ? `${mode}/${level}` : null;
    if (!shown) return;

    const radius = radiusOf(host.plan());
    refs.sliders = SLIDERS.map((slider) => {
      const output = h('output', { class: 'ex-value' });
      const input = h('input', {
        type: 'range',
        min: String(slider.min),
        max: String(slider.max),
        step: String(slider.step),
        oninput: () => {
          ex.settings.disturbance[slider.field] = sliderSetting(slider, Number(input.value), radiusOf(host.plan()));
          output.textContent = sliderText(slider, ex.settings.disturbance, radiusOf(host.plan()));
        },
        onchange: () => changed(),
      });
      input.value = String(sliderValue(slider, ex.settings.disturbance, radius));
      const label = h('label', { class: 'ex-field' }, h('span', { class: 'ex-label' }, slider.label), input, output);
      return { slider, input, output, label };
    });
    refs.kind = h(
      'select',
      { onchange: () => { ex.settings.controller = { ...ex.settings.controller, kind: refs.kind.value }; changed(); } },
      ...CONTROLLER_KINDS.slice(1).map((k) => h('option', { value: k }, CONTROLLER_NAMES[k])),
      h('option', { value: 'open-loop' }, 'Nothing (open loop only)'),
    );
    refs.rate = h(
      'select',
      { onchange: () => { ex.settings.controller = { ...ex.settings.controller, rate: Number(refs.rate.value) }; changed(); } },
      ...RATES.map((r) => h('option', { value: String(r) }, `${r} Hz`)),
    );
    refs.seed = h('input', {
      type: 'number',
      'aria-label': 'Seed',
      min: '0',
      step: '1',
      inputmode: 'numeric',
      class: 'ex-seed',
      onchange: () => {
        try {
          ex.settings.seed = parseSeed(refs.seed.value);
          changed();
        } catch {
          refs.seed.value = String(ex.settings.seed);
        }
      },
    });
    const newSeed = h('button', { type: 'button', onclick: () => { ex.settings.seed += 1; changed(); } }, 'Next seed');
    refs.summary = h('span', { class: 'ex-summary-text' });
    const settings = h(
      'details',
      { class: 'ex-settings' },
      h('summary', {}, h('span', { class: 'ex-summary-title' }, 'Settings'), ' ', refs.summary),
      h(
        'fieldset',
        {},
        h('legend', {}, 'The real plate (unknown to the plan)'),
        ...refs.sliders.slice(0, 3).map((s) => s.label),
      ),
      h('fieldset', {}, h('legend', {}, 'Sensors'), ...refs.sliders.slice(3).map((s) => s.label)),
      h(
        'fieldset',
        {},
        h('legend', {}, 'Controller'),
        h('label', { class: 'ex-field' }, h('span', { class: 'ex-label' }, 'Compare with'), refs.kind),
        h('label', { class: 'ex-field' }, h('span', { class: 'ex-label' }, 'Control rate'), refs.rate),
        h('div', { class: 'ex-field' }, h('label', { class: 'ex-label', for: 'ex-seed' }, 'Seed'), refs.seed, newSeed),
      ),
    );
    refs.seed.id = 'ex-seed';
    settings.open = mode === 'full';

    refs.run = h('button', { type: 'button', class: 'ex-run-button', onclick: () => changed({ now: true, play: true }) }, 'Run');
    // "Watch", not "Play": the page's Play button is the maneuver's.
    refs.play = h('button', { type: 'button', class: 'ex-play', onclick: togglePlay, disabled: '' }, 'Watch');
    refs.scrub = h('input', {
      type: 'range',
      class: 'ex-scrub',
      min: '0',
      max: '1',
      step: 'any',
      value: '0',
      disabled: '',
      'aria-label': 'Execution time',
      oninput: () => {
        seekExecution(ex, Number(refs.scrub.value), performance.now());
        dirty = true;
        host.wake();
      },
    });
    refs.time = h('p', { class: 'ex-time' });
    refs.figures = [0, 1].map((i) => {
      const name = h('b', {});
      const error = h('span', { class: 'ex-error' });
      const note = h('span', { class: 'ex-note' });
      const canvas = h('canvas', { role: 'img', 'aria-label': 'Execution view' });
      const figure = h(
        'figure',
        { class: 'ex-run', 'data-run': String(i) },
        canvas,
        h('figcaption', {}, h('span', { class: 'ex-swatch', 'aria-hidden': 'true' }), name, ' ', error, note),
      );
      renderers.push(createExecutionRenderer(canvas, i));
      return { figure, name, error, note, canvas };
    });
    refs.verdict = h('p', { class: 'ex-verdict' });
    refs.placeholder = h('p', { class: 'ex-placeholder' });
    refs.status = h('p', { class: 'ex-status', role: 'status' });
    const key = (refs.key = h(
      'p',
      { class: 'ex-key' },
      'Dashed path: the plan, which the ghost ball (dashed outline) follows; solid: where the real ball went, drawn at its real size. ',
      'Dashed lines on the ball: how the plan has it turned at that moment; where the colours drift off them, the ball is turned wrong. ',
      'Both runs play on one clock.',
    ));
    const results = h(
      'div',
      { class: 'ex-results' },
      h('div', { class: 'ex-toolbar' }, refs.run, refs.play, refs.scrub),
      refs.time,
      h('div', { class: 'ex-views' }, refs.placeholder, ...refs.figures.map((f) => f.figure)),
      refs.verdict,
      key,
      refs.status,
    );
    // The section itself has no box of its own (it may shrink to nothing in a box of fixed height).
    section.append(
      h(
        'div',
        { class: 'ex-inner' },
        h('h3', {}, 'Execute with disturbances'),
        h('p', { class: 'ex-why' }, WHY_FEEDBACK),
        h('div', { class: 'ex-body' }, settings, results),
      ),
    );
    // The views are sized by CSS: follow them (a canvas is blank until drawn again).
    observer = new ResizeObserver(() => {
      resize(dpr);
      host.wake();
    });
    for (const f of refs.figures) observer.observe(f.canvas);
    dirty = true;
    textAt = -Infinity;
    resize(dpr);
  }

  // ---- executing -------------------------------------------------------

  /** Something changed the settings: execute again (after a pause, or `now`). */
  function changed({ now = false, play = true, wait = SETTLE_MS } = {}) {
    ex.pending = true;
    playAfter = playAfter || play;
    clearTimeout(timer);
    dirty = true;
    writeText(true);
    // After a frame, so that "Running…" is shown before the core is busy.
    const go = () => requestAnimationFrame(() => setTimeout(() => host.ready().then(run, () => {}), 0));
    timer = setTimeout(go, now ? 0 : wait);
  }

  function run() {
    if (!ex.pending) return;
    const api = host.api();
    let out;
    if (!api?.simulate) {
      ex.pending = false;
      out = { error: 'execute: this build of the planner has no simulate()' };
      ex.error = out.error;
    } else {
      out = runExecution(ex, api, host.plan());
    }
    const now = performance.now();
    if (out.error) {
      host.emit('plateball-error', { message: out.error });
      for (const w of waiters) w.reject(new Error(out.error));
    } else {
      // Asked from the panel: play it; asked by the page (or with less motion wanted): show the end.
      if (playAfter && !reducedMotion()) playExecution(ex, now);
      else seekExecution(ex, ex.duration, now);
      // Asked for by the user: the verdict is said (the element's one live region).
      if (playAfter) host.announce(verdictOf(ex.runs));
      host.emit('plateball-execute', out.detail);
      for (const w of waiters) w.resolve(out.detail);
    }
    waiters = [];
    playAfter = false;
    if (!built) build();
    dirty = true;
    textAt = -Infinity;
    host.wake();
  }

  function togglePlay() {
    const now = performance.now();
    if (ex.playing) pauseExecution(ex, now);
    else playExecution(ex, now);
    dirty = true;
    textAt = -Infinity;
    host.wake();
  }

  // ---- the element's side ------------------------------------------------

  /** An attribute (disturbance, controller, seed): read (throws, naming it), then executed. */
  function attribute(name, value) {
    if (value === null) {
      asked = ATTRIBUTES.some((a) => a !== name && host.hasAttribute(a));
      return;
    }
    if (name === 'disturbance') ex.settings.disturbance = parseDisturbance(value);
    else if (name === 'controller') ex.settings.controller = parseController(value);
    else ex.settings.seed = parseSeed(value);
    asked = true;
    if (built === null) build();
    changed({ now: true, play: false });
  }

  /** setState()'s execution keys, read by readExecutionState: executed as one change. */
  function setState(parts) {
    if (!Object.keys(parts).length) return;
    Object.assign(ex.settings, parts);
    asked = true;
    if (built === null) build();
    changed({ now: true, play: false });
  }

  /** The plan changed: an execution that is shown is made again for it. */
  function planChanged() {
    if (!ex.active || !ex.runs) return;
    if (ex.key === executionKey(host.plan(), ex.settings)) return;
    changed({ play: false, wait: PLAN_SETTLE_MS });
  }

  function execute() {
    return new Promise((resolve, reject) => {
      waiters.push({ resolve, reject });
      if (built === null) {
        asked = true;
        build();
      }
      changed({ now: true, play: false });
    });
  }

  /**
   * One frame of the shared loop: advance playback and draw (when `mayDraw`:
   * on screen, and the loop is not shedding load); returns whether more
   * frames are wanted (none off screen: the element is woken when it shows).
   */
  function frame(now, mayDraw, onScreen) {
    if (!built) return false;
    if (ex.playing) {
      if (advanceExecution(ex, now)) textAt = -Infinity; // the end: the text at once
      dirty = true;
    }
    // The views look from the main view's direction: follow it when it is orbited.
    if (state.camera.yaw !== drawnYaw) dirty = true;
    if (dirty && mayDraw) {
      dirty = false;
      for (const r of renderers) r.render(state);
      drawnYaw = state.camera.yaw;
      writeText(now - textAt >= TEXT_MS || !ex.playing);
      if (now - textAt >= TEXT_MS) textAt = now;
    }
    return ex.playing || (dirty && onScreen);
  }

  function resize(pixelRatio = dpr) {
    dpr = pixelRatio;
    if (!refs.figures) return;
    for (let i = 0; i < refs.figures.length; i++) {
      const c = refs.figures[i].canvas;
      renderers[i].resize(c.clientWidth, c.clientHeight, dpr);
    }
    dirty = true;
  }

  // ---- the DOM from the state ----------------------------------------------

  function write(el, prop, value) {
    if (el && el[prop] !== value) el[prop] = value;
  }

  function writeText(all) {
    if (!refs.run) return;
    const root = section.getRootNode();
    const focused = root.activeElement;
    const has = Boolean(ex.runs);
    write(refs.play, 'disabled', !has);
    write(refs.scrub, 'disabled', !has);
    write(refs.play, 'textContent', ex.playing ? 'Pause' : 'Watch');
    if (has) {
      write(refs.scrub, 'max', String(ex.duration));
      write(refs.scrub, 'value', String(ex.t));
      const speed = ex.speed > 1.05 ? ` · played ${ex.speed.toFixed(1)}× faster` : '';
      write(refs.time, 'textContent', `t = ${ex.t.toFixed(1)} s of ${ex.duration.toFixed(1)} s${speed}`);
      write(refs.scrub, 'ariaValueText', `${ex.t.toFixed(1)} of ${ex.duration.toFixed(1)} seconds`);
    } else {
      write(refs.time, 'textContent', '');
    }
    write(refs.time, 'hidden', !has);
    if (!all) return;
    const radius = radiusOf(host.plan());
    const d = ex.settings.disturbance;
    for (const s of refs.sliders) {
      if (s.input !== focused) write(s.input, 'value', String(sliderValue(s.slider, d, radius)));
      write(s.output, 'textContent', sliderText(s.slider, d, radius));
    }
    const c = ex.settings.controller;
    if (refs.kind !== focused) write(refs.kind, 'value', c.kind);
    const rate = c.rate ?? 100;
    if (!RATES.includes(rate) && !refs.rate.querySelector(`option[value="${rate}"]`)) {
      refs.rate.append(h('option', { value: String(rate) }, `${figure(rate)} Hz`));
    }
    if (refs.rate !== focused) write(refs.rate, 'value', String(rate));
    if (refs.seed !== focused) write(refs.seed, 'value', String(ex.settings.seed));
    write(
      refs.summary,
      'textContent',
      `radius ${sliderText(SLIDERS[0], d, radius)}, slip ${sliderText(SLIDERS[1], d, radius)}, ${CONTROLLER_NAMES[c.kind].toLowerCase()} at ${figure(rate)} Hz, seed ${ex.settings.seed}`,
    );
    write(refs.run, 'textContent', ex.pending ? 'Running…' : 'Run');
    const colours = RUN_COLOURS[state.theme] ?? RUN_COLOURS.light;
    write(refs.placeholder, 'hidden', has);
    write(refs.key, 'hidden', !has);
    write(
      refs.placeholder,
      'textContent',
      c.kind === 'open-loop'
        ? 'Run executes the plan shown above on this plate, open loop.'
        : `Run executes the plan shown above on this plate twice, open loop and with ${CONTROLLER_NAMES[c.kind].toLowerCase()}, side by side.`,
    );
    refs.figures.forEach((f, i) => {
      const run = ex.runs?.[i];
      write(f.figure, 'hidden', !run);
      f.figure.style.setProperty('--ex-run', colours[i === 0 ? 0 : 1]);
      write(f.name, 'textContent', run ? runName(run) : i === 0 ? 'Open loop' : CONTROLLER_NAMES[c.kind]);
      write(f.error, 'textContent', run ? `ends ${errorWords(run)}` : '');
      const note = run && run.kind === 'replan' ? ` · ${run.replans.toLocaleString('en')} re-plans` : '';
      write(f.note, 'textContent', note);
      if (run) {
        f.figure.dataset.kind = run.kind;
        f.figure.dataset.positionError = String(run.positionError);
        f.figure.dataset.rotationErrorDeg = String(run.rotationErrorDeg);
      }
      write(f.canvas, 'ariaLabel', run ? `${runName(run)}: the real ball's path beside the plan; it ends ${errorWords(run)}.` : 'Execution view (not run yet)');
    });
    write(refs.verdict, 'textContent', has ? verdictOf(ex.runs) : '');
    const stale = has && !ex.pending && ex.key !== executionKey(host.plan(), ex.settings);
    write(refs.status, 'textContent', ex.error ? `Not executed: ${ex.error}` : stale ? 'These runs are for earlier settings: press Run.' : '');
    write(refs.status, 'hidden', !ex.error && !stale);
    section.classList.toggle('ex-error', Boolean(ex.error));
  }

  return {
    /** Build for a controls mode and heading level (the element's). */
    build(controlsMode, headingLevel) {
      mode = controlsMode;
      level = Math.min(6, Math.max(1, headingLevel));
      build();
    },
    attribute,
    setState,
    getState: () => executionState(ex) ?? {},
    planChanged,
    execute,
    frame,
    resize,
    detail: () => (ex.runs ? executionDetail(ex) : null),
    /** A theme change: the views' colours. */
    redraw() {
      dirty = true;
      textAt = -Infinity;
    },
  };
}
