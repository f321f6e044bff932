// The scene in the playground's state: what the editor shows and how its
// edits become requests. model.js plans them like any other change; this
// module keeps the editor's side (state.sceneDraft, state.sceneEdit) and
// turns its gestures into request changes. Pure: no DOM, no wasm.
//
// The scene the editor shows (the draft) is the one last asked for, like
// the shape editor's: an obstacle drawn over the start is kept, drawn and
// named in the refusal, so that it can be moved or deleted; until the
// scene plans, the following requests carry it too. getState() and the
// hash give the accepted scene (the one the shown plan was made for).

import {
  closePolygon,
  discFromDrag,
  drawableScene,
  goalRefusal,
  marginOf,
  moveObstacle,
  obstacleWords,
  rectFromDrag,
  refusalOf,
  SCENE_KEYS,
  sceneBounds,
  TOOLS,
  workspaceAround,
} from './scene-edit.js';
import { scenePresetChanges } from './scene-presets.js';

/** The editor's part of a new state (state.js createState spreads it in). */
export function createSceneState() {
  return {
    // The accepted scene: what the shown plan was made for (request fields).
    workspace: null,
    obstacles: [],
    margin: null,
    // What the editor shows: the scene last asked for, accepted or not,
    // and why it was refused ({message, reason?, obstacle?}) or null.
    sceneDraft: { workspace: null, obstacles: [], margin: null, error: null },
    sceneAsked: false,
    // A plan refused in its scene: {reason, obstacle, message}, shown in
    // words and its obstacle highlighted (null after a good plan).
    refusal: null,
    // The editor: the tool, the selected obstacle, what is being drawn
    // (preview obstacle, polygon corners, the pointer), the goal refused
    // where it is dragged; `rev` counts changes (the view repaints on it).
    // `editable`: the element lets the view edit the scene (controls="full", not locked).
    sceneEdit: { tool: 'select', editable: false, selected: -1, preview: null, corners: [], pointer: null, goalRefused: null, problem: null, rev: 0 },
  };
}

/** The accepted scene's request fields (state.js acceptedRequest). */
export function acceptedScene(state) {
  return { workspace: state.workspace, obstacles: state.obstacles, margin: state.margin };
}

/** Whether a request change touches the scene. */
export function touchesScene(changes) {
  return SCENE_KEYS.some((k) => k in changes);
}

/** The scene the editor shows and edits. */
export function draftScene(state) {
  const d = state.sceneDraft;
  return { workspace: d.workspace, obstacles: d.obstacles, margin: d.margin };
}

/** The margin in force for what is drawn. */
export function draftMargin(state) {
  return marginOf(state.sceneDraft.margin, state.shape, state.shapeInfo);
}

/** Something the view shows of the scene changed: repaint. */
export function touch(state) {
  state.sceneEdit.rev++;
  state.dirty = true;
}

/**
 * After planWanted: the draft follows what was asked (when it can be
 * drawn), and a refusal is kept for the words and the highlight. On a
 * refused scene the wanted request keeps the draft's scene, so that the
 * next change (a goal moved) is planned with what the editor shows.
 * `wanted`: the request that was planned; `error`: the planner's error, or null.
 */
export function settleScene(state, wanted, error) {
  const asked = state.sceneAsked;
  state.sceneAsked = false;
  const scene = { workspace: wanted.workspace ?? null, obstacles: wanted.obstacles ?? [], margin: wanted.margin ?? null };
  if (!error) {
    state.sceneDraft = { ...acceptedScene(state), error: null };
    state.refusal = null;
  } else {
    const refusal = refusalOf(error);
    state.refusal = refusal ? { ...refusal, message: error.message } : null;
    if (asked && drawableScene(scene)) state.sceneDraft = { ...scene, error: error.message };
    const d = state.sceneDraft;
    const pending = d.error && JSON.stringify(draftScene(state)) !== JSON.stringify(acceptedScene(state));
    if (pending) state.wanted = { ...state.wanted, ...draftScene(state) };
    // The refusal's obstacle is one of the drawn ones only if the refused request had them.
    if (state.refusal && JSON.stringify(scene.obstacles) !== JSON.stringify(d.obstacles)) state.refusal.obstacle = null;
  }
  const e = state.sceneEdit;
  if (e.selected >= state.sceneDraft.obstacles.length) e.selected = -1;
  touch(state);
}

