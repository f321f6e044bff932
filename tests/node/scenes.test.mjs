// Scenes through the Node package: the request's workspace, obstacles and
// margin reach the planner, the maneuver echoes them, its contact path
// keeps them, and a refusal throws an Error carrying its reason.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadPkg, IDENTITY, axisAngle, assertClose } from './helpers.mjs';

const { plan, sample } = await loadPkg();

const scene = {
  workspace: { kind: 'box', min: [-5, -4], max: [5, 4] },
  obstacles: [
    { kind: 'disc', center: [0, 0], radius: 0.8 },
    { kind: 'polygon', points: [[1, 1], [2, 1], [2, 3], [1, 3], [1, 1]] },
  ],
};
const start = { position: [-3, 0], orientation: [1, 0, 0, 0] };
const goal = { position: [3, 0], orientation: axisAngle([1, 0, 0], Math.PI / 2) };

// Clearance of a contact point: the margin (1) from each obstacle, inside the box.
function clearance(p) {
  const [x, y] = p;
  let c = Math.min(x + 5, 5 - x, y + 4, 4 - y);
  c = Math.min(c, Math.hypot(x, y) - 0.8 - 1);
  const dx = Math.max(1 - x, 0, x - 2), dy = Math.max(1 - y, 0, y - 3);
  const inside = x > 1 && x < 2 && y > 1 && y < 3;
  return Math.min(c, (inside ? -1 : Math.hypot(dx, dy)) - 1);
}

test('a scene plan reaches the goal, echoes the scene and keeps it', () => {
  const m = plan({ start, goal, ...scene, id: 'scene' });
  assert.equal(m.id, 'scene');
  assert.deepEqual(m.workspace, scene.workspace);
  assert.equal(m.obstacles.length, 2);
  assert.equal(m.obstacles[1].points.length, 4, 'the closing point is dropped');
  assert.equal(m.margin, 1, 'the default margin is echoed');
  const end = sample(m, m.duration);
  assertClose(end.position, goal.position, 1e-9, 'end position');
  for (let i = 0; i <= 1000; i++) {
    const s = sample(m, (m.duration * i) / 1000);
    assert.ok(clearance(s.position) >= -1e-9, `clearance at ${s.position}`);
  }
});

test('shortest is honoured with a scene', () => {
  const m = plan({ start, goal, ...scene, planner: 'shortest' });
  assert.ok(['shortest', 'scene'].includes(m.planner), m.planner);
  assertClose(sample(m, m.duration).position, goal.position, 1e-9, 'end position');
});

test('a refusal throws with its reason and the obstacle', () => {
  assert.throws(
    () => plan({ start, goal: { position: [0.5, 0], orientation: IDENTITY.orientation }, ...scene }),
    (e) => e instanceof Error && e.reason === 'goal_in_obstacle' && e.obstacle === 0 && /goal\.position/.test(e.message),
  );
  const wall = { obstacles: [{ kind: 'polygon', points: [[-0.2, -9], [0.2, -9], [0.2, 9], [-0.2, 9]] }], workspace: scene.workspace };
  assert.throws(() => plan({ start, goal, ...wall }), (e) => e.reason === 'disconnected');
});

test('scene errors name the field', () => {
  assert.throws(() => plan({ start, goal, obstacles: [{ kind: 'polygon', points: [[0, 0], [1, 1], [1, 0], [0, 1]] }] }), /obstacles\[0\]\.points/);
  assert.throws(() => plan({ start, goal, ...scene, segments: 7 }), /^Error: segments|segments/);
  assert.throws(() => plan({ start, goal, ...scene, planner: 'straight' }), /planner/);
  assert.throws(() => plan({ start, goal, margin: 0 }), /margin/);
});
