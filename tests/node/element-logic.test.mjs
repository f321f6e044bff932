// The element's DOM-free modules: the shared loop (loop.js), attribute and
// state readers (api.js), embed.html's hash (hash.js) and what the
// playground says in words (words.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { applyCamera, cameraToApi, createCameraMemo, parseAspect, parseCamera, parseControls, parseHeadingLevel, parsePoster, parseSpeed, parseTheme, posterTime, splitState } from '../../www/js/api.js';
import { hashToState, stateToHash } from '../../www/js/hash.js';
import { createLoop, LATE_MS } from '../../www/js/loop.js';
import { createState } from '../../www/js/state.js';
import { countNote, describeState, prettyCoreText, roundNumbers, verdictWords } from '../../www/js/words.js';
import { loadPkg } from './helpers.mjs';
import { planWanted, request } from '../../www/js/model.js';

const pkg = await loadPkg();

/** A frame scheduler driven by the test: run(t) runs the pending frame at time t. */
function fakeFrames() {
  let pending = null;
  let id = 0;
  return {
    request(fn) {
      pending = fn;
      return ++id;
    },
    cancel() {
      pending = null;
    },
    get pending() {
      return pending !== null;
    },
    run(t) {
      const fn = pending;
      pending = null;
      fn?.(t);
    },
  };
}

test('loop: frames only while an instance wants them; woken instances share one frame', () => {
  const frames = fakeFrames();
  const loop = createLoop(frames);
  const calls = [];
  const make = (name, wants) => ({ frame: (now) => (calls.push([name, now]), wants()) });
  let aWants = 2;
  const a = loop.register(make('a', () => --aWants > 0));
  const b = loop.register(make('b', () => false));
  assert.equal(frames.pending, false, 'nothing woken: no frame');
  a.wake();
  b.wake();
  b.wake();
  frames.run(16);
  assert.deepEqual(calls, [['a', 16], ['b', 16]], 'one frame for both, each once');
  assert.equal(frames.pending, true, 'a wants another');
  frames.run(33);
  assert.deepEqual(calls.at(-1), ['a', 33]);
  assert.equal(frames.pending, false, 'idle: no frame requested');
  b.unregister();
  b.wake();
  assert.equal(frames.pending, false, 'an unregistered instance is not woken');
  assert.equal(loop.instances().length, 1);
});

test('loop: missed frames make several instances take turns; calm frames end it', () => {
  const frames = fakeFrames();
  const loop = createLoop(frames);
  const drew = { a: 0, b: 0, c: 0 };
  const handles = ['a', 'b', 'c'].map((name) =>
    loop.register({
      frame: (_, mayDraw) => {
        if (mayDraw) drew[name]++;
        return true;
      },
    }),
  );
  for (const h of handles) h.wake();
  let t = 0;
  for (let i = 0; i < 30; i++) frames.run((t += LATE_MS + 10)); // every frame late
  assert.ok(loop.level >= 2, `level ${loop.level}`);
  const before = { ...drew };
  for (let i = 0; i < 12; i++) frames.run((t += LATE_MS + 10));
  const per = Object.keys(drew).map((k) => drew[k] - before[k]);
  assert.ok(per.every((n) => n < 12 && n > 0), `each draws in turn: ${per}`);
  for (let i = 0; i < 1000 && loop.level > 1; i++) frames.run((t += 16.7));
  assert.equal(loop.level, 1, 'back to every frame');
});

