// Scenes: the workspace the contact point must stay in, the obstacles it
// keeps `margin` away from, and the playground's editor of them. The values
// are the planner's request fields, as JSON:
//
//   workspace  {"kind":"box","min":[x,y],"max":[x,y]} | {"kind":"disc","center":[x,y],"radius":R} | null
//   obstacles  [{"kind":"disc","center":[x,y],"radius":R} | {"kind":"polygon","points":[[x,y],…]}, …]
//   margin     a number (world units) | null: the body's default (the ball's radius)
//
// The core checks them (its messages name the field); this module only
// reads attribute text, draws and probes what the core accepted, and makes
// the editor's shapes. Geometry here is for the page (hit-testing, shading,
// the goal drop); a plan's own check is the core's, in closed form.
// Pure: no DOM, no wasm.

/** The scene's request fields, in the order they are written. */
export const SCENE_KEYS = ['workspace', 'obstacles', 'margin'];

/** Machine reasons of a plan refused in its scene (the core's `reason`). */
export const REFUSALS = [
  'start_in_obstacle',
  'goal_in_obstacle',
  'start_outside_workspace',
  'goal_outside_workspace',
  'disconnected',
  'too_narrow',
];

/** The editor's tools: select (and orbit), and the three shapes it draws. */
export const TOOLS = ['select', 'disc', 'rect', 'polygon'];

/** What each tool does, in words (the panel's hint and the view's). */
export const TOOL_HINTS = {
  select:
    'Select: click an obstacle to select it (Delete removes it), drag it to move it, drag the workspace’s edges to resize it; drag the plate to orbit.',
  disc: 'Disc: press on the plate at the centre and drag out the radius. Esc: back to Select.',
  rect: 'Rectangle: drag from one corner to the opposite one. Esc: back to Select.',
  polygon:
    'Polygon: click the corners; click the first corner again, double-click or press Enter to close it. Backspace removes the last corner, Esc cancels.',
};

export const TOOL_LABELS = { select: 'Select', disc: 'Disc', rect: 'Rectangle', polygon: 'Polygon' };

// ---- reading attributes and properties -----------------------------------

function parseJson(value, name) {
  if (typeof value !== 'string') return copy(value);
  try {
    return JSON.parse(value);
  } catch (e) {
    throw new Error(`${name}: not valid JSON (${e.message})`);
  }
}

/** A JSON-like value copied (arrays and plain objects), so a page changing its object later changes nothing here. */
function copy(value) {
  if (Array.isArray(value)) return value.map(copy);
  if (value && typeof value === 'object' && Object.getPrototypeOf(value) === Object.prototype) {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, copy(v)]));
  }
  return value;
}

const blank = (value) => value === null || value === undefined || (typeof value === 'string' && value.trim() === '');

/**
 * A scene field from attribute text or a property's value: absent or empty
 * text means none (no workspace, no obstacles, the default margin); text
 * that is not JSON is refused naming the field; anything else is passed as
 * given, for the core to check.
 */
export function parseSceneField(name, value) {
  if (blank(value)) return name === 'obstacles' ? [] : null;
  return parseJson(value, name);
}

/** The request changes of a scene attribute (`workspace`, `obstacles`, `margin`), or null for another name. */
export function sceneAttributeChanges(name, value) {
  return SCENE_KEYS.includes(name) ? { [name]: parseSceneField(name, value) } : null;
}

/** The scene fields to send with a request: only those set (an empty scene sends nothing). */
export function sceneRequestFields(wanted) {
  const out = {};
  if (wanted.workspace !== null && wanted.workspace !== undefined) out.workspace = wanted.workspace;
  // An empty list is no scene; anything else that is not a list is sent for the core to name.
  const o = wanted.obstacles;
  if (o !== null && o !== undefined && !(Array.isArray(o) && o.length === 0)) out.obstacles = o;
  if (wanted.margin !== null && wanted.margin !== undefined) out.margin = wanted.margin;
  return out;
}

/** Whether a request has a scene (anything sent). */
export function hasScene(wanted) {
  return Object.keys(sceneRequestFields(wanted)).length > 0;
}

// ---- checking what can be drawn --------------------------------------------

