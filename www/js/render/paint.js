// Drawing pieces shared by more than one renderer: a body mesh placed and
// shaded (the 3D view and the goal-ball widget), a meridian curve and its
// axes (the profile editor and the controllability panel), and the key
// comparison that lets a renderer skip a frame that would look the same.
// Nothing here changes the state or calls the planner.

import { NEAR } from '../views.js';
import { applyMatrix, dot3, normalize3, sub3 } from '../quat.js';
import { curvatureSigns } from '../shapes.js';

/** The view's light: from the viewer's upper left, so shading reads the same however the camera is turned. */
function lightOf(view) {
  return normalize3([
    -0.45 * view.right[0] + 0.75 * view.up[0] - 0.5 * view.forward[0],
    -0.45 * view.right[1] + 0.75 * view.up[1] - 0.5 * view.forward[1],
    -0.45 * view.right[2] + 0.75 * view.up[2] - 0.5 * view.forward[2],
  ]);
}

/**
 * World positions of a body mesh's vertices, placed at origin `c` (world)
 * with rotation matrix `m` (body→world), scaled by `scale`; and their
 * screen positions. Null when the eye is too close to draw the body.
 */
export function placeBody(view, mesh, c, m, scale = 1) {
  const world = new Array(mesh.vertices.length);
  const screen = new Array(mesh.vertices.length);
  let x0 = Infinity;
  let y0 = Infinity;
  let x1 = -Infinity;
  let y1 = -Infinity;
  for (let k = 0; k < mesh.vertices.length; k++) {
    const w = applyMatrix(m, mesh.vertices[k]);
    const p = [c[0] + scale * w[0], c[1] + scale * w[1], c[2] + scale * w[2]];
    const s = view.project(p);
    if (s[2] < NEAR) return null;
    world[k] = p;
    screen[k] = s;
    if (s[0] < x0) x0 = s[0];
    if (s[0] > x1) x1 = s[0];
    if (s[1] < y0) y0 = s[1];
    if (s[1] > y1) y1 = s[1];
  }
  return { world, screen, box: [x0, y0, x1, y1] };
}

/**
 * Paint a body: mesh (shapes.js buildMesh) at origin c (world), rotation
 * matrix m (body→world), scaled by `scale`. Only patches facing the eye
 * are painted; a non-convex mesh is painted back to front.
 */
export function paintBody(ctx, view, mesh, c, m, scale = 1, placed = placeBody(view, mesh, c, m, scale)) {
  if (!placed) return; // the eye is too close to draw it
  const light = lightOf(view);
  const { screen } = placed;
  const visible = [];
  for (const patch of mesh.patches) {
    const n = applyMatrix(m, patch.normal);
    const a = applyMatrix(m, patch.anchor);
    const p = [c[0] + scale * a[0], c[1] + scale * a[1], c[2] + scale * a[2]];
    const toEye = normalize3(sub3(view.eye, p));
    if (dot3(n, toEye) <= 0) continue; // faces away from the eye
    visible.push({ patch, n, toEye, depth: mesh.convex ? 0 : dot3(sub3(p, view.eye), view.forward) });
  }
  if (!mesh.convex) visible.sort((x, y) => y.depth - x.depth);

  ctx.lineWidth = 0.8;
  ctx.lineJoin = 'round';
  // Shades are rounded to 1/48 steps, so that patches of one colour share a
  // path: a convex body is a few dozen fills instead of one per patch (the
  // cost of a frame is mostly the number of fills). A non-convex body is
  // painted patch by patch, back to front.
  const groups = new Map();
  for (const { patch, n, toEye } of visible) {
    const diffuse = Math.max(0, dot3(n, light));
    const half = normalize3([light[0] + toEye[0], light[1] + toEye[1], light[2] + toEye[2]]);
    const specular = 0.35 * Math.pow(Math.max(0, dot3(n, half)), 24);
    const shade = Math.round(48 * (0.5 + 0.55 * diffuse)) / 48;
    const spec = Math.round(48 * specular) / 48;
    const [R, G, B] = patch.rgb.map((k) => Math.min(255, Math.round(k * shade + 255 * spec)));
    const colour = `rgb(${R},${G},${B})`;
    if (!mesh.convex) {
      ctx.beginPath();
      patchPath(ctx, patch, screen);
      fillAndSeal(ctx, colour);
      continue;
    }
    let group = groups.get(colour);
    if (!group) groups.set(colour, (group = []));
    group.push(patch);
  }
  // Each patch is grown by half a pixel about its centre, so that
  // neighbours overlap and no seam shows: one fill per colour, no stroke.
  for (const [colour, patches] of groups) {
    ctx.beginPath();
    for (const patch of patches) grownPatchPath(ctx, patch, screen);
    ctx.fillStyle = colour;
    ctx.fill();
  }
}

