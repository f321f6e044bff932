// Input: pointer, wheel and keyboard on the 3D view, the goal-ball widget
// and the profile editor. Handlers only change the camera (or an editor's
// view) in the state or report what the user asked for through `actions`
// (the element plans and redraws); they never draw and never call the
// planner. Screen ↔ world mappings come from views.js, the same ones the
// renderers draw with.

import { fromAxisAngle, fromTwoVectors, multiply, normalize } from './quat.js';
import { PROFILE_MAX, PROFILE_MIN } from './shapes.js';
import {
  clampCamera,
  goalBallPoint,
  goalBallView,
  handleRadiusAt,
  hitsBody,
  makeView,
  nearestHandle,
  plateDirections,
  profileEditorView,
  profileScale,
} from './views.js';

const ORBIT_PER_PIXEL = 0.008; // radians of camera turn per pixel dragged
const ORBIT_PER_KEY = (10 * Math.PI) / 180;
const ZOOM_PER_WHEEL_UNIT = 0.0015; // wheel deltaY is about 100 per notch
const ZOOM_PER_KEY = 1.15;
const TURN_PER_KEY = (15 * Math.PI) / 180;
const FINE_TURN_PER_KEY = (5 * Math.PI) / 180;

function localPoint(element, event) {
  const box = element.getBoundingClientRect();
  return [event.clientX - box.left, event.clientY - box.top];
}

/**
 * The 3D view: drag the goal ball to move the goal, drag elsewhere to orbit,
 * wheel or pinch to zoom. Keys (when focused): arrows move the goal, Shift+arrows
 * orbit, + and − zoom, Space plays or pauses, D describes the view in words.
 * While the page locks the goal (state.locked) a drag orbits and the arrows orbit.
 * actions: {setGoalPosition(x, y), grabGoal(isGrabbed), togglePlay(), describe()}.
 * Returns a function that removes the listeners.
 */
