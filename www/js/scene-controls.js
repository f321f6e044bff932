// The panel's scene section (controls="full"): preset scenes, the drawing
// tools (with what each does in words), the list of obstacles (select,
// delete: the keyboard's way to every obstacle), the workspace's kind and
// size, the margin, and the scene as JSON to read or paste. Built by
// controls.js with its element builder; update() copies the state in,
// touching only what changed. Events become calls on `actions`:
// {setTool(id), selectObstacle(i), deleteObstacle(i), clearObstacles(),
//  replaceObstacle(i, o), presetScene(id), setWorkspaceKind(kind), setWorkspace(w),
//  setMargin(m | null), applyScene(text)}.

import { labelPoint, marginOf, moveObstacle, obstacleWords, refusalWords, TOOL_HINTS, TOOL_LABELS, TOOLS } from './scene-edit.js';
import { SCENE_PRESETS } from './scene-presets.js';
import { bodyName, fixed } from './words.js';

const WORKSPACE_FIELDS = {
  box: [
    ['min x', (w) => w.min[0], (w, v) => ({ ...w, min: [v, w.min[1]] })],
    ['min y', (w) => w.min[1], (w, v) => ({ ...w, min: [w.min[0], v] })],
    ['max x', (w) => w.max[0], (w, v) => ({ ...w, max: [v, w.max[1]] })],
    ['max y', (w) => w.max[1], (w, v) => ({ ...w, max: [w.max[0], v] })],
  ],
  disc: [
    ['centre x', (w) => w.center[0], (w, v) => ({ ...w, center: [v, w.center[1]] })],
    ['centre y', (w) => w.center[1], (w, v) => ({ ...w, center: [w.center[0], v] })],
    ['radius', (w) => w.radius, (w, v) => ({ ...w, radius: v })],
  ],
};

/**
 * The selected obstacle's numbers: a disc's centre and radius; a
 * polygon's centre (typing one moves the whole polygon).
 */
const OBSTACLE_FIELDS = {
  disc: [
    ['centre x', (o) => o.center[0], (o, v) => ({ ...o, center: [v, o.center[1]] })],
    ['centre y', (o) => o.center[1], (o, v) => ({ ...o, center: [o.center[0], v] })],
    ['radius', (o) => o.radius, (o, v) => ({ ...o, radius: v })],
  ],
  polygon: [
    ['centre x', (o) => labelPoint(o)[0], (o, v) => moveObstacle(o, [v - labelPoint(o)[0], 0])],
    ['centre y', (o) => labelPoint(o)[1], (o, v) => moveObstacle(o, [0, v - labelPoint(o)[1]])],
  ],
};

/** The scene as the JSON of the request fields (only those set). */
export function sceneJson(scene) {
  const out = {};
  if (scene.workspace) out.workspace = scene.workspace;
  out.obstacles = scene.obstacles ?? [];
  if (scene.margin !== null && scene.margin !== undefined) out.margin = scene.margin;
  return JSON.stringify(out);
}

/**
 * The drawing tools over the view (controls="full"): a toolbar of
 * Select, Disc, Rectangle and Polygon, and a line saying what the tool on
 * does. `onTool(id)` is called when one is chosen. Returns {element,
 * update(state, enabled)}.
 */
export function createToolbar(doc, onTool) {
  const element = doc.createElement('div');
  element.className = 'scene-toolbar';
  const bar = doc.createElement('div');
  bar.className = 'scene-tools';
  bar.setAttribute('role', 'toolbar');
  bar.setAttribute('aria-label', 'Drawing tools');
  const buttons = new Map();
  for (const tool of TOOLS) {
    const b = doc.createElement('button');
    b.type = 'button';
    b.className = `tool tool-${tool}`;
    b.textContent = TOOL_LABELS[tool];
    b.setAttribute('aria-pressed', 'false');
    b.title = TOOL_HINTS[tool];
    b.addEventListener('click', () => onTool(tool));
    buttons.set(tool, b);
    bar.append(b);
  }
  const banner = doc.createElement('p');
  banner.className = 'tool-banner';
  banner.setAttribute('aria-hidden', 'true');
  element.append(banner, bar);
  return {
    element,
    update(state, enabled) {
      const edit = state.sceneEdit;
      if (bar.hidden === enabled) bar.hidden = !enabled;
      for (const [tool, b] of buttons) {
        const pressed = String(edit.tool === tool);
        if (b.getAttribute('aria-pressed') !== pressed) b.setAttribute('aria-pressed', pressed);
      }
      // What is wrong comes first (a goal dragged where it may not go, a refused plan), then what the tool does.
      const wrong = goalRefusedWords(state) ?? refusalStatus(state) ?? (enabled ? edit.problem : null);
      const text = wrong ?? (enabled && edit.tool !== 'select' ? TOOL_HINTS[edit.tool] : '');
      if (banner.textContent !== text) banner.textContent = text;
      if (banner.hidden !== !text) banner.hidden = !text;
      banner.classList.toggle('wrong', Boolean(wrong));
      if (element.hidden !== !(enabled || text)) element.hidden = !(enabled || text);
    },
  };
}