test('api: attribute readers accept what is documented and name the attribute otherwise', () => {
  assert.equal(parseControls(null), 'minimal');
  assert.equal(parseControls('full'), 'full');
  assert.throws(() => parseControls('fancy'), /^Error: controls: must be one of "full", "minimal", "none", got "fancy"$/);
  assert.equal(parseTheme(''), 'light');
  assert.throws(() => parseTheme('blue'), /theme: must be one of/);
  assert.equal(parseHeadingLevel(null), 3);
  assert.equal(parseHeadingLevel('2'), 2);
  assert.throws(() => parseHeadingLevel('7'), /heading-level: must be a whole number from 1 to 6, got "7"/);
  assert.equal(parseAspect('16/9'), 16 / 9);
  assert.equal(parseAspect(' 4 / 3 '), 4 / 3);
  assert.equal(parseAspect('1.5'), 1.5);
  assert.equal(parseAspect(null), null);
  for (const bad of ['wide', '0', '16/0', '10', '-1']) assert.throws(() => parseAspect(bad), /^Error: aspect: /, bad);
  assert.equal(parsePoster('end'), 'end');
  assert.equal(parsePoster('3.5'), 3.5);
  assert.throws(() => parsePoster('later'), /poster: expected a time/);
  assert.equal(posterTime('end', 7), 7);
  assert.equal(posterTime(9, 7), 7);
  assert.equal(parseSpeed(2), 2);
  for (const bad of [0, -1, Number.NaN, '2', 100]) assert.throws(() => parseSpeed(bad), /^Error: speed: /);
});

test('api: the camera in degrees and body sizes, checked, and read back exactly as set', () => {
  const api = parseCamera('{"yaw":-47.123456789,"pitch":31.9,"distance":9.8,"target":[1,2,0.5]}', 1.6);
  const internal = applyCamera({ yaw: 0, pitch: 0.5, distance: 10, target: [0, 0, 0] }, api, 1.6);
  assert.ok(Math.abs(internal.yaw - (-47.123456789 * Math.PI) / 180) < 1e-15);
  assert.ok(Math.abs(internal.distance - 9.8 * 1.6) < 1e-12, 'distance in body sizes');
  const back = cameraToApi(internal, 1.6);
  assert.ok(Math.abs(back.yaw - api.yaw) < 1e-12);
  const memo = createCameraMemo();
  memo.remember(internal, api, 1.6);
  assert.deepEqual(memo.read(internal, 1.6), api, 'exactly what was set');
  assert.notDeepEqual(memo.read({ ...internal, yaw: 1 }, 1.6), api, 'a moved camera is read afresh');
  assert.deepEqual(parseCamera({ yaw: 10 }), { yaw: 10 }, 'partial');
  assert.throws(() => parseCamera({ pitch: 120 }), /^Error: camera\.pitch: must be in \[8, 88\] degrees, got 120$/);
  assert.throws(() => parseCamera({ zoom: 2 }), /camera: unknown field `zoom`/);
  assert.throws(() => parseCamera({ target: [1, 2] }), /camera\.target: expected 3 finite numbers/);
  assert.throws(() => parseCamera('{'), /camera: not valid JSON/);
  assert.deepEqual(splitState({ goal: 1, t: 2, camera: { yaw: 1 }, planner: null }), { request: { goal: 1, planner: 'auto' }, camera: { yaw: 1 }, t: 2 });
  assert.throws(() => splitState({ colour: 1 }), /state: unknown key `colour`/);
});

test('hash: 6 significant digits, page options, and unreadable keys reported', () => {
  const state = {
    start: { position: [0, 0], orientation: [1, 0, 0, 0] },
    goal: { position: [2.718281828, -1], orientation: [Math.SQRT1_2, 0, 0, Math.SQRT1_2] },
    shape: { kind: 'egg', equatorial: 1, polar: 1.3, taper: 0.2 },
    planner: 'alternating',
    segments: 7,
    camera: { yaw: -60, pitch: 32, distance: 12, target: [1, 0.5, 1] },
    t: 1.25,
  };
  const hash = stateToHash(state, { controls: 'full', autoplay: true, share: false, theme: 'dark' });
  assert.equal(
    hash,
    '#goal=2.71828,-1,0.707107,0,0,0.707107&start=0,0,1,0,0,0&shape=egg,1,1.3,0.2&planner=alternating&segments=7&camera=-60,32,12,1,0.5,1&t=1.25&controls=full&theme=dark&autoplay&share=0',
  );
  const read = hashToState(hash);
  assert.deepEqual(read.problems, []);
  assert.deepEqual(read.state.shape, state.shape);
  assert.deepEqual(read.state.camera, state.camera);
  assert.equal(read.state.goal.position[0], 2.71828);
  assert.deepEqual(read.options, { controls: 'full', theme: 'dark', autoplay: true, locked: false, share: false });
  const bad = hashToState('#goal=1,2,3&shape=torus,1&camera=1,2&t=-1&segments=x');
  assert.deepEqual(bad.problems.sort(), ['camera', 'goal', 'segments', 'shape', 't']);
});

