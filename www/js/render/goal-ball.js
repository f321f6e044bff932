// The goal-ball widget: the goal orientation of the body, drawn as a unit
// ball would be. Nothing here changes the state or calls the planner.

import { toMatrix } from '../quat.js';
import { goalBallView } from '../views.js';
import { paintBody, sameKey } from './paint.js';

/**
 * The goal-ball widget: the goal orientation of the body (scaled to the
 * unit ball) seen from the main camera's direction, so turning it here
 * matches what the 3D view shows.
 */
export function createGoalBallRenderer(canvas) {
  const ctx = canvas.getContext('2d');
  let size = 1;
  let dpr = 1;
  let drawn = null;
  return {
    resize(cssSize, pixelRatio) {
      size = Math.max(1, cssSize);
      dpr = pixelRatio;
      canvas.width = canvas.height = Math.round(size * dpr);
      drawn = null;
    },
    render(state) {
      const { mesh } = state;
      const q = state.goalPose.orientation ?? state.goal.orientation;
      // Redrawn only when the goal, the body or the camera's direction changed (not while playing).
      const key = [mesh, ...q, state.camera.yaw, state.camera.pitch, size, dpr];
      if (sameKey(key, drawn)) return;
      drawn = key;
      const view = goalBallView(state.camera, size);
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.clearRect(0, 0, size, size);
      paintBody(ctx, view, mesh, [0, 0, 0], toMatrix(q), 1 / mesh.bound);
    },
  };
}
