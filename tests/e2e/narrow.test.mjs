// The playground at a phone's width (360 CSS px): nothing may stick out
// sideways, neither on the page nor inside the element's shadow root.

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { frames, OUT, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const browser = useBrowser();

/** Elements (page and shadow roots) whose right edge is beyond the viewport. */
function overflowing() {
  const width = document.documentElement.clientWidth;
  const out = [];
  const visit = (root) => {
    for (const el of root.querySelectorAll('*')) {
      const box = el.getBoundingClientRect();
      if (box.width > 0 && (box.right > width + 0.5 || box.left < -0.5)) {
        out.push(`${el.tagName.toLowerCase()}.${el.className} [${box.left.toFixed(0)}, ${box.right.toFixed(0)}]`);
      }
      if (el.shadowRoot) visit(el.shadowRoot);
    }
  };
  visit(document);
  return { width, scrollWidth: document.documentElement.scrollWidth, out };
}

for (const page of ['index.html', 'examples/course-notes.html', 'embed.html#controls=full']) {
  test(`${page} fits 360 px`, { timeout: 60_000 }, async () => {
    const { page: p, problems } = await openPage(browser.context, browser.baseUrl + page, {
      viewport: { width: 360, height: 760 },
    });
    await playgroundsReady(p);
    const result = await p.evaluate(overflowing);
    assert.equal(result.width, 360);
    assert.ok(result.scrollWidth <= 360, `page scrolls sideways: scrollWidth ${result.scrollWidth}`);
    assert.deepEqual(result.out, [], 'elements beyond the right edge');
    // Instances draw only while on screen: show each once before the full-page shot.
    for (const el of await p.locator('plate-ball-playground').all()) {
      await el.scrollIntoViewIfNeeded();
      await frames(p);
    }
    const name = page.replace(/[^a-z]+/gi, '-').replace(/-html.*$/, '');
    await p.screenshot({ path: path.join(OUT, `narrow-${name}.png`), fullPage: true });
    assert.deepEqual(problems, []);
    await p.close();
  });
}
