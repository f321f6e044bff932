// The planners side by side in a real browser: the playground's planner
// menu (shortest, straight rolls, Li–Canny), the shortest plan drawn over a
// faint alternating one with both lengths in the readout, a drag of the
// goal under the shortest planner (re-planned in a worker), the compare
// view (the `compare` attribute, the panel's picker, one plateball-plan per
// plan, an unknown name refused), and the course-notes page compare.html
// (its quoted figures, axe-core light and dark, print).

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import {
  assertFramesKeepComing,
  axeViolations,
  dragInCircle,
  frames,
  goalOnScreen,
  OUT,
  openPage,
  playgroundsReady,
  recordFrames,
  useBrowser,
} from './helpers.mjs';

const EL = 'plate-ball-playground';
const browser = useBrowser();

/** The playground of index.html, paused, with its panel. */
async function indexPage(options = {}) {
  const opened = await openPage(browser.context, `${browser.baseUrl}index.html`, options);
  await playgroundsReady(opened.page);
  await opened.page.evaluate((sel) => document.querySelector(sel).pause(), EL);
  return opened;
}

/**
 * Run `change` (a function of the element, in the page) and collect the
 * plateball-plan and plateball-error events that follow until `count`
 * plans (or one error) have come.
 */
function eventsAfter(page, change, count) {
  return page.evaluate(
    ([sel, body, n]) =>
      new Promise((resolve) => {
        const el = document.querySelector(sel);
        const plans = [];
        const done = (error) => {
          el.removeEventListener('plateball-plan', onPlan);
          el.removeEventListener('plateball-error', onError);
          resolve({ plans, error });
        };
        const onPlan = (e) => {
          plans.push({ planner: e.detail.planner, path_length: e.detail.path_length, goal: e.detail.goal, plate_stops: e.detail.plate_stops });
          if (plans.length === n) setTimeout(() => done(null), 300); // and no more come
        };
        const onError = (e) => done(e.detail.message);
        el.addEventListener('plateball-plan', onPlan);
        el.addEventListener('plateball-error', onError);
        new Function('el', body)(el);
      }),
    [EL, change, count],
  );
}

