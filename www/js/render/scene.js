// The 3D view: turns a playground state into pixels on two stacked 2D
// canvases. The back one holds what stands still while the body plays (the
// sky, the lower plate, the whole path drawn thin, the markers, the goal
// ghost when it is behind the body) and is repainted only when one of those
// changes (camera, plan, size, theme); the front one is cleared and painted
// every frame with what moves. A software-rasterised frame costs about what
// its fills cover, so most of the picture is not painted again while playing.
//
// There is no depth buffer, so the scene is painted back to front, which is
// simple here because the eye always looks down on the lower plate:
//   lower plate, shadows, centre trace, goal marker
//   → (upper plate, when the eye is below it)
//   → the two bodies (the body and the ghost goal), farther one first; a
//     convex body needs only its front-facing patches, in any order (a
//     non-convex mesh is painter-sorted)
//   → contact curve on the body → (upper plate, when the eye is above it).
// Bodies are surfaces of revolution meshed from the core's meridian samples
// (shapes.js); the ball is the same mesh as any other.
//
// Under the shortest planner the alternating plan's path is drawn faintly
// on the back canvas. A compare view (state.plans) draws every plan's path
// in its own colour and dash (palette.js planStyle), and every plan's body,
// ringed in its style and numbered as in the table, farther ones first; no
// upper plate there (each plan moves it otherwise). The upper plate is
// drawn at the height the sample gives (it rides up and down on an egg).
// Nothing here changes the state or calls the planner.

import { kindColour, planColour, planStyle, SCENE_THEMES, segmentColour } from '../palette.js';
import { PLANNER_LABELS } from '../plans.js';
import { applyMatrix, dot3, sub3, toMatrix } from '../quat.js';
import { octantBorders } from '../shapes.js';
import { segmentAt } from '../state.js';
import { makeView, NEAR } from '../views.js';
import { paintObstacles } from './obstacles.js';
import { paintBody, placeBody, sameKey } from './paint.js';

const GHOST_ALPHA = 0.42;
const SEE_THROUGH_ALPHA = 0.4;

/** Keep the part of a camera-space polygon in front of the near plane (Sutherland–Hodgman). */
function clipNear(points) {
  const out = [];
  for (let i = 0; i < points.length; i++) {
    const a = points[i];
    const b = points[(i + 1) % points.length];
    const aIn = a[2] >= NEAR;
    const bIn = b[2] >= NEAR;
    if (aIn) out.push(a);
    if (aIn !== bIn) out.push(lerpToNear(a, b));
  }
  return out;
}

function lerpToNear(a, b) {
  const s = (NEAR - a[2]) / (b[2] - a[2]);
  return [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), NEAR];
}

/** Add a world-space polygon to the current path (clipped at the near plane). */
function polygonPath(ctx, view, worldPoints) {
  const clipped = clipNear(worldPoints.map(view.toCamera));
  if (clipped.length < 3) return;
  clipped.forEach((c, i) => {
    const [x, y] = view.cameraToScreen(c);
    if (i === 0) ctx.moveTo(x, y);
    else ctx.lineTo(x, y);
  });
  ctx.closePath();
}

/** Add a world-space polyline to the current path, clipping each piece at the near plane. */
function polylinePath(ctx, view, worldPoints) {
  let prev = null;
  let penDown = false;
  for (const p of worldPoints) {
    const c = view.toCamera(p);
    if (prev) {
      let a = prev;
      let b = c;
      if (a[2] < NEAR && b[2] < NEAR) {
        penDown = false;
      } else {
        if (a[2] < NEAR) a = lerpToNear(a, b);
        if (b[2] < NEAR) b = lerpToNear(b, a);
        const sa = view.cameraToScreen(a);
        const sb = view.cameraToScreen(b);
        if (!penDown) ctx.moveTo(sa[0], sa[1]);
        ctx.lineTo(sb[0], sb[1]);
        penDown = b === c;
      }
    }
    prev = c;
  }
}

/** A horizontal circle (on a plate) as a world-space polygon. */
function horizontalCircle(x, y, z, radius, n = 32) {
  const pts = [];
  for (let k = 0; k < n; k++) {
    const a = (2 * Math.PI * k) / n;
    pts.push([x + radius * Math.cos(a), y + radius * Math.sin(a), z]);
  }
  return pts;
}

/** Convex hull (monotone chain) of 2D points [[x, y, ...]], counter-clockwise. */
function hull(points) {
  const p = [...points].sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (p.length < 3) return p;
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lower = [];
  for (const q of p) {
    while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], q) <= 0) lower.pop();
    lower.push(q);
  }
  const upper = [];
  for (let i = p.length - 1; i >= 0; i--) {
    const q = p[i];
    while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], q) <= 0) upper.pop();
    upper.push(q);
  }
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}


/**
 * A curve on the body (contactFrames: body points lifted off the surface,
 * and normals) at the body's pose, split into screen polylines by whether
 * each point faces the eye. `split(i)` may cut it further (segment, past).
 */