/** The scene section; `h` is controls.js's builder ('h3'/'h4' are the panel's heading levels). */
export function sceneSection(h, refs, actions) {
  const preset = h(
    'select',
    {
      class: 'scene-preset',
      'aria-label': 'Preset scene',
      onchange: (e) => {
        if (e.target.value) actions.presetScene(e.target.value);
        e.target.value = '';
      },
    },
    h('option', { value: '' }, 'Preset scene…'),
    ...SCENE_PRESETS.map((p) => h('option', { value: p.id }, p.label)),
  );
  refs.toolHint = h('p', { class: 'hint tool-hint' });
  refs.sceneProblem = h('p', { class: 'scene-problem', hidden: '' });
  refs.sceneRefusal = h('p', { class: 'scene-refusal', hidden: '' });
  refs.obstacleList = h('ol', { class: 'obstacle-list', 'aria-label': 'Obstacles' });
  refs.noObstacles = h('p', { class: 'hint no-obstacles' }, 'No obstacles yet: choose Disc, Rectangle or Polygon and draw on the plate, or pick a preset.');
  refs.obstacleFields = h('div', { class: 'fields obstacle-fields', role: 'group', 'aria-label': 'Selected obstacle' });
  refs.clearObstacles = h('button', { type: 'button', class: 'clear-obstacles', onclick: actions.clearObstacles }, 'Delete all obstacles');

  refs.workspaceKind = h(
    'select',
    { class: 'workspace-kind', onchange: (e) => actions.setWorkspaceKind(e.target.value) },
    h('option', { value: '' }, 'none (the plate is unbounded)'),
    h('option', { value: 'box' }, 'box'),
    h('option', { value: 'disc' }, 'disc'),
  );
  refs.workspaceFields = h('div', { class: 'fields workspace-fields' });
  refs.margin = h('input', {
    class: 'margin',
    type: 'number',
    min: '0',
    step: '0.1',
    'aria-label': 'Margin kept from every obstacle (empty: the default)',
    onchange: (e) => {
      const text = e.target.value.trim();
      const value = Number(text);
      if (text === '') actions.setMargin(null);
      else if (Number.isFinite(value)) actions.setMargin(value);
    },
  });
  refs.marginNote = h('span', { class: 'margin-note' });
  refs.sceneText = h('textarea', { class: 'scene-json', rows: '4', spellcheck: 'false', 'aria-label': 'Scene as JSON: workspace, obstacles, margin' });
  const apply = h('button', { type: 'button', class: 'apply-scene', onclick: () => actions.applyScene(refs.sceneText.value) }, 'Apply');

  refs.sceneSection = h(
    'div',
    { class: 'scene-section', role: 'group', 'aria-labelledby': 'scene-heading' },
    h('h3', { id: 'scene-heading' }, 'Obstacles and workspace'),
    h('div', { class: 'row' }, preset),
    refs.toolHint,
    refs.sceneProblem,
    refs.sceneRefusal,
    refs.obstacleList,
    refs.obstacleFields,
    refs.noObstacles,
    h('div', { class: 'row' }, refs.clearObstacles),
    h(
      'div',
      { class: 'workspace-row' },
      h('label', { class: 'workspace-label' }, h('span', {}, 'Workspace'), refs.workspaceKind),
      refs.workspaceFields,
    ),
    h('label', { class: 'margin-label' }, h('span', {}, 'Margin'), refs.margin, refs.marginNote),
    h('details', { class: 'scene-details' }, h('summary', {}, 'Scene as JSON'), refs.sceneText, h('div', { class: 'row' }, apply)),
  );
  refs.sceneActions = actions;
  return refs.sceneSection;
}

