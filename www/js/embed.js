// embed.html: the page's whole state lives in the URL hash (js/hash.js), so
// a link (or an iframe's src) reproduces a view exactly. This is page code,
// not part of the element: it drives the element through its attributes and
// public API only (getState, setState).

import { hashToState, stateToHash } from './hash.js';

const el = document.querySelector('plate-ball-playground');
const share = document.querySelector('.share');
const shareButton = document.querySelector('#share');
const shareUrl = document.querySelector('#share-url');
const shareStatus = document.querySelector('#share-status');
const overlay = document.querySelector('.overlay-play');

let options = {};

/** Apply the hash to the element. Unreadable entries are reported and skipped. */
function applyHash() {
  const { state, options: opts, problems } = hashToState(location.hash);
  options = opts;
  for (const key of ['controls', 'theme']) {
    if (opts[key]) el.setAttribute(key, opts[key]);
    else el.removeAttribute(key);
  }
  el.toggleAttribute('autoplay', opts.autoplay);
  el.toggleAttribute('locked', opts.locked);
  share.hidden = !opts.share;
  // One change, planned once (the element waits for its planner if needed).
  if (Object.keys(state).length) el.setState(state);
  shareStatus.textContent = problems.length ? `Ignored unreadable ${problems.join(', ')} in the link.` : '';
}

/** The hash describing what the element shows now. */
function currentHash() {
  return stateToHash(el.getState(), {
    controls: el.getAttribute('controls'),
    theme: el.getAttribute('theme'),
    autoplay: el.hasAttribute('autoplay'),
    locked: el.hasAttribute('locked'),
    share: !share.hidden,
  });
}

function writeHash() {
  history.replaceState(null, '', currentHash());
  shareUrl.value = location.href;
}

// Dragging the goal plans on every pointer move; rewriting the URL that often
// would trip the browser's history rate limit, so wait for a pause. A body
// that cannot be steered is adopted with an error event instead of a plan.
let pending = 0;
for (const type of ['plateball-plan', 'plateball-error']) {
  el.addEventListener(type, () => {
    clearTimeout(pending);
    pending = setTimeout(writeHash, 300);
  });
}

shareButton.addEventListener('click', async () => {
  writeHash();
  try {
    await navigator.clipboard.writeText(location.href);
    shareStatus.textContent = 'Link copied.';
  } catch {
    // No clipboard access (e.g. in a sandboxed iframe): let the user copy it.
    shareUrl.select();
    shareStatus.textContent = 'Copy the link above.';
  }
});

// Click to play: a frame that does not autoplay says how to start.
el.addEventListener('plateball-ready', () => {
  if (el.hasAttribute('autoplay') || el.playing || !el.maneuver) return;
  overlay.hidden = false;
});
overlay.addEventListener('click', () => {
  overlay.hidden = true;
  el.play();
  el.shadowRoot?.querySelector('canvas.view')?.focus();
});
el.addEventListener('plateball-play', () => (overlay.hidden = true));

window.addEventListener('hashchange', applyHash);
applyHash();
customElements.whenDefined('plate-ball-playground').then(() => el.ready.then(writeHash, () => {}));
