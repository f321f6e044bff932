// The DOM controls around the 3D view: playback, timeline, goal editor,
// planner options and readouts. Built once per controls mode inside the
// element's shadow root. Events become calls on `actions`; update(state)
// copies the state into the DOM, touching only what changed.
//
// Modes: "full" (everything), "minimal" (playback, timeline and one line of
// readouts), "none" (only the status line, which reports errors).

import { segmentColour } from './palette.js';
import { PRESETS } from './presets.js';
import { fromAxisAngle, toAxisAngle } from './quat.js';
import { PLANNERS, SEGMENT_COUNTS, segmentAt } from './state.js';

const SPEEDS = [0.25, 0.5, 1, 2, 4];

// Icons as inline SVG: symbol fonts for ▶ or ⏭ are missing on many systems.
const svg = (path) => `<svg viewBox="0 0 16 16" width="14" height="14" aria-hidden="true"><path fill="currentColor" d="${path}"/></svg>`;
const ICONS = {
  play: svg('M4 2.5v11l9-5.5z'),
  pause: svg('M3.5 2.5h3v11h-3zM9.5 2.5h3v11h-3z'),
  next: svg('M2.5 2.5v11l8-5.5zM11 2.5h2.5v11H11z'),
};
const DEG = Math.PI / 180;

/** Tiny element builder: h('button', {class: 'play'}, 'Play'). */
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

/**
 * Build the controls into `container` (an element of the shadow root).
 * actions: {togglePlay, nextSegment, seek(t), setSpeed(x), setGoalPosition(x, y, {frame}),
 *           setGoalOrientation(q), setPlanner(name), setSegments(n|null), presetGoal(id), randomGoal()}.
 * Returns {goalBall: the widget canvas or null, update(state)}.
 */
export function createControls(container, mode, actions) {
  const h = builder(container.ownerDocument);
  const refs = {};
  container.replaceChildren();

  if (mode === 'full' || mode === 'minimal') container.append(playbackSection(h, refs, actions, mode));
  if (mode === 'full') {
    container.append(goalSection(h, refs, actions), plannerSection(h, refs, actions), readoutSection(h, refs));
  } else if (mode === 'minimal') {
    refs.summary = h('p', { class: 'summary' });
    container.append(refs.summary);
  }
  refs.status = h('p', { class: 'status', role: 'status', hidden: '' });
  container.append(refs.status);

  // Called every frame: writing only what differs keeps the DOM work small.
  function write(el, prop, value) {
    if (el && el[prop] !== value) el[prop] = value;
  }

  // The maneuver the timeline blocks and amplitude list were built for.
  let timelineFor = null;
  let amplitudesFor = null;

  function update(state) {
    const m = state.maneuver;
    const root = container.getRootNode();
    write(refs.status, 'textContent', state.error ? `Cannot plan this goal: ${state.error}` : '');
    write(refs.status, 'hidden', !state.error);
    if (!m) return;

    if (refs.play) {
      write(refs.playLabel, 'textContent', state.playing ? 'Pause' : 'Play');
      write(refs.playIcon, 'hidden', state.playing);
      write(refs.pauseIcon, 'hidden', !state.playing);
      if (timelineFor !== m) {
        buildTimeline(h, refs.blocks, m);
        refs.scrub.max = String(m.duration);
        timelineFor = m;
      }
      write(refs.scrub, 'value', String(state.t));
      const seg = segmentAt(state, state.t);
      write(
        refs.time,
        'textContent',
        `t = ${state.t.toFixed(2)} / ${m.duration.toFixed(2)} · segment ${seg + 1} of ${m.segments.length} (${m.segments[seg].kind})`,
      );
      write(refs.scrub, 'ariaValueText', `${state.t.toFixed(2)} of ${m.duration.toFixed(2)}, segment ${seg + 1}`);
    }

    if (refs.summary) {
      write(
        refs.summary,
        'textContent',
        `path ${m.path_length.toFixed(2)} · plate ${m.plate_travel.toFixed(2)} · end error ${errorText(m)} · ${state.solveMs.toFixed(2)} ms`,
      );
    }

    if (refs.readouts) {
      write(refs.pathLength, 'textContent', `${m.path_length.toFixed(3)} (radii: ${(m.path_length / m.radius).toFixed(2)})`);
      write(refs.plateTravel, 'textContent', m.plate_travel.toFixed(3));
      write(refs.endError, 'textContent', errorText(m));
      const core = m.solve_time_us > 0 ? ` (core ${m.solve_time_us.toFixed(0)} µs)` : '';
      write(refs.solveTime, 'textContent', `${state.solveMs.toFixed(2)} ms${core}`);
      write(refs.solver, 'textContent', `${m.planner}, ${m.iterations} iterations, ${chartText(m.chart)}`);
      if (amplitudesFor !== m) {
        refs.amplitudes.replaceChildren(
          ...m.segments.map((s, i) =>
            h(
              'li',
              {},
              h('span', { class: 'swatch', style: `background:${segmentColour(s, i)}`, 'aria-hidden': 'true' }),
              `${i + 1}. ${s.kind} ${signed(s.amplitude)}`,
            ),
          ),
        );
        amplitudesFor = m;
      }
    }

    if (refs.goalX) {
      // Fields show the goal, except the one being typed in.
      const focused = root.activeElement;
      const { axis, angle } = toAxisAngle(state.goal.orientation);
      const values = [
        [refs.goalX, state.goal.position[0].toFixed(2)],
        [refs.goalY, state.goal.position[1].toFixed(2)],
        [refs.axisX, axis[0].toFixed(3)],
        [refs.axisY, axis[1].toFixed(3)],
        [refs.axisZ, axis[2].toFixed(3)],
        [refs.angle, (angle / DEG).toFixed(1)],
      ];
      for (const [input, value] of values) if (input !== focused) write(input, 'value', value);
      write(refs.planner, 'value', state.planner);
      write(refs.segments, 'value', state.segments === null ? '' : String(state.segments));
    }
  }

  return { goalBall: refs.goalBall ?? null, update };
}

