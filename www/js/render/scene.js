// The 3D view: turns a playground state into pixels on a 2D canvas.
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
// (shapes.js); the ball is the same mesh as any other. The upper plate is
// drawn at the height the sample gives (it rides up and down on an egg).
// Nothing here changes the state or calls the planner.

import { kindColour, segmentColour } from '../palette.js';
import { applyMatrix, dot3, sub3, toMatrix } from '../quat.js';
import { segmentAt } from '../state.js';
import { makeView, NEAR } from '../views.js';
import { paintBody, placeBody, sameKey } from './paint.js';

const GHOST_ALPHA = 0.42;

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

/** The contact curve (body coordinates) drawn on the body at its current pose. */
function paintContactCurve(ctx, view, state, c, m) {
  const { trace, contactFrames } = state;
  if (!contactFrames) return;
  const { points, normals } = contactFrames;
  const n = trace.t.length;
  const t = state.t;
  // Each visible piece of the curve is drawn twice: a white casing so it
  // reads on every octant colour, then the segment colour on top.
  const pieces = [];
  let piece = null;
  for (let i = 0; i < n; i++) {
    const d = applyMatrix(m, [normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]]);
    const q = applyMatrix(m, [points[3 * i], points[3 * i + 1], points[3 * i + 2]]);
    const p = [c[0] + q[0], c[1] + q[1], c[2] + q[2]];
    const visible = dot3(d, sub3(view.eye, p)) > 0;
    const seg = trace.segment[i];
    const past = trace.t[i] <= t;
    if (!visible) {
      piece = null;
      continue;
    }
    if (!piece || piece.seg !== seg || piece.past !== past) {
      piece = { seg, past, points: piece ? [piece.points.at(-1)] : [] };
      pieces.push(piece);
    }
    piece.points.push(view.project(p));
  }
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  for (const casing of [true, false]) {
    for (const { seg, past, points: pts } of pieces) {
      if (pts.length < 2) continue;
      ctx.beginPath();
      pts.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(x, y) : ctx.lineTo(x, y)));
      const width = past ? 3 : 1.6;
      ctx.globalAlpha = past ? 1 : 0.75;
      ctx.lineWidth = casing ? width + 2.5 : width;
      ctx.strokeStyle = casing ? 'rgba(255,255,255,0.85)' : segmentColour(state.maneuver.segments[seg], seg);
      ctx.stroke();
    }
  }
  ctx.globalAlpha = 1;
}

/** The numbers a camera's view depends on. */
function viewKey(camera) {
  return [camera.yaw, camera.pitch, camera.distance, ...camera.target];
}

/** World position of the body origin in a sample (the ball's centre when the module gives none). */
function centreOf(sample, unit) {
  return sample.centre ? sample.centre : [sample.position[0], sample.position[1], unit];
}

