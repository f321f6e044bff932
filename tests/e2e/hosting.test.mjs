// How the element is hosted: every case either works or shows its reason
// inside the element. A sub-path deploy with one relative script tag; a
// script tag from another origin, with and without CORS headers (the module
// tag shows the tag's fallback content, the classic loader says why); an
// LMS-style sandboxed iframe (origin null); a page opened from file://.

import assert from 'node:assert/strict';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { pathToFileURL } from 'node:url';
import { launchChromium, OUT, WWW } from './helpers.mjs';
import { serveStatic } from './server.mjs';

const FALLBACK = '<p class="fallback">Fallback: this figure needs the plateball module.</p>';
const GOALS = ['[2,0]', '[0,2]', '[-1,1]'];

/** A host page with three instances, loading the element by `script`. */
function hostPage(script) {
  const instances = GOALS.map(
    (p) => `<plate-ball-playground controls="none" goal='{"position":${p},"orientation":[1,0,0,0]}'>${FALLBACK}</plate-ball-playground>`,
  );
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>host</title>${script}</head>
<body><main><h1>Notes</h1>${instances.join('\n')}</main></body></html>`;
}

let browser;
let site; // the course's own site: www/ under /course/plateball/, host pages under /course/
let other; // another origin, serving www/ without CORS headers
let cors; // another origin, serving www/ with Access-Control-Allow-Origin: *
const pages = {};

before(async () => {
  const dir = path.join(OUT, 'hosting');
  const fs = await import('node:fs');
  fs.rmSync(dir, { recursive: true, force: true });
  fs.mkdirSync(dir, { recursive: true });
  other = await serveStatic({ '/plateball/': WWW });
  cors = await serveStatic({ '/plateball/': WWW }, { headers: () => ({ 'Access-Control-Allow-Origin': '*' }) });
  const write = (name, html) => fs.writeFileSync(path.join(dir, name), html);
  write('subpath.html', hostPage('<script type="module" src="plateball/js/plate-ball-playground.js"></script>'));
  write('cross.html', hostPage(`<script type="module" src="${other.url('/plateball/js/plate-ball-playground.js')}"></script>`));
  write('cross-loader.html', hostPage(`<script src="${other.url('/plateball/js/plate-ball-loader.js')}"></script>`));
  write('cors.html', hostPage(`<script type="module" src="${cors.url('/plateball/js/plate-ball-playground.js')}"></script>`));
  write('framed.html', hostPage('<script src="plateball/js/plate-ball-loader.js"></script>'));
  write(
    'lms.html',
    '<!doctype html><html lang="en"><head><meta charset="utf-8"><title>LMS</title></head><body>' +
      '<iframe sandbox="allow-scripts" src="framed.html" width="700" height="900" title="notes"></iframe></body></html>',
  );
  site = await serveStatic({ '/course/plateball/': WWW, '/course/': dir });
  Object.assign(pages, { dir });
  browser = await launchChromium();
});

after(async () => {
  await browser?.close();
  for (const s of [site, other, cors]) await s?.close();
});

/** What each instance shows: started (with a plan) or not, and its visible text. */
async function instances(frame) {
  return frame.evaluate(async () => {
    await new Promise((resolve) => setTimeout(resolve, 300));
    return [...document.querySelectorAll('plate-ball-playground')].map((el) => ({
      started: Boolean(el.shadowRoot),
      planned: Boolean(el.maneuver),
      text: el.shadowRoot ? '' : el.innerText.trim(),
      height: el.getBoundingClientRect().height,
    }));
  });
}

async function open(url) {
  const page = await browser.context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(url);
  return { page, errors };
}

test('sub-path deploy: one relative script tag, three instances planned', { timeout: 60_000 }, async () => {
  const { page, errors } = await open(site.url('/course/subpath.html'));
  const ready = await page.evaluate(async () => {
    await customElements.whenDefined('plate-ball-playground');
    const all = [...document.querySelectorAll('plate-ball-playground')];
    await Promise.all(all.map((el) => el.ready));
    return all.map((el) => el.maneuver.goal.position);
  });
  assert.deepEqual(ready, GOALS.map((g) => JSON.parse(g)));
  const shown = await instances(page);
  assert.ok(shown.every((i) => i.started && i.planned && i.height > 100), JSON.stringify(shown));
  assert.deepEqual(errors, []);
  await page.close();
});

test('another origin with CORS headers: works', { timeout: 60_000 }, async () => {
  const { page, errors } = await open(site.url('/course/cors.html'));
  await page.evaluate(async () => {
    await customElements.whenDefined('plate-ball-playground');
    await Promise.all([...document.querySelectorAll('plate-ball-playground')].map((el) => el.ready));
  });
  const shown = await instances(page);
  assert.ok(shown.every((i) => i.started && i.planned), JSON.stringify(shown));
  assert.deepEqual(errors, []);
  await page.close();
});

test('another origin without CORS headers: the fallback content shows; the loader says why', { timeout: 60_000 }, async () => {
  const { page } = await open(site.url('/course/cross.html'));
  let shown = await instances(page);
  assert.ok(shown.every((i) => !i.started && i.text === 'Fallback: this figure needs the plateball module.'), JSON.stringify(shown));
  await page.close();

  const loader = await open(site.url('/course/cross-loader.html'));
  await loader.page.waitForSelector('.plateball-problem');
  shown = await instances(loader.page);
  for (const i of shown) {
    assert.ok(!i.started);
    assert.match(i.text, /is on another site, which did not allow this page to use it: that site must send the header Access-Control-Allow-Origin/);
  }
  await loader.page.screenshot({ path: path.join(OUT, 'hosting-cross-origin.png') });
  await loader.page.close();
});

test('LMS-style sandboxed iframe (allow-scripts only): the loader says why', { timeout: 60_000 }, async () => {
  const { page } = await open(site.url('/course/lms.html'));
  const frame = page.frames().find((f) => f !== page.mainFrame());
  await frame.waitForSelector('.plateball-problem');
  const shown = await instances(frame);
  for (const i of shown) {
    assert.ok(!i.started);
    assert.match(i.text, /sandboxed frame without allow-same-origin/);
    assert.match(i.text, /Fallback: this figure needs the plateball module\./);
  }
  await page.screenshot({ path: path.join(OUT, 'hosting-sandboxed.png') });
  await page.close();
});

test('file://: the course notes show their fallback text and why', { timeout: 60_000 }, async () => {
  const { page } = await open(pathToFileURL(path.join(WWW, 'examples', 'course-notes.html')).href);
  await page.waitForSelector('.plateball-problem');
  const shown = await instances(page);
  assert.equal(shown.length, 2);
  for (const i of shown) {
    assert.ok(!i.started);
    assert.match(i.text, /opened from a file \(file:\/\/\), and browsers run the playground’s modules only on pages served over http\(s\)/);
    assert.match(i.text, /Interactive figure: /);
  }
  // index.html loads the module directly: its fallback paragraph is what shows.
  const index = await open(pathToFileURL(path.join(WWW, 'index.html')).href);
  const text = await index.page.evaluate(() => document.querySelector('plate-ball-playground .fallback').innerText);
  const visible = await index.page.locator('plate-ball-playground .fallback').isVisible();
  assert.ok(visible, 'the fallback is visible');
  assert.match(text, /served over http\(s\)/);
  await page.screenshot({ path: path.join(OUT, 'hosting-file.png'), fullPage: true });
  await page.close();
  await index.page.close();
});
