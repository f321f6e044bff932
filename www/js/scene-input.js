// The scene editor's input on the 3D view: pointer gestures on the lower
// plate and keys, by the tool chosen (state.sceneEdit.tool, scene-model.js).
// Registered in the capture phase, before the view's own input (input.js):
// a gesture it takes (drawing, moving an obstacle, resizing the workspace)
// is not seen as an orbit; the goal ghost, the wheel and drags on the empty
// plate with the select tool are left to the view. Handlers change the
// editor's state or report request changes through `actions`; they never
// draw and never call the planner.
//
//   select   click an obstacle to select it, drag it to move it; drag the
//            workspace's edge (or a handle) to resize it; elsewhere: orbit
//   disc     drag from the centre out
//   rect     drag from corner to corner
//   polygon  click corners; click the first one, double-click or Enter to close
// Keys on the view: Delete or Backspace removes the selected obstacle (or
// the polygon's last corner), Enter closes a polygon, Escape cancels the
// drawing, then goes back to the select tool, then clears the selection.
//
// actions: {request(changes), enabled(): whether the scene may be edited now}.
// Returns a function that removes the listeners.

import { dragWorkspace, obstacleAt, polygonCorner, workspaceHandleAt } from './scene-edit.js';
import {
  addCorner,
  closePolygonChange,
  deleteObstacleChange,
  finishDrag,
  moveObstacleChange,
  previewDrag,
  removeCorner,
  selectObstacle,
  setPointer,
  setTool,
  workspaceChange,
} from './scene-model.js';
import { hitsBody, makeView } from './views.js';

/** Pixels within which a workspace edge, a polygon's first corner or an obstacle's edge is hit. */
const HIT_PX = 10;
/** A press that moves less than this many pixels is a click. */
const CLICK_PX = 4;

const RESIZE_CURSORS = { x0: 'ew-resize', x1: 'ew-resize', y0: 'ns-resize', y1: 'ns-resize', rim: 'ew-resize' };

