// Accessibility: axe-core (pinned in package-lock.json; its default rule
// set, best-practice rules included) finds no violation on the four pages:
// index.html, embed.html, the course notes and a host page with three
// instances. Also: instances have names of their own, the controllability
// panel announces its verdict only (not every frame), the view can be
// described in words on demand, and small controls are touch targets.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { axeVersion, axeViolations, frames, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const browser = useBrowser();

const PAGES = [
  ['index.html', {}],
  ['embed.html', {}],
  ['embed.html#controls=full', {}],
  ['examples/course-notes.html', {}],
  ['pages/three.html', {}],
  ['index.html', { viewport: { width: 360, height: 760 } }],
];

for (const [url, options] of PAGES) {
  const label = options.viewport ? `${url} at ${options.viewport.width} px` : url;
  test(`axe-core: no violations on ${label}`, { timeout: 60_000 }, async () => {
    const { page, problems } = await openPage(browser.context, browser.baseUrl + url, options);
    await playgroundsReady(page);
    // Paused mid-maneuver, with the full panel's details open: everything shown is checked.
    await page.evaluate(() => {
      for (const el of document.querySelectorAll('plate-ball-playground')) {
        el.pause();
        el.currentTime = el.duration / 2;
        for (const d of el.shadowRoot.querySelectorAll('details')) d.open = true;
      }
    });
    await frames(page);
    const violations = await axeViolations(page);
    assert.match(await axeVersion(page), /^4\./);
    assert.deepEqual(violations, [], JSON.stringify(violations, null, 2));
    // The key open too.
    await page.evaluate(() => {
      for (const el of document.querySelectorAll('plate-ball-playground')) el.shadowRoot.querySelector('.key-toggle')?.click();
    });
    await frames(page);
    const withKey = await axeViolations(page);
    assert.deepEqual(withKey, [], JSON.stringify(withKey, null, 2));
    assert.deepEqual(problems, []);
    await page.close();
  });
}

test('instances have names of their own; the verdict alone is announced; D describes the view', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}pages/three.html`);
  await playgroundsReady(page);
  const names = await page.evaluate(() =>
    [...document.querySelectorAll('plate-ball-playground')].map((el) => el.shadowRoot.querySelector('.pb').getAttribute('aria-label')),
  );
  assert.equal(new Set(names).size, 3, `names: ${names}`);

  // index.html: 2 s of playback with the full panel: the live region says nothing.
  const { page: index } = await openPage(browser.context, `${browser.baseUrl}index.html`);
  await playgroundsReady(index);
  const announced = await index.evaluate(async () => {
    const el = document.querySelector('plate-ball-playground');
    const root = el.shadowRoot;
    const live = [...root.querySelectorAll('[aria-live]')];
    const said = [];
    const observer = new MutationObserver(() => said.push(live.map((n) => n.textContent).join('|')));
    for (const n of live) observer.observe(n, { childList: true, characterData: true, subtree: true });
    el.seek(0);
    el.play();
    await new Promise((resolve) => setTimeout(resolve, 2000));
    observer.disconnect();
    return { regions: live.length, said };
  });
  assert.equal(announced.regions, 1, 'one live region: the announcer');
  assert.deepEqual(announced.said, [], 'nothing announced while playing');

  // A new body changes the verdict: announced once.
  const verdicts = await index.evaluate(async () => {
    const el = document.querySelector('plate-ball-playground');
    el.pause();
    const live = el.shadowRoot.querySelector('.announce');
    el.shape = { kind: 'cylinder', radius: 1, height: 2 };
    await new Promise((resolve) => setTimeout(resolve, 300));
    return live.textContent;
  });
  assert.match(verdicts, /can only reach a two-dimensional set/);

  // D on the focused view: a description in words.
  await index.evaluate(() => (document.querySelector('plate-ball-playground').shape = { kind: 'sphere', radius: 1 }));
  await index.locator('plate-ball-playground canvas.view').focus();
  await index.keyboard.press('d');
  await index.waitForFunction(() => /The goal is at/.test(document.querySelector('plate-ball-playground').shadowRoot.querySelector('.announce').textContent));
  const text = await index.evaluate(() => document.querySelector('plate-ball-playground').describe());
  assert.match(text, /^The ball is at \(-?\d+\.\d\d, -?\d+\.\d\d\), .*The goal is at \(2\.50, 1\.50\), turned 90° about \(0\.00, 0\.00, 1\.00\)\./);

  // Touch targets: every control of the panel is at least 24 px tall and wide.
  const small = await index.evaluate(() => {
    const root = document.querySelector('plate-ball-playground').shadowRoot;
    for (const d of root.querySelectorAll('details')) d.open = true;
    return [...root.querySelectorAll('button, select, input, summary')]
      .filter((e) => e.getClientRects().length)
      .map((e) => [e.className || e.tagName, e.getBoundingClientRect()])
      .filter(([, b]) => b.width > 1 && (b.height < 24 || b.width < 24))
      .map(([c, b]) => `${c} ${b.width.toFixed(0)}×${b.height.toFixed(0)}`);
  });
  assert.deepEqual(small, []);
  assert.deepEqual(problems, []);
  await page.close();
  await index.close();
});
