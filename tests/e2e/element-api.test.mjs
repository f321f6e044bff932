// The element's API from a page script: readiness before the element is
// defined, the state round trip (getState/setState and embed.html's URL
// hash), a maneuver from `plateball plan` shown by setting .maneuver,
// playback properties and events, the end of an instance played off
// screen, `exclusive`, `poster`, `camera`, `locked`, and bad attribute
// values reported with the last good state kept.

import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { configurationError, frames, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const browser = useBrowser();
const repo = path.resolve(import.meta.dirname, '../..');
const CLI = path.join(process.env.CARGO_TARGET_DIR || path.join(repo, 'target'), 'release', 'plateball');

test('readiness: plateball-ready on each instance, whenDefined then .ready, properties set before definition', { timeout: 60_000 }, async () => {
  const page = await browser.context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(e.message));
  // A classic script that runs before the element is defined, as a lecturer's would.
  await page.addInitScript(() => {
    window.readyEvents = [];
    document.addEventListener('plateball-ready', (e) => window.readyEvents.push(e.target.id));
    // As the parser inserts #b, before any module runs.
    new MutationObserver((_, observer) => {
      const el = document.querySelector('#b');
      if (!el) return;
      observer.disconnect();
      window.readyBeforeDefinition = typeof el.ready;
      el.goal = { position: [1, -1], orientation: [1, 0, 0, 0] }; // before the class exists
    }).observe(document, { childList: true, subtree: true });
  });
  await page.goto(`${browser.baseUrl}pages/three.html`);
  const result = await page.evaluate(async () => {
    await customElements.whenDefined('plate-ball-playground');
    const els = [...document.querySelectorAll('plate-ball-playground')];
    await Promise.all(els.map((el) => el.ready));
    return { events: [...window.readyEvents].sort(), before: window.readyBeforeDefinition, goal: document.querySelector('#b').maneuver.goal };
  });
  assert.deepEqual(result.events, ['a', 'b', 'c'], 'one plateball-ready per instance, seen by the document');
  assert.equal(result.before, 'undefined', 'before the definition there is no .ready: hence whenDefined first');
  assert.deepEqual(result.goal.position, [1, -1], 'a goal set before the definition is planned');
  assert.deepEqual(problems, []);
  await page.close();
});

test('getState/setState round trip is exact; the URL hash rounds to 6 digits and reproduces the plan', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}embed.html#controls=minimal`);
  await playgroundsReady(page);
  const trip = await page.evaluate(async () => {
    const el = document.querySelector('plate-ball-playground');
    const planned = [];
    el.addEventListener('plateball-plan', () => planned.push(1));
    const wanted = {
      start: { position: [0.1234567891, -0.3], orientation: [Math.cos(0.3), 0, Math.sin(0.3), 0] },
      goal: { position: [2.718281828, 1.414213562], orientation: [Math.cos(1), Math.sin(1) / Math.SQRT2, 0, Math.sin(1) / Math.SQRT2] },
      shape: { kind: 'spheroid', equatorial: 1, polar: 1.3 },
      planner: 'alternating',
      segments: 7,
      compare: null,
      workspace: null,
      obstacles: [],
      margin: null,
      camera: { yaw: -47.123456789, pitch: 31.987654321, distance: 9.87654321, target: [1.1, 0.2, 0.9] },
      t: 2.345678901,
    };
    el.setState(wanted);
    const got = el.getState();
    el.setState(got);
    const again = el.getState();
    return { wanted, got, again, plans: planned.length, json: JSON.parse(JSON.stringify(got)) };
  });
  assert.deepEqual(trip.got, trip.wanted, 'getState returns exactly what setState was given');
  assert.deepEqual(trip.again, trip.got, 'a second round trip changes nothing');
  assert.deepEqual(trip.json, trip.got, 'JSON-serialisable');
  assert.equal(trip.plans, 2, 'each setState is planned once');

  // The hash: written on change, 6 significant digits, and a fresh page reproduces the state.
  await page.click('#share');
  const url = await page.evaluate(() => location.href);
  assert.match(url, /goal=2\.71828,1\.41421,0\.540302,0\.59501,0,0\.59501/);
  assert.match(url, /camera=-47\.1235,31\.9877,9\.87654,1\.1,0\.2,0\.9/);
  assert.match(url, /shape=spheroid,1,1\.3&planner=alternating&segments=7/);
  const { page: other, problems: otherProblems } = await openPage(browser.context, url);
  await playgroundsReady(other);
  const shared = await other.evaluate(() => document.querySelector('plate-ball-playground').getState());
  assert.ok(configurationError(shared.goal, trip.wanted.goal) < 1e-5);
  assert.deepEqual(shared.shape, trip.wanted.shape);
  assert.equal(shared.segments, 7);
  assert.ok(Math.abs(shared.camera.yaw - trip.wanted.camera.yaw) < 1e-3);
  assert.ok(Math.abs(shared.t - trip.wanted.t) < 1e-5);

  // Refused: nothing of the change is applied (one transaction).
  const refused = await page.evaluate(() => {
    const el = document.querySelector('plate-ball-playground');
    const before = el.getState();
    const errors = [];
    el.addEventListener('plateball-error', (e) => errors.push(e.detail.message));
    el.setState({ goal: { position: [1, 1], orientation: [2, 0, 0, 0] }, camera: { yaw: 10 }, t: 0 });
    el.setState({ colour: 'red' });
    el.setState({ camera: { pitch: 120 } });
    return { errors, same: JSON.stringify(el.getState()) === JSON.stringify(before) };
  });
  assert.match(refused.errors[0], /^goal\.orientation: quaternion norm 2 is not 1/);
  assert.match(refused.errors[1], /^state: unknown key `colour`, expected one of `start`, `goal`/);
  assert.match(refused.errors[2], /^state\.camera\.pitch: must be in \[8, 88\] degrees, got 120$/);
  assert.ok(refused.same, 'the last good state is kept');
  assert.deepEqual(problems, []);
  assert.deepEqual(otherProblems, []);
  await page.close();
  await other.close();
});