/** Copy the state into the scene section. `write(el, prop, value)` writes only what differs. */
export function updateSceneSection(h, refs, state, write) {
  if (!refs.sceneSection) return;
  const root = refs.sceneSection.getRootNode();
  const focused = root.activeElement;
  const edit = state.sceneEdit;
  const draft = state.sceneDraft;
  const disabled = state.locked;
  const hint = disabled
    ? 'The scene is locked by the page.'
    : `Draw on the plate with the tools at the foot of the view (${TOOL_LABELS[edit.tool]} is on): Disc, Rectangle, Polygon; Select picks, moves and deletes obstacles (Delete key) and resizes the workspace.`;
  write(refs.toolHint, 'textContent', hint);
  write(refs.sceneProblem, 'textContent', edit.problem ?? '');
  write(refs.sceneProblem, 'hidden', !edit.problem);
  const margin = marginOf(draft.margin, state.shape, state.shapeInfo);
  const body = state.shape.kind === 'sphere' ? 'the ball' : bodyName(state.shape);
  const words = state.refusal ? `Not planned: ${refusalWords(state.refusal, { margin, body })}` : draft.error ? `Not planned: ${draft.error}` : '';
  write(refs.sceneRefusal, 'textContent', words);
  write(refs.sceneRefusal, 'hidden', !words);

  const highlighted = state.refusal?.obstacle ?? -1;
  const listKey = JSON.stringify([draft.obstacles, edit.selected, highlighted, disabled]);
  if (refs.obstacleList.dataset.key !== listKey) {
    const hadFocus = refs.obstacleList.contains(focused) ? focused.dataset.index : null;
    refs.obstacleList.replaceChildren(
      ...draft.obstacles.map((o, i) => {
        const item = h(
          'li',
          { class: i === highlighted ? 'refused' : '' },
          h(
            'button',
            {
              type: 'button',
              class: 'pick-obstacle',
              'data-index': String(i),
              'aria-pressed': String(i === edit.selected),
              onclick: () => refs.sceneActions.selectObstacle(i === edit.selected ? -1 : i),
            },
            `${i + 1}. ${obstacleWords(o)}`,
          ),
          h(
            'button',
            {
              type: 'button',
              class: 'delete-obstacle',
              'data-index': `d${i}`,
              'aria-label': `Delete obstacle ${i + 1}`,
              onclick: () => refs.sceneActions.deleteObstacle(i),
            },
            'Delete',
          ),
        );
        for (const b of item.querySelectorAll('button')) b.disabled = disabled;
        return item;
      }),
    );
    refs.obstacleList.dataset.key = listKey;
    // Keep the keyboard where it was: on the same entry, or the list's next one after a delete.
    if (hadFocus !== null) {
      const buttons = [...refs.obstacleList.querySelectorAll('button')];
      const same = buttons.find((b) => b.dataset.index === hadFocus);
      const target = same ?? buttons[Math.min(buttons.length - 1, Number(String(hadFocus).replace('d', '')) * 2)] ?? refs.clearObstacles;
      target?.focus();
    }
  }
  write(refs.obstacleList, 'hidden', !draft.obstacles.length);
  updateObstacleFields(h, refs, state, write, focused, disabled);
  write(refs.noObstacles, 'hidden', draft.obstacles.length > 0);
  write(refs.clearObstacles, 'disabled', disabled || !draft.obstacles.length);

  const w = draft.workspace;
  const kind = w?.kind ?? '';
  write(refs.workspaceKind, 'value', kind);
  write(refs.workspaceKind, 'disabled', disabled);
  if (refs.workspaceFields.dataset.kind !== kind) {
    refs.workspaceInputs = (WORKSPACE_FIELDS[kind] ?? []).map(([label, read, change]) => {
      const input = h('input', {
        type: 'number',
        step: '0.1',
        'aria-label': `Workspace ${label}`,
        onchange: (e) => {
          const value = Number(e.target.value);
          const current = state.sceneDraft.workspace;
          if (e.target.value !== '' && Number.isFinite(value) && current) refs.sceneActions.setWorkspace(change(current, value));
        },
      });
      return { input, read, label };
    });
    refs.workspaceFields.replaceChildren(...refs.workspaceInputs.map(({ input, label }) => h('label', {}, h('span', {}, label), input)));
    refs.workspaceFields.dataset.kind = kind;
  }
  for (const { input, read } of refs.workspaceInputs ?? []) {
    if (input !== focused && w) write(input, 'value', fixed(read(w), 2));
    write(input, 'disabled', disabled);
  }
  if (refs.margin !== focused) write(refs.margin, 'value', draft.margin === null || draft.margin === undefined ? '' : String(draft.margin));
  write(refs.margin, 'placeholder', fixed(margin, 2));
  write(refs.margin, 'disabled', disabled);
  const defaultNote = state.shape.kind === 'sphere' ? 'default: the radius' : 'default: the body’s circumradius';
  write(refs.marginNote, 'textContent', draft.margin === null || draft.margin === undefined ? defaultNote : '');
  if (refs.sceneText !== focused) write(refs.sceneText, 'value', sceneJson(draft));
}