function playbackSection(h, refs, actions, mode) {
  refs.playIcon = icon(h, 'play');
  refs.pauseIcon = icon(h, 'pause');
  refs.playLabel = h('span', {}, 'Play');
  refs.play = h(
    'button',
    { class: 'play', type: 'button', onclick: actions.togglePlay },
    refs.playIcon,
    refs.pauseIcon,
    refs.playLabel,
  );
  const next = h(
    'button',
    { class: 'next', type: 'button', 'aria-label': 'Step to the next segment', onclick: actions.nextSegment },
    icon(h, 'next'),
    h('span', { class: 'wide-only' }, 'Next segment'),
  );
  const buttons = h('div', { class: 'buttons' }, refs.play, next);
  if (mode === 'full') {
    const speed = h(
      'select',
      { class: 'speed', onchange: (e) => actions.setSpeed(Number(e.target.value)) },
      ...SPEEDS.map((s) => h('option', { value: String(s) }, `${s}×`)),
    );
    speed.value = '1';
    buttons.append(h('label', { class: 'speed-label' }, 'Speed ', speed));
  }
  refs.blocks = h('div', { class: 'blocks', 'aria-hidden': 'true' });
  // The range input is the accessible scrubber; the coloured blocks behind it
  // show the segments (their widths are their durations).
  refs.scrub = h('input', {
    class: 'scrub',
    type: 'range',
    min: '0',
    max: '1',
    step: 'any',
    value: '0',
    'aria-label': 'Maneuver time',
    oninput: (e) => actions.seek(Number(e.target.value)),
  });
  refs.time = h('p', { class: 'time' });
  return h(
    'section',
    { class: 'playback', 'aria-label': 'Playback' },
    buttons,
    h('div', { class: 'timeline' }, refs.blocks, refs.scrub),
    refs.time,
  );
}

function icon(h, name) {
  const span = h('span', { 'aria-hidden': 'true', class: 'icon' });
  span.innerHTML = ICONS[name];
  return span;
}

function buildTimeline(h, blocks, m) {
  blocks.replaceChildren(
    ...m.segments.map((s, i) =>
      h('span', {
        class: `block ${s.kind}`,
        style: `flex-grow:${s.duration};background:${segmentColour(s, i)}`,
        title: `${i + 1}. ${s.kind}`,
      }),
    ),
  );
}

