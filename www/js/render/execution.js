// The execution views of the "Execute with disturbances" panel: one small
// 3D view per run (open loop, and the chosen controller beside it), drawn
// from state.execution at its playback time. Each shows the lower plate,
// the planned centre path (dashed: where the ghost goes), the true path the
// disturbed ball took (thick where it has been), the ghost ball on the plan
// at the same moment, the true ball (painted by octants, drawn at its true
// size: a radius error shows), and the goal. Both views share one camera
// (the main view's direction), so they compare at a glance.
// Nothing here changes the state or calls the planner.

import { SCENE_THEMES } from '../palette.js';
import { toMatrix } from '../quat.js';
import { executionFrame } from '../disturb.js';
import { makeView } from '../views.js';
import { paintBody, placeBody } from './paint.js';

/** Colours of the runs' true paths: open loop, then the closed loop. */
export const RUN_COLOURS = {
  light: ['#c92a2a', '#2b8a3e'],
  dark: ['#ff8787', '#69db7c'],
};

const GHOST_ALPHA = 0.4;
const PITCH = (52 * Math.PI) / 180;
const HALF_FOV = (20 * Math.PI) / 180; // views.js's field of view, halved

/** The camera of the execution views: the plate area of every path, seen from `yaw`. */
export function executionCamera(execution, radius, yaw) {
  const [minX, maxX, minY, maxY] = pathsBox(execution);
  const half = Math.hypot(maxX - minX, maxY - minY) / 2 + 1.6 * radius;
  return {
    yaw,
    pitch: PITCH,
    distance: half / Math.sin(HALF_FOV),
    target: [(minX + maxX) / 2, (minY + maxY) / 2, radius / 2],
  };
}

const BOXES = new WeakMap();

/** [minX, maxX, minY, maxY] of the ghost's and every run's path (once per execution). */
function pathsBox(execution) {
  if (BOXES.has(execution.runs)) return BOXES.get(execution.runs);
  let box = [Infinity, -Infinity, Infinity, -Infinity];
  for (const p of [execution.ghost.position, ...execution.runs.map((run) => run.position)]) {
    for (let i = 0; i < p.length; i += 2) {
      box = [Math.min(box[0], p[i]), Math.max(box[1], p[i]), Math.min(box[2], p[i + 1]), Math.max(box[3], p[i + 1])];
    }
  }
  BOXES.set(execution.runs, box);
  return box;
}

function strokePath(ctx, view, points, { colour, width, alpha = 1, dash = null }) {
  if (points.length < 2) return;
  ctx.beginPath();
  points.forEach(([x, y], i) => {
    const [sx, sy] = view.project([x, y, 0]);
    if (i === 0) ctx.moveTo(sx, sy);
    else ctx.lineTo(sx, sy);
  });
  ctx.globalAlpha = alpha;
  ctx.lineWidth = width;
  ctx.strokeStyle = colour;
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  if (dash) ctx.setLineDash(dash);
  ctx.stroke();
  ctx.setLineDash([]);
  ctx.globalAlpha = 1;
}

/** Points [x, y] of a track up to sample index `upto` (all when omitted), then `tail` if given. */
function trackPoints(position, upto = position.length / 2 - 1, tail = null) {
  const out = [];
  for (let i = 0; i <= upto; i++) out.push([position[2 * i], position[2 * i + 1]]);
  if (tail) out.push(tail);
  return out;
}

function circle(ctx, view, x, y, radius, n = 28) {
  ctx.beginPath();
  for (let k = 0; k <= n; k++) {
    const a = (2 * Math.PI * k) / n;
    const [sx, sy] = view.project([x + radius * Math.cos(a), y + radius * Math.sin(a), 0]);
    if (k === 0) ctx.moveTo(sx, sy);
    else ctx.lineTo(sx, sy);
  }
}

/**
 * Creates the renderer of one execution view on `canvas`; `index` is the
 * run it shows (0: open loop).
 */