export function attachViewInput(canvas, state, actions) {
  const pointers = new Map(); // pointerId → last [x, y]
  let gesture = null; // {kind:'goal', offset} | {kind:'orbit'} | {kind:'pinch', spread, distance}

  const view = () => makeView(state.camera, canvas.clientWidth, canvas.clientHeight);

  function overGoal(x, y) {
    return Boolean(state.current) && !state.locked && hitsBody(view(), state.goalPose.centre, state.mesh.bound, x, y);
  }

  /** The body is dragged in the plane of its centre, so it stays under the pointer. */
  function planePoint(x, y) {
    return view().pointOnPlane(x, y, state.goalPose.centre[2]);
  }

  function userMovesCamera() {
    state.aim = null; // the user takes over from any automatic framing
    clampCamera(state.camera);
    state.dirty = true;
  }

  function onPointerDown(e) {
    if (e.button !== 0 && e.pointerType === 'mouse') return;
    canvas.setPointerCapture(e.pointerId);
    const p = localPoint(canvas, e);
    pointers.set(e.pointerId, p);
    if (pointers.size === 1) {
      const hit = overGoal(p[0], p[1]) && planePoint(p[0], p[1]);
      if (hit) {
        gesture = { kind: 'goal', offset: [state.goal.position[0] - hit[0], state.goal.position[1] - hit[1]] };
        actions.grabGoal(true);
      } else {
        gesture = { kind: 'orbit' };
      }
    } else if (pointers.size === 2) {
      if (gesture?.kind === 'goal') actions.grabGoal(false);
      const [a, b] = [...pointers.values()];
      gesture = { kind: 'pinch', spread: Math.hypot(a[0] - b[0], a[1] - b[1]) || 1, distance: state.camera.distance };
    }
    e.preventDefault();
  }

  function onPointerMove(e) {
    const p = localPoint(canvas, e);
    const last = pointers.get(e.pointerId);
    if (!last) {
      canvas.style.cursor = overGoal(p[0], p[1]) ? 'grab' : 'default';
      return;
    }
    pointers.set(e.pointerId, p);
    if (gesture?.kind === 'goal') {
      const hit = planePoint(p[0], p[1]);
      if (hit) actions.setGoalPosition(hit[0] + gesture.offset[0], hit[1] + gesture.offset[1]);
      canvas.style.cursor = 'grabbing';
    } else if (gesture?.kind === 'orbit') {
      state.camera.yaw -= (p[0] - last[0]) * ORBIT_PER_PIXEL;
      state.camera.pitch += (p[1] - last[1]) * ORBIT_PER_PIXEL;
      userMovesCamera();
    } else if (gesture?.kind === 'pinch' && pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const spread = Math.hypot(a[0] - b[0], a[1] - b[1]) || 1;
      state.camera.distance = (gesture.distance * gesture.spread) / spread;
      userMovesCamera();
    }
  }

  function onPointerUp(e) {
    if (!pointers.delete(e.pointerId)) return;
    if (gesture?.kind === 'goal') actions.grabGoal(false);
    // Lifting one finger of a pinch ends the gesture; the other finger does nothing more.
    gesture = null;
    canvas.style.cursor = 'default';
  }

  function onWheel(e) {
    e.preventDefault(); // zoom the view, not scroll the page
    state.camera.distance *= Math.exp(e.deltaY * ZOOM_PER_WHEEL_UNIT);
    userMovesCamera();
  }

  function onKeyDown(e) {
    const step = e.shiftKey ? 1 : 0.25; // in radii
    // Goal moves follow the screen: "up" is away from the viewer on the plate.
    const { ahead, side } = plateDirections(view());
    const moveGoal = (a, s) => {
      const r = state.unit;
      const [x, y] = state.goal.position;
      actions.setGoalPosition(x + r * (a * ahead[0] + s * side[0]), y + r * (a * ahead[1] + s * side[1]));
    };
    const orbit = e.shiftKey || state.locked;
    const camera = state.camera;
    switch (e.key) {
      case 'ArrowUp':
        if (orbit) camera.pitch += ORBIT_PER_KEY;
        else moveGoal(step, 0);
        break;
      case 'ArrowDown':
        if (orbit) camera.pitch -= ORBIT_PER_KEY;
        else moveGoal(-step, 0);
        break;
      case 'ArrowLeft':
        if (orbit) camera.yaw += ORBIT_PER_KEY;
        else moveGoal(0, -step);
        break;
      case 'ArrowRight':
        if (orbit) camera.yaw -= ORBIT_PER_KEY;
        else moveGoal(0, step);
        break;
      case '+':
      case '=':
        camera.distance /= ZOOM_PER_KEY;
        break;
      case '-':
      case '_':
        camera.distance *= ZOOM_PER_KEY;
        break;
      case ' ':
        actions.togglePlay();
        break;
      case 'd':
      case 'D':
        actions.describe?.();
        break;
      default:
        return;
    }
    const isArrow = e.key.startsWith('Arrow');
    if ((isArrow && orbit) || (!isArrow && e.key !== ' ' && e.key.toLowerCase() !== 'd')) userMovesCamera();
    e.preventDefault();
  }

  const listeners = [
    ['pointerdown', onPointerDown],
    ['pointermove', onPointerMove],
    ['pointerup', onPointerUp],
    ['pointercancel', onPointerUp],
    ['wheel', onWheel, { passive: false }],
    ['keydown', onKeyDown],
  ];
  for (const [type, fn, opts] of listeners) canvas.addEventListener(type, fn, opts);
  return () => {
    for (const [type, fn, opts] of listeners) canvas.removeEventListener(type, fn, opts);
  };
}

/**
 * The goal-ball widget, an arcball: the point of the ball under the pointer
 * follows the pointer. Keys: arrows turn the ball 15° about the screen's axes
 * (Shift: 5°), Page Up / Page Down about the line of sight.
 * actions: {setGoalOrientation(q)}. Returns a function that removes the listeners.
 */
export function attachGoalBallInput(canvas, state, actions) {
  let drag = null; // {pointerId, from: unit vector, orientation at grab}

  /** The world direction of the ball point under (x, y), or the nearest rim point. */
  const ballPoint = (x, y) => goalBallPoint(goalBallView(state.camera, canvas.clientWidth), x, y);

  function onPointerDown(e) {
    if (e.button !== 0 && e.pointerType === 'mouse') return;
    canvas.setPointerCapture(e.pointerId);
    const [x, y] = localPoint(canvas, e);
    drag = { pointerId: e.pointerId, from: ballPoint(x, y), orientation: state.goal.orientation };
    e.preventDefault();
  }

  function onPointerMove(e) {
    if (!drag || e.pointerId !== drag.pointerId) return;
    const [x, y] = localPoint(canvas, e);
    const turn = fromTwoVectors(drag.from, ballPoint(x, y));
    actions.setGoalOrientation(normalize(multiply(turn, drag.orientation)));
  }

  function onPointerUp(e) {
    if (drag && e.pointerId === drag.pointerId) drag = null;
  }

  function onKeyDown(e) {
    const v = goalBallView(state.camera, canvas.clientWidth);
    const angle = e.shiftKey ? FINE_TURN_PER_KEY : TURN_PER_KEY;
    // Signs chosen so the front of the ball moves the way the arrow points.
    const turns = {
      ArrowRight: [v.up, angle],
      ArrowLeft: [v.up, -angle],
      ArrowUp: [v.right, -angle],
      ArrowDown: [v.right, angle],
      PageUp: [v.forward, -angle],
      PageDown: [v.forward, angle],
    };
    const turn = turns[e.key];
    if (!turn) return;
    actions.setGoalOrientation(normalize(multiply(fromAxisAngle(turn[0], turn[1]), state.goal.orientation)));
    e.preventDefault();
  }

  const listeners = [
    ['pointerdown', onPointerDown],
    ['pointermove', onPointerMove],
    ['pointerup', onPointerUp],
    ['pointercancel', onPointerUp],
    ['keydown', onKeyDown],
  ];
  return listen(canvas, listeners);
}