// ---- the editor's changes ---------------------------------------------------

/** Whether the view may edit the scene; when it may not, no tool, selection or drawing is kept. */
export function setEditable(state, editable) {
  const e = state.sceneEdit;
  if (e.editable === editable) return;
  e.editable = editable;
  if (!editable) Object.assign(e, { tool: 'select', selected: -1, preview: null, corners: [], problem: null });
  touch(state);
}

/** Choose a tool (unknown names: select); drawing in progress is dropped. */
export function setTool(state, tool) {
  const e = state.sceneEdit;
  e.tool = TOOLS.includes(tool) ? tool : 'select';
  e.preview = null;
  e.corners = [];
  e.problem = null;
  touch(state);
}

export function selectObstacle(state, index) {
  const n = state.sceneDraft.obstacles.length;
  state.sceneEdit.selected = index >= 0 && index < n ? index : -1;
  touch(state);
}

const withObstacles = (state, obstacles) => ({ ...draftScene(state), obstacles });

/** The request changes that add obstacle `o` (null: none); the new one is selected. */
export function addObstacleChange(state, o) {
  if (!o) return null;
  const obstacles = [...state.sceneDraft.obstacles, o];
  state.sceneEdit.selected = obstacles.length - 1;
  return withObstacles(state, obstacles);
}

/** The request changes that delete obstacle i (null when there is none). */
export function deleteObstacleChange(state, i) {
  const list = state.sceneDraft.obstacles;
  if (!(i >= 0 && i < list.length)) return null;
  const e = state.sceneEdit;
  e.selected = -1;
  return withObstacles(
    state,
    list.filter((_, j) => j !== i),
  );
}

/** Delete every obstacle. */
export function clearObstaclesChange(state) {
  state.sceneEdit.selected = -1;
  return withObstacles(state, []);
}

/** The request changes that replace obstacle i by `o`. */
export function replaceObstacleChange(state, i, o) {
  const list = state.sceneDraft.obstacles;
  if (!(i >= 0 && i < list.length)) return null;
  return withObstacles(
    state,
    list.map((x, j) => (j === i ? o : x)),
  );
}

/** Obstacle i moved by d from where it was at the grab (`from`). */
export function moveObstacleChange(state, i, from, d) {
  return replaceObstacleChange(state, i, moveObstacle(from, d, state.unit));
}

/** The workspace replaced (null: none). */
export function workspaceChange(state, workspace) {
  return { ...draftScene(state), workspace };
}

/** A workspace of `kind` ('box', 'disc', or '' for none) around what the scene holds. */
export function workspaceKindChange(state, kind) {
  if (!kind) return workspaceChange(state, null);
  const w = workspaceAround(kind, {
    start: state.start.position,
    goal: state.goal.position,
    obstacles: state.sceneDraft.obstacles,
    unit: state.unit,
  });
  return workspaceChange(state, w);
}

/** The margin: a number, or null for the body's default. */
export function marginChange(state, margin) {
  return { ...draftScene(state), margin };
}

/** A preset scene (scene-presets.js) with its start and goal, or null for an unknown id. */
export function presetSceneChange(state, id) {
  const changes = scenePresetChanges(id, state.unit);
  if (changes) state.sceneEdit.selected = -1;
  return changes;
}

// ---- drawing gestures ---------------------------------------------------------

/** The disc or rectangle being dragged from a to b (shown, not yet asked for). */
export function previewDrag(state, a, b) {
  const e = state.sceneEdit;
  e.preview = e.tool === 'disc' ? discFromDrag(a, b, state.unit) : e.tool === 'rect' ? rectFromDrag(a, b, state.unit) : null;
  touch(state);
}

/** The drag ended at b: the change that adds what was dragged (null if it was too small). */
export function finishDrag(state, a, b) {
  const e = state.sceneEdit;
  const o = e.tool === 'disc' ? discFromDrag(a, b, state.unit) : e.tool === 'rect' ? rectFromDrag(a, b, state.unit) : null;
  e.preview = null;
  touch(state);
  return addObstacleChange(state, o);
}