function curvePieces(view, frames, c, m, { back = false, split = null } = {}) {
  const { points, normals } = frames;
  const n = points.length / 3;
  const pieces = [];
  let piece = null;
  for (let i = 0; i < n; i++) {
    const d = applyMatrix(m, [normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]]);
    const q = applyMatrix(m, [points[3 * i], points[3 * i + 1], points[3 * i + 2]]);
    const p = [c[0] + q[0], c[1] + q[1], c[2] + q[2]];
    const facing = dot3(d, sub3(view.eye, p)) > 0;
    if (facing === back) {
      piece = null;
      continue;
    }
    const key = split ? split(i) : 0;
    if (!piece || piece.key !== key) {
      piece = { key, points: piece ? [piece.points.at(-1)] : [] };
      pieces.push(piece);
    }
    piece.points.push(view.project(p));
  }
  return pieces.filter((x) => x.points.length >= 2);
}

function strokeScreen(ctx, pts) {
  ctx.beginPath();
  pts.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(x, y) : ctx.lineTo(x, y)));
  ctx.stroke();
}

/**
 * The contact curve (body coordinates) drawn on the body at its current
 * pose; `back`: its hidden side (see-through). `plan` (a compare view's
 * plan) draws that plan's curve in its colour instead of the shown one's.
 */
function paintContactCurve(ctx, view, state, c, m, colours, back = false, plan = null) {
  const { trace, contactFrames } = plan ?? state;
  if (!contactFrames) return;
  const t = state.t;
  const segments = (plan ?? state).maneuver.segments;
  const colourOf = plan ? () => planColour(plan.planner, state.theme) : (seg) => segmentColour(segments[seg], seg);
  const pieces = curvePieces(view, contactFrames, c, m, {
    back,
    split: (i) => 2 * trace.segment[i] + (trace.t[i] <= t ? 1 : 0),
  });
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  // Each visible piece is drawn twice: a casing so it reads on every octant
  // colour, then the segment colour on top.
  for (const casing of back ? [false] : [true, false]) {
    for (const { key, points } of pieces) {
      const seg = key >> 1;
      const past = key & 1;
      const width = past ? 3 : 1.6;
      ctx.globalAlpha = back ? 0.8 : past ? 1 : 0.75;
      ctx.lineWidth = casing ? width + 2.5 : width;
      ctx.strokeStyle = casing ? colours.casing : colourOf(seg);
      if (back) ctx.setLineDash([4, 3]);
      strokeScreen(ctx, points);
      ctx.setLineDash([]);
    }
  }
  ctx.globalAlpha = 1;
}

/** An orientation's octant borders drawn on the body placed at c, m (visible side only). */
function paintFrameLines(ctx, view, lines, c, m, colour, { dash = null, width = 1.5, alpha = 1 } = {}) {
  if (!lines) return;
  ctx.save();
  ctx.globalAlpha = alpha;
  ctx.lineWidth = width;
  ctx.strokeStyle = colour;
  ctx.lineCap = 'round';
  if (dash) ctx.setLineDash(dash);
  for (const line of lines) for (const { points } of curvePieces(view, line, c, m)) strokeScreen(ctx, points);
  ctx.restore();
}

/** The numbers a camera's view depends on. */
function viewKey(camera) {
  return [camera.yaw, camera.pitch, camera.distance, ...camera.target];
}

/** World position of the body origin in a sample (the ball's centre when the module gives none). */
function centreOf(sample, unit) {
  return sample.centre ? sample.centre : [sample.position[0], sample.position[1], unit];
}

/** Whether the goal is (nearly) where the body starts: the ghost would hide in the body. */
function inPlace(state) {
  const [sx, sy] = state.start.position;
  const [gx, gy] = state.goal.position;
  return Math.hypot(gx - sx, gy - sy) < 0.5 * state.mesh.bound;
}

const FRAMES = new WeakMap();

/** Octant borders of a shape_info, computed once per info. */
function bordersOf(info) {
  if (!FRAMES.has(info)) FRAMES.set(info, octantBorders(info));
  return FRAMES.get(info);
}

/**
 * Creates the renderer of one playground; it draws on `back` and `front`,
 * two canvases of the same size, `front` on top.
 */
