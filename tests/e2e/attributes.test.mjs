// The element's attributes and properties are checked by the planner core's
// rules, not normalised or ignored in JS: what the core refuses raises
// plateball-error (naming the field) and the previous plan is kept; a valid
// change afterwards plans again.

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { configurationError, frames, OUT, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const EL = 'plate-ball-playground';
const browser = useBrowser();

async function openPlayground() {
  const opened = await openPage(browser.context, `${browser.baseUrl}index.html`);
  await playgroundsReady(opened.page);
  await opened.page.evaluate((sel) => document.querySelector(sel).pause(), EL);
  return opened;
}

/**
 * Set attribute `name` to `value` (null: remove it) and report what followed,
 * synchronously: the events, and whether the plan and goal stayed.
 */
function setAttribute(page, name, value) {
  return page.evaluate(
    ([sel, name, value]) => {
      const el = document.querySelector(sel);
      const before = { maneuver: el.maneuver, goal: JSON.stringify(el.goal) };
      const errors = [];
      const plans = [];
      const onError = (e) => errors.push(e.detail);
      const onPlan = (e) => plans.push(e.detail);
      el.addEventListener('plateball-error', onError);
      el.addEventListener('plateball-plan', onPlan);
      if (value === null) el.removeAttribute(name);
      else el.setAttribute(name, value);
      el.removeEventListener('plateball-error', onError);
      el.removeEventListener('plateball-plan', onPlan);
      return {
        errors,
        plans: plans.map((m) => ({ goal: m.goal, planner: m.planner, kinds: m.segments.map((s) => s.kind) })),
        keptPlan: el.maneuver === before.maneuver,
        keptGoal: JSON.stringify(el.goal) === before.goal,
        goal: el.goal,
      };
    },
    [EL, name, value],
  );
}

const statusOf = async (page) => {
  await frames(page); // the status line is written by the next frame
  return page.evaluate((sel) => {
    const status = document.querySelector(sel).shadowRoot.querySelector('.status');
    return status.hidden ? null : status.textContent;
  }, EL);
};

test('goal with a norm-2 quaternion: plateball-error, the previous plan kept; a valid goal plans', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground();
  const bad = await setAttribute(page, 'goal', '{"position":[1,2],"orientation":[2,0,0,0]}');
  assert.equal(bad.plans.length, 0, 'nothing planned');
  assert.equal(bad.errors.length, 1, 'one error event');
  assert.match(bad.errors[0].message, /^goal\.orientation: quaternion norm 2 is not 1 \(tolerance 1e-6\)$/);
  assert.ok(bad.keptPlan, 'the previous plan is kept');
  assert.ok(bad.keptGoal, 'and its goal');
  assert.match(await statusOf(page), /^Cannot plan this goal: goal\.orientation: quaternion norm 2/);

  // Nor is a tiny quaternion normalised: the core sees a norm of 0.
  const tiny = await setAttribute(page, 'goal', '{"position":[1,2],"orientation":[1e-300,0,0,0]}');
  assert.match(tiny.errors[0]?.message ?? '', /^goal\.orientation: quaternion norm 0 is not 1/);
  assert.ok(tiny.keptPlan);

  const goal = { position: [1, 2], orientation: [0, 0, Math.SQRT1_2, Math.SQRT1_2] };
  const good = await setAttribute(page, 'goal', JSON.stringify(goal));
  assert.deepEqual(good.errors, []);
  assert.equal(good.plans.length, 1, 'a valid goal plans');
  assert.ok(configurationError(good.plans[0].goal, goal) < 1e-12);
  assert.equal(await statusOf(page), null, 'the error is gone');
  assert.deepEqual(problems, []);
  await page.close();
});

test('segments="abc" and unknown planners: plateball-error naming the attribute; valid values plan', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground();
  const abc = await setAttribute(page, 'segments', 'abc');
  assert.deepEqual(abc.errors, [{ message: 'segments: expected a whole number, got "abc"' }]);
  assert.equal(abc.plans.length, 0);
  assert.ok(abc.keptPlan);
  assert.match(await statusOf(page), /^Cannot plan: segments: expected a whole number, got "abc"$/);

  // A number the core does not accept: its message.
  const four = await setAttribute(page, 'segments', '4');
  assert.match(four.errors[0]?.message ?? '', /^segments: must be 5, 7 or 9, got 4/);
  assert.ok(four.keptPlan);

  const seven = await setAttribute(page, 'segments', '7');
  assert.deepEqual(seven.errors, []);
  assert.equal(seven.plans.length, 1, 'a valid count plans');
  assert.equal(seven.plans[0].kinds.filter((k) => k !== 'transfer').length, 7, '7 alternating segments');
  assert.equal(await statusOf(page), null);

  const fast = await setAttribute(page, 'planner', 'fast');
  assert.match(fast.errors[0]?.message ?? '', /^planner: must be one of "auto", "alternating", .*got "fast"/);
  assert.ok(fast.keptPlan);
  const alternating = await setAttribute(page, 'planner', 'alternating');
  assert.equal(alternating.plans[0]?.planner, 'alternating');
  // Removed: the defaults again (the planner chooses the count).
  assert.equal((await setAttribute(page, 'segments', null)).plans.length, 1);
  assert.equal((await setAttribute(page, 'planner', null)).plans.length, 1);
  assert.deepEqual(problems, []);
  await page.close();
});

test('invalid JSON in start, goal and shape names the attribute; a bad shape object is the core\'s to refuse', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground();
  for (const name of ['start', 'goal', 'shape']) {
    const r = await setAttribute(page, name, '{"position": [1,');
    assert.equal(r.errors.length, 1, name);
    assert.match(r.errors[0].message, new RegExp(`^${name}: not valid JSON \\(`));
    assert.ok(r.keptPlan && r.keptGoal, `${name}: the previous plan is kept`);
  }
  // Shapes the editor cannot show, refused by the core: the panel stays usable.
  for (const [value, message] of [['7', /^shape: expected an object/], ['{"kind":"sphere","radius":1,"polar":2}', /^shape: a sphere has no field `polar`/]]) {
    const r = await setAttribute(page, 'shape', value);
    assert.match(r.errors[0]?.message ?? '', message);
    assert.ok(r.keptPlan);
  }
  assert.match(await statusOf(page), /^Cannot plan for this shape: a sphere has no field `polar`/);
  await page.locator(EL).screenshot({ path: path.join(OUT, 'attributes-refused-shape.png') });
  const good = await setAttribute(page, 'shape', '{"kind":"spheroid","equatorial":1,"polar":1.6}');
  assert.equal(good.plans.length, 1);
  assert.deepEqual(problems, []);
  await page.close();
});

test('an element created with a refused goal reports it, then plans its default goal', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPlayground();
  const result = await page.evaluate(async () => {
    const el = document.createElement('plate-ball-playground');
    const errors = [];
    el.addEventListener('plateball-error', (e) => errors.push(e.detail.message));
    el.setAttribute('goal', '{"position":[1,1],"orientation":[0,2,0,0]}');
    el.setAttribute('controls', 'none');
    document.body.append(el);
    await el.ready;
    return { errors, planned: Boolean(el.maneuver), goal: el.goal };
  });
  assert.equal(result.errors.length, 1);
  assert.match(result.errors[0], /^goal\.orientation: quaternion norm 2/);
  assert.ok(result.planned, 'the default request was planned instead');
  assert.notDeepEqual(result.goal.position, [1, 1]);
  assert.deepEqual(problems, []);
  await page.close();
});
