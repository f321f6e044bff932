// Sizing, themes, print and stills. The element honours its host's CSS
// size (nothing of it paints outside a 600 × 300 box; a full panel scrolls
// inside it) or its `aspect`; embed.html fits its iframe (Play visible at
// 640 × 480 and 400 × 300); theme="dark" is readable on a black page (axe
// colour contrast) and --plateball-accent reaches in; print emulation shows
// a drawn still of an instance never scrolled into view, without controls;
// toBlob and toDataURL give the view as an image.

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { axeViolations, frames, OUT, openPage, playgroundsReady, useBrowser } from './helpers.mjs';

const browser = useBrowser();

/** Boxes of the host and of every visible element in its shadow root, relative to the host. */
function boxesOf(selector) {
  const host = document.querySelector(selector);
  const h = host.getBoundingClientRect();
  const out = [];
  const visit = (root) => {
    for (const el of root.querySelectorAll('*')) {
      const b = el.getBoundingClientRect();
      if (!b.width || !b.height || getComputedStyle(el).visibility === 'hidden') continue;
      // What a scroll container clips is not painted outside it: skip the children of one.
      let clipped = false;
      for (let a = el.parentElement; a; a = a.parentElement) if (['auto', 'scroll', 'hidden', 'clip'].includes(getComputedStyle(a).overflowY)) clipped = true;
      if (clipped) continue;
      out.push({ name: `${el.tagName.toLowerCase()}.${el.className}`, left: b.left - h.left, top: b.top - h.top, right: b.right - h.left, bottom: b.bottom - h.top });
    }
  };
  visit(host.shadowRoot);
  return { width: h.width, height: h.height, out };
}

