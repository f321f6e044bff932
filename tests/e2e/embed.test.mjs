// embed.html keeps its whole state in the URL hash: a link reproduces the
// goal, and changes (a new goal) are written back to the hash.

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { configurationError, OUT, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const browser = useBrowser();

test('the hash sets the state and the share button writes it back', { timeout: 60_000 }, async () => {
  const hash = '#goal=1.5,-1,0,1,0,0&planner=alternating&segments=7&controls=full&camera=30,45,14,0.5,-0.5,1';
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}embed.html${hash}`);
  await playgroundsReady(page);
  const state = await page.evaluate(() => {
    const el = document.querySelector('plate-ball-playground');
    return { goal: el.goal, segments: el.maneuver.segments.length, planner: el.maneuver.planner, camera: el.camera };
  });
  assert.ok(configurationError(state.goal, { position: [1.5, -1], orientation: [0, 1, 0, 0] }) < 1e-12);
  // 7 alternating segments, possibly after a straight transfer segment.
  assert.ok([7, 8].includes(state.segments), `${state.segments} segments`);
  assert.ok(Math.abs(state.camera.distance - 14) < 1e-9, 'camera from the hash');

  // A new goal, then "Share link": the hash now describes it.
  const goal = { position: [-2, 0.5], orientation: [Math.SQRT1_2, 0, 0, -Math.SQRT1_2] };
  await page.evaluate((g) => (document.querySelector('plate-ball-playground').goal = g), goal);
  await page.click('#share');
  const [url, shown] = await page.evaluate(() => [location.href, document.querySelector('#share-url').value]);
  assert.equal(shown, url, 'the link field shows the URL');
  assert.match(url, /goal=-2,0\.5,0\.707107,0,0,-0\.707107/);

  // Opening the shared link elsewhere shows the same goal.
  const { page: other, problems: otherProblems } = await openPage(browser.context, url);
  await playgroundsReady(other);
  const shared = await other.evaluate(() => document.querySelector('plate-ball-playground').goal);
  assert.ok(configurationError(shared, goal) < 1e-6, `shared ${JSON.stringify(shared)}`);
  await other.screenshot({ path: path.join(OUT, 'embed.png'), fullPage: true });

  assert.deepEqual(problems, []);
  assert.deepEqual(otherProblems, []);
  await page.close();
  await other.close();
});