export function attachSceneInput(canvas, state, actions) {
  let gesture = null; // {kind, pointerId, start: [sx, sy], ...}

  const view = () => makeView(state.camera, canvas.clientWidth, canvas.clientHeight);
  const local = (e) => {
    const box = canvas.getBoundingClientRect();
    return [e.clientX - box.left, e.clientY - box.top];
  };
  const plateAt = (v, [x, y]) => {
    const p = v.pointOnPlane(x, y, 0);
    return p ? [p[0], p[1]] : null;
  };
  /** World length of `px` pixels at plate point p. */
  const worldPx = (v, p, px) => {
    const a = v.project([p[0], p[1], 0]);
    const b = v.project([p[0] + state.unit, p[1], 0]);
    const c = v.project([p[0], p[1] + state.unit, 0]);
    const perUnit = Math.max(Math.hypot(b[0] - a[0], b[1] - a[1]), Math.hypot(c[0] - a[0], c[1] - a[1])) / state.unit;
    return perUnit > 0 ? px / perUnit : 0;
  };
  const overGoal = (v, [x, y]) => Boolean(state.current) && !state.locked && hitsBody(v, state.goalPose.centre, state.mesh.bound, x, y);
  const take = (e) => {
    e.stopImmediatePropagation();
    e.preventDefault();
  };

  function onPointerDown(e) {
    if (!actions.enabled() || (e.button !== 0 && e.pointerType === 'mouse') || gesture) return;
    const v = view();
    const s = local(e);
    const p = plateAt(v, s);
    if (!p || overGoal(v, s)) return;
    const tool = state.sceneEdit.tool;
    const draft = state.sceneDraft;
    const base = { pointerId: e.pointerId, start: s };
    if (tool === 'select') {
      const handle = workspaceHandleAt(draft.workspace, p, worldPx(v, p, HIT_PX));
      const index = handle ? -1 : obstacleAt(draft.obstacles, p, worldPx(v, p, 2));
      if (handle) gesture = { ...base, kind: 'workspace', handle, from: draft.workspace };
      else if (index >= 0) {
        selectObstacle(state, index);
        gesture = { ...base, kind: 'move', index, from: draft.obstacles[index], at: p, moved: false };
      } else {
        // Left to the view (an orbit); a click without motion clears the selection.
        gesture = { ...base, kind: 'orbit' };
        return;
      }
    } else if (tool === 'disc' || tool === 'rect') {
      gesture = { ...base, kind: 'drag', at: p };
    } else if (tool === 'polygon') {
      gesture = { ...base, kind: 'corner' };
    }
    canvas.setPointerCapture(e.pointerId);
    take(e);
  }

  function onPointerMove(e) {
    const v = view();
    const s = local(e);
    const p = plateAt(v, s);
    if (!gesture) {
      if (!actions.enabled()) return;
      // The view's own hover (input.js) would set the cursor back.
      if (hover(v, s, p)) e.stopImmediatePropagation();
      return;
    }
    if (e.pointerId !== gesture.pointerId || gesture.kind === 'orbit') return;
    take(e);
    if (!p) return;
    switch (gesture.kind) {
      case 'drag':
        previewDrag(state, gesture.at, p);
        break;
      case 'move': {
        if (!gesture.moved && Math.hypot(s[0] - gesture.start[0], s[1] - gesture.start[1]) < CLICK_PX) return;
        gesture.moved = true;
        canvas.style.cursor = 'grabbing';
        actions.request(moveObstacleChange(state, gesture.index, gesture.from, [p[0] - gesture.at[0], p[1] - gesture.at[1]]));
        break;
      }
      case 'workspace':
        actions.request(workspaceChange(state, dragWorkspace(gesture.from, gesture.handle, p, state.unit)));
        break;
      case 'corner':
        setPointer(state, p);
        break;
      default:
    }
  }

  function onPointerUp(e) {
    if (!gesture || e.pointerId !== gesture.pointerId) return;
    const g = gesture;
    gesture = null;
    const v = view();
    const s = local(e);
    const p = plateAt(v, s);
    const click = Math.hypot(s[0] - g.start[0], s[1] - g.start[1]) < CLICK_PX;
    if (g.kind === 'orbit') {
      if (click && e.type === 'pointerup' && state.sceneEdit.selected >= 0) selectObstacle(state, -1);
      return;
    }
    take(e);
    if (e.type === 'pointercancel') {
      state.sceneEdit.preview = null;
      setPointer(state, null);
      return;
    }
    if (g.kind === 'drag') actions.request(p ? finishDrag(state, g.at, p) : null);
    else if (g.kind === 'corner' && p) cornerClick(v, p);
    canvas.style.cursor = 'default';
  }

  /** A click with the polygon tool: a corner, or the polygon closed on its first corner. */
  function cornerClick(v, p) {
    const corners = state.sceneEdit.corners;
    if (corners.length >= 3) {
      const [fx, fy] = v.project([corners[0][0], corners[0][1], 0]);
      const [sx, sy] = v.project([p[0], p[1], 0]);
      if (Math.hypot(fx - sx, fy - sy) <= HIT_PX) {
        actions.request(closePolygonChange(state));
        return;
      }
    }
    const corner = polygonCorner(p, state.unit);
    const last = corners.at(-1);
    if (last && last[0] === corner[0] && last[1] === corner[1]) return; // a double click's second press
    addCorner(state, corner);
  }

  /** The cursor over plate point p; true when the editor set it. */
  function hover(v, s, p) {
    const tool = state.sceneEdit.tool;
    if (!p || overGoal(v, s)) return false;
    if (tool === 'polygon') {
      setPointer(state, p);
      canvas.style.cursor = 'crosshair';
    } else if (tool === 'disc' || tool === 'rect') {
      canvas.style.cursor = 'crosshair';
    } else {
      const draft = state.sceneDraft;
      const handle = workspaceHandleAt(draft.workspace, p, worldPx(v, p, HIT_PX));
      if (handle) canvas.style.cursor = RESIZE_CURSORS[handle] ?? (handle === 'x0y0' || handle === 'x1y1' ? 'nesw-resize' : 'nwse-resize');
      else if (obstacleAt(draft.obstacles, p, worldPx(v, p, 2)) >= 0) canvas.style.cursor = 'move';
      else return false;
    }
    return true;
  }

  function onDoubleClick(e) {
    if (!actions.enabled() || state.sceneEdit.tool !== 'polygon') return;
    take(e);
    actions.request(closePolygonChange(state));
  }

  function onKeyDown(e) {
    if (!actions.enabled()) return;
    const edit = state.sceneEdit;
    switch (e.key) {
      case 'Delete':
      case 'Backspace':
        if (edit.corners.length) removeCorner(state);
        else if (edit.selected >= 0) actions.request(deleteObstacleChange(state, edit.selected));
        else return;
        break;
      case 'Enter':
        if (edit.tool !== 'polygon' || !edit.corners.length) return;
        actions.request(closePolygonChange(state));
        break;
      case 'Escape':
        if (edit.corners.length || edit.preview) setTool(state, edit.tool);
        else if (edit.tool !== 'select') setTool(state, 'select');
        else if (edit.selected >= 0) selectObstacle(state, -1);
        else return;
        break;
      default:
        return;
    }
    e.preventDefault();
  }

  const listeners = [
    ['pointerdown', onPointerDown],
    ['pointermove', onPointerMove],
    ['pointerup', onPointerUp],
    ['pointercancel', onPointerUp],
    ['dblclick', onDoubleClick],
    ['keydown', onKeyDown],
  ];
  const options = { capture: true };
  for (const [type, fn] of listeners) canvas.addEventListener(type, fn, options);
  return () => {
    for (const [type, fn] of listeners) canvas.removeEventListener(type, fn, options);
  };
}
