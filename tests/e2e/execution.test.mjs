// The "Execute with disturbances" panel: in the playground (index.html) the
// user sets a radius error and runs, and open loop ends farther from the goal
// than re-planning; in the element, the `disturbance` and `controller`
// attributes execute, an invalid one raises plateball-error naming it;
// getState/setState and embed.html's hash carry the settings; axe-core finds
// nothing. Screenshots (light, dark, phone width) go to tests/e2e/out/.

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { axeViolations, frames, nextEvent, OUT, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const EL = 'plate-ball-playground';
const browser = useBrowser();

/** The panel's readout: each run's kind and final errors, as the figures carry them. */
function readout(page) {
  return page.evaluate((sel) => {
    const root = document.querySelector(sel).shadowRoot;
    return [...root.querySelectorAll('.execution .ex-run:not([hidden])')].map((f) => ({
      kind: f.dataset.kind,
      position: Number(f.dataset.positionError),
      rotationDeg: Number(f.dataset.rotationErrorDeg),
      text: f.querySelector('figcaption').textContent,
    }));
  }, EL);
}

/** Set a range input of the panel to `value` as a user would (input, then change). */
function setSlider(page, index, value) {
  return page.evaluate(
    ([sel, i, v]) => {
      const input = document.querySelector(sel).shadowRoot.querySelectorAll('.execution .ex-settings input[type=range]')[i];
      input.value = String(v);
      input.dispatchEvent(new Event('input', { bubbles: true }));
      input.dispatchEvent(new Event('change', { bubbles: true }));
    },
    [EL, index, value],
  );
}

test('playground: radius error 10 %, no slip, spin or noise, Run: open loop ends farther off than re-planning', { timeout: 90_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}index.html`, { viewport: { width: 1280, height: 800 } });
  await playgroundsReady(page);
  await page.evaluate((sel) => document.querySelector(sel).pause(), EL);
  const panel = page.locator(`${EL} .execution`);
  await panel.scrollIntoViewIfNeeded();
  assert.equal(await panel.locator('h2').textContent(), 'Execute with disturbances');
  assert.match(await panel.locator('.ex-why').textContent(), /open loop.*re-plans/);
  // Sliders: radius error, slip, spin, contact noise, contact rate, camera noise, camera rate.
  const executed = await nextEvent(page, EL, 'plateball-execute');
  await setSlider(page, 0, 10); // percent
  for (const i of [1, 2, 3, 5]) await setSlider(page, i, 0);
  await panel.locator('.ex-run-button').click();
  const detail = await executed.detail();
  assert.equal(detail.disturbance.radius_error, 0.1);
  assert.equal(detail.disturbance.slip, 0);
  await frames(page);
  const runs = await readout(page);
  assert.deepEqual(runs.map((r) => r.kind), ['open-loop', 'replan']);
  const [open, replan] = runs;
  // A radius error alone leaves the centre where the plate sends it, but turns
  // the ball wrong: open loop ends off in orientation, re-planning (with the
  // camera at 10 Hz, the panel's default) on the goal.
  assert.ok(open.rotationDeg > 5 * Math.max(replan.rotationDeg, 0.01), `open loop ${open.rotationDeg}°, replan ${replan.rotationDeg}°`);
  assert.ok(open.position + open.rotationDeg * (Math.PI / 180) > replan.position + replan.rotationDeg * (Math.PI / 180));
  assert.ok(replan.position < 0.02 && replan.rotationDeg < 1, `replan ${replan.position} radii, ${replan.rotationDeg}°`);
  assert.match(open.text, /Open loop ends [\d.]+ radii and [\d.]+° from the goal/);
  assert.deepEqual(detail.runs.map((r) => r.rotation_error_deg), [open.rotationDeg, replan.rotationDeg]);
  assert.match(await panel.locator('.ex-verdict').textContent(), /turned [\d.]+° wrong; Re-planning ends (over )?[\d,]+× closer to the goal's orientation/);
  // It plays: the time advances, both views share it.
  await page.waitForFunction((sel) => {
    const text = document.querySelector(sel).shadowRoot.querySelector('.ex-time').textContent;
    return /^t = (?!0\.0 )/.test(text);
  }, EL);
  await page.screenshot({ path: path.join(OUT, 'execution-1280.png'), fullPage: true });
  await panel.screenshot({ path: path.join(OUT, 'execution-panel.png') });
  // The same seed, the same numbers: run again.
  const again = await nextEvent(page, EL, 'plateball-execute');
  await panel.locator('.ex-run-button').click();
  assert.deepEqual((await again.detail()).runs, detail.runs);
  // The element's state carries the settings; the seed is shown in the panel.
  const state = await page.evaluate((sel) => document.querySelector(sel).getState(), EL);
  assert.equal(state.disturbance.radius_error, 0.1);
  assert.deepEqual(state.controller, { kind: 'replan', rate: 100 });
  assert.equal(await panel.locator('.ex-seed').inputValue(), String(state.seed));
  // The controller menu and the next seed execute again.
  const tracking = await nextEvent(page, EL, 'plateball-execute');
  await panel.getByRole('combobox', { name: 'Compare with' }).selectOption('contact-tracking');
  assert.deepEqual((await tracking.detail()).runs.map((r) => r.controller), ['open-loop', 'contact-tracking']);
  const seeded = await nextEvent(page, EL, 'plateball-execute');
  await panel.getByRole('button', { name: 'Next seed' }).click();
  assert.equal((await seeded.detail()).seed, state.seed + 1);
  assert.equal(await panel.locator('.ex-seed').inputValue(), String(state.seed + 1));
  assert.deepEqual(problems, []);
  await page.close();
});

/** A host page with one element; `attrs` its attributes. */
async function hostPage(attrs = '', { theme = 'light', viewport = { width: 900, height: 900 } } = {}) {
  const html = `<!doctype html><html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>execution</title><link rel="icon" href="data:,"><script type="module" src="/js/plate-ball-playground.js"></script>
<style>body{margin:16px;font:15px system-ui;background:${theme === 'dark' ? '#16191d' : '#fff'};color:${theme === 'dark' ? '#e9ecef' : '#222'}}</style></head>
<body><main><h1>Execution</h1><${EL} heading-level="2" theme="${theme}" goal='{"position":[2,1],"orientation":[0.7071068,0,0,0.7071068]}' ${attrs}></${EL}></main></body></html>`;
  const page = await browser.context.newPage();
  await page.setViewportSize(viewport);
  const problems = [];
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('console', (msg) => msg.type() === 'error' && problems.push(`console error: ${msg.text()}`));
  page.on('response', (res) => res.status() >= 400 && problems.push(`HTTP ${res.status()}: ${res.url()}`));
  // Events from the first moments (before a test could listen) are recorded on window.
  await page.addInitScript(() => {
    window.__events = [];
    for (const type of ['plateball-execute', 'plateball-error']) {
      document.addEventListener(type, (e) => window.__events.push({ type, detail: e.detail }));
    }
  });
  await page.route('**/host.html', (route) => route.fulfill({ contentType: 'text/html', body: html }));
  await page.goto(`${browser.baseUrl}host.html`);
  await playgroundsReady(page);
  return { page, problems };
}

const events = (page, type) => page.evaluate((t) => window.__events.filter((e) => e.type === t).map((e) => e.detail), type);

test('element: the disturbance and controller attributes execute; the panel shows both runs', { timeout: 90_000 }, async () => {
  const { page, problems } = await hostPage(`disturbance='{"radius_error":0.1,"slip":0.02}' controller='{"kind":"contact-tracking","rate":50}' seed="4"`);
  await page.waitForFunction(() => window.__events.some((e) => e.type === 'plateball-execute'));
  const [detail] = await events(page, 'plateball-execute');
  assert.deepEqual(detail.runs.map((r) => r.controller), ['open-loop', 'contact-tracking']);
  assert.equal(detail.seed, 4);
  assert.equal(detail.disturbance.radius_error, 0.1);
  assert.equal(detail.disturbance.orientation_rate, 0); // the core's default, written out
  assert.ok(detail.runs[0].position_error > detail.runs[1].position_error);
  // Shown in minimal mode too (an attribute asked for it), at the end (no motion asked for).
  await frames(page);
  const runs = await readout(page);
  assert.equal(runs.length, 2);
  assert.match(runs[1].text, /^Contact tracking ends/);
  const time = await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.ex-time').textContent, EL);
  assert.match(time, /^t = ([\d.]+) s of \1 s/);
  // A new attribute value executes again; execute() resolves with the same detail as the event.
  await page.evaluate((sel) => document.querySelector(sel).setAttribute('controller', '{"kind":"replan"}'), EL);
  await page.waitForFunction(() => window.__events.filter((e) => e.type === 'plateball-execute').length === 2);
  const viaMethod = await page.evaluate((sel) => document.querySelector(sel).execute(), EL);
  assert.equal(viaMethod.runs[1].controller, 'replan');
  assert.deepEqual(viaMethod.runs, (await events(page, 'plateball-execute'))[1].runs);
  // A new goal executes again (after a pause, so that a drag is not stalled), for that goal.
  await page.evaluate((sel) => document.querySelector(sel).setAttribute('goal', '{"position":[-1,2],"orientation":[1,0,0,0]}'), EL);
  await page.waitForFunction(() => window.__events.filter((e) => e.type === 'plateball-execute').length === 3);
  const moved = await page.evaluate((sel) => document.querySelector(sel).execute(), EL);
  assert.notDeepEqual(moved.runs[0].duration, viaMethod.runs[0].duration);
  assert.deepEqual(problems, []);
  await page.close();
});

test('element: invalid JSON or fields raise plateball-error naming the attribute; the last good settings stay', { timeout: 90_000 }, async () => {
  const { page, problems } = await hostPage(`disturbance='{"radius_error":0.1'`);
  const [first] = await events(page, 'plateball-error');
  assert.match(first.message, /^disturbance: not valid JSON/);
  const cases = [
    ['controller', '{"kind":"pid"}', /^controller\.kind: must be one of "open-loop", "contact-tracking", "replan", got "pid"/],
    ['disturbance', '{"jitter":1}', /^disturbance: unknown field "jitter"/],
    ['controller', '{"rate":', /^controller: not valid JSON/],
    ['seed', 'abc', /^seed: expected a whole number/],
  ];
  for (const [name, value, message] of cases) {
    const errors = await page.evaluate(
      ([sel, n, v]) => {
        const el = document.querySelector(sel);
        const got = [];
        const on = (e) => got.push(e.detail.message);
        el.addEventListener('plateball-error', on);
        el.setAttribute(n, v);
        el.removeEventListener('plateball-error', on);
        return got;
      },
      [EL, name, value],
    );
    assert.equal(errors.length, 1, `${name}=${value}: ${errors}`);
    assert.match(errors[0], message);
  }
  // Out of range: read, then refused by the core when it executes (its message names the field).
  await page.evaluate((sel) => document.querySelector(sel).setAttribute('disturbance', '{"slip":0.9}'), EL);
  await page.waitForFunction(() => window.__events.some((e) => e.type === 'plateball-error' && /slip/.test(e.detail.message)));
  const last = (await events(page, 'plateball-error')).at(-1);
  assert.match(last.message, /^disturbance\.slip: must be in \[-0\.5, 0\.5\], got 0\.9/);
  await frames(page);
  const status = await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.ex-status').textContent, EL);
  assert.match(status, /^Not executed: disturbance\.slip/);
  // A valid value afterwards executes.
  await page.evaluate((sel) => document.querySelector(sel).setAttribute('disturbance', '{"slip":0.05}'), EL);
  await page.waitForFunction(() => window.__events.some((e) => e.type === 'plateball-execute'));
  assert.deepEqual(problems, []);
  await page.close();
});

test('state and hash: getState carries the execution settings, setState executes them, embed.html round-trips them', { timeout: 90_000 }, async () => {
  const hash =
    '#goal=2,1,0.707107,0,0,0.707107&start=0,0,1,0,0,0&disturbance=slip:0.01,spin:0,radius_error:-0.1,contact_noise:0.002,contact_rate:50,orientation_noise:0,orientation_rate:0&controller=replan,rate:50&seed=9&controls=full';
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}embed.html${hash}`);
  await playgroundsReady(page);
  await page.waitForFunction((sel) => document.querySelector(sel).shadowRoot.querySelector('.ex-run[data-kind]'), EL);
  const state = await page.evaluate((sel) => document.querySelector(sel).getState(), EL);
  assert.equal(state.disturbance.radius_error, -0.1);
  assert.equal(state.disturbance.contact_rate, 50);
  assert.deepEqual(state.controller, { kind: 'replan', rate: 50 });
  assert.equal(state.seed, 9);
  // The page writes the hash back from getState(): the same execution entries.
  await page.waitForFunction(() => /seed=9/.test(location.hash));
  const written = await page.evaluate(() => location.hash);
  for (const key of ['disturbance', 'controller', 'seed']) {
    const get = (h) => new URLSearchParams(h.slice(1)).get(key);
    assert.equal(get(written), get(hash), key);
  }
  // setState(getState()) on a fresh element: the same runs.
  const same = await page.evaluate(async (sel) => {
    const a = document.querySelector(sel);
    const b = document.createElement(sel);
    document.body.append(b);
    await b.ready;
    const done = new Promise((resolve) => b.addEventListener('plateball-execute', (e) => resolve(e.detail), { once: true }));
    b.setState(a.getState());
    const detail = await done;
    const first = await a.execute();
    b.remove();
    return { a: first.runs, b: detail.runs, state: JSON.stringify(b.getState()) === JSON.stringify(a.getState()) };
  }, EL);
  assert.deepEqual(same.a, same.b);
  // setState refuses a bad execution key by name and changes nothing.
  const refused = await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    const got = [];
    el.addEventListener('plateball-error', (e) => got.push(e.detail.message), { once: true });
    el.setState({ controller: { kind: 'replan', rate: 'fast' } });
    return got;
  }, EL);
  assert.match(refused[0], /^controller\.rate: expected a number/);
  assert.deepEqual(problems, []);
  await page.close();
});