export function createSceneRenderer(back, front) {
  const bctx = back.getContext('2d');
  const ctx = front.getContext('2d');
  // Translucent bodies (the ghost; the body seen through) are painted opaque
  // on a layer, then copied translucent: painting translucent patches
  // directly would darken every seam.
  const ghostLayer = new OffscreenCanvas(1, 1);
  const ghostCtx = ghostLayer.getContext('2d');
  const bodyLayer = new OffscreenCanvas(1, 1);
  const bodyCtx = bodyLayer.getContext('2d');
  let width = 1;
  let height = 1;
  let dpr = 1;
  let ghostFor = null; // what the ghost was placed for (see render)
  let ghostPlaced = null;
  let ghostPainted = false;
  let backFor = null; // what the back canvas shows
  const floorLayer = new OffscreenCanvas(1, 1); // the sky and the lower plate
  const floorCtx = floorLayer.getContext('2d');
  let floorFor = null;
  let legendEnd = 10; // where the legend on the back canvas ends (the playhead's text follows)

  function resize(cssWidth, cssHeight, pixelRatio) {
    width = Math.max(1, cssWidth);
    height = Math.max(1, cssHeight);
    dpr = pixelRatio;
    const w = Math.round(width * dpr);
    const h = Math.round(height * dpr);
    for (const c of [back, front, ghostLayer, bodyLayer, floorLayer]) {
      if (c.width !== w) c.width = w;
      if (c.height !== h) c.height = h;
    }
    ghostFor = null;
    backFor = null;
    floorFor = null;
  }

  /** Copy the device-pixel box `box` (CSS pixels) of a layer onto ctx at alpha. */
  function blit(layer, box, alpha) {
    const [x0, y0, x1, y1] = deviceBox(box);
    if (x1 <= x0 || y1 <= y0) return;
    ctx.save();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.globalAlpha = alpha;
    ctx.drawImage(layer, x0, y0, x1 - x0, y1 - y0, x0, y0, x1 - x0, y1 - y0);
    ctx.restore();
  }

  function deviceBox([bx0, by0, bx1, by1]) {
    const margin = 4; // for anti-aliasing
    return [
      Math.max(0, Math.floor((bx0 - margin) * dpr)),
      Math.max(0, Math.floor((by0 - margin) * dpr)),
      Math.min(front.width, Math.ceil((bx1 + margin) * dpr)),
      Math.min(front.height, Math.ceil((by1 + margin) * dpr)),
    ];
  }

  /** Paint a body on a layer (cleared in its box first). */
  function paintOnLayer(layerCtx, view, mesh, centre, m, placed) {
    const [x0, y0, x1, y1] = deviceBox(placed.box);
    layerCtx.setTransform(dpr, 0, 0, dpr, 0, 0);
    layerCtx.clearRect(x0 / dpr, y0 / dpr, (x1 - x0) / dpr, (y1 - y0) / dpr);
    paintBody(layerCtx, view, mesh, centre, m, 1, placed);
  }

  function render(state) {
    const colours = SCENE_THEMES[state.theme] ?? SCENE_THEMES.light;
    const view = makeView(state.camera, width, height);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, width, height);
    if (!state.current) {
      paintBack(state, view, colours, null);
      return;
    }
    if (state.plans.length) {
      renderCompare(state, view, colours);
      return;
    }
    const { mesh } = state;
    const cur = state.current;
    const centre = centreOf(cur, state.unit);
    const goalCentre = state.goalPose.centre;
    const plateZ = cur.plate_height ?? 2 * state.unit;
    const eyeAbovePlate = view.eye[2] > plateZ;
    const m = toMatrix(cur.orientation);
    const gm = toMatrix(state.goalPose.orientation ?? state.goal.orientation);
    const body = placeBody(view, mesh, centre, m);
    // The ghost stands still while the body plays: placed (and painted)
    // again only when it or the camera moved.
    const ghost = placeGhost(state, view, gm);
    const apart = Math.hypot(centre[0] - goalCentre[0], centre[1] - goalCentre[1]) >= 2 * mesh.bound;
    const ghostBehind = apart && view.toCamera(goalCentre)[2] > view.toCamera(centre)[2];
    paintBack(state, view, colours, { ghost, goalCentre, gm, ghostBehind });

    paintShadow(ctx, view, body, centre, 0.14, colours, mesh.sphere ? mesh.bound : null);
    if (state.trace) paintTrace(ctx, view, state, colours, { past: true });
    if (!eyeAbovePlate) paintUpperPlate(ctx, view, state, plateZ, body, colours);

    const paintActual = () => {
      if (!body) return;
      if (state.seeThrough) {
        if (state.trace) paintContactCurve(ctx, view, state, centre, m, colours, true);
        paintOnLayer(bodyCtx, view, mesh, centre, m, body);
        blit(bodyLayer, body.box, SEE_THROUGH_ALPHA);
      } else {
        paintBody(ctx, view, mesh, centre, m, 1, body);
      }
      if (state.trace) paintContactCurve(ctx, view, state, centre, m, colours);
    };
    const paintGhostBody = () => {
      if (!ghost) return;
      if (!ghostPainted) {
        paintOnLayer(ghostCtx, view, mesh, goalCentre, gm, ghost);
        ghostPainted = true;
      }
      blit(ghostLayer, ghost.box, GHOST_ALPHA);
    };
    const paintGhost = () => {
      paintGhostBody();
      paintGhostOutline(view, state, ghost, goalCentre, colours);
    };
    if (apart) {
      // Two separate bodies: the farther one first (a ghost behind is on the back canvas).
      if (ghostBehind) paintGhostOutline(view, state, ghost, goalCentre, colours);
      paintActual();
      if (!ghostBehind) paintGhost();
    } else {
      // Overlapping (a goal in place, or the end of the maneuver): a
      // translucent ghost over the body would blend two orientations into
      // one picture, so the body hides the ghost, and the goal's
      // orientation is drawn on the body as its octant borders (dashed).
      paintGhostBody();
      paintActual();
      paintGhostOutline(view, state, ghost, goalCentre, colours);
      if (inPlace(state) && body) {
        const borders = bordersOf(state.shapeInfo);
        // Where it started (faint), once it has moved; where it must end up (dashed).
        if (state.t > 0) paintFrameLines(ctx, view, borders, centre, toMatrix(state.start.orientation), colours.frame, { width: 1.2, alpha: 0.55 });
        if (state.t < state.duration) paintFrameLines(ctx, view, borders, centre, gm, colours.goal, { dash: [5, 4], width: 2 });
      }
    }

    if (eyeAbovePlate) paintUpperPlate(ctx, view, state, plateZ, body, colours);
    if (state.maneuver) paintPlayhead(ctx, state, colours, legendEnd, legendY(width));
  }

  /** The ghost's placement, kept while it and the camera stand still. */
  function placeGhost(state, view, gm) {
    const goalCentre = state.goalPose.centre;
    const ghostKey = [state.mesh, ...gm, ...goalCentre, ...viewKey(state.camera), width, height, dpr];
    if (!sameKey(ghostKey, ghostFor)) {
      ghostFor = ghostKey;
      ghostPlaced = placeBody(view, state.mesh, goalCentre, gm);
      ghostPainted = false;
    }
    return ghostPlaced;
  }

  /**
   * A compare view: every plan's path (thin on the back canvas, thick
   * where its body has been), then the bodies and the ghost, farther first
   * (a body on the goal hides the ghost); each body ringed in its plan's
   * style and numbered.
   */
  function renderCompare(state, view, colours) {
    const { mesh } = state;
    const goalCentre = state.goalPose.centre;
    const gm = toMatrix(state.goalPose.orientation ?? state.goal.orientation);
    const ghost = placeGhost(state, view, gm);
    paintBack(state, view, colours, { ghost, goalCentre, gm, ghostBehind: false });
    const bodies = state.plans.map((plan, i) => {
      const cur = plan.current ?? state.current;
      const centre = centreOf(cur, state.unit);
      const m = toMatrix(cur.orientation);
      return { plan, i, centre, m, placed: placeBody(view, mesh, centre, m), depth: view.toCamera(centre)[2] };
    });
    for (const b of bodies) paintShadow(ctx, view, b.placed, b.centre, 0.12, colours, mesh.sphere ? mesh.bound : null);
    state.plans.forEach((plan) => paintPlanPath(ctx, view, state, plan, colours, { past: true }));
    // Farther first; a body on the goal after the ghost, which it hides.
    const ghostDepth = view.toCamera(goalCentre)[2];
    const items = bodies.map((b) => {
      const onGoal = Math.hypot(b.centre[0] - goalCentre[0], b.centre[1] - goalCentre[1]) < 2 * mesh.bound;
      return { ...b, order: onGoal ? Math.min(b.depth, ghostDepth - 1e-6) : b.depth };
    });
    items.push({ ghost: true, order: ghostDepth });
    items.sort((a, b) => b.order - a.order);
    for (const item of items) {
      if (item.ghost) {
        if (!ghost) continue;
        if (!ghostPainted) {
          paintOnLayer(ghostCtx, view, mesh, goalCentre, gm, ghost);
          ghostPainted = true;
        }
        blit(ghostLayer, ghost.box, GHOST_ALPHA);
        paintGhostOutline(view, state, ghost, goalCentre, colours);
        continue;
      }
      if (!item.placed) continue;
      if (state.seeThrough) continue; // below, all together
      paintBody(ctx, view, mesh, item.centre, item.m, 1, item.placed);
      paintContactCurve(ctx, view, state, item.centre, item.m, colours, false, item.plan);
      paintPlanRing(ctx, view, state, item, colours);
    }
    if (!state.seeThrough) return;
    // See-through: the bodies painted opaque on one layer (farther first),
    // copied translucent once, so that bodies in one place (at the start,
    // on the goal) do not stack up into an opaque one; then their curves and rings.
    const shown = items.filter((item) => !item.ghost && item.placed);
    if (!shown.length) return;
    const box = shown.reduce(
      (b, { placed: { box: p } }) => [Math.min(b[0], p[0]), Math.min(b[1], p[1]), Math.max(b[2], p[2]), Math.max(b[3], p[3])],
      [Infinity, Infinity, -Infinity, -Infinity],
    );
    const [x0, y0, x1, y1] = deviceBox(box);
    bodyCtx.setTransform(dpr, 0, 0, dpr, 0, 0);
    bodyCtx.clearRect(x0 / dpr, y0 / dpr, (x1 - x0) / dpr, (y1 - y0) / dpr);
    for (const item of shown) paintContactCurve(ctx, view, state, item.centre, item.m, colours, true, item.plan);
    for (const item of shown) paintBody(bodyCtx, view, mesh, item.centre, item.m, 1, item.placed);
    blit(bodyLayer, box, SEE_THROUGH_ALPHA);
    for (const item of shown) {
      paintContactCurve(ctx, view, state, item.centre, item.m, colours, false, item.plan);
      paintPlanRing(ctx, view, state, item, colours);
    }
  }

  /** A compare view's body: a ring in its plan's colour and dash, and its number on a tag. */
  function paintPlanRing(ctx, view, state, { plan, i, centre, placed }, colours) {
    const colour = planColour(plan.planner, state.theme);
    const [sx, sy, depth] = view.project(centre);
    const rho = state.mesh.sphere ? view.pixelRadius(state.mesh.bound, depth) + 2 : null;
    ctx.beginPath();
    if (rho) ctx.arc(sx, sy, rho, 0, 2 * Math.PI);
    else {
      hull(placed.screen).forEach(([x, y], k) => (k === 0 ? ctx.moveTo(x, y) : ctx.lineTo(x, y)));
      ctx.closePath();
    }
    ctx.lineWidth = 2.5;
    ctx.lineCap = 'round';
    ctx.strokeStyle = colour;
    ctx.setLineDash(planStyle(plan.planner).dash);
    ctx.stroke();
    ctx.setLineDash([]);
    // Tags around the rim, each plan at its own angle, so bodies that meet (at the start, on the goal) stay readable.
    const r = rho ?? Math.max(placed.box[2] - placed.box[0], placed.box[3] - placed.box[1]) / 2;
    const a = (-50 + 32 * i) * (Math.PI / 180);
    const tx = sx + (r + 2) * Math.cos(a);
    const ty = sy - (r + 2) * Math.sin(a);
    ctx.beginPath();
    ctx.arc(tx, ty, 8, 0, 2 * Math.PI);
    ctx.fillStyle = colour;
    ctx.fill();
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = colours.casing;
    ctx.stroke();
    ctx.font = 'bold 11px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillStyle = colours.tagText;
    ctx.fillText(String(i + 1), tx, ty + 0.5);
    ctx.textAlign = 'start';
  }

  /** The back canvas: repainted only when what it shows changed. */
  function paintBack(state, view, colours, ghostInfo) {
    const key = [
      ...viewKey(state.camera), width, height, dpr, state.theme, state.maneuver, state.trace, state.mesh, state.plans, state.reference,
      ...state.start.position, ...state.goal.position, state.unplannable, state.current ? 1 : 0,
      ghostInfo?.ghostBehind ?? null, ghostInfo?.ghost ?? null, state.goalGrabbed, state.sceneEdit.rev,
    ];
    if (sameKey(key, backFor)) return;
    backFor = key;
    // The sky and the lower plate change only with the camera and the
    // plate's extent (whole cells): while the goal is dragged (a new plan
    // per move) they are copied from their own layer, not painted again.
    const plate = state.current ? plateBounds(state) : null;
    const floorKey = [...viewKey(state.camera), width, height, dpr, state.theme, state.unit, ...(plate ?? [])];
    if (!sameKey(floorKey, floorFor)) {
      floorFor = floorKey;
      floorCtx.setTransform(dpr, 0, 0, dpr, 0, 0);
      const sky = floorCtx.createLinearGradient(0, 0, 0, height);
      sky.addColorStop(0, colours.sky[0]);
      sky.addColorStop(1, colours.sky[1]);
      floorCtx.fillStyle = sky;
      floorCtx.fillRect(0, 0, width, height);
      if (plate) paintLowerPlate(floorCtx, view, state, colours, plate);
    }
    bctx.setTransform(1, 0, 0, 1, 0, 0);
    bctx.drawImage(floorLayer, 0, 0);
    bctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    if (!state.current) return;
    paintObstacles(bctx, view, state, state.theme, plate);
    if (ghostInfo?.ghost) paintShadow(bctx, view, ghostInfo.ghost, ghostInfo.goalCentre, 0.05, colours, state.mesh.sphere ? state.mesh.bound : null);
    if (state.reference) paintReference(bctx, view, state, colours);
    if (state.plans.length) for (const plan of state.plans) paintPlanPath(bctx, view, state, plan, colours, { past: false });
    else if (state.trace) paintTrace(bctx, view, state, colours, { past: false });
    paintMarkers(bctx, view, state, colours);
    if (state.plans.length) paintCompareLegend(bctx, state, colours, legendY(width), width);
    else if (state.maneuver) legendEnd = paintLegend(bctx, state, colours, legendY(width));
    if (ghostInfo?.ghostBehind && ghostInfo.ghost) {
      ghostCtx.setTransform(dpr, 0, 0, dpr, 0, 0);
      paintOnLayer(ghostCtx, view, state.mesh, ghostInfo.goalCentre, ghostInfo.gm, ghostInfo.ghost);
      ghostPainted = true;
      const [x0, y0, x1, y1] = deviceBox(ghostInfo.ghost.box);
      if (x1 > x0 && y1 > y0) {
        bctx.save();
        bctx.setTransform(1, 0, 0, 1, 0, 0);
        bctx.globalAlpha = GHOST_ALPHA;
        bctx.drawImage(ghostLayer, x0, y0, x1 - x0, y1 - y0, x0, y0, x1 - x0, y1 - y0);
        bctx.restore();
      }
    }
  }

  /** A dashed outline says "the body should end up here"; solid while dragged. */
  function paintGhostOutline(view, state, ghost, centre, colours) {
    if (!ghost) return;
    ctx.beginPath();
    if (state.mesh.sphere) {
      const [sx, sy, depth] = view.project(centre);
      ctx.arc(sx, sy, view.pixelRadius(state.mesh.bound, depth), 0, 2 * Math.PI);
    } else {
      hull(ghost.screen).forEach(([x, y], i) => (i === 0 ? ctx.moveTo(x, y) : ctx.lineTo(x, y)));
      ctx.closePath();
    }
    ctx.setLineDash(state.goalGrabbed ? [] : [5, 4]);
    ctx.lineWidth = state.goalGrabbed ? 2.5 : 1.5;
    ctx.strokeStyle = state.goalGrabbed ? colours.goal : colours.ghostOutline;
    ctx.stroke();
    ctx.setLineDash([]);
  }

  /**
   * The whole picture on one canvas (for toBlob, toDataURL and print):
   * renders the state, then composes the back and front canvases.
   */
  function snapshot(state) {
    render(state);
    const out = new OffscreenCanvas(front.width, front.height);
    const o = out.getContext('2d');
    o.drawImage(back, 0, 0);
    o.drawImage(front, 0, 0);
    return out;
  }

  return { resize, render, snapshot };
}

