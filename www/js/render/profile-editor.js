// The profile editor: the draft profile's meridian and its radius handles.
// Nothing here changes the state or calls the planner.

import { handleScreen, profileEditorView } from '../views.js';
import { paintMeridian, paintMeridianAxes } from './paint.js';

/**
 * The profile editor: the draft profile's meridian (the core's spline, from
 * shape_info; red where it is not convex), and its radius handles at equally
 * spaced polar angles. The active handle is ringed while the editor has focus.
 */
export function createProfileEditorRenderer(canvas) {
  const ctx = canvas.getContext('2d');
  let width = 1;
  let height = 1;
  let dpr = 1;
  return {
    resize(cssWidth, cssHeight, pixelRatio) {
      width = Math.max(1, cssWidth);
      height = Math.max(1, cssHeight);
      dpr = pixelRatio;
      canvas.width = Math.round(width * dpr);
      canvas.height = Math.round(height * dpr);
    },
    render(state) {
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.clearRect(0, 0, width, height);
      const { shape, info } = state.draft;
      if (shape.kind !== 'profile') return;
      const radii = shape.radii;
      const editor = state.profileEditor;
      const view = profileEditorView(radii, editor.scale, width, height);
      paintMeridianAxes(ctx, view);
      if (info) {
        paintMeridian(ctx, view, info);
      } else {
        // No spline (the radii were refused): straight lines between the handles.
        ctx.beginPath();
        radii.forEach((_, i) => {
          const [x, y] = handleScreen(view, radii, i);
          if (i === 0) ctx.moveTo(x, y);
          else ctx.lineTo(x, y);
        });
        ctx.lineWidth = 2;
        ctx.strokeStyle = '#e03131';
        ctx.stroke();
      }
      const focused = canvas.getRootNode().activeElement === canvas;
      radii.forEach((_, i) => {
        const [x, y] = handleScreen(view, radii, i);
        // The ray the handle slides on.
        const [ox, oy] = view.toScreen(0, 0);
        ctx.beginPath();
        ctx.moveTo(ox, oy);
        ctx.lineTo(x, y);
        ctx.lineWidth = 1;
        ctx.strokeStyle = 'rgba(73,80,87,0.12)';
        ctx.stroke();
        ctx.beginPath();
        ctx.arc(x, y, 5.5, 0, 2 * Math.PI);
        ctx.fillStyle = '#fff';
        ctx.fill();
        ctx.lineWidth = 2;
        ctx.strokeStyle = '#212529';
        ctx.stroke();
        if (i === editor.active && (focused || editor.dragging)) {
          ctx.beginPath();
          ctx.arc(x, y, 9, 0, 2 * Math.PI);
          ctx.lineWidth = 2;
          ctx.strokeStyle = '#c2255c';
          ctx.stroke();
        }
      });
    },
  };
}
