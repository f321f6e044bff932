// The course notes page: two independent playgrounds from one script tag.
// Each is played to its end and must land on its own goal.

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { configurationError, nextEvent, OUT, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const browser = useBrowser();

test('both embedded playgrounds reach their goals', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}examples/course-notes.html`);
  await playgroundsReady(page);
  const ids = await page.evaluate(() => [...document.querySelectorAll('plate-ball-playground')].map((el) => el.id));
  assert.equal(ids.length, 2);

  const goals = [];
  for (const id of ids) {
    const sel = `#${id}`;
    const goal = await page.evaluate((s) => document.querySelector(s).goal, sel);
    goals.push(goal);
    // Clicking scrolls the instance into view, which starts its animation loop.
    const end = await nextEvent(page, sel, 'plateball-end');
    await page.locator(`${sel} button.play`).click();
    const shown = await end.detail();
    assert.ok(configurationError(shown, goal) < 1e-6, `${id}: end ${JSON.stringify(shown)} vs goal ${JSON.stringify(goal)}`);
    await page.locator(sel).screenshot({ path: path.join(OUT, `course-notes-${id}.png`) });
  }
  assert.ok(configurationError(goals[0], goals[1]) > 0.5, 'the two instances have different goals');

  await page.screenshot({ path: path.join(OUT, 'course-notes.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});