/**
 * Grid spacing for a plate `span` long: one radius, or a 1-2-5 multiple of it
 * once that would mean more than 60 lines (a goal dragged far away).
 */
function gridStep(span, r) {
  let step = r;
  for (let k = 0; span / step > 60; k++) step *= k % 3 === 1 ? 2.5 : 2;
  return step;
}

/**
 * The lower plate's area [x0, x1, y0, y1]: it covers the maneuver with a
 * margin, and always the region around the origin, on whole grid cells of one radius.
 */
function plateBounds(state) {
  const r = state.unit;
  const { minX, maxX, minY, maxY } = state.extent;
  return [
    Math.floor(Math.min(minX, -4 * r) / r - 3) * r,
    Math.ceil(Math.max(maxX, 4 * r) / r + 3) * r,
    Math.floor(Math.min(minY, -4 * r) / r - 3) * r,
    Math.ceil(Math.max(maxY, 4 * r) / r + 3) * r,
  ];
}

function paintLowerPlate(ctx, view, state, colours, [x0, x1, y0, y1]) {
  const r = state.unit;

  ctx.beginPath();
  polygonPath(ctx, view, [[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]]);
  ctx.fillStyle = colours.plate;
  ctx.fill();

  const step = gridStep(Math.max(x1 - x0, y1 - y0), r);
  ctx.beginPath();
  for (let x = Math.ceil(x0 / step) * step; x <= x1 + 1e-9; x += step) polylinePath(ctx, view, [[x, y0, 0], [x, y1, 0]]);
  for (let y = Math.ceil(y0 / step) * step; y <= y1 + 1e-9; y += step) polylinePath(ctx, view, [[x0, y, 0], [x1, y, 0]]);
  ctx.lineWidth = 1;
  ctx.strokeStyle = colours.grid;
  ctx.stroke();

  // The axes through the origin, slightly stronger, to orient the viewer.
  ctx.beginPath();
  polylinePath(ctx, view, [[x0, 0, 0], [x1, 0, 0]]);
  polylinePath(ctx, view, [[0, y0, 0], [0, y1, 0]]);
  ctx.strokeStyle = colours.axes;
  ctx.stroke();
}