for (const [label, options] of [
  ['light, 1280 px', { theme: 'light', viewport: { width: 1280, height: 800 }, full: true }],
  ['dark, 1280 px', { theme: 'dark', viewport: { width: 1280, height: 800 }, full: true }],
  ['light, phone width', { theme: 'light', viewport: { width: 360, height: 780 }, full: true }],
  ['dark, phone width, minimal', { theme: 'dark', viewport: { width: 360, height: 780 }, full: false }],
]) {
  test(`axe-core: no violations with the panel executed (${label})`, { timeout: 90_000 }, async () => {
    const attrs = `${options.full ? 'controls="full"' : ''} disturbance='{"radius_error":0.1,"slip":0.02,"spin":0.01,"contact_noise":0.005,"orientation_noise":0.0174533,"orientation_rate":10}'`;
    const { page, problems } = await hostPage(attrs, options);
    await page.waitForFunction(() => window.__events.some((e) => e.type === 'plateball-execute'));
    await page.evaluate((sel) => {
      const el = document.querySelector(sel);
      el.pause();
      for (const d of el.shadowRoot.querySelectorAll('details')) d.open = true;
    }, EL);
    await frames(page);
    // The views' canvases follow their CSS size (a panel built before layout once left them 1 × 1 pixels).
    const sizes = await page.evaluate((sel) => {
      const canvases = document.querySelector(sel).shadowRoot.querySelectorAll('.ex-run:not([hidden]) canvas');
      return [...canvases].map((c) => [c.width, Math.round(c.clientWidth * Math.min(2, devicePixelRatio))]);
    }, EL);
    assert.ok(sizes.length >= 1 && sizes.every(([w, css]) => w === css && w > 100), JSON.stringify(sizes));
    const violations = await axeViolations(page);
    assert.deepEqual(violations, [], JSON.stringify(violations, null, 2));
    const name = `execution-${label.replace(/[ ,]+/g, '-')}.png`;
    await page.locator(`${EL} .execution`).screenshot({ path: path.join(OUT, name) });
    await page.screenshot({ path: path.join(OUT, `page-${name}`), fullPage: true });
    assert.deepEqual(problems, []);
    await page.close();
  });
}
