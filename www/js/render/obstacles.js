// The scene on the lower plate: the workspace (outside it dimmed, its edge
// a line with handles to resize it), each obstacle grown by the margin
// (the band the contact point keeps out of, hatched), the obstacles
// themselves with their numbers, and the editor's marks (the shape being
// drawn, polygon corners, the selection, a refused goal, the obstacle a
// refusal names). Painted on the back canvas (render/scene.js) between the
// plate and the path. Nothing here changes the state.

import {
  circlePoints,
  counterClockwise,
  drawableObstacle,
  drawableWorkspace,
  grownPieces,
  labelPoint,
  workspaceOutline,
} from '../scene-edit.js';
import { draftMargin } from '../scene-model.js';
import { NEAR } from '../views.js';

/** The scene's colours per theme (the canvas is not reached by CSS). */
export const OBSTACLE_THEMES = {
  light: {
    outside: 'rgba(52,58,64,0.30)',
    edge: '#495057',
    band: 'rgba(240,140,0,0.20)',
    hatch: 'rgba(200,110,0,0.35)',
    fill: '#6c7a89',
    stroke: '#343a40',
    label: '#ffffff',
    selected: '#1c7ed6',
    refused: '#e03131',
    preview: '#1c7ed6',
    handle: '#ffffff',
  },
  dark: {
    outside: 'rgba(0,0,0,0.45)',
    edge: '#ced4da',
    band: 'rgba(255,169,77,0.16)',
    hatch: 'rgba(255,169,77,0.32)',
    fill: '#8796a5',
    stroke: '#e9ecef',
    label: '#111417',
    selected: '#74c0fc',
    refused: '#ff6b6b',
    preview: '#74c0fc',
    handle: '#1c2127',
  },
};

/** Keep the part of a camera-space polygon in front of the near plane (Sutherland–Hodgman). */
function clipNear(points) {
  const out = [];
  for (let i = 0; i < points.length; i++) {
    const a = points[i];
    const b = points[(i + 1) % points.length];
    if (a[2] >= NEAR) out.push(a);
    if (a[2] >= NEAR !== b[2] >= NEAR) {
      const s = (NEAR - a[2]) / (b[2] - a[2]);
      out.push([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), NEAR]);
    }
  }
  return out;
}

/** Add a polygon of plate points [x, y] to the current path (closed). */
function planePolygon(ctx, view, points) {
  const clipped = clipNear(points.map(([x, y]) => view.toCamera([x, y, 0])));
  if (clipped.length < 3) return;
  clipped.forEach((c, i) => {
    const [sx, sy] = view.cameraToScreen(c);
    if (i === 0) ctx.moveTo(sx, sy);
    else ctx.lineTo(sx, sy);
  });
  ctx.closePath();
}

/** Add an open polyline of plate points (pieces behind the eye left out). */
function planePolyline(ctx, view, points) {
  let pen = false;
  for (const [x, y] of points) {
    const [sx, sy, depth] = view.project([x, y, 0]);
    if (depth < NEAR) {
      pen = false;
      continue;
    }
    if (pen) ctx.lineTo(sx, sy);
    else ctx.moveTo(sx, sy);
    pen = true;
  }
}

function outlineOf(o) {
  return o.kind === 'disc' ? circlePoints(o.center, o.radius, 64) : counterClockwise(o.points);
}

/** A hatch pattern for the margin band (made once per colour). */
const HATCHES = new Map();
function hatch(ctx, colour) {
  if (!HATCHES.has(colour) && typeof OffscreenCanvas !== 'undefined') {
    const tile = new OffscreenCanvas(8, 8);
    const t = tile.getContext('2d');
    t.strokeStyle = colour;
    t.lineWidth = 1.2;
    t.beginPath();
    t.moveTo(0, 8);
    t.lineTo(8, 0);
    t.moveTo(-2, 2);
    t.lineTo(2, -2);
    t.moveTo(6, 10);
    t.lineTo(10, 6);
    t.stroke();
    HATCHES.set(colour, tile);
  }
  const tile = HATCHES.get(colour);
  return tile ? ctx.createPattern(tile, 'repeat') : colour;
}

function dot(ctx, view, p, radius, fill, stroke) {
  const [sx, sy, depth] = view.project([p[0], p[1], 0]);
  if (depth < NEAR) return;
  ctx.beginPath();
  ctx.arc(sx, sy, radius, 0, 2 * Math.PI);
  ctx.fillStyle = fill;
  ctx.fill();
  ctx.lineWidth = 1.5;
  ctx.strokeStyle = stroke;
  ctx.stroke();
}

/** Handles of a workspace for resizing: a box's corners and edge midpoints, a disc's rim at four points. */
export function workspaceHandles(w) {
  if (w.kind === 'disc') {
    const [cx, cy] = w.center;
    return [[cx + w.radius, cy], [cx, cy + w.radius], [cx - w.radius, cy], [cx, cy - w.radius]];
  }
  const [x0, y0] = w.min;
  const [x1, y1] = w.max;
  const mx = (x0 + x1) / 2;
  const my = (y0 + y1) / 2;
  return [[x0, y0], [mx, y0], [x1, y0], [x1, my], [x1, y1], [mx, y1], [x0, y1], [x0, my]];
}

/**
 * Paint the scene the editor shows (state.sceneDraft, with the margin in
 * force) on ctx, for the plate area `plate` [x0, x1, y0, y1].
 */