/** A soft shadow: the body's outline seen from above, shrunk a little towards its centre. */
function paintShadow(ctx, view, placed, centre, alpha, colours, sphere = null) {
  if (!placed) return;
  // A ball's outline from above is a circle: no hull to compute every frame.
  const outline = sphere
    ? horizontalCircle(centre[0], centre[1], 0, 0.9 * sphere, 24)
    : hull(placed.world).map(([x, y]) => [centre[0] + 0.9 * (x - centre[0]), centre[1] + 0.9 * (y - centre[1]), 0]);
  ctx.beginPath();
  polygonPath(ctx, view, outline);
  ctx.fillStyle = `rgba(${colours.shadow},${alpha})`;
  ctx.fill();
}

/**
 * The contact point's path on the lower plate (the ball's centre's). The
 * back canvas has all of it thin; each frame draws the part the body has
 * covered thick (`past`), with the knots on top.
 */
function paintTrace(ctx, view, state, colours, { past }) {
  const { trace, maneuver, t, current } = state;
  const pos = trace.position;
  const n = trace.t.length;
  const now = segmentAt(state, t);
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  for (let s = 0; s < maneuver.segments.length; s++) {
    if (past && s > now) break;
    const points = [];
    for (let i = 0; i < n; i++) {
      if (trace.segment[i] !== s) continue;
      if (past && s === now && trace.t[i] > t) break;
      points.push([pos[2 * i], pos[2 * i + 1], 0]);
    }
    const colour = segmentColour(maneuver.segments[s], s);
    if (past) {
      // Split exactly at the body, so the thick part ends under it.
      if (s === now) points.push([current.position[0], current.position[1], 0]);
      strokePolyline(ctx, view, points, colour, 4, 1);
    } else {
      strokePolyline(ctx, view, points, colour, 2, 0.55);
    }
  }
  if (!past) return;

  // Knots: where the plates must stop (a switch of heading between segments).
  for (const s of state.stops) {
    const i = trace.segment.indexOf(s);
    if (i < 0) continue;
    const [x, y, depth] = view.project([pos[2 * i], pos[2 * i + 1], 0]);
    if (depth < NEAR) continue;
    ctx.beginPath();
    ctx.arc(x, y, 3, 0, 2 * Math.PI);
    ctx.fillStyle = colours.knotFill;
    ctx.fill();
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = colours.knotStroke;
    ctx.stroke();
  }
}