/** Why the goal being dragged stays where it is, or null. */
function goalRefusedWords(state) {
  const r = state.sceneEdit.goalRefused;
  if (!r) return null;
  if (r.reason === 'goal_outside_workspace') return 'The goal stays inside the workspace.';
  const margin = marginOf(state.sceneDraft.margin, state.shape, state.shapeInfo);
  return `The goal cannot go into obstacle ${r.obstacle + 1} or within its margin (${+margin.toPrecision(3)}).`;
}

/** The status line's words for a plan refused in its scene, or null (controls.js statusText). */
export function refusalStatus(state) {
  if (!state.refusal) return null;
  const margin = marginOf(state.sceneDraft.margin, state.shape, state.shapeInfo);
  const body = state.shape.kind === 'sphere' ? 'the ball' : bodyName(state.shape);
  return `Cannot plan: ${refusalWords(state.refusal, { margin, body })}`;
}


/** The view key's entries for the scene (list items; the swatches are playground.css's). */
export function sceneKeyMarkup() {
  return `
      <li><span class="sym obstacle" aria-hidden="true"></span><span><b>Grey shapes</b>, numbered: obstacles on the lower plate; <b>red</b>: the one a refused plan names.</span></li>
      <li><span class="sym band" aria-hidden="true"></span><span><b>Hatched band</b>: the margin round each obstacle, which the contact point keeps out of (the ball's equator would touch the obstacle at its edge).</span></li>
      <li><span class="sym outside" aria-hidden="true"></span><span><b>Dimmed plate</b>: outside the workspace, where the contact point may not go.</span></li>`;
}

/** Number fields of the selected obstacle (none selected: none). */
function updateObstacleFields(h, refs, state, write, focused, disabled) {
  const i = state.sceneEdit.selected;
  const o = state.sceneDraft.obstacles[i];
  const layout = o ? `${i}/${o.kind}` : '';
  if (refs.obstacleFields.dataset.layout !== layout) {
    refs.obstacleInputs = (o ? OBSTACLE_FIELDS[o.kind] ?? [] : []).map(([label, read, change]) => {
      const input = h('input', {
        type: 'number',
        step: '0.1',
        'aria-label': `Obstacle ${i + 1} ${label}`,
        onchange: (e) => {
          const value = Number(e.target.value);
          const current = state.sceneDraft.obstacles[i];
          if (e.target.value !== '' && Number.isFinite(value) && current) refs.sceneActions.replaceObstacle(i, change(current, value));
        },
      });
      return { input, read, label };
    });
    refs.obstacleFields.replaceChildren(...(refs.obstacleInputs ?? []).map(({ input, label }) => h('label', {}, h('span', {}, `${i + 1}: ${label}`), input)));
    refs.obstacleFields.dataset.layout = layout;
  }
  write(refs.obstacleFields, 'hidden', !o);
  for (const { input, read } of refs.obstacleInputs ?? []) {
    if (input !== focused && o) write(input, 'value', fixed(read(o), 2));
    write(input, 'disabled', disabled);
  }
}
