// The DOM controls around the 3D view: playback, timeline, goal editor,
// planner options and readouts. Built once per controls mode inside the
// element's shadow root. Events become calls on `actions`; update(state)
// copies the state into the DOM, touching only what changed.
//
// Modes: "full" (everything, with the shape editor and the controllability
// panel), "minimal" (playback, timeline and one line of readouts), "none"
// (only the status line, which reports errors). A compare view adds the
// table of its plans' metrics (full and minimal; in minimal it replaces the
// line of readouts).

import { planColour, planStyle, segmentColour } from './palette.js';
import { COMPARABLE, limitsText, metricRows, PLANNER_LABELS, plannerMenu, plannerNote, referenceText, SEGMENTED } from './plans.js';
import { PRESETS } from './presets.js';
import { fromAxisAngle, toAxisAngle } from './quat.js';
import { refusalStatus, sceneSection, updateSceneSection } from './scene-controls.js';
import { presetIdOf, SHAPE_PARAMS, SHAPE_PRESETS } from './shapes.js';
import { SEGMENT_COUNTS, segmentAt } from './state.js';
import { countNote, fixed, prettyCoreText, roundNumbers, verdictWords } from './words.js';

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
 * Build the controls into `container` (an element of the shadow root);
 * `headingLevel` is the level of the panel's headings (the host page's
 * outline decides it), its sub-headings one deeper.
 * actions: {togglePlay, nextSegment, seek(t), setSpeed(x), setGoalPosition(x, y, {frame}),
 *           setGoalOrientation(q), setPlanner(name), setSegments(n|null), setCompare(names),
 *           presetGoal(id), randomGoal(),
 *           chooseShape(presetId), setShapeParam(key, value), setProfileRadius(i, r),
 *           scene: the scene section's actions (scene-controls.js)}.
 * Returns {goalBall, profileEditor, meridian: canvases or null, wantsLie: whether
 * the controllability analysis is shown, update(state)}.
 */
export function createControls(container, mode, actions, { headingLevel = 3 } = {}) {
  const base = builder(container.ownerDocument);
  const level = Math.min(6, Math.max(1, headingLevel));
  // h('h3') and h('h4') stand for the panel's heading and sub-heading levels.
  const h = (tag, attrs = {}, ...rest) => {
    if (tag === 'h3') return base(`h${level}`, { ...attrs, class: 'panel-heading' }, ...rest);
    if (tag === 'h4') return base(`h${Math.min(6, level + 1)}`, { ...attrs, class: 'panel-subheading' }, ...rest);
    return base(tag, attrs, ...rest);
  };
  const refs = {};
  container.replaceChildren();

  if (mode === 'full' || mode === 'minimal') container.append(playbackSection(h, refs, actions, mode));
  if (mode === 'full') {
    container.append(
      h(
        'div',
        { class: 'panel', part: 'panel' },
        compareSection(h, refs, mode),
        shapeSection(h, refs, actions),
        controllabilitySection(h, refs),
        goalSection(h, refs, actions),
        sceneSection(h, refs, actions.scene),
        plannerSection(h, refs, actions),
        readoutSection(h, refs),
      ),
    );
  } else if (mode === 'minimal') {
    refs.summary = h('p', { class: 'summary' });
    container.append(refs.summary, compareSection(h, refs, mode));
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
  // What the compare table and the planner menu were built for.
  let tableFor = null;
  let menuFor = null;

  // What the shape fields and the growth sparkline were built for.
  let fieldsFor = null;
  let sparkFor = null;

  function update(state) {
    const m = state.maneuver;
    const root = container.getRootNode();
    const focused = root.activeElement;
    write(refs.status, 'textContent', statusText(state));
    write(refs.status, 'hidden', !state.error && !state.unplannable);

    if (refs.shape) {
      const { shape, error } = state.draft;
      write(refs.shape, 'value', presetIdOf(shape));
      const layout = `${shape.kind}/${shape.kind === 'profile' ? shape.radii.length : ''}`;
      if (fieldsFor !== layout) {
        buildShapeFields(h, refs, actions, shape);
        fieldsFor = layout;
      }
      for (const [key, input] of refs.shapeInputs) {
        const value = key.startsWith('r') && shape.kind === 'profile' ? shape.radii[Number(key.slice(1))] : shape[key];
        if (input !== focused && Number.isFinite(value)) write(input, 'value', String(+value.toFixed(3)));
      }
      write(refs.profileRow, 'hidden', shape.kind !== 'profile');
      write(refs.shapeError, 'textContent', error ? `Not planned: ${roundNumbers(shapeMessage(error))}` : '');
      write(refs.shapeError, 'hidden', !error);
    }

    updateSceneSection(h, refs, state, write);
    if (refs.lie) updateControllability(h, refs, state, () => sparkFor, (v) => (sparkFor = v), write);

    if (refs.play) {
      // No maneuver (a body that cannot be steered): nothing to play.
      for (const el of [refs.play, refs.next, refs.scrub]) write(el, 'disabled', !m);
      if (!m && timelineFor) {
        refs.blocks.replaceChildren();
        write(refs.scrub, 'value', '0');
        timelineFor = null;
      }
    }
    if (refs.goalFields) write(refs.goalFields, 'disabled', state.locked);
    updatePlans(state);
    if (refs.readoutSection) write(refs.readoutSection, 'hidden', !m);
    const note = countNote(state);
    if (refs.countNote) {
      write(refs.countNote, 'textContent', note ?? '');
      write(refs.countNote, 'hidden', !note);
    }
    if (!m) {
      const none = state.unplannable ? 'No maneuver: this body cannot be steered.' : '';
      if (refs.time) write(refs.time, 'textContent', none);
      if (refs.summary) write(refs.summary, 'textContent', none);
      return;
    }

    if (refs.play) {
      write(refs.playLabel, 'textContent', state.playing ? 'Pause' : 'Play');
      write(refs.playIcon, 'hidden', state.playing);
      write(refs.pauseIcon, 'hidden', !state.playing);
      const timeline = state.plans.length ? [state.theme, ...state.plans.map((p) => p.maneuver)] : [m];
      if (!timelineFor || timeline.length !== timelineFor.length || !timeline.every((x, i) => x === timelineFor[i])) {
        if (state.plans.length) buildCompareTimeline(h, refs.blocks, state);
        else buildTimeline(h, refs.blocks, m);
        refs.scrub.max = String(state.duration);
        timelineFor = timeline;
      }
      write(refs.scrub, 'value', String(state.t));
      const seg = segmentAt(state, state.t);
      write(
        refs.time,
        'textContent',
        state.plans.length
          ? `t = ${state.t.toFixed(2)} / ${state.duration.toFixed(2)} · ${state.plans.length} plans at one speed: time is the distance rolled`
          : `t = ${state.t.toFixed(2)} / ${state.duration.toFixed(2)} · segment ${seg + 1} of ${m.segments.length} (${m.segments[seg].kind})`,
      );
      write(refs.scrub, 'ariaValueText', `${state.t.toFixed(2)} of ${state.duration.toFixed(2)}, segment ${seg + 1}`);
    }
    if (refs.speed) write(refs.speed, 'value', String(state.speed));

    if (refs.summary) {
      const parts = [];
      if (Number.isFinite(m.path_length)) parts.push(`path ${m.path_length.toFixed(2)}`);
      const versus = referenceText(m, state.reference);
      if (versus) parts.push(versus);
      if (Number.isFinite(m.plate_travel)) parts.push(`plate ${m.plate_travel.toFixed(2)}`);
      if (m.end_error) parts.push(`end error ${errorText(m)}`);
      parts.push(state.solveMs === null ? 'given maneuver' : `${state.solveMs.toFixed(2)} ms`);
      write(refs.summary, 'textContent', parts.join(' · '));
    }

    if (refs.readouts) {
      write(refs.planHeading, 'textContent', state.plans.length ? `Plan 1: ${PLANNER_LABELS[state.plans[0].planner]}` : 'This plan');
      const unit = state.shape.kind === 'sphere' ? 'radii' : 'body sizes';
      const num = (x, d) => (Number.isFinite(x) ? x.toFixed(d) : '—');
      write(refs.pathLength, 'textContent', Number.isFinite(m.path_length) ? `${m.path_length.toFixed(3)} (${unit}: ${(m.path_length / state.unit).toFixed(2)})` : '—');
      write(refs.plateTravel, 'textContent', num(m.plate_travel, 3));
      const versus = state.reference ? `${state.reference.maneuver.path_length.toFixed(3)}: the shortest is ${Math.round(100 * (1 - m.path_length / state.reference.maneuver.path_length))}% shorter` : '';
      write(refs.referenceLength, 'textContent', versus);
      write(refs.referenceTerm, 'hidden', !versus);
      write(refs.referenceLength, 'hidden', !versus);
      write(refs.stops, 'textContent', Number.isFinite(m.plate_stops) ? String(m.plate_stops) : '—');
      write(refs.executionTime, 'textContent', Number.isFinite(m.execution_time) ? `${m.execution_time.toFixed(2)} s` : '—');
      write(refs.endError, 'textContent', m.end_error ? errorText(m) : '—');
      const core = m.solve_time_us > 0 ? ` (core ${m.solve_time_us.toFixed(0)} µs)` : '';
      write(refs.solveTime, 'textContent', state.solveMs === null ? 'given, not planned here' : `${state.solveMs.toFixed(2)} ms${core}`);
      write(refs.solver, 'textContent', m.planner ? `${m.planner}, ${m.iterations} iterations, ${chartText(m.chart)}` : '—');
      if (amplitudesFor !== m) {
        refs.amplitudes.replaceChildren(
          ...m.segments.map((s, i) =>
            h(
              'li',
              {},
              h('span', { class: 'swatch', style: `background:${segmentColour(s, i)}`, 'aria-hidden': 'true' }),
              `${i + 1}. ${s.kind}${Number.isFinite(s.amplitude) ? ` ${signed(s.amplitude)}` : ''}`,
            ),
          ),
        );
        amplitudesFor = m;
      }
    }

    if (refs.goalX) {
      // Fields show the goal, except the one being typed in.
      const { axis, angle } = toAxisAngle(state.goal.orientation);
      const values = [
        [refs.goalX, fixed(state.goal.position[0], 2)],
        [refs.goalY, fixed(state.goal.position[1], 2)],
        [refs.axisX, fixed(axis[0], 3)],
        [refs.axisY, fixed(axis[1], 3)],
        [refs.axisZ, fixed(axis[2], 3)],
        [refs.angle, (angle / DEG).toFixed(1)],
      ];
      for (const [input, value] of values) if (input !== focused) write(input, 'value', value);
    }
  }

  /**
   * The planner options and the compare table: what is wanted (the menu
   * shows a choice at once, while a worker plans it), which planners this
   * body can use, and the compared plans' metrics.
   */
  function updatePlans(state) {
    const w = state.wanted;
    if (refs.planner) {
      const menuKey = `${w.shape?.kind}`;
      if (menuFor !== menuKey) {
        menuFor = menuKey;
        for (const item of plannerMenu(w.shape)) {
          const option = refs.plannerOptions.get(item.name);
          option.disabled = item.disabled;
          option.textContent = item.label;
        }
        for (const [name, box] of refs.compareBoxes) {
          const item = plannerMenu(w.shape).find((p) => p.name === name);
          box.disabled = item.disabled;
          box.closest('label').classList.toggle('disabled', item.disabled);
        }
        const note = plannerNote(w.shape);
        write(refs.plannerNote, 'textContent', note ?? '');
        write(refs.plannerNote, 'hidden', !note);
      }
      const comparing = Boolean(w.compare);
      write(refs.planner, 'value', w.planner);
      write(refs.planner, 'disabled', comparing);
      write(refs.segments, 'value', w.segments === null || w.segments === undefined ? '' : String(w.segments));
      write(refs.segments, 'disabled', !comparing && !SEGMENTED.includes(w.planner));
      write(refs.segmentsNote, 'hidden', comparing || SEGMENTED.includes(w.planner));
      // A compare view shows its list; without one, a single tick the user
      // made stays ticked (the view starts at two), anything else is clear.
      if (w.compare) refs.pendingTicks = null;
      const ticks = w.compare ?? refs.pendingTicks ?? [];
      for (const [name, box] of refs.compareBoxes) write(box, 'checked', ticks.includes(name));
      write(refs.compareNote, 'textContent', comparing ? 'Comparing: the Planner menu is back when fewer than two are ticked.' : 'Tick two or more: their plans share the plate and play at the same speed.');
    }
    if (refs.compare) {
      const plans = state.plans;
      write(refs.compare, 'hidden', !plans.length);
      if (refs.summary) write(refs.summary, 'hidden', Boolean(plans.length));
      const key = plans.length ? [state.theme, ...plans.map((p) => p.maneuver)] : null;
      if (plans.length && !(tableFor && key.length === tableFor.length && key.every((x, i) => x === tableFor[i]))) {
        tableFor = key;
        buildCompareTable(h, refs, state);
      }
      if (!plans.length) tableFor = null;
    }
  }

  return {
    goalBall: refs.goalBall ?? null,
    profileEditor: refs.profileEditor ?? null,
    meridian: refs.meridian ?? null,
    wantsLie: Boolean(refs.lie),
    update,
  };
}

/** A core message about the shape without its field prefix ("shape: …"), which the sentence around it says. */
function shapeMessage(message) {
  return message.replace(/^shape: /, '');
}

/** "a cylinder", "this body" (for the status line). */
function bodyOf(state) {
  const kind = state.shape?.kind;
  return kind && kind !== 'profile' ? `a ${kind}` : 'this body';
}

/** The status line: why the last request was refused, or why this body cannot be planned for. */
function statusText(state) {
  if (state.error && state.refusal) return refusalStatus(state);
  if (state.error) {
    if (state.errorKind === 'shape') return `Cannot plan for this shape: ${shapeMessage(state.error)}`;
    if (state.errorKind === 'goal') return `Cannot plan this goal: ${state.error}`;
    if (state.errorKind === 'maneuver') return `Cannot show this maneuver: ${state.error}`;
    if (state.errorKind === 'attribute') return `Ignored: ${state.error}`;
    return `Cannot plan: ${state.error}`;
  }
  if (state.unplannable) return `No plan: ${bodyOf(state)} cannot be steered (see Controllability for why).`;
  return '';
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
  const next = (refs.next = h(
    'button',
    { class: 'next', type: 'button', 'aria-label': 'Step to the next segment', onclick: actions.nextSegment },
    icon(h, 'next'),
    h('span', { class: 'wide-only' }, 'Next segment'),
  ));
  const buttons = h('div', { class: 'buttons' }, refs.play, next);
  if (mode === 'full') {
    const speed = (refs.speed = h(
      'select',
      { class: 'speed', onchange: (e) => actions.setSpeed(Number(e.target.value)) },
      ...SPEEDS.map((s) => h('option', { value: String(s) }, `${s}×`)),
    ));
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
  refs.countNote = h('p', { class: 'count-note', hidden: '' });
  // A group, not a region: several instances on a page would repeat the landmark.
  return h(
    'div',
    { class: 'playback', role: 'group', 'aria-label': 'Playback', part: 'playback' },
    buttons,
    h('div', { class: 'timeline' }, refs.blocks, refs.scrub),
    refs.time,
    refs.countNote,
  );
}

function icon(h, name) {
  const span = h('span', { 'aria-hidden': 'true', class: 'icon' });
  span.innerHTML = ICONS[name];
  return span;
}

function buildTimeline(h, blocks, m) {
  blocks.classList.remove('stacked');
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

  refs.goalFields = h('fieldset', { class: 'goal-fields' });
  refs.goalFields.append(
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
  return h('div', { class: 'goal', role: 'group', 'aria-labelledby': 'goal-heading' }, h('h3', { id: 'goal-heading' }, 'Goal'), refs.goalFields);
}

function shapeSection(h, refs, actions) {
  refs.shape = h(
    'select',
    { class: 'shape', onchange: (e) => actions.chooseShape(e.target.value) },
    ...SHAPE_PRESETS.map((p) => h('option', { value: p.id }, p.label)),
  );
  refs.shapeFields = h('div', { class: 'fields shape-fields' });
  refs.profileEditor = h('canvas', {
    class: 'profile-editor',
    tabindex: '0',
    role: 'application',
    'aria-roledescription': 'profile editor',
    'aria-label':
      'Profile editor: the body\'s meridian, half of its outline, with a handle per radius. Drag a handle in or out; ' +
      'or Up and Down pick a handle, Right and Left make its radius larger or smaller (Shift: finer).',
  });
  refs.radii = h('div', { class: 'fields radii' });
  refs.profileRow = h(
    'div',
    { class: 'profile-row', hidden: '' },
    refs.profileEditor,
    h(
      'div',
      { class: 'profile-side' },
      h('p', { class: 'hint' }, 'Drag the handles. Radii at equal polar angles, south tip to north tip; the planner needs a strictly convex body.'),
      h('details', {}, h('summary', {}, 'Radii'), refs.radii),
    ),
  );
  refs.shapeError = h('p', { class: 'shape-error', role: 'alert', hidden: '' });
  return h(
    'div',
    { class: 'shape-section', role: 'group', 'aria-labelledby': 'body-heading' },
    h('h3', { id: 'body-heading' }, 'Body'),
    h('label', { class: 'shape-label' }, h('span', {}, 'Shape'), refs.shape),
    refs.shapeFields,
    refs.profileRow,
    refs.shapeError,
  );
}

/** Number inputs for the shape's parameters (or a profile's radii), rebuilt when its kind changes. */
function buildShapeFields(h, refs, actions, shape) {
  refs.shapeInputs = new Map();
  const field = (key, label, step, onchange) => {
    const input = h('input', { type: 'number', step: String(step), min: '0', 'aria-label': label, onchange });
    refs.shapeInputs.set(key, input);
    return h('label', {}, h('span', {}, label), input);
  };
  refs.shapeFields.replaceChildren(
    ...SHAPE_PARAMS[shape.kind].map(([key, label, step]) =>
      field(key, label, step, (e) => {
        const value = Number(e.target.value);
        if (e.target.value !== '' && Number.isFinite(value)) actions.setShapeParam(key, value);
      }),
    ),
  );
  const radii = shape.kind === 'profile' ? shape.radii : [];
  refs.radii.replaceChildren(
    ...radii.map((_, i) => {
      const deg = Math.round(-90 + (180 * i) / (radii.length - 1));
      return field(`r${i}`, `r at ${deg}°`, 0.05, (e) => {
        const value = Number(e.target.value);
        if (e.target.value !== '' && Number.isFinite(value)) actions.setProfileRadius(i, value);
      });
    }),
  );
}

function controllabilitySection(h, refs) {
  refs.growth = h('span', { class: 'growth' });
  refs.verdict = h('span', { class: 'verdict' });
  refs.headline = h('span', { class: 'headline' });
  refs.spark = h('span', { class: 'spark', 'aria-hidden': 'true' });
  refs.marks = h('ul', { class: 'marks' });
  refs.meridian = h('canvas', { class: 'meridian', 'aria-hidden': 'true' });
  refs.explanation = h('p', { class: 'explanation' });
  refs.impossible = h('p', { class: 'impossible', hidden: '' });
  refs.reason = h('p', { class: 'reason', hidden: '' });
  refs.chart = h('p', { class: 'chart-state' });
  refs.singularValues = h('ol', { class: 'singular-values' });
  // Not a live region: the state changes every frame while playing. The
  // element announces the verdict alone, when it changes.
  refs.lie = h(
    'div',
    { class: 'controllability', role: 'group', 'aria-labelledby': 'lie-heading' },
    h('h3', { id: 'lie-heading' }, 'Controllability'),
    h('p', { class: 'verdict-line' }, refs.verdict, ' ', refs.headline),
    refs.impossible,
    h(
      'div',
      { class: 'lie-row' },
      refs.meridian,
      h(
        'div',
        { class: 'lie-text' },
        h('p', { class: 'growth-line' }, h('span', { class: 'label' }, 'Growth vector '), refs.growth, refs.spark),
        refs.marks,
      ),
    ),
    h(
      'details',
      { class: 'lie-details' },
      h('summary', {}, 'Details: fields, brackets, singular values'),
      refs.chart,
      refs.reason,
      refs.explanation,
      h('p', { class: 'sv-label' }, 'Singular values per bracket level'),
      refs.singularValues,
    ),
  );
  return refs.lie;
}

function updateControllability(h, refs, state, sparkFor, setSparkFor, write) {
  const lie = state.lie;
  const unplannable = state.unplannable ? shapeMessage(state.unplannable) : '';
  // The core's reason reads "a cylinder cannot be steered: its curvature form …": the box says the first part.
  const [why] = unplannable.split(/:\s/);
  const impossible = unplannable
    ? `Planning is impossible: ${why}. It is shown laid on its side, the only contact its model has; the play controls are off.`
    : '';
  write(refs.impossible, 'textContent', impossible);
  write(refs.impossible, 'hidden', !impossible);
  const contact = state.current?.contact;
  // The contact at a tip (rho = 0) of a closed body: where the chart (u, v, ψ) is singular. Not an error:
  // the default start of every body of revolution is on its tip.
  const atTip =
    state.shapeInfo.closed && Array.isArray(contact) && Math.hypot(contact[0], contact[1]) < 1e-6 * state.unit;
  const marks = [];
  // The ball has no tips of its own (any chart's pole is one): nothing to say there.
  if ((atTip || lie?.singular?.pole) && state.shape.kind !== 'sphere') marks.push(['note', 'The contact is at a tip: the chart is singular there (not the rolling), so the analysis is taken just beside it.']);
  if (lie?.singular?.curvature_zero || !state.shapeInfo.closed) marks.push(['warn', 'Curvature zero here (κ = 0): a singular set of the rolling.']);
  const marksText = marks.map((m) => m.join(':')).join('|');
  if (refs.marks.dataset.text !== marksText) {
    refs.marks.replaceChildren(...marks.map(([cls, text]) => h('li', { class: cls }, text)));
    refs.marks.dataset.text = marksText;
  }
  const words = verdictWords(state);
  write(refs.headline, 'textContent', words.headline);
  if (!lie) {
    write(refs.growth, 'textContent', state.lieError ? '—' : '…');
    write(refs.verdict, 'textContent', '');
    write(refs.verdict, 'className', 'verdict');
    write(refs.chart, 'textContent', '');
    write(refs.explanation, 'textContent', '');
    write(refs.reason, 'hidden', true);
    return;
  }
  const growth = `[${lie.growth_vector.join(', ')}]`;
  write(refs.growth, 'textContent', growth);
  write(refs.verdict, 'textContent', lie.controllable ? 'controllable' : 'not controllable');
  write(refs.verdict, 'className', `verdict ${lie.controllable ? 'yes' : 'no'}`);
  if (sparkFor() !== growth) {
    refs.spark.innerHTML = sparkline(lie.growth_vector);
    setSparkFor(growth);
  }
  const [u, v, psi] = lie.state ?? [];
  const deg = (x) => `${Math.round((x * 180) / Math.PI) || 0}°`; // no "-0°"
  const k = lie.singular && Number.isFinite(lie.singular.k) ? `, k = ${fixed(lie.singular.k, 3)}` : '';
  const where = state.lieNote ? ` (${state.lieWhere})` : '';
  const fields = lie.fields === 'montana' ? "Montana's fields" : `${lie.fields} fields`;
  write(
    refs.chart,
    'textContent',
    lie.state ? `Analysed with ${fields} at u = ${deg(u)}, v = ${deg(v)}, ψ = ${deg(psi)}${k}${where}.` : `${fields}.`,
  );
  // The core's message names its field ("state: …", "orientation: …"): the sentence here says what it is about.
  const note = state.lieNote
    ? `Not analysed at the shown state itself: ${state.lieNote.replace(/^\w+: /, '')}. Analysed ${state.lieWhere}. `
    : '';
  write(refs.explanation, 'textContent', prettyCoreText(note + (lie.explanation ?? '')));
  const reason = lie.reason ? prettyCoreText(lie.reason[0].toUpperCase() + lie.reason.slice(1)) + '.' : '';
  write(refs.reason, 'textContent', reason);
  write(refs.reason, 'hidden', !reason);
  const values = (lie.singular_values ?? [])
    .map((level, i) => `Γ${i}: ${level.map((x) => x.toExponential(1)).join(', ')}`)
    .concat(Number.isFinite(lie.tolerance) ? [`relative rank tolerance ${lie.tolerance.toExponential(0)}`] : [])
    .join('|');
  if (refs.singularValues.dataset.text !== values) {
    refs.singularValues.replaceChildren(...values.split('|').filter(Boolean).map((t) => h('li', {}, t)));
    refs.singularValues.dataset.text = values;
  }
}

/** Bars of the rank at each bracket level (out of the 5 dimensions of the configuration space). */
function sparkline(growth) {
  const w = 10;
  const H = 20;
  const bars = growth
    .map((rank, i) => {
      const hgt = (H * Math.min(rank, 5)) / 5;
      const colour = rank >= 5 ? '#2f9e44' : '#868e96';
      return `<rect x="${i * (w + 3)}" y="${H - hgt}" width="${w}" height="${hgt}" rx="1.5" fill="${colour}"/>`;
    })
    .join('');
  const width = growth.length * (w + 3);
  return `<svg viewBox="0 0 ${width} ${H}" width="${width}" height="${H}"><rect x="0" y="0" width="${width}" height="0.8" fill="#ced4da"/>${bars}</svg>`;
}

function plannerSection(h, refs, actions) {
  refs.plannerOptions = new Map();
  refs.planner = h(
    'select',
    { class: 'planner', onchange: (e) => actions.setPlanner(e.target.value) },
    ...plannerMenu(null).map((p) => {
      const option = h('option', { value: p.name }, p.label);
      refs.plannerOptions.set(p.name, option);
      return option;
    }),
  );
  refs.segments = h(
    'select',
    { class: 'segments', onchange: (e) => actions.setSegments(e.target.value ? Number(e.target.value) : null) },
    ...SEGMENT_COUNTS.map((n) => h('option', { value: n === null ? '' : String(n) }, n === null ? 'auto' : String(n))),
  );
  refs.segmentsNote = h('span', { class: 'option-note' }, 'chosen by the planner');
  refs.plannerNote = h('p', { class: 'planner-note hint', hidden: '' });
  refs.compareBoxes = new Map();
  refs.pendingTicks = null; // ticks that make no compare view yet (fewer than two)
  const picked = () => COMPARABLE.filter((name) => refs.compareBoxes.get(name).checked);
  const boxes = COMPARABLE.map((name) => {
    const onchange = () => {
      const names = picked();
      refs.pendingTicks = names.length < 2 ? names : null;
      actions.setCompare(names);
    };
    const box = h('input', { type: 'checkbox', value: name, onchange });
    refs.compareBoxes.set(name, box);
    return h('label', { class: 'compare-pick' }, box, ` ${PLANNER_LABELS[name]}`);
  });
  refs.compareNote = h('p', { class: 'hint compare-note' });
  return h(
    'div',
    { class: 'planner-options', role: 'group', 'aria-label': 'Planner options' },
    h('label', {}, 'Planner', refs.planner),
    h('label', {}, 'Alternating segments', refs.segments, refs.segmentsNote),
    refs.plannerNote,
    h('fieldset', { class: 'compare-picker' }, h('legend', {}, 'Compare planners on one plate'), h('div', { class: 'picks' }, ...boxes), refs.compareNote),
  );
}

/**
 * The compare view's table (hidden without one): a row per plan, numbered
 * as on the plate, its line drawn as on the plate (colour and dash).
 */
function compareSection(h, refs, mode) {
  refs.compareCaption = h('caption', {});
  refs.compareBody = h('tbody');
  const th = (text) => h('th', { scope: 'col' }, text);
  refs.compareTable = h(
    'table',
    { class: 'compare-table' },
    refs.compareCaption,
    h('thead', {}, h('tr', {}, th('Plan'), th('Path'), th('Seg\u00adments'), th('Stops'), th('Time'))),
    refs.compareBody,
  );
  const children = mode === 'full' ? [h('h3', { id: 'compare-heading' }, 'Compared plans'), refs.compareTable] : [refs.compareTable];
  refs.compare = h('div', { class: 'compare', role: 'group', 'aria-label': 'Compared plans', hidden: '' }, ...children);
  return refs.compare;
}

/** A plan's line as in the view: its colour and dash, on a short SVG stroke. */
function planLine(h, planner, theme) {
  const span = h('span', { class: 'plan-line', 'aria-hidden': 'true' });
  const dash = planStyle(planner).dash;
  span.innerHTML = `<svg viewBox="0 0 22 8" width="22" height="8"><path d="M2 4h18" stroke="${planColour(planner, theme)}" stroke-width="3" stroke-linecap="round" fill="none"${
    dash.length ? ` stroke-dasharray="${dash.map((d) => d * 0.8).join(' ')}"` : ''
  }/></svg>`;
  return span;
}

function buildCompareTable(h, refs, state) {
  const unit = state.shape.kind === 'sphere' ? 'radii' : 'body sizes';
  const limits = limitsText(state.plans);
  refs.compareCaption.textContent = `The same goal by ${state.plans.length} planners. Path: its length in ${unit}; stops: where the plate must stop and turn; time: the execution time with the ${limits}.`;
  refs.compareBody.replaceChildren(
    ...metricRows(state.plans).map((row) =>
      h(
        'tr',
        { class: row.shortest ? 'least' : '', 'data-planner': row.planner },
        h('th', { scope: 'row' }, planLine(h, row.planner, state.theme), h('span', { class: 'plan-number' }, String(row.index)), ` ${row.label}`),
        h('td', {}, row.length),
        h('td', {}, row.segments),
        h('td', {}, row.stops),
        h('td', {}, row.time),
      ),
    ),
  );
}

/** The compare view's timeline: a bar per plan, as long as its plan (they share one clock). */
function buildCompareTimeline(h, blocks, state) {
  blocks.classList.add('stacked');
  blocks.replaceChildren(
    ...state.plans.map((p, i) =>
      h('span', {
        class: 'bar',
        style: `width:${(100 * p.duration) / state.duration}%;background:${planColour(p.planner, state.theme)}`,
        title: `${i + 1}. ${PLANNER_LABELS[p.planner] ?? p.planner}`,
      }),
    ),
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
    (refs.referenceTerm = h('dt', { hidden: '' }, 'Alternating plan (faint)')),
    dd('referenceLength'),
    h('dt', {}, 'Plate stops'),
    dd('stops'),
    h('dt', {}, 'Execution time'),
    dd('executionTime'),
    h('dt', {}, 'End error'),
    dd('endError'),
    h('dt', {}, 'Solve time'),
    dd('solveTime'),
    h('dt', {}, 'Solver'),
    dd('solver'),
  );
  refs.readoutSection = h(
    'div',
    { class: 'readout', role: 'group', 'aria-labelledby': 'plan-heading' },
    (refs.planHeading = h('h3', { id: 'plan-heading' }, 'This plan')),
    refs.readouts,
    h('h4', {}, 'Segment amplitudes'),
    refs.amplitudes,
  );
  return refs.readoutSection;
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