function strokePolyline(ctx, view, points, colour, width, alpha) {
  if (points.length < 2) return;
  ctx.beginPath();
  polylinePath(ctx, view, points);
  ctx.globalAlpha = alpha;
  ctx.lineWidth = width;
  ctx.strokeStyle = colour;
  ctx.stroke();
  ctx.globalAlpha = 1;
}

/**
 * Under the shortest planner: the alternating plan for the same goal, its
 * whole path faint and dashed, with faint knots where its plate stops.
 */
function paintReference(ctx, view, state, colours) {
  const { trace, stops } = state.reference;
  const pos = trace.position;
  const points = [];
  for (let i = 0; i < trace.t.length; i++) points.push([pos[2 * i], pos[2 * i + 1], 0]);
  ctx.save();
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  ctx.setLineDash([6, 4]);
  strokePolyline(ctx, view, points, colours.reference, 2, 1);
  ctx.setLineDash([]);
  ctx.globalAlpha = 0.7;
  for (const s of stops) {
    const i = trace.segment.indexOf(s);
    if (i < 0) continue;
    const [x, y, depth] = view.project(points[i]);
    if (depth < NEAR) continue;
    ctx.beginPath();
    ctx.arc(x, y, 2.5, 0, 2 * Math.PI);
    ctx.lineWidth = 1.2;
    ctx.strokeStyle = colours.reference;
    ctx.stroke();
  }
  ctx.restore();
}

