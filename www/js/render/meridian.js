// The controllability panel's diagram: the body's meridian, its singular
// sets and the contact point. Nothing here changes the state or calls the planner.

import { singularSets } from '../shapes.js';
import { meridianView } from '../views.js';
import { paintMeridian, paintMeridianAxes, sameKey } from './paint.js';

const SINGULAR = new WeakMap();

/** The singular sets of a shape_info, computed once per info. */
function singularOf(info) {
  if (!SINGULAR.has(info)) SINGULAR.set(info, singularSets(info));
  return SINGULAR.get(info);
}

/**
 * The controllability panel's diagram: the body's meridian with its
 * singular sets in red (tips, latitudes where k = 0; all of a cylinder or
 * cone), and the current lower contact point.
 */
export function createMeridianRenderer(canvas) {
  const ctx = canvas.getContext('2d');
  let width = 1;
  let height = 1;
  let dpr = 1;
  let drawn = null; // [info, contact x, y, z] of the last drawing: redraw only on change
  return {
    resize(cssWidth, cssHeight, pixelRatio) {
      width = Math.max(1, cssWidth);
      height = Math.max(1, cssHeight);
      dpr = pixelRatio;
      canvas.width = Math.round(width * dpr);
      canvas.height = Math.round(height * dpr);
      drawn = null;
    },
    render(state) {
      const info = state.shapeInfo;
      const contact = state.current?.contact;
      const key = [info, ...(contact ?? [])];
      if (sameKey(key, drawn)) return;
      drawn = key;
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.clearRect(0, 0, width, height);
      const view = meridianView(info, width, height);
      paintMeridianAxes(ctx, view);
      const singular = singularOf(info);
      paintMeridian(ctx, view, info, { singular });
      const n = info.rho.length - 1;
      const dot = (s, colour, radius) => {
        const i = Math.round(s * n);
        const [x, y] = view.toScreen(info.rho[i], info.h[i]);
        ctx.beginPath();
        ctx.arc(x, y, radius, 0, 2 * Math.PI);
        ctx.fillStyle = colour;
        ctx.fill();
      };
      for (const s of [...singular.tips, ...singular.circles]) dot(s, '#e03131', 4);
      if (contact) {
        // The contact point in its meridian plane: (distance from the axis, height).
        const [x, y] = view.toScreen(Math.hypot(contact[0], contact[1]), contact[2]);
        ctx.beginPath();
        ctx.arc(x, y, 5, 0, 2 * Math.PI);
        ctx.fillStyle = '#212529';
        ctx.fill();
        ctx.lineWidth = 2;
        ctx.strokeStyle = '#fff';
        ctx.stroke();
      }
    },
  };
}