test('the planner menu offers shortest, straight rolls and Li–Canny; shortest draws the alternating plan faintly and reads out both lengths', { timeout: 60_000 }, async () => {
  const { page, problems } = await indexPage();
  const menu = await page.evaluate((sel) => [...document.querySelector(sel).shadowRoot.querySelectorAll('select.planner option')].map((o) => [o.value, o.textContent, o.disabled]), EL);
  assert.deepEqual(menu.map(([v]) => v), ['auto', 'alternating', 'shortest', 'straight', 'li-canny']);
  assert.ok(menu.every(([, , disabled]) => !disabled), 'all of them plan the ball');

  // Chosen from the menu, as a user does.
  const planned = page.evaluate(
    (sel) => new Promise((resolve) => document.querySelector(sel).addEventListener('plateball-plan', (e) => resolve(e.detail), { once: true })),
    EL,
  );
  await page.locator(EL).locator('select.planner').selectOption('shortest');
  const m = await planned;
  assert.equal(m.planner, 'shortest');
  assert.equal(m.plate_stops, 0);
  await frames(page);
  const shown = await page.evaluate((sel) => {
    const root = document.querySelector(sel).shadowRoot;
    const readout = root.querySelector('.readout');
    const terms = [...readout.querySelectorAll('dt')].filter((dt) => !dt.hidden).map((dt) => [dt.textContent, dt.nextElementSibling.textContent]);
    return { terms: Object.fromEntries(terms), describe: document.querySelector(sel).describe(), summary: root.querySelector('.summary')?.textContent ?? null };
  }, EL);
  const ref = m.optimality.reference_length;
  assert.match(shown.terms['Path length'], new RegExp(`^${m.path_length.toFixed(3)} `));
  assert.ok('Alternating plan (faint)' in shown.terms, `the reference's row is shown: ${JSON.stringify(shown.terms)}`);
  assert.match(shown.terms['Alternating plan (faint)'], new RegExp(`^${ref.toFixed(3)}: the shortest is \\d+% shorter$`));
  assert.equal(shown.terms['Plate stops'], '0');
  assert.match(shown.describe, new RegExp(`Drawn faintly behind it: the alternating plan, path ${ref.toFixed(2)} against ${m.path_length.toFixed(2)}`));

  // Another planner: no faint plan.
  await page.locator(EL).locator('select.planner').selectOption('straight');
  await page.waitForFunction((sel) => document.querySelector(sel).maneuver.planner === 'straight', EL);
  await frames(page);
  const after = await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.readout dt[hidden]')?.textContent, EL);
  assert.equal(after, 'Alternating plan (faint)', 'the reference row is hidden again');
  assert.ok(!(await page.evaluate((sel) => document.querySelector(sel).describe(), EL)).includes('faintly'));
  await page.screenshot({ path: path.join(OUT, 'compare-menu.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('dragging the goal under the shortest planner re-plans in a worker while the frames go on', { timeout: 90_000 }, async () => {
  const page = await browser.context.newPage();
  const problems = [];
  page.on('console', (msg) => msg.type() === 'error' && problems.push(msg.text()));
  page.on('pageerror', (err) => problems.push(err.message));
  // Count the workers the page starts.
  await page.addInitScript(() => {
    const Native = window.Worker;
    window.__workers = [];
    window.Worker = class extends Native {
      constructor(url, options) {
        super(url, options);
        window.__workers.push(options?.name ?? String(url));
      }
    };
  });
  await page.goto(`${browser.baseUrl}index.html`);
  await playgroundsReady(page);
  await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    el.pause();
    el.setAttribute('planner', 'shortest');
    window.plans = [];
    el.addEventListener('plateball-plan', (e) => window.plans.push({ planner: e.detail.planner, goal: e.detail.goal.position }));
  }, EL);
  const from = await goalOnScreen(page, EL);
  const stop = await recordFrames(page);
  const moves = await dragInCircle(page, from, { ms: 2500 });
  const recording = await stop();
  // The last move's goal is planned once the worker has answered.
  await page.waitForFunction(
    (sel) => {
      const el = document.querySelector(sel);
      const last = window.plans.at(-1);
      return last && Math.hypot(last.goal[0] - el.goal.position[0], last.goal[1] - el.goal.position[1]) < 1e-12;
    },
    EL,
    { timeout: 10_000 },
  );
  const { plans, workers, maneuver } = await page.evaluate((sel) => ({ plans: window.plans, workers: window.__workers, maneuver: document.querySelector(sel).maneuver.planner }), EL);
  assert.deepEqual(workers, ['plateball planner'], 'one worker, started for the slow planner');
  assert.ok(plans.length > 10, `re-planned during the drag (${plans.length} plans in ${moves} moves)`);
  assert.ok(plans.every((p) => p.planner === 'shortest'));
  assert.equal(maneuver, 'shortest');
  assertFramesKeepComing(recording, 'a 2.5 s drag with the shortest planner');
  assert.deepEqual(problems, []);
  await page.close();
});

test('compare attribute: one plateball-plan per planner in order, detail.planner naming it; a table row each', { timeout: 60_000 }, async () => {
  const { page, problems } = await indexPage();
  const { plans, error } = await eventsAfter(page, "el.setAttribute('compare', 'alternating shortest straight')", 3);
  assert.equal(error, null);
  assert.deepEqual(plans.map((p) => p.planner), ['alternating', 'shortest', 'straight']);
  const goal = await page.evaluate((sel) => document.querySelector(sel).goal.position, EL);
  assert.ok(plans.every((p) => p.goal.position[0] === goal[0] && p.goal.position[1] === goal[1]), 'the same goal');
  await frames(page);
  const table = await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    const root = el.shadowRoot;
    return {
      hidden: root.querySelector('.compare').hidden,
      rows: [...root.querySelectorAll('.compare-table tbody tr')].map((tr) => [tr.dataset.planner, ...[...tr.cells].map((c) => c.textContent.trim())]),
      menuDisabled: root.querySelector('select.planner').disabled,
      ticked: [...root.querySelectorAll('.compare-pick input')].filter((b) => b.checked).map((b) => b.value),
      state: el.getState().compare,
      hash: location.hash,
    };
  }, EL);
  assert.equal(table.hidden, false);
  assert.deepEqual(table.rows.map((r) => r[0]), ['alternating', 'shortest', 'straight']);
  for (const [i, row] of table.rows.entries()) {
    assert.equal(row[2], plans[i].path_length.toFixed(2), `${row[0]}: path`);
    assert.equal(row[4], String(plans[i].plate_stops), `${row[0]}: stops`);
  }
  assert.ok(table.menuDisabled, 'the planner menu waits while comparing');
  assert.deepEqual(table.ticked.sort(), ['alternating', 'shortest', 'straight']);
  assert.deepEqual(table.state, ['alternating', 'shortest', 'straight']);

  // Played in sync: one clock, each plan's body where its own maneuver puts it.
  const synced = await page.evaluate(async (sel) => {
    const el = document.querySelector(sel);
    el.seek(2);
    return { t: el.currentTime, duration: el.duration };
  }, EL);
  assert.equal(synced.t, 2);
  const longest = Math.max(...plans.map((p) => p.path_length));
  assert.ok(Math.abs(synced.duration - longest) < 1e-6, `one clock at unit speed: duration ${synced.duration}, longest path ${longest}`);
  await page.screenshot({ path: path.join(OUT, 'compare-view.png') });

  // An unknown name: an error event naming compare; the view stays.
  const bad = await eventsAfter(page, "el.setAttribute('compare', 'alternating fastest')", 1);
  assert.deepEqual(bad.plans, []);
  assert.match(bad.error, /^compare: unknown planner "fastest", expected names among "alternating", "shortest", "straight", "li-canny"$/);
  assert.deepEqual(await page.evaluate((sel) => document.querySelector(sel).getState().compare, EL), ['alternating', 'shortest', 'straight']);
  const auto = await eventsAfter(page, "el.setState({ compare: ['auto', 'shortest'] })", 1);
  assert.match(auto.error ?? '', /compare: "auto" plans with "alternating"/);

  // Removed: one plan again, no table.
  const single = await eventsAfter(page, "el.removeAttribute('compare')", 1);
  assert.equal(single.plans.length, 1);
  await frames(page);
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.compare').hidden, EL), true);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the panel picker: two ticks make a compare view, one tick ends it', { timeout: 60_000 }, async () => {
  const { page, problems } = await indexPage();
  const box = (name) => page.locator(EL).locator(`.compare-pick input[value="${name}"]`);
  await box('straight').check();
  await frames(page);
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).getState().compare, EL), null, 'one ticked: no view yet');
  assert.ok(await box('straight').isChecked(), 'the tick stays');
  const done = eventsAfter(page, '', 2);
  await box('shortest').check();
  const { plans } = await done;
  assert.deepEqual(plans.map((p) => p.planner), ['straight', 'shortest']);
  await frames(page);
  const rows = await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelectorAll('.compare-table tbody tr').length, EL);
  assert.equal(rows, 2);
  const single = eventsAfter(page, '', 1);
  await box('straight').uncheck();
  await single;
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).getState().compare, EL), null);
  await frames(page);
  assert.deepEqual([await box('straight').isChecked(), await box('shortest').isChecked()], [false, true]);
  assert.equal(await page.locator(EL).locator('select.planner').isDisabled(), false, 'the planner menu is back');
  assert.deepEqual(problems, []);
  await page.close();
});

