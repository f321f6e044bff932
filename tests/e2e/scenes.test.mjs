// Scenes in the element and the playground: obstacles and a workspace set
// by attribute are planned around (the maneuver echoes them, and its path,
// integrated here in closed form, keeps the margin); a disc drawn by
// dragging on the plate is planned around and deleted with the keyboard;
// the goal cannot be dropped into an obstacle; refusals say why in words
// and name the obstacle; invalid attribute text raises an error naming the
// attribute and loses nothing; the embed page's hash carries the scene;
// axe-core finds nothing with the scene tools and panel shown. Screenshots
// of what a person sees go to tests/e2e/out/scene-*.png.

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { axeViolations, frames, OUT, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const EL = 'plate-ball-playground';
const browser = useBrowser();

/** Open a page, wait for its playground, pause it. */
async function open(url, options) {
  const opened = await openPage(browser.context, `${browser.baseUrl}${url}`, options);
  await playgroundsReady(opened.page);
  await opened.page.evaluate((sel) => document.querySelector(sel).pause(), EL);
  return opened;
}

/** Wait until the camera has stopped gliding (a new plan frames itself). */
async function settled(page) {
  let last = '';
  for (let i = 0; i < 100; i++) {
    await frames(page);
    const now = await page.evaluate((sel) => JSON.stringify(document.querySelector(sel).camera), EL);
    if (now === last) return;
    last = now;
  }
}

/** Page pixels of plate points [x, y] (z = 0) in the element's view. */
function onScreen(page, points) {
  return page.evaluate(
    async ([sel, pts]) => {
      const { makeView } = await import('/js/views.js');
      const el = document.querySelector(sel);
      const canvas = el.shadowRoot.querySelector('canvas.view');
      const box = canvas.getBoundingClientRect();
      const c = el.camera;
      const unit = el.maneuver?.radius ?? 1;
      const view = makeView(
        { yaw: (c.yaw * Math.PI) / 180, pitch: (c.pitch * Math.PI) / 180, distance: c.distance * unit, target: c.target },
        canvas.clientWidth,
        canvas.clientHeight,
      );
      return pts.map(([x, y, z = 0]) => {
        const [sx, sy] = view.project([x, y, z]);
        return { x: box.left + sx, y: box.top + sy };
      });
    },
    [EL, points],
  );
}

/**
 * The contact point's path of a maneuver in closed form: during a segment
 * the velocity is Rot(turn_rate·t)·velocity (docs/wasm-api.md). Returns
 * `n` points per segment.
 */
function pathOf(m, n = 200) {
  const out = [];
  let [x, y] = m.start.position;
  for (const s of m.segments) {
    const [vx, vy] = s.velocity;
    const w = s.turn_rate;
    const at = (t) => {
      if (Math.abs(w * t) < 1e-9) return [x + vx * t, y + vy * t];
      const a = Math.sin(w * t) / w;
      const b = (1 - Math.cos(w * t)) / w;
      return [x + a * vx - b * vy, y + b * vx + a * vy];
    };
    for (let i = 0; i <= n; i++) out.push(at((s.duration * i) / n));
    [x, y] = at(s.duration);
  }
  return out;
}

/** Least distance of a path to the edge of disc obstacles, less the margin (negative: a broken constraint). */
function discClearance(points, obstacles, margin) {
  let least = Infinity;
  for (const p of points) {
    for (const o of obstacles) least = Math.min(least, Math.hypot(p[0] - o.center[0], p[1] - o.center[1]) - o.radius - margin);
  }
  return least;
}

test('obstacles and a workspace by attribute: the plan goes round them, the maneuver echoes them', { timeout: 90_000 }, async () => {
  const { page, problems } = await open('index.html');
  const obstacles = [
    { kind: 'disc', center: [1.25, 0.75], radius: 0.4 },
    { kind: 'disc', center: [1, -1.5], radius: 0.3 },
  ];
  const workspace = { kind: 'box', min: [-2, -2], max: [6, 4] };
  const got = await page.evaluate(
    ([sel, obstacles, workspace]) => {
      const el = document.querySelector(sel);
      const plans = [];
      const errors = [];
      el.addEventListener('plateball-plan', (e) => plans.push(e.detail));
      el.addEventListener('plateball-error', (e) => errors.push(e.detail));
      el.setAttribute('workspace', JSON.stringify(workspace));
      el.setAttribute('obstacles', JSON.stringify(obstacles));
      return { plans, errors, state: el.getState(), property: el.obstacles };
    },
    [EL, obstacles, workspace],
  );
  assert.deepEqual(got.errors, []);
  assert.equal(got.plans.length, 2, 'each attribute planned');
  const m = got.plans.at(-1);
  assert.deepEqual(m.obstacles, obstacles, 'the maneuver echoes the obstacles');
  assert.deepEqual(m.workspace, workspace);
  assert.equal(m.margin, 1, 'and the margin in force (the radius)');
  assert.deepEqual(got.state.obstacles, obstacles, 'getState');
  assert.deepEqual(got.property, obstacles, 'the property');
  const path_ = pathOf(m);
  const clearance = discClearance(path_, obstacles, m.margin);
  assert.ok(clearance >= -1e-9, `the path keeps the margin (clearance ${clearance})`);
  for (const [x, y] of path_) assert.ok(x >= -2 - 1e-9 && x <= 6 + 1e-9 && y >= -2 - 1e-9 && y <= 4 + 1e-9, `in the workspace: ${x}, ${y}`);
  // The plain plan (no scene) would have crossed the first post: the scene changed the plan.
  const plain = await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    el.removeAttribute('obstacles');
    el.removeAttribute('workspace');
    return el.maneuver;
  }, EL);
  assert.ok(!('obstacles' in plain), 'no scene, none echoed');
  assert.ok(discClearance(pathOf(plain), obstacles, 1) < 0, 'the plain plan would have hit a post');
  assert.deepEqual(problems, []);
  await page.close();
});