test('words: plain verdicts, added segments explained, core text readable, a description of the state', () => {
  assert.equal(prettyCoreText('the chart (u, v, psi); K = kappa^2; K^-1; g1, g2; [X1, X2]'), 'the chart (u, v, ψ); K = κ²; K⁻¹; g₁, g₂; [X₁, X₂]');
  assert.equal(roundNumbers('near latitude -0.015364611434498457 and k = -1.5675479029086123e-16'), 'near latitude -0.01536 and k = 0');
  const state = createState();
  planWanted(state, pkg, { frame: true });
  assert.equal(verdictWords(state).tone, 'unknown', 'not analysed yet');
  state.lie = { controllable: true, growth_vector: [2, 3, 5] };
  assert.match(verdictWords(state).headline, /^Rolling, the ball can reach any position and orientation/);
  state.lie = { controllable: false, growth_vector: [2, 2] };
  state.shape = { kind: 'cylinder', radius: 1, height: 2 };
  assert.match(verdictWords(state).headline, /^Rolling, this cylinder can only reach a two-dimensional set/);

  const ball = createState();
  request(ball, { segments: 5 });
  planWanted(ball, pkg);
  const kinds = ball.maneuver.segments.map((s) => s.kind);
  if (kinds.length > 5) assert.match(countNote(ball), /^6 segments: the 5 alternating ones asked for, after a straight transfer roll/);
  const body = createState();
  request(body, { shape: { kind: 'spheroid', equatorial: 1, polar: 1.6 }, segments: 9 });
  planWanted(body, pkg);
  const n = body.maneuver.segments.length;
  assert.ok(n > 9, `${n} segments`);
  assert.match(countNote(body), new RegExp(`^${n} segments: the 9 alternating ones asked for, and ${n - 9} segments? the planner added to roll the body off a tip`));
  request(body, { segments: null });
  planWanted(body, pkg);
  assert.equal(countNote(body), null, 'nothing asked for, nothing to explain');

  ball.current = pkg.sample(ball.maneuver, 0);
  assert.match(describeState(ball), /^The ball is at \(0\.00, 0\.00\), not turned\. The goal is at \(2\.50, 1\.50\), turned 90° about \(0\.00, 0\.00, 1\.00\)\. Paused at time 0\.00 of /);
});

test('plate stops: every switch of an alternating plan, none inside a smooth run', async () => {
  const { plateStops } = await import('../../www/js/state.js');
  const state = createState();
  planWanted(state, pkg);
  const n = state.maneuver.segments.length;
  assert.deepEqual(state.stops, Array.from({ length: n - 1 }, (_, i) => i + 1), 'the alternating plan stops at every switch');
  // Two arcs that join tangentially (the second starts heading where the first ends), then a corner.
  const arc = (heading, turn) => ({ duration: 1, velocity: [Math.cos(heading), Math.sin(heading)], turn_rate: turn });
  assert.deepEqual(plateStops([arc(0, 0.5), arc(0.5, -0.2), arc(2, 0)]), [2]);
  assert.deepEqual(plateStops([arc(Math.PI - 0.1, 0.2), arc(-Math.PI + 0.1, 0)]), [], 'headings compared modulo a full turn');
});