function grownPatchPath(ctx, patch, screen) {
  const k = patch.corners;
  let cx = 0;
  let cy = 0;
  for (const i of k) {
    cx += screen[i][0];
    cy += screen[i][1];
  }
  cx /= k.length;
  cy /= k.length;
  k.forEach((i, j) => {
    const [x, y] = screen[i];
    const d = Math.hypot(x - cx, y - cy) || 1;
    const g = 1 + 0.6 / d;
    const px = cx + g * (x - cx);
    const py = cy + g * (y - cy);
    if (j === 0) ctx.moveTo(px, py);
    else ctx.lineTo(px, py);
  });
  ctx.closePath();
}

function patchPath(ctx, patch, screen) {
  patch.corners.forEach((k, i) => {
    const s = screen[k];
    if (i === 0) ctx.moveTo(s[0], s[1]);
    else ctx.lineTo(s[0], s[1]);
  });
  ctx.closePath();
}

/**
 * Fill the path; stroking it with the fill colour closes the hairline seams
 * that anti-aliasing leaves between neighbouring patches.
 */
function fillAndSeal(ctx, colour) {
  ctx.fillStyle = colour;
  ctx.fill();
  ctx.strokeStyle = colour;
  ctx.stroke();
}

/** Whether two redraw keys (arrays) hold the same values; `b` may be null (never drawn). */
export function sameKey(a, b) {
  return b !== null && a.length === b.length && a.every((x, i) => x === b[i]);
}

const SIGNS = new WeakMap();

/** Curvature signs of a shape_info's meridian, computed once per info. */
function signsOf(info) {
  if (!SIGNS.has(info)) SIGNS.set(info, curvatureSigns(info));
  return SIGNS.get(info);
}

/** Paint a meridian (and its mirror image, faint) from shape_info samples; concave parts red. */
export function paintMeridian(ctx, view, info, { mirror = true, width = 2, singular = null } = {}) {
  const { rho, h } = info;
  if (mirror) {
    ctx.beginPath();
    for (let i = 0; i < rho.length; i++) {
      const [x, y] = view.toScreen(-rho[i], h[i]);
      if (i === 0) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    }
    ctx.lineWidth = 1;
    ctx.strokeStyle = 'rgba(73,80,87,0.35)';
    ctx.stroke();
  }
  const signs = info.closed ? signsOf(info) : null;
  const bad = (i) => (singular?.everywhere ? true : signs ? signs[i] < 0 : false);
  ctx.lineCap = 'round';
  for (let i = 0; i < rho.length - 1; i++) {
    const [x0, y0] = view.toScreen(rho[i], h[i]);
    const [x1, y1] = view.toScreen(rho[i + 1], h[i + 1]);
    ctx.beginPath();
    ctx.moveTo(x0, y0);
    ctx.lineTo(x1, y1);
    ctx.lineWidth = bad(i) ? width + 2 : width;
    ctx.strokeStyle = bad(i) ? '#e03131' : '#1971c2';
    ctx.stroke();
  }
}

/** The symmetry axis and the equatorial line through the body origin. */
export function paintMeridianAxes(ctx, view) {
  const { scale } = view;
  ctx.beginPath();
  const [ax0, ay0] = view.toScreen(0, -scale);
  const [ax1, ay1] = view.toScreen(0, scale);
  ctx.moveTo(ax0, ay0);
  ctx.lineTo(ax1, ay1);
  const [ex0, ey0] = view.toScreen(-scale, 0);
  const [ex1, ey1] = view.toScreen(scale, 0);
  ctx.moveTo(ex0, ey0);
  ctx.lineTo(ex1, ey1);
  ctx.setLineDash([3, 3]);
  ctx.lineWidth = 1;
  ctx.strokeStyle = 'rgba(73,80,87,0.35)';
  ctx.stroke();
  ctx.setLineDash([]);
}
