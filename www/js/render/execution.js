// The execution views of the "Execute with disturbances" panel: one small
// 3D view per run (open loop, and the chosen controller beside it), drawn
// from state.execution at its playback time. Each shows the lower plate,
// the planned centre path (dashed: where the ghost goes), the true path the
// disturbed ball took (thick where it has been), the ghost ball on the plan
// at the same moment, the true ball (painted by octants, drawn at its true
// size: a radius error shows), and the goal. While the two balls overlap,
// the ghost is only its dashed outline and the plan's orientation is drawn
// on the true ball as dashed octant borders: the rotation error is the
// distance between those and the ball's colour borders. Both views share one camera
// (the main view's direction), so they compare at a glance.
// Nothing here changes the state or calls the planner.

import { SCENE_THEMES } from '../palette.js';
import { applyMatrix, dot3, sub3, toMatrix } from '../quat.js';
import { executionFrame } from '../disturb.js';
import { makeView } from '../views.js';
import { paintBody, placeBody } from './paint.js';

/**
 * Colours of the runs' true paths: open loop, then the closed loop. Red
 * and blue, which stay apart for the common colour-vision deficiencies
 * (red and green would not); the captions name the runs as well.
 */
export const RUN_COLOURS = {
  light: ['#c92a2a', '#1864ab'],
  dark: ['#ff8787', '#74c0fc'],
};

const GHOST_ALPHA = 0.4;
const PITCH = (58 * Math.PI) / 180;
const HALF_FOV = (20 * Math.PI) / 180; // views.js's field of view, halved

/**
 * The camera of the execution views, seen from `yaw`: it frames the box
 * over every path (a radius around it, up to the top of the larger ball)
 * on a canvas of `width` × `height`. Perspective: fitted in a few steps
 * (scale the distance to the box's screen size, move the target under the
 * box's screen centre).
 */
export function executionCamera(execution, radius, yaw, width = 4, height = 3) {
  const [minX, maxX, minY, maxY] = pathsBox(execution);
  const top = 2 * radius * (1 + Math.max(0, ...execution.runs.map((r) => r.disturbance?.radius_error ?? 0)));
  const corners = [];
  for (const x of [minX - radius, maxX + radius]) {
    for (const y of [minY - radius, maxY + radius]) for (const z of [0, top]) corners.push([x, y, z]);
  }
  const half = Math.hypot(maxX - minX, maxY - minY) / 2 + 1.5 * radius;
  const camera = { yaw, pitch: PITCH, distance: half / Math.sin(HALF_FOV), target: [(minX + maxX) / 2, (minY + maxY) / 2, top / 4] };
  for (let step = 0; step < 4; step++) {
    const view = makeView(camera, width, height);
    let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
    for (const p of corners) {
      const [sx, sy] = view.project(p);
      [x0, y0, x1, y1] = [Math.min(x0, sx), Math.min(y0, sy), Math.max(x1, sx), Math.max(y1, sy)];
    }
    const under = view.pointOnPlane((x0 + x1) / 2, (y0 + y1) / 2, camera.target[2]);
    if (under) camera.target = [under[0], under[1], camera.target[2]];
    camera.distance *= Math.max((x1 - x0) / (0.94 * width), (y1 - y0) / (0.9 * height));
  }
  return camera;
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
  let camera = null; // fitted once per execution, size and direction
  let cameraFor = null;
  let cameraKeyText = '';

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
    const cameraKey = [ex.runs, state.camera.yaw, width, height].join();
    if (cameraFor !== ex.runs || cameraKey !== cameraKeyText) {
      cameraFor = ex.runs;
      cameraKeyText = cameraKey;
      camera = executionCamera(ex, r, state.camera.yaw, width, height);
    }
    const view = makeView(camera, width, height);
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
    // When they overlap, the ghost is only its outline, and the plan's
    // orientation now is drawn on the true ball as dashed octant borders:
    // how far they are from its colour borders is the rotation error.
    const mesh = state.mesh;
    const scale = 1 + (run.disturbance?.radius_error ?? 0);
    const ghost = { centre: [frame.ghost.position[0], frame.ghost.position[1], r], m: toMatrix(frame.ghost.orientation), scale: 1, ghost: true };
    const truth = { centre: [now.position[0], now.position[1], r * scale], m: toMatrix(now.orientation), scale, ghost: false };
    const overlap = Math.hypot(ghost.centre[0] - truth.centre[0], ghost.centre[1] - truth.centre[1]) < r * (1 + scale);
    const depth = (b) => view.toCamera(b.centre)[2];
    const bodies = [ghost, truth].sort((a, b) => depth(b) - depth(a));
    for (const b of bodies) {
      shadow(ctx, view, b.centre, r * b.scale, colours);
      if (!b.ghost) paintBody(ctx, view, mesh, b.centre, b.m, b.scale);
      else if (!overlap) paintGhost(view, mesh, b, colours);
    }
    if (overlap) {
      ghostOutline(view, mesh, ghost, colours);
      paintBorders(ctx, view, truth.centre, r * scale, ghost.m, colours.goal);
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
    ghostOutline(view, mesh, b, colours);
  }

  function ghostOutline(view, mesh, b, colours) {
    const [cx, cy, d] = view.project(b.centre);
    ctx.beginPath();
    ctx.arc(cx, cy, view.pixelRadius(mesh.bound * b.scale, d), 0, 2 * Math.PI);
    ctx.setLineDash([4, 3]);
    ctx.lineWidth = 1.4;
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

/** Body points of the ball's three octant borders (great circles in its x = 0, y = 0, z = 0 planes). */
const BORDERS = [0, 1, 2].map((axis) => {
  const pts = [];
  for (let k = 0; k <= 72; k++) {
    const a = (2 * Math.PI * k) / 72;
    const [c, s] = [Math.cos(a), Math.sin(a)];
    pts.push(axis === 0 ? [0, c, s] : axis === 1 ? [c, 0, s] : [c, s, 0]);
  }
  return pts;
});

/**
 * The octant borders of orientation `m` on a ball of `radius` at `centre`,
 * dashed, on its visible side only.
 */
function paintBorders(ctx, view, centre, radius, m, colour) {
  ctx.save();
  ctx.beginPath();
  for (const line of BORDERS) {
    let down = false;
    for (const p of line) {
      const n = applyMatrix(m, p);
      const w = [centre[0] + 1.01 * radius * n[0], centre[1] + 1.01 * radius * n[1], centre[2] + 1.01 * radius * n[2]];
      const facing = dot3(n, sub3(view.eye, w)) > 0;
      if (!facing) {
        down = false;
        continue;
      }
      const [sx, sy] = view.project(w);
      if (down) ctx.lineTo(sx, sy);
      else ctx.moveTo(sx, sy);
      down = true;
    }
  }
  ctx.setLineDash([5, 4]);
  ctx.lineWidth = 2;
  ctx.lineCap = 'round';
  ctx.strokeStyle = colour;
  ctx.stroke();
  ctx.restore();
}

function shadow(ctx, view, centre, radius, colours) {
  circle(ctx, view, centre[0], centre[1], 0.9 * radius, 24);
  ctx.fillStyle = `rgba(${colours.shadow},0.14)`;
  ctx.fill();
}
