// The playground's planner choices and compare view without a DOM
// (www/js/plans.js, and the model's plan requests and transaction with the
// Node build of the planner): the compare list, the requests a wanted
// state needs, the metrics table, the shortest plan over its faint
// reference, answers made elsewhere (the worker), and the URL hash.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { splitState } from '../../www/js/api.js';
import { hashToState, stateToHash } from '../../www/js/hash.js';
import {
  attributeChanges,
  compareChange,
  plannerChange,
  plannersForBody,
  planRequests,
  plansSlowly,
  planWanted,
  presetShapeChange,
  request,
} from '../../www/js/model.js';
import {
  COMPARE_NAMES,
  compareError,
  limitsText,
  metricRows,
  metricsOf,
  parseCompare,
  plannerMenu,
  plannerRefusal,
  PLANNERS,
  referenceText,
  sameCompare,
} from '../../www/js/plans.js';
import { createState } from '../../www/js/state.js';
import { describeState } from '../../www/js/words.js';
import { axisAngle, loadPkg } from './helpers.mjs';

const pkg = await loadPkg();

const SIDESTEP = { position: [0, 2], orientation: [1, 0, 0, 0] };
const EGG = { kind: 'egg', equatorial: 1, polar: 1.3, taper: 0.2 };

function plannedState(changes = {}) {
  const state = createState();
  request(state, changes);
  const outcome = planWanted(state, pkg, { frame: true });
  assert.ok(outcome.maneuver, outcome.error?.message);
  return { state, outcome };
}

test('compare list: spaces or commas, absent or empty is no view; unknown, repeated and auto names are refused naming compare', () => {
  assert.deepEqual(parseCompare('alternating shortest  straight'), ['alternating', 'shortest', 'straight']);
  assert.deepEqual(parseCompare(' li-canny,shortest '), ['li-canny', 'shortest']);
  assert.deepEqual(parseCompare(['straight', ' shortest']), ['straight', 'shortest']);
  for (const none of [null, undefined, '', '   ', []]) assert.equal(parseCompare(none), null, JSON.stringify(none));
  assert.throws(() => parseCompare('alternating fastest'), /^Error: compare: unknown planner "fastest", expected names among "alternating", "shortest", "straight", "li-canny"$/);
  assert.throws(() => parseCompare('shortest shortest'), /compare: "shortest" is named twice/);
  assert.throws(() => parseCompare('auto shortest'), /compare: "auto" plans with "alternating"/);
  assert.throws(() => parseCompare(3), /compare: expected planner names separated by spaces, got 3/);
  assert.throws(() => parseCompare(['straight', 1]), /compare: expected planner names/);
  assert.deepEqual(COMPARE_NAMES, PLANNERS.filter((p) => p !== 'auto'));
  assert.ok(sameCompare(null, undefined) && sameCompare(['a', 'b'], ['a', 'b']));
  assert.ok(!sameCompare(['a', 'b'], ['b', 'a']) && !sameCompare(null, ['a']));
  // The attribute and setState read it the same way.
  assert.deepEqual(attributeChanges('compare', 'straight shortest'), { compare: ['straight', 'shortest'] });
  assert.deepEqual(attributeChanges('compare', null), { compare: null });
  assert.deepEqual(splitState({ compare: 'straight shortest' }).request, { compare: ['straight', 'shortest'] });
  assert.throws(() => splitState({ compare: ['nope'] }), /compare: unknown planner "nope"/);
});

test('planner menu: every planner, the ball-only ones greyed out for other bodies', () => {
  assert.deepEqual(
    plannerMenu(null).map((p) => [p.name, p.disabled]),
    PLANNERS.map((name) => [name, false]),
  );
  assert.ok(['shortest', 'straight', 'li-canny'].every((name) => PLANNERS.includes(name)));
  const egg = plannerMenu(EGG);
  assert.deepEqual(egg.filter((p) => p.disabled).map((p) => p.name), ['straight', 'li-canny']);
  assert.match(egg.find((p) => p.name === 'straight').label, /ball only/);
  assert.equal(plannerRefusal('alternating', EGG), null);
  assert.equal(plannerRefusal('straight', { kind: 'sphere', radius: 2 }), null);
  // The core agrees: each of them refuses a body, naming planner.
  for (const planner of ['straight', 'li-canny']) {
    assert.throws(() => pkg.plan({ start: { position: [0, 0], orientation: [1, 0, 0, 0] }, goal: SIDESTEP, shape: EGG, planner }), /planner/);
  }
});