export function createExecutionRenderer(canvas, index) {
  const ctx = canvas.getContext('2d');
  const layer = new OffscreenCanvas(1, 1); // the ghost, painted opaque then copied translucent
  const lctx = layer.getContext('2d');
  let width = 1;
  let height = 1;
  let dpr = 1;

  function resize(cssWidth, cssHeight, pixelRatio) {
    width = Math.max(1, cssWidth);
    height = Math.max(1, cssHeight);
    dpr = pixelRatio;
    for (const c of [canvas, layer]) {
      const w = Math.round(width * dpr);
      const h = Math.round(height * dpr);
      if (c.width !== w) c.width = w;
      if (c.height !== h) c.height = h;
    }
  }

  function render(state) {
    const ex = state.execution;
    const colours = SCENE_THEMES[state.theme] ?? SCENE_THEMES.light;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const sky = ctx.createLinearGradient(0, 0, 0, height);
    sky.addColorStop(0, colours.sky[0]);
    sky.addColorStop(1, colours.sky[1]);
    ctx.fillStyle = sky;
    ctx.fillRect(0, 0, width, height);
    const run = ex.runs?.[index];
    if (!run) return;
    const r = run.radius ?? state.unit;
    const view = makeView(executionCamera(ex, r, state.camera.yaw), width, height);
    const frame = executionFrame(ex);
    paintPlate(ctx, view, ex, r, colours);

    // The plan (the ghost's path), then the true path: all of it faint, the
    // part travelled so far thick.
    strokePath(ctx, view, trackPoints(ex.ghost.position), { colour: colours.start, width: 1.6, alpha: 0.8, dash: [5, 4] });
    const now = frame.runs[index];
    const colour = (RUN_COLOURS[state.theme] ?? RUN_COLOURS.light)[index === 0 ? 0 : 1];
    strokePath(ctx, view, trackPoints(run.position), { colour, width: 1.4, alpha: 0.35 });
    strokePath(ctx, view, trackPoints(run.position, now.index, now.position), { colour, width: 3.2 });

    // Start ring, goal crosshair.
    const [sx, sy] = [ex.ghost.position[0], ex.ghost.position[1]];
    circle(ctx, view, sx, sy, 0.25 * r);
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = colours.start;
    ctx.stroke();
    const goal = run.goal;
    circle(ctx, view, goal[0], goal[1], 0.25 * r);
    const g0 = view.project([goal[0] - 0.4 * r, goal[1], 0]);
    const g1 = view.project([goal[0] + 0.4 * r, goal[1], 0]);
    const g2 = view.project([goal[0], goal[1] - 0.4 * r, 0]);
    const g3 = view.project([goal[0], goal[1] + 0.4 * r, 0]);
    ctx.moveTo(g0[0], g0[1]);
    ctx.lineTo(g1[0], g1[1]);
    ctx.moveTo(g2[0], g2[1]);
    ctx.lineTo(g3[0], g3[1]);
    ctx.lineWidth = 2;
    ctx.strokeStyle = colours.goal;
    ctx.stroke();

    // The two balls, farther one first: the ghost on the plan, the true one.
    const mesh = state.mesh;
    const scale = 1 + (run.disturbance?.radius_error ?? 0);
    const ghost = { centre: [frame.ghost.position[0], frame.ghost.position[1], r], m: toMatrix(frame.ghost.orientation), scale: 1 };
    const truth = { centre: [now.position[0], now.position[1], r * scale], m: toMatrix(now.orientation), scale };
    const depth = (b) => view.toCamera(b.centre)[2];
    const bodies = [
      { ...ghost, ghost: true },
      { ...truth, ghost: false },
    ].sort((a, b) => depth(b) - depth(a));
    for (const b of bodies) {
      shadow(ctx, view, b.centre, r * b.scale, colours);
      if (b.ghost) paintGhost(view, mesh, b, colours);
      else paintBody(ctx, view, mesh, b.centre, b.m, b.scale);
    }
  }

  function paintGhost(view, mesh, b, colours) {
    const placed = placeBody(view, mesh, b.centre, b.m, b.scale);
    if (!placed) return;
    lctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    lctx.clearRect(0, 0, width, height);
    paintBody(lctx, view, mesh, b.centre, b.m, b.scale, placed);
    ctx.save();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.globalAlpha = GHOST_ALPHA;
    ctx.drawImage(layer, 0, 0);
    ctx.restore();
    const [cx, cy, d] = view.project(b.centre);
    ctx.beginPath();
    ctx.arc(cx, cy, view.pixelRadius(mesh.bound * b.scale, d), 0, 2 * Math.PI);
    ctx.setLineDash([4, 3]);
    ctx.lineWidth = 1.2;
    ctx.strokeStyle = colours.ghostOutline;
    ctx.stroke();
    ctx.setLineDash([]);
  }

  return { resize, render };
}

/** The lower plate: a square around every path, with a grid of one radius. */
function paintPlate(ctx, view, ex, r, colours) {
  const [x0, x1, y0, y1] = executionBox(ex, r);
  const corner = (x, y) => view.project([x, y, 0]);
  ctx.beginPath();
  [[x0, y0], [x1, y0], [x1, y1], [x0, y1]].forEach(([x, y], i) => {
    const [sx, sy] = corner(x, y);
    if (i === 0) ctx.moveTo(sx, sy);
    else ctx.lineTo(sx, sy);
  });
  ctx.closePath();
  ctx.fillStyle = colours.plate;
  ctx.fill();
  ctx.beginPath();
  for (let x = Math.ceil(x0 / r) * r; x <= x1 + 1e-9; x += r) {
    const [a, b] = [corner(x, y0), corner(x, y1)];
    ctx.moveTo(a[0], a[1]);
    ctx.lineTo(b[0], b[1]);
  }
  for (let y = Math.ceil(y0 / r) * r; y <= y1 + 1e-9; y += r) {
    const [a, b] = [corner(x0, y), corner(x1, y)];
    ctx.moveTo(a[0], a[1]);
    ctx.lineTo(b[0], b[1]);
  }
  ctx.lineWidth = 1;
  ctx.strokeStyle = colours.grid;
  ctx.stroke();
}

/** The plate area drawn: the paths' box with two radii around it, on whole cells. */
function executionBox(ex, r) {
  const [minX, maxX, minY, maxY] = pathsBox(ex);
  const lo = (v) => Math.floor(v / r - 2) * r;
  const hi = (v) => Math.ceil(v / r + 2) * r;
  return [lo(minX), hi(maxX), lo(minY), hi(maxY)];
}

function shadow(ctx, view, centre, radius, colours) {
  circle(ctx, view, centre[0], centre[1], 0.9 * radius, 24);
  ctx.fillStyle = `rgba(${colours.shadow},0.14)`;
  ctx.fill();
}