test('draw a disc by dragging on the plate, then delete it from the keyboard', { timeout: 90_000 }, async () => {
  const { page, problems } = await open('index.html');
  await settled(page);
  const root = (q) => page.locator(`${EL} ${q}`);
  await root('.scene-tools .tool-disc').click();
  await frames(page); // the tools and the panel are written by the next frame
  assert.equal(await root('.scene-tools .tool-disc').getAttribute('aria-pressed'), 'true');
  assert.match(await root('.tool-banner').textContent(), /^Disc: press on the plate at the centre and drag out the radius/);
  await frames(page);
  await page.screenshot({ path: path.join(OUT, 'scene-disc-tool.png') });

  const [a, b] = await onScreen(page, [[1.5, -1.5], [2.1, -1.5]]);
  await page.evaluate((sel) => {
    window.plans = [];
    document.querySelector(sel).addEventListener('plateball-plan', (e) => window.plans.push(e.detail));
  }, EL);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move(b.x, b.y, { steps: 8 });
  // While dragged: a preview, no plan yet.
  assert.equal(await page.evaluate(() => window.plans.length), 0);
  await page.mouse.up();
  const drawn = await page.evaluate((sel) => ({ obstacles: document.querySelector(sel).obstacles, plans: window.plans }), EL);
  assert.equal(drawn.obstacles.length, 1);
  const [disc] = drawn.obstacles;
  assert.equal(disc.kind, 'disc');
  assert.ok(Math.hypot(disc.center[0] - 1.5, disc.center[1] + 1.5) < 0.03, `centre ${disc.center}`);
  assert.ok(Math.abs(disc.radius - 0.6) < 0.03, `radius ${disc.radius}`);
  assert.equal(drawn.plans.length, 1, 'planned once, on release');
  assert.deepEqual(drawn.plans[0].obstacles, [disc]);
  assert.ok(discClearance(pathOf(drawn.plans[0]), [disc], 1) >= -1e-9, 'planned around it');
  // Listed in the panel, selected.
  await frames(page);
  assert.match(await root('.obstacle-list li:nth-child(1) .pick-obstacle').textContent(), /^1\. disc at \(1\.5, -1\.5\), radius 0\.6/);
  assert.equal(await root('.obstacle-list .pick-obstacle').getAttribute('aria-pressed'), 'true');
  await page.screenshot({ path: path.join(OUT, 'scene-disc-drawn.png') });

  // Escape: back to Select; Delete on the view removes the selected obstacle.
  await page.keyboard.press('Escape');
  await frames(page);
  assert.equal(await root('.scene-tools .tool-select').getAttribute('aria-pressed'), 'true');
  await page.keyboard.press('Delete');
  const after = await page.evaluate((sel) => ({ obstacles: document.querySelector(sel).obstacles, plans: window.plans.length }), EL);
  assert.deepEqual(after.obstacles, []);
  assert.equal(after.plans, 2, 'planned again without it');

  // A rectangle, deleted with the panel's Delete button (by the keyboard).
  await root('.scene-tools .tool-rect').click();
  const [c, d] = await onScreen(page, [[1, -2], [2, -1]]);
  await page.mouse.move(c.x, c.y);
  await page.mouse.down();
  await page.mouse.move(d.x, d.y, { steps: 5 });
  await page.mouse.up();
  const rect = await page.evaluate((sel) => document.querySelector(sel).obstacles, EL);
  assert.equal(rect.length, 1);
  assert.equal(rect[0].kind, 'polygon');
  assert.equal(rect[0].points.length, 4, 'a rectangle is a polygon of 4 corners');
  await root('.delete-obstacle').focus();
  await page.keyboard.press('Enter');
  assert.deepEqual(await page.evaluate((sel) => document.querySelector(sel).obstacles, EL), []);
  assert.deepEqual(problems, []);
  await page.close();
});