/**
 * A compare view's plan on the lower plate, in its colour and dash: all of
 * it thin (the back canvas), or (`past`) thick up to where its body is,
 * with knots where its plate stops.
 */
function paintPlanPath(ctx, view, state, plan, colours, { past }) {
  const { trace } = plan;
  const pos = trace.position;
  const points = [];
  for (let i = 0; i < trace.t.length; i++) {
    if (past && trace.t[i] > state.t) break;
    points.push([pos[2 * i], pos[2 * i + 1], 0]);
  }
  const cur = plan.current;
  if (past && cur && state.t < plan.duration) points.push([cur.position[0], cur.position[1], 0]);
  const colour = planColour(plan.planner, state.theme);
  ctx.save();
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  ctx.setLineDash(planStyle(plan.planner).dash);
  strokePolyline(ctx, view, points, colour, past ? 3.5 : 2, past ? 1 : 0.6);
  ctx.setLineDash([]);
  ctx.restore();
  if (!past) return;
  for (const s of plan.stops) {
    const i = trace.segment.indexOf(s);
    if (i < 0) continue;
    const [x, y, depth] = view.project([pos[2 * i], pos[2 * i + 1], 0]);
    if (depth < NEAR) continue;
    ctx.beginPath();
    ctx.arc(x, y, 3, 0, 2 * Math.PI);
    ctx.fillStyle = colours.knotFill;
    ctx.fill();
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = colour;
    ctx.stroke();
  }
}

/** Where the body started (a ring) and where it must go (a crosshair), marked on the lower plate. */
function paintMarkers(ctx, view, state, colours) {
  const r = state.unit;
  const [sx, sy] = state.start.position;
  const [gx, gy] = state.goal.position;
  ctx.beginPath();
  polygonPath(ctx, view, horizontalCircle(sx, sy, 0, 0.25 * r));
  ctx.lineWidth = 1.5;
  ctx.strokeStyle = colours.start;
  ctx.stroke();

  ctx.beginPath();
  polygonPath(ctx, view, horizontalCircle(gx, gy, 0, 0.25 * r));
  polylinePath(ctx, view, [[gx - 0.4 * r, gy, 0], [gx + 0.4 * r, gy, 0]]);
  polylinePath(ctx, view, [[gx, gy - 0.4 * r, 0], [gx, gy + 0.4 * r, 0]]);
  ctx.lineWidth = 2;
  ctx.strokeStyle = colours.goal;
  ctx.stroke();
}

/**
 * The upper plate at height z: a glass slab with edges and a thickness (so
 * it reads as a plate above the body, not a rectangle on the floor), a grid
 * that shows its motion, and its marker (the point that was above the start)
 * joined by a line to where the body touches it now.
 */