function goalSection(h, refs, actions) {
  refs.goalBall = h('canvas', {
    class: 'goal-ball',
    tabindex: '0',
    role: 'application',
    'aria-roledescription': 'goal ball',
    'aria-label':
      'Goal orientation. Drag to turn the goal ball; arrow keys turn it 15° (Shift: 5°), Page Up and Page Down about the line of sight.',
  });
  const number = (cls, label, step) => {
    const input = h('input', { class: cls, type: 'number', step, 'aria-label': label });
    refs[cls.replace(/-(\w)/g, (_, c) => c.toUpperCase())] = input;
    return input;
  };
  const position = () => {
    const x = Number(refs.goalX.value);
    const y = Number(refs.goalY.value);
    if (Number.isFinite(x) && Number.isFinite(y)) actions.setGoalPosition(x, y, { frame: true });
  };
  const orientation = () => {
    const axis = [refs.axisX, refs.axisY, refs.axisZ].map((el) => Number(el.value));
    const angle = Number(refs.angle.value) * DEG;
    if ([...axis, angle].every(Number.isFinite) && axis.some((a) => a !== 0)) {
      actions.setGoalOrientation(fromAxisAngle(axis, angle));
    }
  };
  const field = (label, input) => h('label', {}, h('span', {}, label), input);

  const preset = h(
    'select',
    {
      class: 'preset',
      'aria-label': 'Preset goal',
      onchange: (e) => {
        if (e.target.value) actions.presetGoal(e.target.value);
        e.target.value = '';
      },
    },
    h('option', { value: '' }, 'Preset goal…'),
    ...PRESETS.map((p) => h('option', { value: p.id }, p.label)),
  );

  return h(
    'section',
    { class: 'goal', 'aria-label': 'Goal' },
    h('h3', {}, 'Goal'),
    h(
      'div',
      { class: 'goal-row' },
      refs.goalBall,
      h('p', { class: 'hint' }, 'Drag this ball to turn the goal. Drag the ghost ball in the view to move it.'),
    ),
    h(
      'div',
      { class: 'fields', onchange: position },
      field('x', number('goal-x', 'Goal x', '0.1')),
      field('y', number('goal-y', 'Goal y', '0.1')),
    ),
    h(
      'fieldset',
      { class: 'fields axis-angle', onchange: orientation },
      h('legend', {}, 'Orientation: axis and angle'),
      field('axis x', number('axis-x', 'Rotation axis x', '0.1')),
      field('y', number('axis-y', 'Rotation axis y', '0.1')),
      field('z', number('axis-z', 'Rotation axis z', '0.1')),
      field('angle °', number('angle', 'Rotation angle in degrees', '5')),
    ),
    h(
      'div',
      { class: 'row' },
      preset,
      h('button', { class: 'random', type: 'button', onclick: actions.randomGoal }, 'Random goal'),
    ),
  );
}

function plannerSection(h, refs, actions) {
  refs.planner = h(
    'select',
    { class: 'planner', onchange: (e) => actions.setPlanner(e.target.value) },
    ...PLANNERS.map((p) => h('option', { value: p }, p)),
  );
  refs.segments = h(
    'select',
    { class: 'segments', onchange: (e) => actions.setSegments(e.target.value ? Number(e.target.value) : null) },
    ...SEGMENT_COUNTS.map((n) => h('option', { value: n === null ? '' : String(n) }, n === null ? 'auto' : String(n))),
  );
  return h(
    'section',
    { class: 'planner-options', 'aria-label': 'Planner options' },
    h('label', {}, 'Planner', refs.planner),
    h('label', {}, 'Alternating segments', refs.segments),
  );
}

function readoutSection(h, refs) {
  const dd = (key) => (refs[key] = h('dd'));
  refs.amplitudes = h('ol', { class: 'amplitudes' });
  refs.readouts = h(
    'dl',
    { class: 'readouts' },
    h('dt', {}, 'Path length'),
    dd('pathLength'),
    h('dt', {}, 'Plate travel'),
    dd('plateTravel'),
    h('dt', {}, 'End error'),
    dd('endError'),
    h('dt', {}, 'Solve time'),
    dd('solveTime'),
    h('dt', {}, 'Solver'),
    dd('solver'),
  );
  return h(
    'section',
    { class: 'readout', 'aria-label': 'Plan readouts' },
    h('h3', {}, 'This plan'),
    refs.readouts,
    h('h4', {}, 'Segment amplitudes'),
    refs.amplitudes,
  );
}

function errorText(m) {
  return `${m.end_error.position.toExponential(1)} (position), ${m.end_error.rotation.toExponential(1)} rad`;
}

/** The contact chart the planner used, e.g. "chart axis, pole (1, 0, 0)". */
function chartText(chart) {
  if (!chart || typeof chart !== 'object') return `chart ${chart}`;
  const pole = Array.isArray(chart.pole) ? `, pole (${chart.pole.map((x) => +x.toFixed(3)).join(', ')})` : '';
  return `chart ${chart.name}${pole}`;
}

function signed(x) {
  return (x >= 0 ? '+' : '−') + Math.abs(x).toFixed(3);
}