const isPoint = (p) => Array.isArray(p) && p.length === 2 && p.every((x) => typeof x === 'number' && Number.isFinite(x));
const positive = (x) => typeof x === 'number' && Number.isFinite(x) && x > 0;

/** A polygon's corners without a repeated closing point (the core drops it too). */
export function polygonCorners(points) {
  const p = points.slice();
  if (p.length > 1 && p[0][0] === p.at(-1)[0] && p[0][1] === p.at(-1)[1]) p.pop();
  return p;
}

/** Twice the signed area of a polygon (positive: counter-clockwise). */
export function signedArea2(points) {
  let a = 0;
  for (let i = 0; i < points.length; i++) {
    const [x0, y0] = points[i];
    const [x1, y1] = points[(i + 1) % points.length];
    a += x0 * y1 - x1 * y0;
  }
  return a;
}

function orient(a, b, c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

function onSegment(a, b, p) {
  return Math.min(a[0], b[0]) <= p[0] && p[0] <= Math.max(a[0], b[0]) && Math.min(a[1], b[1]) <= p[1] && p[1] <= Math.max(a[1], b[1]);
}

/** Whether closed segments ab and cd meet. */
export function segmentsMeet(a, b, c, d) {
  const o1 = orient(a, b, c);
  const o2 = orient(a, b, d);
  const o3 = orient(c, d, a);
  const o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  return (
    (o1 === 0 && onSegment(a, b, c)) ||
    (o2 === 0 && onSegment(a, b, d)) ||
    (o3 === 0 && onSegment(c, d, a)) ||
    (o4 === 0 && onSegment(c, d, b))
  );
}

/**
 * Why a polygon's corners make no obstacle (fewer than 3, no area, edges
 * that cross), or null. The editor asks before it closes a polygon; the
 * core's check of a request is the reference.
 */
export function polygonProblem(points) {
  const p = polygonCorners(points);
  if (p.length < 3) return 'a polygon needs at least 3 corners';
  if (!p.every(isPoint)) return 'corners must be pairs of finite numbers';
  const n = p.length;
  for (let i = 0; i < n; i++) {
    for (let j = i + 1; j < n; j++) {
      // Neighbouring edges share a corner: they meet there and only there.
      if (j === i + 1 || (i === 0 && j === n - 1)) continue;
      if (segmentsMeet(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return `its edges ${i + 1} and ${j + 1} cross`;
    }
  }
  if (Math.abs(signedArea2(p)) < 1e-12) return 'the corners enclose no area';
  return null;
}

/** Whether an obstacle has the shape this module can draw (its numbers are the core's to judge finely). */
export function drawableObstacle(o) {
  if (!o || typeof o !== 'object') return false;
  if (o.kind === 'disc') return isPoint(o.center) && positive(o.radius);
  if (o.kind === 'polygon') return Array.isArray(o.points) && o.points.length >= 3 && o.points.every(isPoint);
  return false;
}

/** Whether a workspace can be drawn (null: none). */
export function drawableWorkspace(w) {
  if (w === null || w === undefined) return true;
  if (w.kind === 'box') return isPoint(w.min) && isPoint(w.max) && w.min[0] < w.max[0] && w.min[1] < w.max[1];
  if (w.kind === 'disc') return isPoint(w.center) && positive(w.radius);
  return false;
}

/** Whether a whole scene {workspace, obstacles, margin} can be drawn. */
export function drawableScene(scene) {
  const m = scene.margin;
  return (
    drawableWorkspace(scene.workspace) &&
    Array.isArray(scene.obstacles ?? []) &&
    (scene.obstacles ?? []).every(drawableObstacle) &&
    (m === null || m === undefined || (typeof m === 'number' && Number.isFinite(m) && m >= 0))
  );
}

// ---- geometry -------------------------------------------------------------

function distanceToSegment(p, a, b) {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  const len2 = dx * dx + dy * dy;
  const s = len2 > 0 ? Math.min(1, Math.max(0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2)) : 0;
  return Math.hypot(p[0] - a[0] - s * dx, p[1] - a[1] - s * dy);
}

/** Whether p is inside a polygon (even–odd rule; either orientation, convex or not). */
export function insidePolygon(p, points) {
  let inside = false;
  for (let i = 0, j = points.length - 1; i < points.length; j = i++) {
    const [xi, yi] = points[i];
    const [xj, yj] = points[j];
    if (yi > p[1] !== yj > p[1] && p[0] < ((xj - xi) * (p[1] - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

/** Signed distance from p to an obstacle: negative inside. */
export function obstacleDistance(o, p) {
  if (o.kind === 'disc') return Math.hypot(p[0] - o.center[0], p[1] - o.center[1]) - o.radius;
  const c = polygonCorners(o.points);
  let d = Infinity;
  for (let i = 0; i < c.length; i++) d = Math.min(d, distanceToSegment(p, c[i], c[(i + 1) % c.length]));
  return insidePolygon(p, c) ? -d : d;
}

/** Distance from p to the workspace's boundary, positive inside (Infinity without one). */
export function workspaceDistance(w, p) {
  if (!w) return Infinity;
  if (w.kind === 'disc') return w.radius - Math.hypot(p[0] - w.center[0], p[1] - w.center[1]);
  const inside = Math.min(p[0] - w.min[0], w.max[0] - p[0], p[1] - w.min[1], w.max[1] - p[1]);
  if (inside >= 0) return inside;
  const dx = Math.max(w.min[0] - p[0], 0, p[0] - w.max[0]);
  const dy = Math.max(w.min[1] - p[1], 0, p[1] - w.max[1]);
  return -Math.hypot(dx, dy);
}

/** Tolerance (relative to the body's size) below which a contact point still counts as free: rounding. */
const FREE_TOLERANCE = 1e-12;

/**
 * Where a contact point stands in a scene with `margin` in force:
 * {free, clearance (distance to the nearest obstacle less the margin, or to
 * the workspace boundary from inside; Infinity when nothing constrains),
 * limit: obstacle index | 'workspace' | null}.
 */
export function locate(scene, p, margin, unit = 1) {
  let clearance = workspaceDistance(scene.workspace, p);
  let limit = Number.isFinite(clearance) ? 'workspace' : null;
  (scene.obstacles ?? []).forEach((o, i) => {
    const c = obstacleDistance(o, p) - margin;
    // Inside an obstacle is worse than outside the workspace: name the obstacle then.
    if (c < clearance || (c < 0 && limit === 'workspace')) {
      clearance = c;
      limit = i;
    }
  });
  return { free: clearance >= -FREE_TOLERANCE * unit, clearance, limit };
}

/**
 * Whether the goal may be dropped at p: null if so, else the refusal the
 * core would give ({reason, obstacle?}).
 */
export function goalRefusal(scene, p, margin, unit = 1) {
  const at = locate(scene, p, margin, unit);
  if (at.free) return null;
  return typeof at.limit === 'number' ? { reason: 'goal_in_obstacle', obstacle: at.limit } : { reason: 'goal_outside_workspace' };
}

/** The margin in force: the scene's, else the body's default (the ball's radius; a body's circumradius). */
export function marginOf(margin, shape, info) {
  if (typeof margin === 'number' && Number.isFinite(margin)) return margin;
  if (!shape || shape.kind === 'sphere') return shape?.radius ?? 1;
  let r = 0;
  for (let i = 0; i < (info?.rho?.length ?? 0); i++) r = Math.max(r, Math.hypot(info.rho[i], info.h[i]));
  return r || info?.size || 1;
}

/** The obstacle's bounding box [x0, y0, x1, y1]. */
export function obstacleBounds(o) {
  if (o.kind === 'disc') return [o.center[0] - o.radius, o.center[1] - o.radius, o.center[0] + o.radius, o.center[1] + o.radius];
  const xs = o.points.map((p) => p[0]);
  const ys = o.points.map((p) => p[1]);
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
}

/** The box [x0, y0, x1, y1] around a scene's workspace and obstacles (grown by the margin), or null for none. */
export function sceneBounds(scene, margin = 0) {
  const boxes = (scene.obstacles ?? []).map((o) => obstacleBounds(o).map((x, i) => x + (i < 2 ? -margin : margin)));
  const w = scene.workspace;
  if (w?.kind === 'box') boxes.push([...w.min, ...w.max]);
  if (w?.kind === 'disc') boxes.push([w.center[0] - w.radius, w.center[1] - w.radius, w.center[0] + w.radius, w.center[1] + w.radius]);
  if (!boxes.length) return null;
  return [
    Math.min(...boxes.map((b) => b[0])),
    Math.min(...boxes.map((b) => b[1])),
    Math.max(...boxes.map((b) => b[2])),
    Math.max(...boxes.map((b) => b[3])),
  ];
}

/** Where to put an obstacle's number: a disc's centre; a polygon's centroid if inside it, else its first corner's neighbourhood. */
export function labelPoint(o) {
  if (o.kind === 'disc') return [...o.center];
  const c = polygonCorners(o.points);
  const a = signedArea2(c);
  let x = 0;
  let y = 0;
  for (let i = 0; i < c.length; i++) {
    const [x0, y0] = c[i];
    const [x1, y1] = c[(i + 1) % c.length];
    const k = x0 * y1 - x1 * y0;
    x += (x0 + x1) * k;
    y += (y0 + y1) * k;
  }
  const centroid = a ? [x / (3 * a), y / (3 * a)] : c[0];
  if (insidePolygon(centroid, c)) return centroid;
  // A non-convex polygon (a U): the midpoint of the longest diagonal from corner 0 that stays inside.
  for (let i = 2; i < c.length - 1; i++) {
    const mid = [(c[0][0] + c[i][0]) / 2, (c[0][1] + c[i][1]) / 2];
    if (insidePolygon(mid, c)) return mid;
  }
  return [...c[0]];
}

// ---- shading: the obstacles grown by the margin ---------------------------

/** A circle as a counter-clockwise polygon of n corners. */
export function circlePoints(center, radius, n = 48) {
  const out = [];
  for (let k = 0; k < n; k++) {
    const a = (2 * Math.PI * k) / n;
    out.push([center[0] + radius * Math.cos(a), center[1] + radius * Math.sin(a)]);
  }
  return out;
}

/** A polygon's corners counter-clockwise. */
export function counterClockwise(points) {
  const c = polygonCorners(points);
  return signedArea2(c) < 0 ? c.reverse() : c;
}

/**
 * The region the contact point must not enter because of obstacle `o`:
 * the obstacle grown by `margin` (its Minkowski sum with a disc), as
 * counter-clockwise polygons whose union it is — a disc's grown circle; a
 * polygon itself, a rectangle along each edge (both sides) and a disc at
 * each corner. Filled together with the nonzero rule they paint the union
 * once, so a translucent fill does not darken where pieces overlap.
 */
export function grownPieces(o, margin, n = 32) {
  if (o.kind === 'disc') return [circlePoints(o.center, o.radius + margin, 2 * n)];
  const c = counterClockwise(o.points);
  const pieces = [c];
  if (!(margin > 0)) return pieces;
  for (let i = 0; i < c.length; i++) {
    const a = c[i];
    const b = c[(i + 1) % c.length];
    const len = Math.hypot(b[0] - a[0], b[1] - a[1]);
    if (len === 0) continue;
    const nx = ((b[1] - a[1]) / len) * margin;
    const ny = (-(b[0] - a[0]) / len) * margin;
    // Counter-clockwise: out along the normal at a, then b, then back on the inner side.
    pieces.push([
      [a[0] + nx, a[1] + ny],
      [b[0] + nx, b[1] + ny],
      [b[0] - nx, b[1] - ny],
      [a[0] - nx, a[1] - ny],
    ]);
    if (signedArea2(pieces.at(-1)) < 0) pieces.at(-1).reverse();
    pieces.push(circlePoints(a, margin, n));
  }
  return pieces;
}

/** The workspace's outline as a counter-clockwise polygon (null without one). */
export function workspaceOutline(w, n = 96) {
  if (!w) return null;
  if (w.kind === 'disc') return circlePoints(w.center, w.radius, n);
  const [x0, y0] = w.min;
  const [x1, y1] = w.max;
  return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
}

// ---- the editor's shapes ----------------------------------------------------

/** Rounding step for drawn shapes: a hundredth of the body's size, as a power of ten (0.01 for the unit ball). */
export function gridStep(unit = 1) {
  return 10 ** Math.floor(Math.log10(unit || 1)) / 100;
}

function snap(x, step) {
  return Number((Math.round(x / step) * step).toFixed(Math.max(0, -Math.floor(Math.log10(step)))));
}

const snapPoint = (p, step) => [snap(p[0], step), snap(p[1], step)];

/** Smallest size (body sizes) a dragged disc or rectangle must have: shorter drags are clicks. */
export const MIN_SHAPE = 0.1;

/** The disc dragged from its centre a to b, or null when too small. */
export function discFromDrag(a, b, unit = 1) {
  const step = gridStep(unit);
  const center = snapPoint(a, step);
  const radius = snap(Math.hypot(b[0] - a[0], b[1] - a[1]), step);
  return radius >= MIN_SHAPE * unit ? { kind: 'disc', center, radius } : null;
}

/** The rectangle dragged from corner a to corner b (a 4-corner polygon, counter-clockwise), or null when too thin. */
export function rectFromDrag(a, b, unit = 1) {
  const step = gridStep(unit);
  const [x0, x1] = [Math.min(a[0], b[0]), Math.max(a[0], b[0])].map((x) => snap(x, step));
  const [y0, y1] = [Math.min(a[1], b[1]), Math.max(a[1], b[1])].map((y) => snap(y, step));
  if (x1 - x0 < MIN_SHAPE * unit || y1 - y0 < MIN_SHAPE * unit) return null;
  return { kind: 'polygon', points: [[x0, y0], [x1, y0], [x1, y1], [x0, y1]] };
}

/** A polygon corner where the pointer is (rounded). */
export function polygonCorner(p, unit = 1) {
  return snapPoint(p, gridStep(unit));
}

/** The polygon of the drawn corners, or {problem} when they make none. */
export function closePolygon(corners) {
  const problem = polygonProblem(corners);
  return problem ? { problem } : { obstacle: { kind: 'polygon', points: polygonCorners(corners).map((p) => [...p]) } };
}

/** An obstacle moved by d = [dx, dy] (rounded). */
export function moveObstacle(o, d, unit = 1) {
  const step = gridStep(unit);
  const move = (p) => snapPoint([p[0] + d[0], p[1] + d[1]], step);
  return o.kind === 'disc' ? { ...o, center: move(o.center) } : { ...o, points: o.points.map(move) };
}

/**
 * The topmost obstacle (the last drawn) at p or within `tolerance` of it,
 * or -1. An obstacle inside another is found first when it is on top.
 */
export function obstacleAt(obstacles, p, tolerance = 0) {
  for (let i = obstacles.length - 1; i >= 0; i--) {
    if (drawableObstacle(obstacles[i]) && obstacleDistance(obstacles[i], p) <= tolerance) return i;
  }
  return -1;
}

/**
 * The workspace handle at p within `tolerance`: a box's corner
 * ('x0y0', 'x1y0', 'x1y1', 'x0y1') or edge ('x0', 'x1', 'y0', 'y1'); a
 * disc's rim ('rim'). Null when none.
 */
export function workspaceHandleAt(w, p, tolerance) {
  if (!w) return null;
  if (w.kind === 'disc') {
    return Math.abs(Math.hypot(p[0] - w.center[0], p[1] - w.center[1]) - w.radius) <= tolerance ? 'rim' : null;
  }
  const near = (a, b) => Math.abs(a - b) <= tolerance;
  const within = (x, lo, hi) => x >= lo - tolerance && x <= hi + tolerance;
  const sx = near(p[0], w.min[0]) ? 'x0' : near(p[0], w.max[0]) ? 'x1' : null;
  const sy = near(p[1], w.min[1]) ? 'y0' : near(p[1], w.max[1]) ? 'y1' : null;
  if (sx && sy) return sx + sy;
  if (sx && within(p[1], w.min[1], w.max[1])) return sx;
  if (sy && within(p[0], w.min[0], w.max[0])) return sy;
  return null;
}

/** The workspace with `handle` dragged to p (rounded; a box keeps at least MIN_SHAPE body sizes across). */
export function dragWorkspace(w, handle, p, unit = 1) {
  const step = gridStep(unit);
  if (w.kind === 'disc') {
    const radius = snap(Math.max(MIN_SHAPE * unit, Math.hypot(p[0] - w.center[0], p[1] - w.center[1])), step);
    return { ...w, center: [...w.center], radius };
  }
  const min = [...w.min];
  const max = [...w.max];
  const gap = MIN_SHAPE * unit;
  if (handle.includes('x0')) min[0] = snap(Math.min(p[0], max[0] - gap), step);
  if (handle.includes('x1')) max[0] = snap(Math.max(p[0], min[0] + gap), step);
  if (handle.includes('y0')) min[1] = snap(Math.min(p[1], max[1] - gap), step);
  if (handle.includes('y1')) max[1] = snap(Math.max(p[1], min[1] + gap), step);
  return { kind: 'box', min, max };
}

/**
 * A workspace of `kind` ('box' | 'disc' | null) around the start and
 * goal, and the obstacles, with room for the body: what the panel's
 * workspace menu makes.
 */
export function workspaceAround(kind, { start, goal, obstacles = [], unit = 1 }) {
  if (!kind) return null;
  const points = [start, goal];
  const b = sceneBounds({ obstacles }) ?? [start[0], start[1], start[0], start[1]];
  const x0 = Math.min(b[0], ...points.map((p) => p[0])) - 2 * unit;
  const y0 = Math.min(b[1], ...points.map((p) => p[1])) - 2 * unit;
  const x1 = Math.max(b[2], ...points.map((p) => p[0])) + 2 * unit;
  const y1 = Math.max(b[3], ...points.map((p) => p[1])) + 2 * unit;
  const step = gridStep(unit) * 10;
  if (kind === 'box') return { kind: 'box', min: [snap(x0, step), snap(y0, step)], max: [snap(x1, step), snap(y1, step)] };
  const center = [snap((x0 + x1) / 2, step), snap((y0 + y1) / 2, step)];
  return { kind: 'disc', center, radius: snap(Math.hypot(x1 - x0, y1 - y0) / 2, step) };
}

// ---- refusals in words ------------------------------------------------------

/**
 * The refusal a planner error carries ({reason, obstacle} or null): the
 * error's own `reason` and `obstacle` when it has them (the core's
 * machine-readable fields), else read from its message.
 */
export function refusalOf(error) {
  const reason = error?.reason;
  if (REFUSALS.includes(reason)) {
    const obstacle = Number.isInteger(error.obstacle) ? error.obstacle : null;
    return { reason, obstacle };
  }
  const message = String(error?.message ?? '');
  const inside = /^(start|goal)\.position: .*inside obstacles\[(\d+)\]/.exec(message);
  if (inside) return { reason: `${inside[1]}_in_obstacle`, obstacle: Number(inside[2]) };
  const outside = /^(start|goal)\.position: .*outside the workspace/.exec(message);
  if (outside) return { reason: `${outside[1]}_outside_workspace`, obstacle: null };
  return null;
}

const short = (x) => String(Number(x.toPrecision(3)));

/**
 * A refusal in words, for the status line: what is wrong and where.
 * `margin`: the margin in force; `body`: "the ball" or "the body".
 */
export function refusalWords(refusal, { margin = 1, body = 'the ball' } = {}) {
  const n = refusal.obstacle === null || refusal.obstacle === undefined ? '' : ` ${refusal.obstacle + 1}`;
  const closer = `or closer to it than the margin (${short(margin)})`;
  switch (refusal.reason) {
    case 'start_in_obstacle':
      return `the start is inside obstacle${n}, ${closer}. Move or delete the obstacle.`;
    case 'goal_in_obstacle':
      return `the goal is inside obstacle${n}, ${closer}. Move the goal out of it.`;
    case 'start_outside_workspace':
      return 'the start is outside the workspace. Make the workspace larger.';
    case 'goal_outside_workspace':
      return 'the goal is outside the workspace. Move the goal in, or make the workspace larger.';
    case 'disconnected':
      return `no way from the start to the goal: a wall is in between, or no passage is wide enough for ${body} and the margin.`;
    case 'too_narrow':
      return 'the only passage from the start to the goal is too narrow to plan through.';
    default:
      return refusal.reason;
  }
}

/** An obstacle in a few words, for its list entry: "disc at (1, 2), radius 0.5", "polygon of 4 corners". */
export function obstacleWords(o) {
  const n = (x) => String(Number(x.toFixed(2)));
  if (o.kind === 'disc') return `disc at (${n(o.center[0])}, ${n(o.center[1])}), radius ${n(o.radius)}`;
  const c = polygonCorners(o.points);
  const rect =
    c.length === 4 &&
    c.every((p, i) => {
      const q = c[(i + 1) % 4];
      return p[0] === q[0] || p[1] === q[1];
    });
  if (rect) {
    const [x0, y0, x1, y1] = obstacleBounds(o);
    return `rectangle ${n(x1 - x0)} × ${n(y1 - y0)} at (${n((x0 + x1) / 2)}, ${n((y0 + y1) / 2)})`;
  }
  return `polygon of ${c.length} corners`;
}

// ---- the URL hash -------------------------------------------------------------

const num = (x) => String(Number(x.toPrecision(6)));

function numbersOf(text) {
  const v = (text ?? '').split(',').map((s) => (s.trim() === '' ? NaN : Number(s)));
  return v.every(Number.isFinite) ? v : null;
}

/** A workspace in the hash: `box,x0,y0,x1,y1` or `disc,cx,cy,r`. */
export function workspaceToText(w) {
  if (w.kind === 'disc') return ['disc', ...[...w.center, w.radius].map(num)].join(',');
  return ['box', ...[...w.min, ...w.max].map(num)].join(',');
}

export function workspaceFromText(text) {
  const [kind, ...rest] = String(text).split(',');
  const v = numbersOf(rest.join(','));
  if (!v) return null;
  if (kind === 'box' && v.length === 4) return { kind: 'box', min: v.slice(0, 2), max: v.slice(2) };
  if (kind === 'disc' && v.length === 3) return { kind: 'disc', center: v.slice(0, 2), radius: v[2] };
  return null;
}

/** Obstacles in the hash: `;`-separated `disc,x,y,r` and `poly,x1,y1,x2,y2,…`. */
export function obstaclesToText(obstacles) {
  return obstacles
    .map((o) =>
      o.kind === 'disc'
        ? ['disc', ...[...o.center, o.radius].map(num)].join(',')
        : ['poly', ...o.points.flat().map(num)].join(','),
    )
    .join(';');
}

export function obstaclesFromText(text) {
  if (String(text).trim() === '') return [];
  const out = [];
  for (const item of String(text).split(';')) {
    const [kind, ...rest] = item.split(',');
    const v = numbersOf(rest.join(','));
    if (!v) return null;
    if (kind === 'disc' && v.length === 3) out.push({ kind: 'disc', center: v.slice(0, 2), radius: v[2] });
    else if (kind === 'poly' && v.length >= 6 && v.length % 2 === 0) {
      const points = [];
      for (let i = 0; i < v.length; i += 2) points.push([v[i], v[i + 1]]);
      out.push({ kind: 'polygon', points });
    } else return null;
  }
  return out;
}

/** The hash entries [key, text] of a getState() object's scene (only what is set). */
export function sceneToHashEntries(state) {
  const entries = [];
  if (state.workspace && drawableWorkspace(state.workspace)) entries.push(['workspace', workspaceToText(state.workspace)]);
  if (Array.isArray(state.obstacles) && state.obstacles.length && state.obstacles.every(drawableObstacle)) {
    entries.push(['obstacles', obstaclesToText(state.obstacles)]);
  }
  if (typeof state.margin === 'number' && Number.isFinite(state.margin)) entries.push(['margin', num(state.margin)]);
  return entries;
}

/**
 * Read the scene entries of a hash (URLSearchParams) into `state` (a
 * setState() object); keys that cannot be read go to `problems`.
 */
export function sceneFromHashParams(params, state, problems) {
  if (params.has('workspace')) {
    const text = params.get('workspace');
    const w = text === '' ? null : workspaceFromText(text);
    if (w || text === '') state.workspace = w;
    else problems.push('workspace');
  }
  if (params.has('obstacles')) {
    const o = obstaclesFromText(params.get('obstacles'));
    if (o) state.obstacles = o;
    else problems.push('obstacles');
  }
  if (params.has('margin')) {
    const text = params.get('margin');
    const m = text === '' ? null : Number(text);
    if (m === null || (Number.isFinite(m) && m >= 0)) state.margin = m;
    else problems.push('margin');
  }
}