test('CSS size 600 × 300: nothing outside the box, the next paragraph uncovered, a full panel scrolls inside', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}pages/sizing.html`);
  await playgroundsReady(page);
  for (const id of ['#boxed', '#boxed-full']) {
    const { width, height, out } = await page.evaluate(boxesOf, id);
    assert.equal(width, 600);
    assert.equal(height, 300);
    const outside = out.filter((b) => b.left < -0.5 || b.top < -0.5 || b.right > width + 0.5 || b.bottom > height + 0.5);
    assert.deepEqual(outside, [], `${id}: parts outside the 600 × 300 box`);
    const view = out.find((b) => b.name.startsWith('canvas.view'));
    assert.ok(view.bottom - view.top >= 100, `${id}: the view keeps a useful height (${view.bottom - view.top})`);
  }
  // The paragraph after the box is where the page puts it, and on top.
  const covered = await page.evaluate(() =>
    ['#after-boxed', '#after-full'].map((sel) => {
      const p = document.querySelector(sel);
      const b = p.getBoundingClientRect();
      return document.elementFromPoint(b.left + 5, b.top + b.height / 2) === p;
    }),
  );
  assert.deepEqual(covered, [true, true], 'the next paragraph is not covered');
  const panel = await page.evaluate(() => {
    // Stacked (600 px is narrow for the panel beside the view), the panel scrolls.
    const c = document.querySelector('#boxed-full').shadowRoot.querySelector('.panel');
    return { scrollHeight: c.scrollHeight, clientHeight: c.clientHeight, overflow: getComputedStyle(c).overflowY };
  });
  assert.ok(panel.scrollHeight > panel.clientHeight && panel.overflow === 'auto', `the panel scrolls: ${JSON.stringify(panel)}`);
  // aspect="16/9": the view is 640 × 360.
  const wide = await page.evaluate(() => {
    const b = document.querySelector('#wide').shadowRoot.querySelector('canvas.view').getBoundingClientRect();
    return [b.width, b.height];
  });
  assert.deepEqual(wide, [640, 360]);
  await page.locator('#boxed').screenshot({ path: path.join(OUT, 'sizing-600x300.png') });
  await page.locator('#boxed-full').screenshot({ path: path.join(OUT, 'sizing-600x300-full.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

for (const [width, height] of [
  [640, 480],
  [400, 300],
]) {
  test(`embed.html in a ${width} × ${height} iframe: the view fits, Play is visible`, { timeout: 60_000 }, async () => {
    const page = await browser.context.newPage();
    const hash = '#goal=2,1,0.707107,0,0,0.707107';
    await page.setContent(
      `<!doctype html><html lang="en"><title>frame</title><body style="margin:0"><iframe src="${browser.baseUrl}embed.html${hash}" width="${width}" height="${height}" style="border:0" title="playground"></iframe></body></html>`,
    );
    const frame = page.frames()[1];
    await frame.waitForFunction(() => document.querySelector('plate-ball-playground')?.maneuver);
    await frame.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
    const fit = await frame.evaluate(() => {
      const el = document.querySelector('plate-ball-playground');
      const play = el.shadowRoot.querySelector('button.play').getBoundingClientRect();
      const view = el.shadowRoot.querySelector('canvas.view').getBoundingClientRect();
      const share = document.querySelector('.share').getBoundingClientRect();
      return { play: [play.top, play.bottom], view: [view.top, view.bottom], share: share.bottom, scroll: document.documentElement.scrollHeight, inner: innerHeight, overlay: !document.querySelector('.overlay-play').hidden };
    });
    assert.ok(fit.play[1] <= height, `Play at ${fit.play} is inside the ${height} px frame`);
    assert.ok(fit.share <= height + 0.5, `the share row is inside the frame (${fit.share})`);
    assert.ok(fit.scroll <= height, `nothing to scroll (${fit.scroll})`);
    assert.ok(fit.view[1] - fit.view[0] >= height / 3, `the view takes the rest (${fit.view})`);
    assert.ok(fit.overlay, 'click to play is offered');
    await page.screenshot({ path: path.join(OUT, `embed-${width}x${height}.png`) });
    // The overlay plays; share=0 hides the share row.
    await frame.click('.overlay-play');
    assert.equal(await frame.evaluate(() => document.querySelector('plate-ball-playground').playing), true);
    await frame.evaluate(() => (location.hash = '#goal=2,1,0.707107,0,0,0.707107&share=0'));
    await frame.waitForFunction(() => document.querySelector('.share').hidden);
    await page.close();
  });
}

test('theme="dark" on a black page: readable (axe colour contrast); --plateball-accent reaches in', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}pages/sizing.html`);
  await playgroundsReady(page);
  await page.evaluate(() => {
    document.body.classList.add('black');
    for (const el of document.querySelectorAll('plate-ball-playground')) el.setAttribute('theme', 'dark');
    for (const el of document.querySelectorAll('plate-ball-playground')) el.currentTime = 1;
  });
  await frames(page);
  const violations = await axeViolations(page);
  assert.deepEqual(violations, [], JSON.stringify(violations, null, 2));
  const colours = await page.evaluate(() => {
    const el = document.querySelector('#boxed-full').shadowRoot;
    const style = (sel, prop) => getComputedStyle(el.querySelector(sel))[prop];
    const accented = document.querySelector('#accented').shadowRoot;
    const accent = getComputedStyle(accented.querySelector('button.play')).backgroundColor;
    const parts = [getComputedStyle(accented.querySelector('.stage')).outlineColor, getComputedStyle(accented.querySelector('.controls')).borderTopColor];
    return { time: style('.time', 'color'), text: style('.pb', 'color'), accent, parts };
  });
  assert.equal(colours.text, 'rgb(233, 236, 239)');
  assert.equal(colours.accent, 'rgb(156, 54, 181)', '--plateball-accent on the host');
  assert.deepEqual(colours.parts, ['rgb(1, 2, 3)', 'rgb(4, 5, 6)'], '::part(view) and ::part(controls)');
  // theme="auto" follows the system's colour scheme.
  await page.evaluate(() => document.querySelector('#wide').setAttribute('theme', 'auto'));
  const scheme = async (colorScheme) => {
    await page.emulateMedia({ colorScheme });
    // The media query's change event comes with the next rendering update.
    await page.waitForFunction((want) => document.querySelector('#wide').shadowRoot.querySelector('.pb').dataset.theme === want, colorScheme, { timeout: 5000 }).catch(() => {});
    return page.evaluate(() => document.querySelector('#wide').shadowRoot.querySelector('.pb').dataset.theme);
  };
  assert.equal(await scheme('dark'), 'dark');
  assert.equal(await scheme('light'), 'light');
  await page.locator('#boxed-full').screenshot({ path: path.join(OUT, 'theme-dark-full.png') });
  await page.locator('#boxed').screenshot({ path: path.join(OUT, 'theme-dark.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('print: every instance drawn (one never scrolled into view too), controls hidden; toBlob and toDataURL', { timeout: 60_000 }, async () => {
  const { page, problems } = await openPage(browser.context, `${browser.baseUrl}pages/sizing.html`);
  await playgroundsReady(page);
  await page.emulateMedia({ media: 'print' });
  await frames(page);
  const printed = await page.evaluate(() => {
    const el = document.querySelector('#far');
    const root = el.shadowRoot;
    const still = document.createElement('canvas');
    const front = root.querySelector('canvas.view');
    const back = root.querySelector('canvas.back');
    still.width = front.width;
    still.height = front.height;
    const ctx = still.getContext('2d');
    ctx.drawImage(back, 0, 0);
    ctx.drawImage(front, 0, 0);
    // Distinct colours in the still: a drawn scene has many, a blank view one.
    const data = ctx.getImageData(0, 0, still.width, still.height).data;
    const colours = new Set();
    for (let i = 0; i < data.length; i += 4 * 97) colours.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
    return {
      colours: colours.size,
      below: el.getBoundingClientRect().top > innerHeight,
      controls: getComputedStyle(root.querySelector('.controls')).display,
      tools: getComputedStyle(root.querySelector('.view-tools')).display,
      pixels: front.width,
      css: front.clientWidth,
    };
  });
  assert.ok(printed.below, 'never scrolled into view');
  assert.ok(printed.colours > 50, `a drawn still (${printed.colours} colours)`);
  assert.equal(printed.controls, 'none');
  assert.equal(printed.tools, 'none');
  assert.equal(printed.pixels, 2 * printed.css, 'drawn at print resolution');
  await page.pdf({ path: path.join(OUT, 'print.pdf') }).catch(() => {}); // headful-only in some builds
  await page.emulateMedia({ media: 'screen' });
  const images = await page.evaluate(async () => {
    const el = document.querySelector('#boxed');
    const blob = await el.toBlob();
    const url = el.toDataURL('image/jpeg', 0.8);
    return { type: blob.type, size: blob.size, url: url.slice(0, 23) };
  });
  assert.equal(images.type, 'image/png');
  assert.ok(images.size > 5000);
  assert.equal(images.url, 'data:image/jpeg;base64,');
  assert.deepEqual(problems, []);
  await page.close();
});