/**
 * The profile editor: drag a handle along its ray to change that radius.
 * Keys: Up/Down pick the next handle to the north or south (Home/End: the
 * tips), Right/Left make the radius 0.05 larger or smaller (Shift: 0.01).
 * The frame's scale is frozen while a handle is dragged, so the handle
 * stays under the pointer. actions: {setProfileRadius(i, r)}.
 * Returns a function that removes the listeners.
 */
export function attachProfileInput(canvas, state, actions) {
  let drag = null; // {pointerId, index}
  const editor = state.profileEditor;
  const radii = () => (state.draft.shape.kind === 'profile' ? state.draft.shape.radii : null);
  const view = () => profileEditorView(radii(), editor.scale, canvas.clientWidth, canvas.clientHeight);
  const clamp = (r) => Math.min(PROFILE_MAX, Math.max(PROFILE_MIN, Math.round(r * 1000) / 1000));
  const nearest = (x, y) => nearestHandle(view(), radii(), x, y);
  /** Radius of handle i under the pointer: the pointer projected on the handle's ray. */
  const radiusAt = (i, x, y) => clamp(handleRadiusAt(view(), i, radii().length, x, y));

  function onPointerDown(e) {
    if (!radii() || (e.button !== 0 && e.pointerType === 'mouse')) return;
    const [x, y] = localPoint(canvas, e);
    const hit = nearest(x, y);
    if (hit.distance > 28) return;
    canvas.setPointerCapture(e.pointerId);
    editor.scale = profileScale(radii());
    editor.active = hit.index;
    editor.dragging = true;
    drag = { pointerId: e.pointerId, index: hit.index };
    state.dirty = true;
    e.preventDefault();
  }

  function onPointerMove(e) {
    const [x, y] = localPoint(canvas, e);
    if (!drag) {
      canvas.style.cursor = radii() && nearest(x, y).distance <= 28 ? 'grab' : 'default';
      return;
    }
    if (e.pointerId !== drag.pointerId) return;
    canvas.style.cursor = 'grabbing';
    const r = radiusAt(drag.index, x, y);
    if (r !== radii()[drag.index]) actions.setProfileRadius(drag.index, r);
  }

  function onPointerUp(e) {
    if (!drag || e.pointerId !== drag.pointerId) return;
    drag = null;
    editor.dragging = false;
    editor.scale = null; // re-fit the frame
    state.dirty = true;
  }

  function onKeyDown(e) {
    const r = radii();
    if (!r) return;
    const step = e.shiftKey ? 0.01 : 0.05;
    const i = Math.min(editor.active, r.length - 1);
    switch (e.key) {
      case 'ArrowUp':
        editor.active = Math.min(r.length - 1, i + 1);
        break;
      case 'ArrowDown':
        editor.active = Math.max(0, i - 1);
        break;
      case 'Home':
        editor.active = 0;
        break;
      case 'End':
        editor.active = r.length - 1;
        break;
      case 'ArrowRight':
        actions.setProfileRadius(i, clamp(r[i] + step));
        break;
      case 'ArrowLeft':
        actions.setProfileRadius(i, clamp(r[i] - step));
        break;
      default:
        return;
    }
    state.dirty = true;
    e.preventDefault();
  }

  const redraw = () => (state.dirty = true);
  const listeners = [
    ['pointerdown', onPointerDown],
    ['pointermove', onPointerMove],
    ['pointerup', onPointerUp],
    ['pointercancel', onPointerUp],
    ['keydown', onKeyDown],
    ['focus', redraw],
    ['blur', redraw],
  ];
  return listen(canvas, listeners);
}

/** Adds `[type, handler]` listeners to `target`; returns the function that removes them. */
function listen(target, listeners) {
  for (const [type, fn] of listeners) target.addEventListener(type, fn);
  return () => {
    for (const [type, fn] of listeners) target.removeEventListener(type, fn);
  };
}