test('a maneuver from `plateball plan` is shown by setting .maneuver; a bad one is refused naming the field', { timeout: 60_000 }, async () => {
  assert.ok(fs.existsSync(CLI), `${CLI} is missing: cargo build --release --bin plateball`);
  const request = { start: { position: [1, 0], orientation: [1, 0, 0, 0] }, goal: { position: [-1, 2], orientation: [0, 0, 0, 1] }, shape: { kind: 'egg', equatorial: 1, polar: 1.3, taper: 0.2 }, id: 'from-cli' };
  const cli = spawnSync(CLI, ['plan'], { input: JSON.stringify(request) + '\n', encoding: 'utf8' });
  assert.equal(cli.status, 0, cli.stderr);
  const line = cli.stdout.trim();
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}index.html`);
  await playgroundsReady(page);
  const shown = await page.evaluate((text) => {
    const el = document.querySelector('plate-ball-playground');
    el.pause();
    const events = [];
    el.addEventListener('plateball-plan', (e) => events.push(e.detail.id));
    el.maneuver = JSON.parse(text);
    const state = el.getState();
    const errors = [];
    el.addEventListener('plateball-error', (e) => errors.push(e.detail.message));
    const bad = JSON.parse(text);
    bad.segments[2].duration = -1;
    el.maneuver = bad;
    el.maneuver = { format: 'plateball-maneuver/0' };
    return { events, state, errors, id: el.maneuver.id, duration: el.duration, kept: el.maneuver.segments[2].duration > 0 };
  }, line);
  const m = JSON.parse(line);
  assert.deepEqual(shown.events, ['from-cli']);
  assert.equal(shown.id, 'from-cli');
  assert.deepEqual(shown.state.shape, request.shape);
  assert.deepEqual(shown.state.start, request.start);
  assert.ok(configurationError(shown.state.goal, request.goal) < 1e-12);
  assert.ok(Math.abs(shown.duration - m.duration) < 1e-12);
  assert.match(shown.errors[0], /^maneuver\.segments\[2\]\.duration: must be a finite number > 0, got -1$/);
  assert.match(shown.errors[1], /^maneuver\.format: expected "plateball-maneuver\/1", got "plateball-maneuver\/0"$/);
  assert.ok(shown.kept, 'the last good maneuver is kept');
  await frames(page);
  const readout = await page.evaluate(() => document.querySelector('plate-ball-playground').shadowRoot.querySelector('.readouts').textContent);
  assert.match(readout, /given, not planned here/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('playback properties and events: play, pause, timeupdate (≤ 4/s and on every seek), end; speed; currentTime', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}pages/three.html`);
  await playgroundsReady(page);
  const log = await page.evaluate(async () => {
    const el = document.querySelector('#c');
    const events = [];
    for (const type of ['plateball-play', 'plateball-pause', 'plateball-timeupdate', 'plateball-end']) {
      el.addEventListener(type, (e) => events.push({ type: type.slice(10), at: performance.now(), detail: e.detail }));
    }
    el.currentTime = 1.5; // a seek: one timeupdate
    const afterSeek = { t: el.currentTime, playing: el.playing };
    el.speed = 2;
    const started = performance.now();
    el.play();
    const playing = el.playing;
    await new Promise((resolve) => setTimeout(resolve, 1500));
    el.pause();
    const paused = { t: el.currentTime, playing: el.playing, elapsed: (performance.now() - started) / 1000 };
    el.currentTime = el.duration - 0.2;
    el.play();
    await new Promise((resolve) => el.addEventListener('plateball-end', resolve, { once: true }));
    const errors = [];
    el.addEventListener('plateball-error', (e) => errors.push(e.detail.message));
    el.speed = -1;
    el.currentTime = Number.NaN;
    return { events, afterSeek, playing, paused, duration: el.duration, end: el.currentTime, speed: el.speed, errors };
  });
  const types = log.events.map((e) => e.type);
  assert.equal(types[0], 'timeupdate', 'a seek fires timeupdate');
  assert.deepEqual(log.events[0].detail, { currentTime: 1.5, duration: log.duration });
  assert.equal(log.afterSeek.t, 1.5);
  assert.equal(log.playing, true);
  assert.equal(types[1], 'play');
  // While playing: at most 4 timeupdates per second.
  const during = log.events.slice(2, types.indexOf('pause')).filter((e) => e.type === 'timeupdate');
  assert.ok(during.length >= 3 && during.length <= 4 * 1.5 + 1, `${during.length} timeupdates in 1.5 s`);
  const gaps = during.slice(1).map((e, i) => e.at - during[i].at);
  assert.ok(gaps.every((g) => g >= 249), `at most 4 per second: gaps ${gaps.map((g) => g.toFixed(0))} ${JSON.stringify(log.events.map((e) => [e.type, Math.round(e.at), e.detail?.currentTime]))}`);
  // Speed 2: two time units per second of wall time.
  assert.ok(Math.abs(log.paused.t - (1.5 + 2 * log.paused.elapsed)) < 0.1, JSON.stringify(log.paused));
  assert.equal(log.paused.playing, false);
  const tail = types.slice(types.lastIndexOf('play'));
  assert.deepEqual(tail.slice(-3), ['timeupdate', 'pause', 'end'], `end: ${tail}`);
  assert.equal(log.end, log.duration);
  assert.equal(log.speed, 2, 'a bad speed keeps the last good one');
  assert.match(log.errors[0], /^speed: must be a number in \(0, 64\], got -1$/);
  assert.match(log.errors[1], /^currentTime: expected a finite number, got NaN$/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('an instance playing off screen keeps its clock and ends on time; exclusive pauses the others', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}pages/three.html`, { viewport: { width: 1280, height: 500 } });
  await playgroundsReady(page);
  const result = await page.evaluate(async () => {
    const [a, b, c] = document.querySelectorAll('plate-ball-playground');
    window.scrollTo(0, 0); // c is far below the fold
    const box = c.getBoundingClientRect();
    c.speed = 4;
    const started = performance.now();
    const ended = new Promise((resolve) => c.addEventListener('plateball-end', () => resolve(performance.now()), { once: true }));
    c.play();
    const at = await ended;
    const expected = (1000 * c.duration) / 4;
    // exclusive: b plays, a (exclusive) then pauses it.
    b.play();
    a.setAttribute('exclusive', '');
    a.play();
    return { below: box.top > innerHeight, ms: at - started, expected, a: a.playing, b: b.playing };
  });
  assert.ok(result.below, 'the instance was off screen');
  assert.ok(result.ms >= result.expected - 20 && result.ms < result.expected + 400, `ended after ${result.ms.toFixed(0)} ms, expected ${result.expected.toFixed(0)}`);
  assert.ok(result.a && !result.b, 'exclusive: the other instance was paused');
  assert.deepEqual(problems, []);
  await page.close();
});

test('idle instances request no frames; poster draws a still; camera and locked attributes; bad attribute values', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}pages/three.html`);
  await playgroundsReady(page);
  const idle = await page.evaluate(async () => {
    for (const el of document.querySelectorAll('plate-ball-playground')) el.pause();
    await new Promise((resolve) => setTimeout(resolve, 500)); // camera glides settle
    let requests = 0;
    const raf = window.requestAnimationFrame;
    window.requestAnimationFrame = (fn) => (requests++, raf(fn));
    await new Promise((resolve) => setTimeout(resolve, 500));
    window.requestAnimationFrame = raf;
    return requests;
  });
  assert.equal(idle, 0, 'no requestAnimationFrame while nothing changes');

  const attrs = await page.evaluate(async () => {
    const el = document.createElement('plate-ball-playground');
    el.setAttribute('poster', 'end');
    el.setAttribute('autoplay', '');
    el.setAttribute('camera', '{"yaw":30,"pitch":40,"distance":9,"target":[0,0,1]}');
    el.setAttribute('locked', '');
    el.setAttribute('goal', '{"position":[2,0],"orientation":[1,0,0,0]}');
    document.querySelector('main').append(el);
    await el.ready;
    const state = { t: el.currentTime, duration: el.duration, playing: el.playing, camera: el.camera };
    const errors = [];
    el.addEventListener('plateball-error', (e) => errors.push(e.detail.message));
    for (const [name, value] of [
      ['segments', 'abc'],
      ['goal', '{"position":[1,1],"orientation":[1,0.01,0,0]}'],
      ['camera', '{"yaw":"north"}'],
      ['theme', 'blue'],
      ['controls', 'fancy'],
      ['heading-level', '9'],
      ['aspect', 'wide'],
      ['poster', 'later'],
    ]) el.setAttribute(name, value);
    return { state, errors, goal: el.goal, planned: el.maneuver.goal, mode: el.shadowRoot.querySelector('.controls').dataset.mode };
  });
  assert.equal(attrs.state.t, attrs.state.duration, 'poster="end" shows the end');
  assert.equal(attrs.state.playing, false, 'and does not autoplay');
  assert.deepEqual(attrs.state.camera, { yaw: 30, pitch: 40, distance: 9, target: [0, 0, 1] }, 'the camera attribute wins over the first framing');
  assert.deepEqual(attrs.errors, [
    'segments: expected a whole number, got "abc"',
    'goal.orientation: quaternion norm 1.00005 is not 1 (tolerance 1e-6)',
    'camera.yaw: expected a finite number, got "north"',
    'theme: must be one of "light", "dark", "auto", got "blue"',
    'controls: must be one of "full", "minimal", "none", got "fancy"',
    'heading-level: must be a whole number from 1 to 6, got "9"',
    'aspect: expected a width/height ratio from 1/4 to 4 such as "16/9" or "1.5", got "wide"',
    'poster: expected a time ≥ 0, "start" or "end", got "later"',
  ]);
  assert.deepEqual(attrs.goal.position, [2, 0], 'the last good goal is kept');
  assert.equal(attrs.mode, 'minimal', 'the last good controls are kept');

  // locked: dragging the ghost orbits instead of moving the goal.
  const el = page.locator('plate-ball-playground').last();
  await el.scrollIntoViewIfNeeded();
  const { goalOnScreen } = await import('./helpers.mjs');
  await page.evaluate(() => document.querySelectorAll('plate-ball-playground')[3].setAttribute('id', 'locked'));
  const from = await goalOnScreen(page, '#locked');
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(from.x + 60, from.y + 30, { steps: 5 });
  await page.mouse.up();
  const after = await page.evaluate(() => {
    const e = document.querySelector('#locked');
    return { goal: e.goal.position, yaw: e.camera.yaw };
  });
  assert.deepEqual(after.goal, [2, 0], 'locked: the goal did not move');
  assert.notEqual(after.yaw, 30, 'the drag orbited');
  assert.deepEqual(problems, []);
  await page.close();
});