export function paintObstacles(ctx, view, state, theme, plate) {
  const c = OBSTACLE_THEMES[theme] ?? OBSTACLE_THEMES.light;
  const draft = state.sceneDraft;
  const edit = state.sceneEdit;
  const margin = draftMargin(state);
  const obstacles = (draft.obstacles ?? []).filter(drawableObstacle);
  const workspace = drawableWorkspace(draft.workspace) ? draft.workspace : null;
  const hasScene = Boolean(workspace || obstacles.length || edit.preview || edit.corners.length || edit.goalRefused);
  if (!hasScene) return;
  ctx.save();
  ctx.lineJoin = 'round';
  ctx.lineCap = 'round';

  // Outside the workspace: the plate dimmed, with the workspace cut out (even–odd).
  if (workspace) {
    const [x0, x1, y0, y1] = plate;
    const b = workspace.kind === 'box' ? [...workspace.min, ...workspace.max] : null;
    const lo = [Math.min(x0, b ? b[0] : x0) - 1, Math.min(y0, b ? b[1] : y0) - 1];
    const hi = [Math.max(x1, b ? b[2] : x1) + 1, Math.max(y1, b ? b[3] : y1) + 1];
    ctx.beginPath();
    planePolygon(ctx, view, [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]);
    planePolygon(ctx, view, workspaceOutline(workspace));
    ctx.fillStyle = c.outside;
    ctx.fill('evenodd');
    ctx.beginPath();
    planePolygon(ctx, view, workspaceOutline(workspace));
    ctx.lineWidth = 2.5;
    ctx.strokeStyle = c.edge;
    ctx.stroke();
  }

  // The margin band: every obstacle grown by the margin, one union, hatched.
  const grown = [...obstacles];
  if (edit.preview) grown.push(edit.preview);
  if (grown.length && margin > 0) {
    ctx.beginPath();
    for (const o of grown) for (const piece of grownPieces(o, margin)) planePolygon(ctx, view, piece);
    ctx.fillStyle = c.band;
    ctx.fill('nonzero');
    ctx.fillStyle = hatch(ctx, c.hatch);
    ctx.fill('nonzero');
  }

  // The obstacles, numbered as in the panel and in the messages (from 1).
  const refused = state.refusal && Number.isInteger(state.refusal.obstacle) ? state.refusal.obstacle : -1;
  const goalHit = edit.goalRefused && Number.isInteger(edit.goalRefused.obstacle) ? edit.goalRefused.obstacle : -1;
  obstacles.forEach((o, i) => {
    const bad = i === refused || i === goalHit;
    const selected = i === edit.selected;
    ctx.beginPath();
    planePolygon(ctx, view, outlineOf(o));
    ctx.fillStyle = bad ? c.refused : c.fill;
    ctx.globalAlpha = 0.92;
    ctx.fill();
    ctx.globalAlpha = 1;
    ctx.lineWidth = selected ? 3 : 1.5;
    ctx.strokeStyle = selected ? c.selected : bad ? c.refused : c.stroke;
    if (selected) ctx.setLineDash([6, 4]);
    ctx.stroke();
    ctx.setLineDash([]);
  });
  ctx.font = 'bold 12px system-ui, sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  obstacles.forEach((o, i) => {
    const [sx, sy, depth] = view.project([...labelPoint(o), 0]);
    if (depth < NEAR) return;
    ctx.fillStyle = c.label;
    ctx.fillText(String(i + 1), sx, sy);
  });
  ctx.textAlign = 'start';

  // The shape being dragged out.
  if (edit.preview) {
    ctx.beginPath();
    planePolygon(ctx, view, outlineOf(edit.preview));
    ctx.fillStyle = c.preview;
    ctx.globalAlpha = 0.35;
    ctx.fill();
    ctx.globalAlpha = 1;
    ctx.setLineDash([5, 4]);
    ctx.lineWidth = 2;
    ctx.strokeStyle = c.preview;
    ctx.stroke();
    ctx.setLineDash([]);
  }

  // A polygon being drawn: its corners, its edges and the edge to the pointer.
  if (edit.corners.length) {
    const pts = [...edit.corners];
    ctx.beginPath();
    planePolyline(ctx, view, pts);
    ctx.lineWidth = 2;
    ctx.strokeStyle = c.preview;
    ctx.stroke();
    if (edit.pointer) {
      ctx.beginPath();
      planePolyline(ctx, view, [pts.at(-1), edit.pointer]);
      ctx.setLineDash([4, 4]);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    pts.forEach((p, i) => dot(ctx, view, p, i === 0 ? 7 : 4, i === 0 ? c.handle : c.preview, c.preview));
  }

  // Handles to resize the workspace (the select tool).
  if (workspace && edit.tool === 'select' && edit.editable) {
    for (const p of workspaceHandles(workspace)) dot(ctx, view, p, 4.5, c.handle, c.edge);
  }

  // The goal dragged where it may not go: a ring of the margin's radius, crossed.
  if (edit.goalRefused) {
    const [x, y] = edit.goalRefused.position;
    ctx.beginPath();
    planePolygon(ctx, view, circlePoints([x, y], Math.max(margin, 0.25 * state.unit), 48));
    ctx.lineWidth = 2.5;
    ctx.strokeStyle = c.refused;
    ctx.setLineDash([6, 4]);
    ctx.stroke();
    ctx.setLineDash([]);
    const r = 0.35 * state.unit;
    ctx.beginPath();
    planePolyline(ctx, view, [[x - r, y - r], [x + r, y + r]]);
    planePolyline(ctx, view, [[x - r, y + r], [x + r, y - r]]);
    ctx.lineWidth = 3;
    ctx.stroke();
  }
  ctx.restore();
}