function paintUpperPlate(ctx, view, state, z, body, colours) {
  const r = state.unit;
  const [px, py] = state.current.plate;
  const h = state.plateHalfSize;
  const th = 0.12 * r;
  const corner = (i, zz) => {
    const sx = i === 0 || i === 3 ? -1 : 1;
    const sy = i < 2 ? -1 : 1;
    return [px + sx * h, py + sy * h, zz];
  };
  const bottom = [0, 1, 2, 3].map((i) => corner(i, z));
  const top = [0, 1, 2, 3].map((i) => corner(i, z + th));
  const eyeAbove = view.eye[2] > z + th;

  // The side faces the eye sees: a band along the near edges.
  ctx.beginPath();
  const outward = [[0, -1], [1, 0], [0, 1], [-1, 0]];
  for (let i = 0; i < 4; i++) {
    const j = (i + 1) % 4;
    const [ox, oy] = outward[i];
    const mid = [px + ox * h, py + oy * h, z];
    if (ox * (view.eye[0] - mid[0]) + oy * (view.eye[1] - mid[1]) <= 0) continue;
    polygonPath(ctx, view, [bottom[i], bottom[j], top[j], top[i]]);
  }
  ctx.fillStyle = colours.upperSide;
  ctx.fill();

  // No fill of the face itself: it covers half the view, and a
  // translucent fill that size is the most expensive thing in a frame.
  ctx.beginPath();
  polygonPath(ctx, view, top);
  polygonPath(ctx, view, bottom);
  for (let i = 0; i < 4; i++) polylinePath(ctx, view, [bottom[i], top[i]]);
  ctx.lineWidth = 1.2;
  ctx.strokeStyle = colours.upperEdge;
  ctx.stroke();

  const zz = eyeAbove ? z + th : z;
  const step = gridStep(2 * h, r);
  ctx.beginPath();
  for (let k = -h + step; k < h - 1e-9; k += step) {
    polylinePath(ctx, view, [[px + k, py - h, zz], [px + k, py + h, zz]]);
    polylinePath(ctx, view, [[px - h, py + k, zz], [px + h, py + k, zz]]);
  }
  ctx.lineWidth = 1;
  ctx.strokeStyle = colours.upperGrid;
  ctx.stroke();

  // Where the body touches the plate now: its highest point.
  let touch = null;
  if (body) {
    for (const p of body.world) if (!touch || p[2] > touch[2]) touch = p;
  }
  if (touch) {
    ctx.beginPath();
    polylinePath(ctx, view, [[touch[0], touch[1], z], [px, py, z]]);
    ctx.setLineDash([4, 3]);
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = colours.marker;
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.beginPath();
    polygonPath(ctx, view, horizontalCircle(touch[0], touch[1], z, 0.06 * r, 12));
    ctx.fillStyle = colours.marker;
    ctx.fill();
  }
  ctx.beginPath();
  polygonPath(ctx, view, horizontalCircle(px, py, z, 0.22 * r));
  ctx.fillStyle = colours.marker;
  ctx.fill();
  ctx.lineWidth = 1.5;
  ctx.strokeStyle = colours.markerRing;
  ctx.stroke();
}

/** Which colour is which kind (only the kinds this maneuver has); on the back canvas. */
/** The legend's line: under the view's buttons (top right) when the view is too narrow for both. */
function legendY(width) {
  return width < 460 ? 46 : 16;
}

function paintLegend(ctx, state, colours, y) {
  const kinds = new Set(state.maneuver.segments.map((s) => s.kind));
  const items = ['transfer', 'arc', 'line'].filter((k) => kinds.has(k)).map((k) => [k, kindColour(k)]);
  ctx.font = '12px system-ui, sans-serif';
  ctx.textBaseline = 'middle';
  let x = 10;
  for (const [label, colour] of items) {
    ctx.fillStyle = colour;
    ctx.fillRect(x, y - 2, 16, 4);
    ctx.fillStyle = colours.text;
    ctx.fillText(label, x + 21, y);
    x += 26 + ctx.measureText(label).width + 10;
  }
  if (state.reference) {
    const label = 'alternating (faint)';
    ctx.save();
    ctx.setLineDash([6, 4]);
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.lineTo(x + 18, y);
    ctx.lineWidth = 2;
    ctx.strokeStyle = colours.reference;
    ctx.stroke();
    ctx.restore();
    ctx.fillStyle = colours.text;
    ctx.fillText(label, x + 23, y);
    x += 28 + ctx.measureText(label).width + 10;
  }
  return x;
}

/** A compare view's legend: each plan's number, its line (colour and dash) and its planner; wrapped to the view's width. */
function paintCompareLegend(ctx, state, colours, y0, width) {
  ctx.font = '12px system-ui, sans-serif';
  ctx.textBaseline = 'middle';
  let x = 10;
  let y = y0;
  state.plans.forEach((plan, i) => {
    const label = `${i + 1} ${PLANNER_LABELS[plan.planner] ?? plan.planner}`;
    const w = 30 + ctx.measureText(label).width + 14;
    // Beside the view's buttons (top right) when it is wide, under them when it is narrow.
    if (x > 10 && x + w > (width < 460 ? width - 10 : width - 250)) {
      x = 10;
      y += 18;
    }
    ctx.save();
    ctx.setLineDash(planStyle(plan.planner).dash);
    ctx.lineCap = 'round';
    ctx.beginPath();
    ctx.moveTo(x + 1, y);
    ctx.lineTo(x + 24, y);
    ctx.lineWidth = 3;
    ctx.strokeStyle = planColour(plan.planner, state.theme);
    ctx.stroke();
    ctx.restore();
    ctx.fillStyle = colours.text;
    ctx.fillText(label, x + 30, y);
    x += w;
  });
}

/** Where playback is, after the legend. */
function paintPlayhead(ctx, state, colours, x, y) {
  ctx.font = '12px system-ui, sans-serif';
  ctx.textBaseline = 'middle';
  ctx.fillStyle = colours.text;
  const seg = state.maneuver.segments.length;
  ctx.fillText(`segment ${segmentAt(state, state.t) + 1}/${seg}`, x + 4, y);
}
