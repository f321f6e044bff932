// The scene editor's DOM-free modules: reading the scene attributes
// (scene-edit.js), its geometry (probing, hit-testing, the shading's grown
// obstacles), the editor's shapes, the URL hash, the presets
// (scene-presets.js) and the editor's state (scene-model.js); and, with
// the Node build, planning a scene through the playground's model.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { hashToState, stateToHash } from '../../www/js/hash.js';
import { adoptManeuver, planWanted, randomGoalChange, request, requestOf } from '../../www/js/model.js';
import {
  closePolygon,
  discFromDrag,
  dragWorkspace,
  goalRefusal,
  grownPieces,
  insidePolygon,
  locate,
  marginOf,
  obstacleAt,
  obstacleDistance,
  obstaclesFromText,
  obstaclesToText,
  parseSceneField,
  polygonProblem,
  rectFromDrag,
  refusalOf,
  refusalWords,
  sceneAttributeChanges,
  sceneBounds,
  sceneRequestFields,
  workspaceAround,
  workspaceDistance,
  workspaceFromText,
  workspaceHandleAt,
  workspaceToText,
} from '../../www/js/scene-edit.js';
import {
  addCorner,
  addObstacleChange,
  closePolygonChange,
  deleteObstacleChange,
  goalFree,
  goalMayGo,
  presetSceneChange,
  sceneWords,
  setTool,
} from '../../www/js/scene-model.js';
import { SCENE_PRESETS, scenePresetChanges } from '../../www/js/scene-presets.js';
import { createState } from '../../www/js/state.js';
import { loadPkg } from './helpers.mjs';

const pkg = await loadPkg();

/** Whether this build of the planner takes scene fields (before it did, it refused them as unknown). */
function plansScenes() {
  try {
    pkg.plan({ start: { position: [0, 0], orientation: [1, 0, 0, 0] }, goal: { position: [1, 0], orientation: [1, 0, 0, 0] }, obstacles: [] });
    return true;
  } catch (e) {
    return !/unknown field/.test(e.message);
  }
}

/** A seeded generator in [0, 1) (mulberry32), for reproducible samples. */
function seeded(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const square = (x0, y0, x1, y1) => ({ kind: 'polygon', points: [[x0, y0], [x1, y0], [x1, y1], [x0, y1]] });
const U = { kind: 'polygon', points: [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]] };