test('plan requests: one plan; the shortest with its auto reference; a compare view at unit speed, segments only where taken', () => {
  const wanted = { ...createState().wanted, goal: SIDESTEP };
  assert.deepEqual(planRequests(wanted).map((r) => [r.role, r.planner]), [['main', 'auto']]);
  const shortest = planRequests({ ...wanted, planner: 'shortest' });
  assert.deepEqual(shortest.map((r) => [r.role, r.planner]), [['main', 'shortest'], ['reference', 'auto']]);
  assert.equal(shortest[1].request.planner, 'auto');
  const compare = planRequests({ ...wanted, segments: 7, compare: ['straight', 'alternating', 'shortest'] });
  assert.deepEqual(compare.map((r) => [r.role, r.planner]), [['compare', 'straight'], ['compare', 'alternating'], ['compare', 'shortest']]);
  assert.ok(compare.every((r) => r.request.timing === 'length'), 'one clock: every plan at unit speed');
  assert.deepEqual(compare.map((r) => r.request.segments), [undefined, 7, undefined]);
  assert.ok(!plansSlowly(wanted) && plansSlowly({ ...wanted, planner: 'shortest' }));
  assert.ok(plansSlowly({ ...wanted, compare: ['straight', 'shortest'] }) && !plansSlowly({ ...wanted, compare: ['straight', 'li-canny'] }));
});

test('panel changes: a planner that chooses its count drops segments; the picker needs two; a body drops ball-only planners', () => {
  const { state } = plannedState({ segments: 7 });
  assert.deepEqual(plannerChange(state, 'shortest'), { planner: 'shortest', segments: null });
  assert.deepEqual(plannerChange(state, 'alternating'), { planner: 'alternating', segments: 7 });
  assert.deepEqual(compareChange(['straight']), { compare: null });
  assert.deepEqual(compareChange(['straight', 'shortest']), { compare: ['straight', 'shortest'] });
  request(state, { planner: 'straight', compare: ['straight', 'alternating', 'shortest'] });
  assert.deepEqual(plannersForBody(state, EGG), { planner: 'auto', compare: ['alternating', 'shortest'] }, 'the ball-only planners leave');
  request(state, { planner: 'li-canny', compare: ['straight', 'alternating'] });
  assert.deepEqual(plannersForBody(state, EGG), { planner: 'auto', compare: null }, 'one planner left: no compare view');
  request(state, { compare: ['straight', 'alternating', 'shortest'] });
  assert.deepEqual(plannersForBody(state, { kind: 'sphere', radius: 2 }), {}, 'any ball keeps them');
  request(state, { planner: 'straight', compare: ['straight', 'alternating', 'shortest'] });
  assert.deepEqual(presetShapeChange(state, 'egg'), { shape: EGG, planner: 'auto', compare: ['alternating', 'shortest'] }, 'the body picker does the same');
  request(state, { planner: 'alternating', compare: null });
  assert.deepEqual(presetShapeChange(state, 'egg'), { shape: EGG });
});

test('the shortest planner: its plan shown, the auto plan kept as the faint reference, both lengths in words', () => {
  const { state, outcome } = plannedState({ goal: SIDESTEP, planner: 'shortest' });
  const m = outcome.maneuver;
  assert.equal(m.planner, 'shortest');
  assert.equal(state.maneuver, m);
  assert.deepEqual(outcome.plans, [m], 'the reference is not an event of its own');
  assert.equal(state.reference.planner, 'auto');
  assert.equal(state.reference.maneuver.planner, 'alternating');
  const ref = state.reference.maneuver.path_length;
  assert.ok(Math.abs(ref - m.optimality.reference_length) < 1e-9, `reference ${ref} vs the core's ${m.optimality.reference_length}`);
  assert.ok(m.path_length <= ref, 'no longer than the auto plan');
  assert.ok(state.reference.stops.length > 0, 'the alternating plan stops at its switches');
  assert.equal(state.plans.length, 0);
  const text = referenceText(m, state.reference);
  assert.equal(text, `alternating ${ref.toFixed(2)}, ${Math.round(100 * (ref / m.path_length - 1))}% longer`);
  assert.match(describeState(state), new RegExp(`the alternating plan, path ${ref.toFixed(2)} against ${m.path_length.toFixed(2)}`));
  // Back to auto: no reference.
  request(state, { planner: 'auto' });
  assert.ok(planWanted(state, pkg).maneuver);
  assert.equal(state.reference, null);
  assert.equal(referenceText(state.maneuver, state.reference), null);
});