/** Creates the renderer of one playground; it owns the canvases it draws on. */
export function createSceneRenderer(canvas) {
  const ctx = canvas.getContext('2d');
  // The ghost body is painted opaque here, then copied translucent onto the
  // main canvas: painting translucent patches directly would darken every seam.
  const ghostLayer = new OffscreenCanvas(1, 1);
  const ghostCtx = ghostLayer.getContext('2d');
  let width = 1;
  let height = 1;
  let dpr = 1;
  let ghostFor = null; // what the ghost was placed for (see render)
  let ghostPlaced = null;
  let ghostPainted = null; // the device-pixel box of the ghost layer, once painted

  function resize(cssWidth, cssHeight, pixelRatio) {
    width = Math.max(1, cssWidth);
    height = Math.max(1, cssHeight);
    dpr = pixelRatio;
    canvas.width = ghostLayer.width = Math.round(width * dpr);
    canvas.height = ghostLayer.height = Math.round(height * dpr);
    ghostFor = null;
  }

  function render(state) {
    const view = makeView(state.camera, width, height);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const sky = ctx.createLinearGradient(0, 0, 0, height);
    sky.addColorStop(0, '#fbfcfd');
    sky.addColorStop(1, '#e4e9ef');
    ctx.fillStyle = sky;
    ctx.fillRect(0, 0, width, height);
    if (!state.current) return;

    const { mesh } = state;
    const cur = state.current;
    const centre = centreOf(cur, state.unit);
    const goalCentre = state.goalPose.centre;
    const plateZ = cur.plate_height ?? 2 * state.unit;
    const eyeAbovePlate = view.eye[2] > plateZ;

    const m = toMatrix(cur.orientation);
    const gm = toMatrix(state.goalPose.orientation ?? state.goal.orientation);
    const body = placeBody(view, mesh, centre, m);
    // The ghost stands still while the body plays: placed (and painted, see
    // paintGhostBody) again only when it or the camera moved.
    const ghostKey = [mesh, ...gm, ...goalCentre, ...viewKey(state.camera), width, height, dpr];
    if (!sameKey(ghostKey, ghostFor)) {
      ghostFor = ghostKey;
      ghostPlaced = placeBody(view, mesh, goalCentre, gm);
      ghostPainted = null;
    }
    const ghost = ghostPlaced;

    paintLowerPlate(ctx, view, state);
    paintShadow(ctx, view, ghost, goalCentre, 0.05);
    paintShadow(ctx, view, body, centre, 0.14);
    if (state.trace) paintTrace(ctx, view, state);
    paintMarkers(ctx, view, state);
    if (!eyeAbovePlate) paintUpperPlate(ctx, view, state, plateZ);

    const paintActual = () => {
      paintBody(ctx, view, mesh, centre, m, 1, body);
      if (state.trace) paintContactCurve(ctx, view, state, centre, m);
    };
    const paintGhost = () => {
      paintGhostBody(view, state, ghost, goalCentre, gm);
      paintGhostOutline(view, state, ghost, goalCentre);
    };
    const apart = Math.hypot(centre[0] - goalCentre[0], centre[1] - goalCentre[1]) >= 2 * mesh.bound;
    if (apart) {
      // Two separate bodies: the farther one is painted first.
      const ghostFirst = view.toCamera(goalCentre)[2] > view.toCamera(centre)[2];
      if (ghostFirst) paintGhost();
      paintActual();
      if (!ghostFirst) paintGhost();
    } else {
      // Overlapping (e.g. a goal in place, or the end of the maneuver): a
      // translucent ghost over the body would blend two orientations into
      // one confusing picture, so the body hides the ghost's and only
      // the ghost's outline is drawn over it.
      paintGhostBody(view, state, ghost, goalCentre, gm);
      paintActual();
      paintGhostOutline(view, state, ghost, goalCentre);
    }

    if (eyeAbovePlate) paintUpperPlate(ctx, view, state, plateZ);
    if (state.maneuver) paintLegend(ctx, state);
  }

  /** A dashed outline says "the body should end up here"; solid while dragged. */
  function paintGhostOutline(view, state, ghost, centre) {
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
    ctx.strokeStyle = state.goalGrabbed ? '#c2255c' : 'rgba(60,60,80,0.75)';
    ctx.stroke();
    ctx.setLineDash([]);
  }

  /** The goal body itself, translucent. */
  function paintGhostBody(view, state, ghost, centre, gm) {
    if (!ghost) return;
    const [bx0, by0, bx1, by1] = ghost.box;
    const margin = 4; // for anti-aliasing
    // Work on the ghost's bounding box only, in device pixels.
    const x0 = Math.max(0, Math.floor((bx0 - margin) * dpr));
    const y0 = Math.max(0, Math.floor((by0 - margin) * dpr));
    const x1 = Math.min(ghostLayer.width, Math.ceil((bx1 + margin) * dpr));
    const y1 = Math.min(ghostLayer.height, Math.ceil((by1 + margin) * dpr));
    if (x1 <= x0 || y1 <= y0) return;
    if (!ghostPainted) {
      ghostCtx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ghostCtx.clearRect(x0 / dpr, y0 / dpr, (x1 - x0) / dpr, (y1 - y0) / dpr);
      paintBody(ghostCtx, view, state.mesh, centre, gm, 1, ghost);
      ghostPainted = true;
    }
    ctx.save();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.globalAlpha = GHOST_ALPHA;
    ctx.drawImage(ghostLayer, x0, y0, x1 - x0, y1 - y0, x0, y0, x1 - x0, y1 - y0);
    ctx.restore();
  }

  return { resize, render };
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

function paintLowerPlate(ctx, view, state) {
  const r = state.unit;
  // The plate covers the maneuver with a margin, and always the region
  // around the origin, on whole grid cells of one radius.
  const { minX, maxX, minY, maxY } = state.extent;
  const x0 = Math.floor(Math.min(minX, -4 * r) / r - 3) * r;
  const x1 = Math.ceil(Math.max(maxX, 4 * r) / r + 3) * r;
  const y0 = Math.floor(Math.min(minY, -4 * r) / r - 3) * r;
  const y1 = Math.ceil(Math.max(maxY, 4 * r) / r + 3) * r;

  ctx.beginPath();
  polygonPath(ctx, view, [[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]]);
  ctx.fillStyle = '#f3f1ec';
  ctx.fill();

  const step = gridStep(Math.max(x1 - x0, y1 - y0), r);
  ctx.beginPath();
  for (let x = Math.ceil(x0 / step) * step; x <= x1 + 1e-9; x += step) polylinePath(ctx, view, [[x, y0, 0], [x, y1, 0]]);
  for (let y = Math.ceil(y0 / step) * step; y <= y1 + 1e-9; y += step) polylinePath(ctx, view, [[x0, y, 0], [x1, y, 0]]);
  ctx.lineWidth = 1;
  ctx.strokeStyle = 'rgba(90,100,120,0.16)';
  ctx.stroke();

  // The axes through the origin, slightly stronger, to orient the viewer.
  ctx.beginPath();
  polylinePath(ctx, view, [[x0, 0, 0], [x1, 0, 0]]);
  polylinePath(ctx, view, [[0, y0, 0], [0, y1, 0]]);
  ctx.strokeStyle = 'rgba(90,100,120,0.38)';
  ctx.stroke();
}

/** A soft shadow: the body's outline seen from above, shrunk a little towards its centre. */
function paintShadow(ctx, view, placed, centre, alpha) {
  if (!placed) return;
  const outline = hull(placed.world).map(([x, y]) => [
    centre[0] + 0.9 * (x - centre[0]),
    centre[1] + 0.9 * (y - centre[1]),
    0,
  ]);
  ctx.beginPath();
  polygonPath(ctx, view, outline);
  ctx.fillStyle = `rgba(20,30,50,${alpha})`;
  ctx.fill();
}

/** The contact point's path on the lower plate (the ball's centre's): thick where the body has been, thin ahead. */
function paintTrace(ctx, view, state) {
  const { trace, maneuver, t, current } = state;
  const pos = trace.position;
  const n = trace.t.length;
  const now = segmentAt(state, t);
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  for (let s = 0; s < maneuver.segments.length; s++) {
    const past = [];
    const ahead = [];
    for (let i = 0; i < n; i++) {
      if (trace.segment[i] !== s) continue;
      const p = [pos[2 * i], pos[2 * i + 1], 0];
      if (s < now || (s === now && trace.t[i] <= t)) past.push(p);
      else ahead.push(p);
    }
    // Split exactly at the ball, so the thick part ends under it.
    if (s === now) {
      const here = [current.position[0], current.position[1], 0];
      past.push(here);
      ahead.unshift(here);
    }
    const colour = segmentColour(maneuver.segments[s], s);
    strokePolyline(ctx, view, ahead, colour, 2, 0.55);
    strokePolyline(ctx, view, past, colour, 4, 1);
  }

  // Knots: the plates must stop at every switch between segments.
  const starts = state.segmentStarts;
  for (let s = 1; s < starts.length - 1; s++) {
    const i = trace.segment.indexOf(s);
    if (i < 0) continue;
    const [x, y, depth] = view.project([pos[2 * i], pos[2 * i + 1], 0]);
    if (depth < NEAR) continue;
    ctx.beginPath();
    ctx.arc(x, y, 3, 0, 2 * Math.PI);
    ctx.fillStyle = '#fff';
    ctx.fill();
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = '#495057';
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

/** Where the ball started and where it must go, marked on the lower plate. */
function paintMarkers(ctx, view, state) {
  const r = state.unit;
  const [sx, sy] = state.start.position;
  const [gx, gy] = state.goal.position;
  ctx.beginPath();
  polygonPath(ctx, view, horizontalCircle(sx, sy, 0, 0.25 * r));
  ctx.lineWidth = 1.5;
  ctx.strokeStyle = '#495057';
  ctx.stroke();

  ctx.beginPath();
  polygonPath(ctx, view, horizontalCircle(gx, gy, 0, 0.25 * r));
  polylinePath(ctx, view, [[gx - 0.4 * r, gy, 0], [gx + 0.4 * r, gy, 0]]);
  polylinePath(ctx, view, [[gx, gy - 0.4 * r, 0], [gx, gy + 0.4 * r, 0]]);
  ctx.lineWidth = 2;
  ctx.strokeStyle = '#c2255c';
  ctx.stroke();
}

/** The translucent upper plate at height z, with its own grid so its motion shows. */
function paintUpperPlate(ctx, view, state, z) {
  const r = state.unit;
  const [px, py] = state.current.plate;
  const h = state.plateHalfSize;
  ctx.beginPath();
  polygonPath(ctx, view, [[px - h, py - h, z], [px + h, py - h, z], [px + h, py + h, z], [px - h, py + h, z]]);
  ctx.fillStyle = 'rgba(150,190,230,0.10)';
  ctx.fill();
  ctx.lineWidth = 1.5;
  ctx.strokeStyle = 'rgba(60,100,150,0.45)';
  ctx.stroke();

  const step = gridStep(2 * h, r);
  ctx.beginPath();
  for (let k = -h + step; k < h - 1e-9; k += step) {
    polylinePath(ctx, view, [[px + k, py - h, z], [px + k, py + h, z]]);
    polylinePath(ctx, view, [[px - h, py + k, z], [px + h, py + k, z]]);
  }
  ctx.lineWidth = 1;
  ctx.strokeStyle = 'rgba(60,100,150,0.10)';
  ctx.stroke();

  // A handle on the plate, at the point that was above the start: it
  // travels twice as far as the ball (and other bodies at other rates).
  ctx.beginPath();
  polygonPath(ctx, view, horizontalCircle(px, py, z, 0.22 * r));
  ctx.fillStyle = 'rgba(28,95,168,0.55)';
  ctx.fill();
  ctx.lineWidth = 1.5;
  ctx.strokeStyle = 'rgba(255,255,255,0.9)';
  ctx.stroke();
}

/** Which colour is which kind (only the kinds this maneuver has), and where playback is. */
function paintLegend(ctx, state) {
  const kinds = new Set(state.maneuver.segments.map((s) => s.kind));
  const items = ['transfer', 'arc', 'line'].filter((k) => kinds.has(k)).map((k) => [k, kindColour(k)]);
  ctx.font = '12px system-ui, sans-serif';
  ctx.textBaseline = 'middle';
  let x = 10;
  const y = 16;
  for (const [label, colour] of items) {
    ctx.fillStyle = colour;
    ctx.fillRect(x, y - 2, 16, 4);
    ctx.fillStyle = '#343a40';
    ctx.fillText(label, x + 21, y);
    x += 26 + ctx.measureText(label).width + 10;
  }
  const seg = state.maneuver.segments.length;
  ctx.fillStyle = '#495057';
  ctx.fillText(`segment ${segmentAt(state, state.t) + 1}/${seg}`, x + 4, y);
}