test('scene attributes: empty means none, text that is not JSON is refused naming the attribute, the rest is the core’s', () => {
  assert.equal(parseSceneField('workspace', null), null);
  assert.equal(parseSceneField('workspace', '  '), null);
  assert.deepEqual(parseSceneField('obstacles', ''), []);
  assert.equal(parseSceneField('margin', null), null);
  assert.equal(parseSceneField('margin', '0.5'), 0.5);
  assert.throws(() => parseSceneField('obstacles', '[{"kind":"disc",'), /^Error: obstacles: not valid JSON \(/);
  assert.throws(() => sceneAttributeChanges('workspace', '{box}'), /^Error: workspace: not valid JSON/);
  // Passed as given: a wrong kind is for the core to name.
  assert.deepEqual(sceneAttributeChanges('obstacles', '[{"kind":"star"}]'), { obstacles: [{ kind: 'star' }] });
  assert.equal(sceneAttributeChanges('goal', '{}'), null, 'only the scene’s names');
  // An object property is copied: changing it later changes nothing here.
  const given = [{ kind: 'disc', center: [1, 2], radius: 0.5 }];
  const read = parseSceneField('obstacles', given);
  given[0].center[0] = 9;
  assert.equal(read[0].center[0], 1);
});

test('requests carry only the scene fields that are set', () => {
  const wanted = { start: {}, goal: {}, shape: { kind: 'sphere', radius: 1 }, planner: 'auto', segments: null };
  assert.deepEqual(sceneRequestFields({ ...wanted, workspace: null, obstacles: [], margin: null }), {});
  const disc = { kind: 'disc', center: [1, 1], radius: 0.5 };
  const req = requestOf({ ...wanted, workspace: null, obstacles: [disc], margin: 0.25 });
  assert.deepEqual(req.obstacles, [disc]);
  assert.equal(req.margin, 0.25);
  assert.ok(!('workspace' in req));
  assert.deepEqual(Object.keys(requestOf({ ...wanted, workspace: null, obstacles: [], margin: null })).sort(), ['goal', 'planner', 'start']);
});

test('polygons: simple ones of either orientation pass; crossing edges, no area and too few corners are named', () => {
  assert.equal(polygonProblem(square(0, 0, 1, 1).points), null);
  assert.equal(polygonProblem([...square(0, 0, 1, 1).points].reverse()), null);
  assert.equal(polygonProblem(U.points), null, 'not convex');
  assert.equal(polygonProblem([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]), null, 'a repeated closing point is dropped');
  assert.equal(polygonProblem([[0, 0], [1, 0], [2, 0], [2, 1]]), null, 'collinear corners');
  assert.match(polygonProblem([[0, 0], [1, 1], [1, 0], [0, 1]]), /edges 1 and 3 cross/);
  assert.match(polygonProblem([[0, 0], [1, 0], [2, 0]]), /no area/);
  assert.match(polygonProblem([[0, 0], [1, 0]]), /at least 3/);
  assert.deepEqual(closePolygon([[0, 0], [1, 1], [1, 0], [0, 1]]).problem, 'its edges 1 and 3 cross');
});

test('distances: signed distance to discs and polygons (convex or not), to the workspace from inside', () => {
  const disc = { kind: 'disc', center: [1, 0], radius: 0.5 };
  assert.equal(obstacleDistance(disc, [3, 0]), 1.5);
  assert.equal(obstacleDistance(disc, [1, 0]), -0.5);
  assert.equal(obstacleDistance(square(0, 0, 2, 2), [3, 1]), 1);
  assert.equal(obstacleDistance(square(0, 0, 2, 2), [1, 1.5]), -0.5);
  // In the U's notch: outside, 0.5 from both arms.
  assert.ok(!insidePolygon([1.5, 2], U.points));
  assert.equal(obstacleDistance(U, [1.5, 2]), 0.5);
  assert.equal(obstacleDistance(U, [0.5, 2]), -0.5);
  assert.equal(workspaceDistance({ kind: 'box', min: [0, 0], max: [4, 2] }, [1, 1]), 1);
  assert.equal(workspaceDistance({ kind: 'box', min: [0, 0], max: [4, 2] }, [7, 6]), -5);
  assert.equal(workspaceDistance({ kind: 'disc', center: [0, 0], radius: 2 }, [0, 3]), -1);
  assert.equal(workspaceDistance(null, [5, 5]), Infinity);
});

test('locate and the goal drop: inside an obstacle or its margin, or out of the workspace, is refused with the core’s reason', () => {
  const scene = { workspace: { kind: 'box', min: [-3, -3], max: [6, 3] }, obstacles: [{ kind: 'disc', center: [3, 0], radius: 0.5 }, square(-1, 2, 1, 2.5)] };
  assert.deepEqual(goalRefusal(scene, [0, 0], 1), null);
  assert.deepEqual(goalRefusal(scene, [3, 1.2], 1), { reason: 'goal_in_obstacle', obstacle: 0 }, 'in the margin');
  assert.deepEqual(goalRefusal(scene, [3, 1.6], 1), null, 'just beyond it');
  assert.deepEqual(goalRefusal(scene, [0, 1.2], 1), { reason: 'goal_in_obstacle', obstacle: 1 });
  assert.deepEqual(goalRefusal(scene, [8, 0], 1), { reason: 'goal_outside_workspace' });
  // Touching at exactly the margin is allowed.
  assert.equal(locate(scene, [3, 1.5], 1).free, true);
  assert.equal(locate(scene, [3, 1.5], 1).limit, 0);
  // Inside an obstacle that sticks out of the workspace: the obstacle is named.
  const edge = { workspace: { kind: 'box', min: [0, 0], max: [2, 2] }, obstacles: [{ kind: 'disc', center: [2, 1], radius: 0.5 }] };
  assert.deepEqual(goalRefusal(edge, [2.1, 1], 0.1), { reason: 'goal_in_obstacle', obstacle: 0 });
  assert.equal(marginOf(null, { kind: 'sphere', radius: 2 }), 2, 'the ball’s radius by default');
  assert.equal(marginOf(0.3, { kind: 'sphere', radius: 2 }), 0.3);
  assert.equal(marginOf(null, { kind: 'spheroid' }, { rho: [0, 1, 0], h: [-1.5, 0, 1.5], size: 1.5 }), 1.5, 'a body’s circumradius');
});

test('the shaded margin: the grown pieces cover exactly the points within the margin of an obstacle', () => {
  const rand = seeded(7);
  const margin = 0.6;
  for (const o of [U, { kind: 'disc', center: [1, 1], radius: 0.7 }, { kind: 'polygon', points: [[0, 0], [3, 1], [0, 2]].reverse() }]) {
    const pieces = grownPieces(o, margin);
    let checked = 0;
    for (let k = 0; k < 4000; k++) {
      const p = [-1.5 + 6 * rand(), -1.5 + 6 * rand()];
      const d = obstacleDistance(o, p);
      // The circles are polygons of 32 (64) corners: within 0.5% of the margin of the true boundary.
      if (Math.abs(d - margin) < 0.01 * margin) continue;
      const inUnion = pieces.some((piece) => insidePolygon(p, piece));
      assert.equal(inUnion, d < margin, `${o.kind} at [${p}]: distance ${d}`);
      checked++;
    }
    assert.ok(checked > 3500);
  }
});

test('drawing: discs and rectangles from drags (rounded to a hundredth), clicks make nothing', () => {
  assert.deepEqual(discFromDrag([1.234, 2.345], [2.234, 2.345]), { kind: 'disc', center: [1.23, 2.35], radius: 1 });
  assert.equal(discFromDrag([0, 0], [0.05, 0]), null);
  assert.deepEqual(rectFromDrag([2, 1], [0, 0]), { kind: 'polygon', points: [[0, 0], [2, 0], [2, 1], [0, 1]] });
  assert.equal(rectFromDrag([0, 0], [2, 0.05]), null, 'too thin');
  // A body of size 10 rounds to a tenth.
  assert.deepEqual(discFromDrag([1.234, 0], [1.234, 5.56], 10), { kind: 'disc', center: [1.2, 0], radius: 5.6 });
});

test('hit-testing: the topmost obstacle, the workspace’s corners, edges and rim', () => {
  const obstacles = [square(0, 0, 4, 4), { kind: 'disc', center: [2, 2], radius: 0.5 }];
  assert.equal(obstacleAt(obstacles, [2, 2]), 1, 'the one drawn last is on top');
  assert.equal(obstacleAt(obstacles, [3, 3]), 0);
  assert.equal(obstacleAt(obstacles, [4.05, 3], 0.1), 0, 'within the tolerance');
  assert.equal(obstacleAt(obstacles, [5, 5], 0.1), -1);
  const box = { kind: 'box', min: [0, 0], max: [4, 2] };
  assert.equal(workspaceHandleAt(box, [0.05, 1], 0.1), 'x0');
  assert.equal(workspaceHandleAt(box, [3.95, 2.05], 0.1), 'x1y1');
  assert.equal(workspaceHandleAt(box, [2, 1], 0.1), null);
  assert.equal(workspaceHandleAt(box, [0.05, 5], 0.1), null, 'beyond the edge’s ends');
  assert.deepEqual(dragWorkspace(box, 'x1y1', [6.004, 3]), { kind: 'box', min: [0, 0], max: [6, 3] });
  assert.deepEqual(dragWorkspace(box, 'x0', [9, 1]), { kind: 'box', min: [3.9, 0], max: [4, 2] }, 'never inside out');
  const disc = { kind: 'disc', center: [0, 0], radius: 3 };
  assert.equal(workspaceHandleAt(disc, [0, 3.05], 0.1), 'rim');
  assert.deepEqual(dragWorkspace(disc, 'rim', [4, 0]), { kind: 'disc', center: [0, 0], radius: 4 });
  const around = workspaceAround('box', { start: [0, 0], goal: [3, 1], obstacles: [{ kind: 'disc', center: [5, 0], radius: 1 }] });
  assert.deepEqual(around, { kind: 'box', min: [-2, -3], max: [8, 3] });
  assert.deepEqual(sceneBounds({ workspace: null, obstacles: [] }), null);
});

test('the hash: workspace, obstacles and margin round-trip (6 digits); unreadable ones are reported, the rest kept', () => {
  const scene = {
    workspace: { kind: 'box', min: [-2, -2.5], max: [9, 2.5] },
    obstacles: [{ kind: 'disc', center: [1.5, 2], radius: 0.3 }, square(2.5, 1.3, 5.5, 2.6), U],
    margin: 0.75,
  };
  const state = {
    start: { position: [0, 0], orientation: [1, 0, 0, 0] },
    goal: { position: [7, 0], orientation: [Math.SQRT1_2, 0, 0, Math.SQRT1_2] },
    shape: { kind: 'sphere', radius: 1 },
    planner: 'auto',
    segments: null,
    ...scene,
    camera: { yaw: -60, pitch: 32, distance: 12, target: [1, 0.5, 1] },
    t: 0,
  };
  const hash = stateToHash(state);
  assert.match(hash, /&workspace=box,-2,-2\.5,9,2\.5&obstacles=disc,1\.5,2,0\.3;poly,2\.5,1\.3,5\.5,1\.3,/);
  assert.match(hash, /&margin=0\.75/);
  const back = hashToState(hash);
  assert.deepEqual(back.problems, []);
  for (const key of ['workspace', 'obstacles', 'margin']) assert.deepEqual(back.state[key], scene[key], key);
  // None: nothing in the hash.
  assert.doesNotMatch(stateToHash({ ...state, workspace: null, obstacles: [], margin: null }), /workspace|obstacles|margin/);
  assert.deepEqual(workspaceFromText(workspaceToText({ kind: 'disc', center: [1, 2], radius: 3 })), { kind: 'disc', center: [1, 2], radius: 3 });
  assert.deepEqual(obstaclesFromText(obstaclesToText([])), []);
  const bad = hashToState('#workspace=box,1,2,3&obstacles=disc,1,2,x&margin=-1&goal=1,2,1,0,0,0');
  assert.deepEqual(bad.problems.sort(), ['margin', 'obstacles', 'workspace']);
  assert.deepEqual(bad.state.goal, { position: [1, 2], orientation: [1, 0, 0, 0] });
  assert.equal(obstaclesFromText('poly,0,0,1,0,1'), null, 'odd coordinate count');
});

test('presets: valid polygons, start and goal in the free space with the default margin, scaled to the body', () => {
  assert.ok(SCENE_PRESETS.length >= 5);
  for (const p of SCENE_PRESETS) {
    const changes = scenePresetChanges(p.id);
    for (const o of changes.obstacles) if (o.kind === 'polygon') assert.equal(polygonProblem(o.points), null, p.id);
    for (const key of ['start', 'goal']) {
      const at = locate(changes, changes[key].position, 1);
      assert.ok(at.free && at.clearance > 0.1, `${p.id}: the ${key} has clearance ${at.clearance}`);
    }
    const q = changes.goal.orientation;
    assert.ok(Math.abs(Math.hypot(...q) - 1) < 1e-12);
  }
  for (const id of ['corridor', 'parking', 'pocket']) assert.ok(SCENE_PRESETS.some((p) => p.id === id), id);
  const big = scenePresetChanges('corridor', 2);
  assert.deepEqual(big.workspace, { kind: 'box', min: [-4, -5.2], max: [18, 5.2] });
  assert.equal(scenePresetChanges('nowhere'), null);
});

test('refusals: the error’s reason and obstacle (or its message) become words naming the obstacle from 1', () => {
  assert.deepEqual(refusalOf(Object.assign(new Error('x'), { reason: 'goal_in_obstacle', obstacle: 2 })), { reason: 'goal_in_obstacle', obstacle: 2 });
  assert.deepEqual(refusalOf(Object.assign(new Error('x'), { reason: 'disconnected' })), { reason: 'disconnected', obstacle: null });
  assert.deepEqual(
    refusalOf(new Error('start.position: the contact point is inside obstacles[3] or nearer to it than the margin 1 (short by 0.2)')),
    { reason: 'start_in_obstacle', obstacle: 3 },
  );
  assert.equal(refusalOf(new Error('goal.orientation: quaternion norm 2 is not 1')), null);
  assert.match(refusalWords({ reason: 'goal_in_obstacle', obstacle: 2 }, { margin: 1 }), /^the goal is inside obstacle 3, or closer to it than the margin \(1\)/);
  assert.match(refusalWords({ reason: 'disconnected', obstacle: null }), /no way from the start to the goal/);
  assert.match(refusalWords({ reason: 'too_narrow', obstacle: null }), /too narrow/);
  assert.match(refusalWords({ reason: 'start_outside_workspace', obstacle: null }), /start is outside the workspace/);
});

test('the editor’s state: tools, a polygon that crosses itself is not closed, the goal is kept out of obstacles', () => {
  const state = createState();
  setTool(state, 'polygon');
  for (const p of [[0, 0], [1, 1], [1, 0], [0, 1]]) addCorner(state, p);
  assert.equal(closePolygonChange(state), null);
  assert.match(state.sceneEdit.problem, /edges 1 and 3 cross/);
  assert.equal(state.sceneEdit.corners.length, 4, 'the corners stay, to be fixed');
  setTool(state, 'nonsense');
  assert.equal(state.sceneEdit.tool, 'select');
  assert.equal(state.sceneEdit.corners.length, 0);

  const disc = { kind: 'disc', center: [3, 0], radius: 0.5 };
  const changes = addObstacleChange(state, disc);
  assert.deepEqual(changes, { workspace: null, obstacles: [disc], margin: null });
  assert.equal(state.sceneEdit.selected, 0, 'the new obstacle is selected');
  state.sceneDraft = { ...changes, error: null };
  assert.equal(goalMayGo(state, 3, 1.2), false);
  assert.deepEqual(state.sceneEdit.goalRefused, { position: [3, 1.2], reason: 'goal_in_obstacle', obstacle: 0 });
  assert.equal(goalMayGo(state, 3, 2), true);
  assert.equal(state.sceneEdit.goalRefused, null);
  assert.deepEqual(deleteObstacleChange(state, 0).obstacles, []);
  assert.equal(deleteObstacleChange(state, 5), null);
  assert.equal(presetSceneChange(state, 'pocket').obstacles.length, 1);

  // In words, for the view's description; a random goal lands in the free space.
  state.sceneDraft = { workspace: { kind: 'box', min: [-3, -3], max: [3, 3] }, obstacles: [disc, square(-3, -3, 3, -1)], margin: 0.5, error: null };
  assert.equal(
    sceneWords(state),
    'The contact point stays in a box from (-3.00, -3.00) to (3.00, 3.00). 2 obstacles, kept 0.50 away: 1, a disc at (3, 0), radius 0.5; 2, a rectangle 6 × 2 at (0, -2).',
  );
  const rand = seeded(3);
  for (let i = 0; i < 20; i++) assert.ok(goalFree(state, randomGoalChange(state, rand).goal.position));
});

test('planning a scene through the model: the maneuver echoes it; a refused scene stays drawn with its reason', { skip: !plansScenes() && 'this build of the planner takes no scene fields' }, () => {
  const state = createState();
  const post = { kind: 'disc', center: [1.25, 0.75], radius: 0.4 };
  request(state, { obstacles: [post] });
  const ok = planWanted(state, pkg);
  assert.ok(ok.maneuver, ok.error?.message);
  assert.deepEqual(ok.maneuver.obstacles, [post]);
  assert.equal(ok.maneuver.margin, 1, 'the margin in force: the radius');
  assert.deepEqual(state.obstacles, [post]);
  assert.deepEqual(state.sceneDraft.obstacles, [post]);

  // A post on the start: refused, named; the accepted scene stays, the draft shows what was asked.
  const onStart = { kind: 'disc', center: [0, 0], radius: 0.3 };
  request(state, { obstacles: [post, onStart] });
  const refused = planWanted(state, pkg);
  assert.equal(refused.error.reason, 'start_in_obstacle');
  assert.equal(refused.error.obstacle, 1);
  assert.deepEqual(state.obstacles, [post], 'the accepted scene');
  assert.deepEqual(state.sceneDraft.obstacles, [post, onStart], 'the drawn one');
  assert.equal(state.refusal.obstacle, 1);
  // The next change (a goal moved) is planned with the drawn scene: still refused.
  request(state, { goal: { position: [3, 1], orientation: state.goal.orientation } });
  assert.equal(planWanted(state, pkg).error?.reason, 'start_in_obstacle');
  // Deleting the post plans again.
  request(state, deleteObstacleChange(state, 1));
  assert.ok(planWanted(state, pkg).maneuver);
  assert.equal(state.refusal, null);

  // A maneuver document with a scene (a line of `plateball plan`) brings its scene along.
  const doc = pkg.plan({ start: state.start, goal: state.goal, workspace: { kind: 'disc', center: [1, 1], radius: 4 }, obstacles: [post], margin: 0.5 });
  const fresh = createState();
  assert.ok(adoptManeuver(fresh, pkg, doc).maneuver);
  assert.deepEqual(fresh.workspace, { kind: 'disc', center: [1, 1], radius: 4 });
  assert.deepEqual(fresh.sceneDraft.obstacles, [post]);
  assert.equal(fresh.margin, 0.5);
});