test('a compare view: one plan per name in order, one clock, the table rows, the longest plan sets the duration', () => {
  const names = ['straight', 'li-canny', 'alternating', 'shortest'];
  const { state, outcome } = plannedState({ goal: SIDESTEP, compare: names });
  assert.deepEqual(outcome.plans.map((m) => m.planner), names, 'one maneuver per planner, detail.planner naming it');
  assert.deepEqual(state.plans.map((p) => p.planner), names);
  assert.equal(state.plans[0].maneuver, state.maneuver, 'the first plan is the shown maneuver');
  assert.equal(state.reference, null);
  assert.deepEqual(state.compare, names);
  for (const p of state.plans) {
    // Unit speed: each segment's duration is its length.
    assert.ok(Math.abs(p.duration - p.maneuver.path_length) < 1e-6, `${p.planner}: duration ${p.duration}, length ${p.maneuver.path_length}`);
    assert.equal(p.stops.length, p.maneuver.plate_stops, `${p.planner}: plate stops as the core counts them`);
  }
  assert.equal(state.duration, Math.max(...state.plans.map((p) => p.duration)));
  const rows = metricRows(state.plans);
  assert.deepEqual(rows.map((r) => r.index), [1, 2, 3, 4]);
  assert.deepEqual(rows.map((r) => r.label), ['straight rolls', 'Li–Canny', 'alternating', 'shortest']);
  const least = rows.filter((r) => r.shortest).map((r) => r.planner);
  assert.deepEqual(least, ['shortest'], 'the shortest plan is the least');
  const shortest = state.plans[3].maneuver;
  assert.equal(rows[3].length, shortest.path_length.toFixed(2));
  assert.equal(rows[3].stops, '0');
  assert.equal(rows[3].time, `${shortest.execution_time.toFixed(1)} s`);
  assert.equal(rows[0].segments, String(state.plans[0].maneuver.segments.length));
  assert.match(limitsText(state.plans), /^upper plate at most 1 per s and 1 per s²/);
  assert.match(describeState(state), /Comparing 4 plans of the same goal/);
  // Leaving the compare view.
  request(state, { compare: null });
  const single = planWanted(state, pkg);
  assert.deepEqual(single.plans, [single.maneuver]);
  assert.deepEqual(state.plans, []);
});

test('metrics of a document without them read as dashes', () => {
  assert.deepEqual(metricsOf({ segments: [{}, {}] }), { length: null, segments: 2, stops: null, time: null });
  const [row] = metricRows([{ planner: 'straight', maneuver: { segments: [{}] } }]);
  assert.deepEqual([row.length, row.segments, row.stops, row.time, row.shortest], ['—', '1', '—', '—', false]);
});

test('a compare view with a refused plan keeps the last good state; the refusal names compare', () => {
  const { state } = plannedState({ goal: SIDESTEP });
  const before = state.maneuver;
  request(state, { shape: EGG, compare: ['alternating', 'straight'] });
  const outcome = planWanted(state, pkg);
  assert.match(outcome.error.message, /^compare: /);
  assert.equal(state.maneuver, before);
  assert.equal(state.compare, null);
  assert.equal(state.wanted.compare, null, 'wanted is reset to what is shown');
  assert.equal(compareError('straight', 'planner: "straight" plans the ball only'), 'compare: "straight" plans the ball only');
  assert.equal(compareError('straight', 'goal.orientation: not a unit quaternion'), 'goal.orientation: not a unit quaternion');
});

test('answers made elsewhere (the worker) are adopted as if planned here; an error answer is refused', () => {
  const goal = { position: [1.5, -0.5], orientation: axisAngle([0, 0, 1], 0.8) };
  const here = plannedState({ goal, planner: 'shortest' }).state;
  const { state } = plannedState();
  request(state, { goal, planner: 'shortest' });
  const wanted = state.wanted;
  const answers = planRequests(wanted).map((r) => ({ maneuver: pkg.plan(r.request), ms: 1.5 }));
  const outcome = planWanted(state, pkg, { wanted, answers });
  assert.ok(outcome.maneuver);
  assert.equal(state.solveMs, 1.5);
  assert.equal(state.maneuver.path_length, here.maneuver.path_length, 'deterministic: the same plan as made here');
  assert.equal(state.reference.maneuver.path_length, here.reference.maneuver.path_length);
  const shown = state.maneuver;
  request(state, { goal: SIDESTEP });
  const refused = planWanted(state, pkg, { wanted: state.wanted, answers: [{ error: 'goal: no plan' }, { maneuver: shown, ms: 1 }] });
  assert.equal(refused.error.message, 'goal: no plan');
  assert.equal(state.maneuver, shown, 'the last good plan stays');
});

test('hash: the compare list as names joined by commas, read back as given (the element checks the names)', () => {
  const state = {
    start: { position: [0, 0], orientation: [1, 0, 0, 0] },
    goal: { position: [0, 2], orientation: [1, 0, 0, 0] },
    planner: 'auto',
    segments: null,
    compare: ['straight', 'li-canny', 'shortest'],
  };
  const hash = stateToHash(state);
  assert.match(hash, /&compare=straight,li-canny,shortest(&|$)/);
  assert.deepEqual(hashToState(hash).state.compare, ['straight', 'li-canny', 'shortest']);
  assert.doesNotMatch(stateToHash({ ...state, compare: null }), /compare=/);
  assert.equal(hashToState('#compare=').state.compare, null);
  assert.deepEqual(hashToState('#compare=nope,shortest').state.compare, ['nope', 'shortest'], 'unchecked here');
});
