// The view mappings of the playground (www/js/views.js): what the renderers
// draw with and what the input handlers hit-test with must invert each other.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { assertClose } from './helpers.mjs';
import {
  clampCamera,
  distanceToFit,
  goalBallPoint,
  goalBallView,
  handleRadiusAt,
  handleScreen,
  hitsBody,
  makeView,
  meridianView,
  nearestHandle,
  plateDirections,
  profileEditorView,
  profileView,
} from '../../www/js/views.js';
import { sphereInfo } from '../../www/js/shapes.js';

const DEG = Math.PI / 180;
const CAMERAS = [
  { yaw: -60 * DEG, pitch: 32 * DEG, distance: 12, target: [1, 0.5, 1] },
  { yaw: 130 * DEG, pitch: 70 * DEG, distance: 5, target: [-2, 3, 0.5] },
  { yaw: 0, pitch: 8 * DEG, distance: 40, target: [0, 0, 0] },
];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

test('3D view: screen → plane → screen and plane → screen → plane', () => {
  for (const camera of CAMERAS) {
    const view = makeView(camera, 800, 500);
    for (const [sx, sy] of [[400, 400], [10, 490], [790, 300], [123.5, 456.25]]) {
      for (const h of [0, 1, 1.6]) {
        const p = view.pointOnPlane(sx, sy, h);
        if (!p) continue; // the ray misses the plane (above the horizon)
        assert.equal(p[2], h);
        assertClose(view.project(p).slice(0, 2), [sx, sy], 1e-9, `screen (${sx}, ${sy}) at z = ${h}`);
      }
    }
    for (const p of [[0, 0, 0], [2.5, 1.5, 1], [-3, 4, 2]]) {
      const [sx, sy, depth] = view.project(p);
      assert.ok(depth > 0, 'in front of the eye');
      assertClose(view.pointOnPlane(sx, sy, p[2]), p, 1e-9, `world ${p}`);
    }
  }
});

test('3D view: a body is hit within its projected bound, and arrows follow the screen', () => {
  const view = makeView(CAMERAS[0], 800, 500);
  const centre = [2.5, 1.5, 1];
  const [sx, sy, depth] = view.project(centre);
  const px = view.pixelRadius(1, depth);
  assert.ok(hitsBody(view, centre, 1, sx, sy));
  assert.ok(hitsBody(view, centre, 1, sx + 1.05 * px, sy));
  assert.ok(!hitsBody(view, centre, 1, sx + 1.2 * px, sy));

  const { ahead, side } = plateDirections(view);
  assert.ok(Math.abs(Math.hypot(...ahead) - 1) < 1e-12 && Math.abs(Math.hypot(...side) - 1) < 1e-12);
  assert.ok(Math.abs(dot(ahead, side)) < 1e-12, 'perpendicular');
  // From the point the camera looks at (the screen centre), so perspective adds no drift.
  const t = CAMERAS[0].target;
  const [tx, ty] = view.project(t);
  const [ax, ay] = view.project([t[0] + ahead[0], t[1] + ahead[1], t[2]]);
  const [bx, by] = view.project([t[0] + side[0], t[1] + side[1], t[2]]);
  assert.ok(ay < ty && Math.abs(ax - tx) < 1e-9, '"ahead" moves straight up the screen');
  assert.ok(bx > tx && Math.abs(by - ty) < 1e-9, '"side" moves straight right');
});

test('camera limits and the distance that fits a maneuver', () => {
  const c = clampCamera({ yaw: 0, pitch: -1, distance: 1000, target: [0, 0, 0] });
  assert.equal(c.pitch, 8 * DEG);
  assert.equal(c.distance, 80);
  assert.ok(distanceToFit(3) > 3 && distanceToFit(3) < distanceToFit(6));
});

test('goal ball: screen → ball direction → screen, rim beyond the ball', () => {
  for (const camera of CAMERAS) {
    const view = goalBallView(camera, 120);
    const [cx, cy, depth] = view.project([0, 0, 0]);
    const rho = view.pixelRadius(1, depth);
    // The arcball's own mapping back to the screen: the direction's components along screen right and up.
    const back = (d) => [cx + rho * dot(d, view.right), cy - rho * dot(d, view.up)];
    for (const [x, y] of [[60, 60], [30, 70], [85, 40], [cx + 0.99 * rho, cy]]) {
      const d = goalBallPoint(view, x, y);
      assert.ok(Math.abs(Math.hypot(...d) - 1) < 1e-12, 'a unit direction');
      assert.ok(dot(d, view.forward) <= 1e-12, 'on the half facing the viewer');
      assertClose(back(d), [x, y], 1e-9, `goal ball (${x}, ${y})`);
    }
    assertClose(goalBallPoint(view, cx, cy), view.forward.map((v) => -v), 1e-12, 'the centre points at the viewer');
    const rim = goalBallPoint(view, cx + 3 * rho, cy);
    assert.ok(Math.abs(dot(rim, view.forward)) < 1e-12, 'off the ball: on the rim');
    assertClose(back(rim), [cx + rho, cy], 1e-9, 'the nearest rim point');
  }
});

test('profile editor: meridian ↔ screen, and handles ↔ radii', () => {
  const radii = [1, 1.1, 1.3, 1.2, 0.9, 1, 1.05, 0.8, 0.7];
  for (const [w, h] of [[220, 220], [160, 300], [400, 180]]) {
    const view = profileEditorView(radii, null, w, h);
    assert.equal(view.scale, 1.75, 'the frame fits the largest radius with a margin');
    for (const [rho, z] of [[0, 0], [1.2, -0.4], [0.3, 1.1]]) {
      const [x, y] = view.toScreen(rho, z);
      assertClose(view.fromScreen(x, y), [rho, z], 1e-12, 'meridian → screen → meridian');
    }
    for (const [x, y] of [[5, 5], [w / 2, h / 3]]) {
      assertClose(view.toScreen(...view.fromScreen(x, y)), [x, y], 1e-9, 'screen → meridian → screen');
    }
    radii.forEach((r, i) => {
      const [x, y] = handleScreen(view, radii, i);
      assert.ok(Math.abs(handleRadiusAt(view, i, radii.length, x, y) - r) < 1e-12, `handle ${i} radius`);
      assert.deepEqual(nearestHandle(view, radii, x + 0.5, y), { index: i, distance: 0.5 });
    });
  }
  // A frozen scale (while dragging) is the one used.
  assert.equal(profileEditorView(radii, 3, 200, 200).scale, 3);
});

test('meridian panel: the whole body fits the frame', () => {
  const view = meridianView(sphereInfo(2), 120, 120);
  assert.ok(Math.abs(view.scale - 2.2) < 1e-12);
  for (const [rho, z] of [[2, 0], [-2, 0], [0, 2], [0, -2]]) {
    const [x, y] = view.toScreen(rho, z);
    assert.ok(x >= 0 && x <= 120 && y >= 0 && y <= 120, `(${rho}, ${z}) inside: ${x}, ${y}`);
  }
  const same = profileView(2.2, 120, 120);
  assert.deepEqual(view.toScreen(1, 1), same.toScreen(1, 1));
});