/** Where the pointer is over the plate (for the polygon's rubber band), or null. */
export function setPointer(state, p) {
  state.sceneEdit.pointer = p;
  if (state.sceneEdit.tool === 'polygon' && state.sceneEdit.corners.length) touch(state);
}

/** A polygon corner added at p. */
export function addCorner(state, p) {
  const e = state.sceneEdit;
  e.corners = [...e.corners, p];
  e.problem = null;
  touch(state);
}

/** The last corner removed. */
export function removeCorner(state) {
  const e = state.sceneEdit;
  e.corners = e.corners.slice(0, -1);
  e.problem = null;
  touch(state);
}

/**
 * Close the polygon being drawn: the change that adds it, or null (fewer
 * than three corners, or edges that cross: `sceneEdit.problem` says so and
 * the corners stay, to be fixed).
 */
export function closePolygonChange(state) {
  const e = state.sceneEdit;
  if (e.corners.length < 3) {
    e.problem = e.corners.length ? 'a polygon needs at least 3 corners' : null;
    touch(state);
    return null;
  }
  const closed = closePolygon(e.corners);
  if (closed.problem) {
    e.problem = `Not closed: ${closed.problem}. Backspace removes the last corner.`;
    touch(state);
    return null;
  }
  e.corners = [];
  e.problem = null;
  touch(state);
  return addObstacleChange(state, closed.obstacle);
}

// ---- the goal dropped into the scene --------------------------------------------

/**
 * Whether the goal may go to (x, y) in the drawn scene: true, or false
 * with `sceneEdit.goalRefused` set ({position, reason, obstacle?}) for the
 * view to show where and why.
 */
export function goalMayGo(state, x, y) {
  const e = state.sceneEdit;
  const refusal = goalRefusal(draftScene(state), [x, y], draftMargin(state), state.unit);
  const was = e.goalRefused;
  e.goalRefused = refusal ? { position: [x, y], ...refusal } : null;
  if (was || refusal) touch(state);
  return !refusal;
}

/** Whether the goal may be at p in the drawn scene (no state changes). */
export function goalFree(state, p) {
  return !goalRefusal(draftScene(state), p, draftMargin(state), state.unit);
}

/** The goal is let go: nothing refused is shown any more. */
export function releaseGoal(state) {
  if (!state.sceneEdit.goalRefused) return;
  state.sceneEdit.goalRefused = null;
  touch(state);
}

/** An extent {minX, maxX, minY, maxY} grown to hold the accepted scene: the plate and the framing show it all. */
export function extendToScene(state, extent) {
  const b = sceneBounds(acceptedScene(state), marginOf(state.margin, state.shape, state.shapeInfo));
  if (!b) return extent;
  return {
    minX: Math.min(extent.minX, b[0]),
    minY: Math.min(extent.minY, b[1]),
    maxX: Math.max(extent.maxX, b[2]),
    maxY: Math.max(extent.maxY, b[3]),
  };
}

const two = (x) => (Number(x.toFixed(2)) === 0 ? '0.00' : x.toFixed(2));

/** The scene in a sentence, for the view's description (words.js describeState), or ''. */
export function sceneWords(state) {
  const d = state.sceneDraft;
  const n = d.obstacles.length;
  const parts = [];
  const w = d.workspace;
  if (w?.kind === 'box') parts.push(`The contact point stays in a box from (${two(w.min[0])}, ${two(w.min[1])}) to (${two(w.max[0])}, ${two(w.max[1])}).`);
  if (w?.kind === 'disc') parts.push(`The contact point stays in a disc of radius ${two(w.radius)} about (${two(w.center[0])}, ${two(w.center[1])}).`);
  if (n) {
    const margin = marginOf(d.margin, state.shape, state.shapeInfo);
    const list = d.obstacles.map((o, i) => `${i + 1}, a ${obstacleWords(o)}`).join('; ');
    parts.push(`${n === 1 ? 'One obstacle' : `${n} obstacles`}, kept ${two(margin)} away: ${list}.`);
  }
  return parts.join(' ');
}