test('embed.html: a compare view from the URL hash, written back to it', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}embed.html#goal=0,2,1,0,0,0&compare=straight,li-canny`);
  await playgroundsReady(page);
  await page.waitForFunction((sel) => document.querySelector(sel).getState().compare?.length === 2, EL);
  const rows = await page.evaluate((sel) => [...document.querySelector(sel).shadowRoot.querySelectorAll('.compare-table tbody tr')].map((tr) => tr.dataset.planner), EL);
  assert.deepEqual(rows, ['straight', 'li-canny']);
  await page.evaluate((sel) => document.querySelector(sel).setAttribute('compare', 'shortest alternating'), EL);
  await page.waitForFunction(() => location.hash.includes('compare=shortest,alternating'), null, { timeout: 10_000 });
  assert.deepEqual(problems, []);
  await page.close();
});

for (const viewport of [{ width: 1280, height: 800 }, { width: 390, height: 844 }]) {
  test(`compare.html at ${viewport.width} px: three figures of four plans, the text's figures are the plans', no console error, no axe violation`, { timeout: 90_000 }, async () => {
    const { page, problems } = await openPage(browser.context, `${browser.baseUrl}examples/compare.html`, { viewport });
    await playgroundsReady(page);
    const figures = await page.evaluate(() =>
      [...document.querySelectorAll('plate-ball-playground')].map((el) => ({
        id: el.id,
        compare: el.getState().compare,
        rows: el.shadowRoot.querySelectorAll('.compare-table tbody tr').length,
      })),
    );
    assert.deepEqual(figures.map((f) => f.id), ['quarter-turn', 'sidestep', 'far-goal']);
    for (const f of figures) {
      assert.deepEqual(f.compare, ['straight', 'li-canny', 'alternating', 'shortest'], f.id);
      assert.equal(f.rows, 4, f.id);
    }
    // Every number the text quotes (data-metric="figure planner metric") is the plan's own.
    const quoted = await page.evaluate(() =>
      [...document.querySelectorAll('[data-metric]')].map((span) => {
        const [id, planner, metric] = span.dataset.metric.split(' ');
        const row = document.getElementById(id).shadowRoot.querySelector(`.compare-table tbody tr[data-planner="${planner}"]`);
        const cells = [...row.cells].map((c) => c.textContent.trim());
        return { what: span.dataset.metric, text: span.textContent.trim(), shown: { length: cells[1], segments: cells[2], stops: cells[3] }[metric] };
      }),
    );
    assert.ok(quoted.length >= 24, `${quoted.length} quoted figures`);
    for (const q of quoted) assert.equal(q.text, q.shown, q.what);

    await page.evaluate(() => {
      for (const el of document.querySelectorAll('plate-ball-playground')) {
        el.pause();
        el.currentTime = el.duration / 2;
      }
    });
    await frames(page);
    const violations = await axeViolations(page);
    assert.deepEqual(violations, [], JSON.stringify(violations, null, 2));
    await page.emulateMedia({ colorScheme: 'dark' });
    await frames(page);
    const dark = await axeViolations(page);
    assert.deepEqual(dark, [], `dark: ${JSON.stringify(dark, null, 2)}`);
    await page.screenshot({ path: path.join(OUT, `compare-notes-${viewport.width}.png`), fullPage: true });
    // In print each figure keeps its table under the still of its view, and no controls.
    await page.emulateMedia({ media: 'print', colorScheme: 'light' });
    const printed = await page.evaluate(() =>
      [...document.querySelectorAll('plate-ball-playground')].map((el) => {
        const shown = (sel) => el.shadowRoot.querySelector(sel).checkVisibility();
        return [shown('.compare-table'), shown('.playback')];
      }),
    );
    assert.deepEqual(printed, [[true, false], [true, false], [true, false]]);
    assert.deepEqual(problems, []);
    await page.close();
  });
}