test('select: drag an obstacle to move it, the workspace’s edge to resize it; the panel sets the workspace and the margin', { timeout: 90_000 }, async () => {
  const { page, problems } = await open('index.html');
  await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    el.workspace = { kind: 'box', min: [-3, -3], max: [6, 4] };
    el.obstacles = [{ kind: 'disc', center: [1.5, -1.5], radius: 0.4 }];
  }, EL);
  await settled(page);
  const [grab, to, edge, out] = await onScreen(page, [[1.5, -1.5], [1.5, -2.2], [6, 0.5], [7, 0.5]]);
  await page.mouse.move(grab.x, grab.y);
  await page.mouse.down();
  await page.mouse.move(to.x, to.y, { steps: 6 });
  await page.mouse.up();
  const moved = await page.evaluate((sel) => document.querySelector(sel).obstacles[0], EL);
  assert.ok(Math.hypot(moved.center[0] - 1.5, moved.center[1] + 2.2) < 0.03, `moved to ${moved.center}`);
  assert.equal(moved.radius, 0.4);
  const camera = await page.evaluate((sel) => document.querySelector(sel).camera, EL);
  await page.mouse.move(edge.x, edge.y);
  await page.mouse.down();
  await page.mouse.move(out.x, out.y, { steps: 6 });
  await page.mouse.up();
  const resized = await page.evaluate((sel) => ({ workspace: document.querySelector(sel).workspace, camera: document.querySelector(sel).camera }), EL);
  assert.ok(Math.abs(resized.workspace.max[0] - 7) < 0.03, `resized to ${JSON.stringify(resized.workspace)}`);
  assert.deepEqual(resized.workspace.min, [-3, -3]);
  assert.deepEqual(resized.camera, camera, 'the edge was dragged, the view did not orbit');
  // The selected obstacle's numbers, typed.
  await frames(page);
  const radius = page.locator(`${EL} .obstacle-fields input[aria-label="Obstacle 1 radius"]`);
  assert.equal(await radius.inputValue(), '0.40');
  await radius.fill('0.7');
  await radius.press('Enter');
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).obstacles[0].radius, EL), 0.7);

  // The panel: a disc workspace around the scene, then a margin.
  await page.selectOption(`${EL} select.workspace-kind`, 'disc');
  const disc = await page.evaluate((sel) => document.querySelector(sel).workspace, EL);
  assert.equal(disc.kind, 'disc');
  await page.locator(`${EL} input.margin`).fill('0.5');
  await page.locator(`${EL} input.margin`).press('Enter');
  await page.locator(`${EL} input.margin`).blur();
  const after = await page.evaluate((sel) => ({ margin: document.querySelector(sel).margin, echoed: document.querySelector(sel).maneuver.margin }), EL);
  assert.deepEqual(after, { margin: 0.5, echoed: 0.5 });
  // The scene as JSON, pasted.
  await page.evaluate((sel) => (document.querySelector(sel).shadowRoot.querySelector('details.scene-details').open = true), EL);
  await page.locator(`${EL} textarea.scene-json`).fill('{"obstacles":[{"kind":"disc","center":[4,-1],"radius":0.5}]}');
  await page.locator(`${EL} button.apply-scene`).click();
  const pasted = await page.evaluate((sel) => document.querySelector(sel).getState(), EL);
  assert.deepEqual([pasted.workspace, pasted.obstacles, pasted.margin], [null, [{ kind: 'disc', center: [4, -1], radius: 0.5 }], null]);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a polygon of clicked corners, closed on its first corner', { timeout: 90_000 }, async () => {
  const { page, problems } = await open('index.html');
  await settled(page);
  await page.locator(`${EL} .scene-tools .tool-polygon`).click();
  const corners = [[1, -1.5], [2.5, -1.5], [2.5, -0.8], [1, -0.8]];
  const pts = await onScreen(page, corners);
  for (const p of pts) await page.mouse.click(p.x, p.y);
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).obstacles.length, EL), 0, 'not closed yet');
  await page.mouse.click(pts[0].x, pts[0].y);
  const [polygon] = await page.evaluate((sel) => document.querySelector(sel).obstacles, EL);
  assert.equal(polygon.kind, 'polygon');
  assert.equal(polygon.points.length, 4);
  for (let i = 0; i < 4; i++) {
    assert.ok(Math.hypot(polygon.points[i][0] - corners[i][0], polygon.points[i][1] - corners[i][1]) < 0.03, `corner ${i}: ${polygon.points[i]}`);
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('the goal cannot be dropped inside an obstacle or its margin', { timeout: 90_000 }, async () => {
  const { page, problems } = await open('index.html');
  await page.evaluate((sel) => document.querySelector(sel).setAttribute('obstacles', '[{"kind":"disc","center":[4.5,-1],"radius":0.5}]'), EL);
  await settled(page);
  const before = await page.evaluate((sel) => document.querySelector(sel).goal, EL);
  const [from, into] = await onScreen(page, [[...before.position, 1], [4.5, -1, 1]]);
  await page.evaluate((sel) => {
    window.goals = [];
    document.querySelector(sel).addEventListener('plateball-plan', (e) => window.goals.push(e.detail.goal.position));
  }, EL);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(into.x, into.y, { steps: 20 });
  const planned = await page.evaluate(() => window.goals.length);
  await frames(page);
  await page.screenshot({ path: path.join(OUT, 'scene-goal-refused.png') });
  await page.mouse.up();
  const after = await page.evaluate((sel) => ({ goal: document.querySelector(sel).goal, goals: window.goals }), EL);
  assert.ok(planned >= 1, 'the goal moved (and was planned) on its way');
  for (const [x, y] of after.goals) assert.ok(Math.hypot(x - 4.5, y + 1) - 0.5 >= 1 - 1e-9, `a goal planned at (${x}, ${y}), within the margin`);
  assert.ok(Math.hypot(after.goal.position[0] - 4.5, after.goal.position[1] + 1) >= 1.5 - 1e-9, `dropped outside: ${after.goal.position}`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('refusals: a goal in an obstacle, a wall with no gap, the start in an obstacle say why, name the obstacle, keep the plan', { timeout: 90_000 }, async () => {
  const { page, problems } = await open('index.html');
  const tryAttribute = (name, value) =>
    page.evaluate(
      ([sel, name, value]) => {
        const el = document.querySelector(sel);
        const before = el.maneuver;
        const errors = [];
        const on = (e) => errors.push(e.detail);
        el.addEventListener('plateball-error', on);
        el.setAttribute(name, value);
        el.removeEventListener('plateball-error', on);
        return { errors, kept: el.maneuver === before };
      },
      [EL, name, value],
    );
  const status = async () => {
    await frames(page);
    return page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.status').textContent, EL);
  };
  const goal = await tryAttribute('obstacles', '[{"kind":"disc","center":[3,3],"radius":0.2},{"kind":"disc","center":[2.5,1.5],"radius":0.3}]');
  assert.equal(goal.errors.length, 1);
  assert.equal(goal.errors[0].reason, 'goal_in_obstacle');
  assert.equal(goal.errors[0].obstacle, 1);
  assert.match(goal.errors[0].message, /^goal\.position: .*obstacles\[1\]/);
  assert.ok(goal.kept, 'the last plan stays');
  assert.match(await status(), /^Cannot plan: the goal is inside obstacle 2, or closer to it than the margin \(1\)/);
  assert.match(await page.locator(`${EL} .scene-refusal`).textContent(), /goal is inside obstacle 2/);
  assert.equal(await page.locator(`${EL} .obstacle-list li:nth-child(2)`).getAttribute('class'), 'refused', 'highlighted in the list');
  await page.screenshot({ path: path.join(OUT, 'scene-refused-goal.png') });

  // A wall across the whole workspace: no way round.
  assert.deepEqual((await tryAttribute('workspace', '{"kind":"box","min":[-3,-3],"max":[6,4]}')).errors.filter((e) => e.reason !== 'goal_in_obstacle'), []);
  const wall = await tryAttribute('obstacles', '[{"kind":"polygon","points":[[1.1,-5],[1.4,-5],[1.4,5],[1.1,5]]}]');
  assert.equal(wall.errors[0]?.reason, 'disconnected', JSON.stringify(wall.errors));
  assert.match(await status(), /^Cannot plan: no way from the start to the goal/);

  const start = await tryAttribute('obstacles', '[{"kind":"disc","center":[0.5,0],"radius":0.2}]');
  assert.equal(start.errors[0]?.reason, 'start_in_obstacle');
  assert.equal(start.errors[0]?.obstacle, 0);
  assert.match(await status(), /^Cannot plan: the start is inside obstacle 1/);

  const outside = await tryAttribute('workspace', '{"kind":"disc","center":[0,0],"radius":2}');
  assert.ok(['goal_outside_workspace', 'start_in_obstacle'].includes(outside.errors[0]?.reason), JSON.stringify(outside.errors));
  assert.deepEqual(problems, []);
  await page.close();
});

test('invalid attribute text: an error event naming the attribute, nothing else lost', { timeout: 60_000 }, async () => {
  const { page, problems } = await open('index.html');
  const result = await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    el.setAttribute('obstacles', '[{"kind":"disc","center":[3.5,-1],"radius":0.4}]');
    const before = { maneuver: el.maneuver, state: JSON.stringify(el.getState()) };
    const out = {};
    for (const [name, value] of [
      ['obstacles', '[{"kind":"disc",'],
      ['workspace', '{box}'],
      ['margin', 'wide'],
    ]) {
      const errors = [];
      const plans = [];
      const onError = (e) => errors.push(e.detail);
      const onPlan = (e) => plans.push(e.detail);
      el.addEventListener('plateball-error', onError);
      el.addEventListener('plateball-plan', onPlan);
      el.setAttribute(name, value);
      el.removeEventListener('plateball-error', onError);
      el.removeEventListener('plateball-plan', onPlan);
      out[name] = { errors, plans: plans.length, kept: el.maneuver === before.maneuver && JSON.stringify(el.getState()) === before.state };
    }
    // A polygon whose edges cross: the core's message names the field.
    const errors = [];
    el.addEventListener('plateball-error', (e) => errors.push(e.detail), { once: true });
    el.obstacles = [{ kind: 'polygon', points: [[0, 3], [1, 4], [1, 3], [0, 4]] }];
    out.crossing = { errors, kept: el.maneuver === before.maneuver };
    return out;
  }, EL);
  for (const name of ['obstacles', 'workspace', 'margin']) {
    const r = result[name];
    assert.equal(r.errors.length, 1, name);
    assert.match(r.errors[0].message, new RegExp(`^${name}: not valid JSON`), name);
    assert.equal(r.plans, 0, `${name}: nothing planned`);
    assert.ok(r.kept, `${name}: the plan and the state stay`);
  }
  assert.match(result.crossing.errors[0]?.message ?? '', /^obstacles\[0\]/);
  assert.ok(result.crossing.kept);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the embed page’s hash carries the scene: set from a link, written back, reproduced elsewhere', { timeout: 90_000 }, async () => {
  const hash = '#goal=4,0,0.707107,0,0,0.707107&workspace=box,-2,-2.5,6,2.5&obstacles=disc,2,0.2,0.5;poly,1,-2.5,3,-2.5,3,-1.4,1,-1.4&margin=0.8&controls=full';
  const { page, problems } = await open(`embed.html${hash}`);
  const state = await page.evaluate((sel) => document.querySelector(sel).getState(), EL);
  assert.deepEqual(state.workspace, { kind: 'box', min: [-2, -2.5], max: [6, 2.5] });
  assert.deepEqual(state.obstacles, [
    { kind: 'disc', center: [2, 0.2], radius: 0.5 },
    { kind: 'polygon', points: [[1, -2.5], [3, -2.5], [3, -1.4], [1, -1.4]] },
  ]);
  assert.equal(state.margin, 0.8);
  assert.deepEqual((await page.evaluate((sel) => document.querySelector(sel).maneuver.obstacles, EL)).length, 2);
  // A preset from the panel, then Share: the hash has the new scene.
  await page.selectOption(`${EL} select.scene-preset`, 'pocket');
  await page.click('#share');
  const url = await page.evaluate(() => location.href);
  assert.match(url, /obstacles=poly,2\.5,1\.2,2\.5,2\.8,/);
  assert.doesNotMatch(url, /workspace=|margin=/, 'the pocket has neither');
  const { page: other, problems: otherProblems } = await open(url.replace(browser.baseUrl, ''));
  const shared = await other.evaluate((sel) => document.querySelector(sel).getState(), EL);
  const mine = await page.evaluate((sel) => document.querySelector(sel).getState(), EL);
  for (const key of ['workspace', 'obstacles', 'margin']) assert.deepEqual(shared[key], mine[key], key);
  assert.deepEqual(problems, []);
  assert.deepEqual(otherProblems, []);
  await page.close();
  await other.close();
});

// The playground light (index.html); dark on the embed page (index.html's own page is light only).
for (const [label, viewport, url] of [
  ['1280 × 800, light', { width: 1280, height: 800 }, 'index.html'],
  ['1280 × 800, dark', { width: 1280, height: 800 }, 'embed.html#controls=full&theme=dark&autoplay'],
  ['phone (390 × 844), light', { width: 390, height: 844 }, 'index.html'],
  ['phone (390 × 844), dark', { width: 390, height: 844 }, 'embed.html#controls=full&theme=dark&autoplay'],
]) {
  test(`presets and the scene panel at ${label}: planned, shown, and axe-core finds no violation`, { timeout: 120_000 }, async () => {
    const { page, problems } = await open(url, { viewport });
    const name = label.replace(/[^a-z0-9]+/gi, '-').toLowerCase();
    for (const id of ['corridor', 'parking', 'pocket', 'small-box', 'round-plate']) {
      const outcome = await page.evaluate(
        ([sel, id]) =>
          new Promise((resolve) => {
            const el = document.querySelector(sel);
            const done = (ok) => (e) => resolve({ ok, detail: ok ? { obstacles: e.detail.obstacles?.length ?? null } : e.detail });
            el.addEventListener('plateball-plan', done(true), { once: true });
            el.addEventListener('plateball-error', done(false), { once: true });
            const select = el.shadowRoot.querySelector('select.scene-preset');
            select.value = id;
            select.dispatchEvent(new Event('change'));
          }),
        [EL, id],
      );
      assert.ok(outcome.ok, `${id}: ${JSON.stringify(outcome.detail)}`);
      assert.ok(outcome.detail.obstacles !== null, `${id}: the maneuver echoes its obstacles`);
      if (id === 'corridor' || id === 'pocket') {
        await settled(page);
        await page.evaluate((sel) => {
          const el = document.querySelector(sel);
          el.currentTime = el.duration * 0.4;
        }, EL);
        await frames(page);
        await page.screenshot({ path: path.join(OUT, `scene-${id}-${name}.png`) });
      }
    }
    await page.locator(`${EL} .scene-tools .tool-polygon`).click();
    await page.evaluate((sel) => {
      const root = document.querySelector(sel).shadowRoot;
      for (const d of root.querySelectorAll('details')) d.open = true;
      root.querySelector('.scene-section').scrollIntoView();
    }, EL);
    await frames(page);
    await page.screenshot({ path: path.join(OUT, `scene-panel-${name}.png`) });
    const violations = await axeViolations(page);
    assert.deepEqual(violations, [], JSON.stringify(violations, null, 2));
    assert.deepEqual(problems, []);
    await page.close();
  });
}
