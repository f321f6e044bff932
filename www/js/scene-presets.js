// Preset scenes: a workspace, obstacles and a start and goal chosen to
// show one way the ball gets round what is in its way. Coordinates are in
// body sizes (radii of the ball) and scaled to the body; every one is
// feasible: start and goal are joined in the free space (the margin is the
// body's default). Pure: no DOM.

import { fromAxisAngle, IDENTITY } from './quat.js';

const DEG = Math.PI / 180;
const rect = (x0, y0, x1, y1) => ({ kind: 'polygon', points: [[x0, y0], [x1, y0], [x1, y1], [x0, y1]] });
const post = (x, y, r) => ({ kind: 'disc', center: [x, y], radius: r });

export const SCENE_PRESETS = [
  {
    id: 'none',
    label: 'Empty plate',
    // No workspace and no obstacles: the plain planner's plan.
    workspace: null,
    obstacles: [],
    goal: { position: [2.5, 1.5], orientation: [Math.SQRT1_2, 0, 0, Math.SQRT1_2] },
  },
  {
    id: 'corridor',
    label: 'Corridor: through a passage, turned 90°',
    // Walls from the workspace's edges leave a passage 2.6 radii wide: 0.6
    // radii of free width for the centre, with the default margin of one
    // radius. The turn is made where there is room.
    workspace: { kind: 'box', min: [-2, -2.6], max: [9, 2.6] },
    obstacles: [rect(2.5, 1.3, 5.5, 2.6), rect(2.5, -2.6, 5.5, -1.3)],
    goal: { position: [7, 0], orientation: fromAxisAngle([0, 0, 1], 90 * DEG) },
  },
  {
    id: 'parking',
    label: 'Parking between posts: sidestep into the gap',
    // Two posts 3.6 radii apart and a kerb behind them: the gap leaves 1
    // radius of free width for the centre; the goal keeps the start's
    // orientation (parallel parking).
    workspace: null,
    obstacles: [post(2, 2, 0.3), post(5.6, 2, 0.3), rect(-1, 3.4, 8.6, 4)],
    goal: { position: [3.8, 2], orientation: IDENTITY },
  },
  {
    id: 'pocket',
    label: 'Pocket: in through a door, a half turn inside',
    // A C-shaped wall (one polygon, not convex) with a door 2.4 radii wide
    // (0.4 of free width) and a room of 2.4 × 2.8 radii of free space.
    workspace: null,
    obstacles: [
      {
        kind: 'polygon',
        points: [
          [2.5, 1.2], [2.5, 2.8], [7.7, 2.8], [7.7, -2.8], [2.5, -2.8], [2.5, -1.2],
          [2.9, -1.2], [2.9, -2.4], [7.3, -2.4], [7.3, 2.4], [2.9, 2.4], [2.9, 1.2],
        ],
      },
    ],
    goal: { position: [5.1, 0], orientation: fromAxisAngle([0, 0, 1], 180 * DEG) },
  },
  {
    id: 'small-box',
    label: 'Small box: a quarter tip-over in 2.4 × 2.4 radii',
    // No obstacle, but the contact point must stay in a box 2.4 radii
    // wide: the turn is made of many small loops.
    workspace: { kind: 'box', min: [-1.2, -1.2], max: [1.2, 1.2] },
    obstacles: [],
    goal: { position: [0, 0], orientation: fromAxisAngle([1, 0, 0], 90 * DEG) },
  },
  {
    id: 'round-plate',
    label: 'Round plate with posts',
    workspace: { kind: 'disc', center: [2.5, 0], radius: 5 },
    obstacles: [post(2.5, 0, 0.6), post(1.5, 2.4, 0.4), post(3.6, -2.4, 0.4), post(5, 1.2, 0.35)],
    goal: { position: [5.5, -0.5], orientation: fromAxisAngle([1, 1, 0], 120 * DEG) },
  },
];

const scale = (p, k) => [p[0] * k, p[1] * k];

function scaleObstacle(o, k) {
  return o.kind === 'disc'
    ? { kind: 'disc', center: scale(o.center, k), radius: o.radius * k }
    : { kind: 'polygon', points: o.points.map((p) => scale(p, k)) };
}

function scaleWorkspace(w, k) {
  if (!w) return null;
  return w.kind === 'disc'
    ? { kind: 'disc', center: scale(w.center, k), radius: w.radius * k }
    : { kind: 'box', min: scale(w.min, k), max: scale(w.max, k) };
}

/**
 * The request changes of preset `id` for a body of size `unit` (start at
 * the origin, unturned; the default margin), or null for an unknown id.
 */
export function scenePresetChanges(id, unit = 1) {
  const p = SCENE_PRESETS.find((x) => x.id === id);
  if (!p) return null;
  return {
    start: { position: [0, 0], orientation: [...IDENTITY] },
    // cos 90° is 6e-17 in floating point: written 0, for a readable link.
    goal: { position: scale(p.goal.position, unit), orientation: p.goal.orientation.map((x) => (Math.abs(x) < 1e-15 ? 0 : x)) },
    workspace: scaleWorkspace(p.workspace, unit),
    obstacles: p.obstacles.map((o) => scaleObstacle(o, unit)),
    margin: null,
  };
}
