// embed.html: the page's whole state lives in the URL hash, so a link (or an
// iframe's src) reproduces a view exactly. Example:
//
//   embed.html#goal=2,1,0.707107,0,0,0.707107&start=0,0,1,0,0,0&planner=auto
//             &segments=5&controls=minimal&camera=-60,32,12,1,0.5,1&autoplay
//             &shape=spheroid,1,1.6
//
// goal, start: x,y,w,qx,qy,qz (position, then the quaternion [w,x,y,z]);
// camera: yaw°,pitch°,distance,targetX,targetY,targetZ;
// shape: the kind, then its numbers in the order of the element's shape JSON:
//   sphere,r  spheroid,a,c  egg,a,c,e  cylinder,r,h  cone,r,h  profile,r0,r1,…,rN
// (absent: the ball of radius 1). All keys are optional.
// This is page code, not part of the element: it drives the element through
// its attributes and public API only.

const el = document.querySelector('plate-ball-playground');
const shareButton = document.querySelector('#share');
const shareUrl = document.querySelector('#share-url');
const shareStatus = document.querySelector('#share-status');

const DEG = Math.PI / 180;

/** Numbers in the hash: short, but exact enough to reproduce the plan. */
function num(x, digits = 6) {
  return String(Number(x.toFixed(digits)));
}

function numbers(text, count) {
  const values = (text ?? '').split(',').map(Number);
  return values.length === count && values.every(Number.isFinite) ? values : null;
}

function configurationToText(c) {
  return [...c.position, ...c.orientation].map((x) => num(x)).join(',');
}

function configurationFromText(text) {
  const v = numbers(text, 6);
  return v && { position: v.slice(0, 2), orientation: v.slice(2) };
}

/** The numbers of each shape kind, in hash order. */
const SHAPE_FIELDS = {
  sphere: ['radius'],
  spheroid: ['equatorial', 'polar'],
  egg: ['equatorial', 'polar', 'taper'],
  cylinder: ['radius', 'height'],
  cone: ['radius', 'height'],
};

function shapeToText(shape) {
  const values = shape.kind === 'profile' ? shape.radii : SHAPE_FIELDS[shape.kind].map((k) => shape[k]);
  return [shape.kind, ...values.map((x) => num(x))].join(',');
}

function shapeFromText(text) {
  const [kind, ...rest] = (text ?? '').split(',');
  const values = rest.map(Number);
  if (!values.every(Number.isFinite)) return null;
  if (kind === 'profile') return values.length >= 3 ? { kind, radii: values } : null;
  const fields = SHAPE_FIELDS[kind];
  if (!fields || fields.length !== values.length) return null;
  return Object.fromEntries([['kind', kind], ...fields.map((k, i) => [k, values[i]])]);
}

/** Apply the hash to the element. Unreadable entries are reported and skipped. */
function applyHash() {
  const params = new URLSearchParams(location.hash.slice(1));
  const problems = [];
  for (const key of ['start', 'goal']) {
    if (!params.has(key)) continue;
    const c = configurationFromText(params.get(key));
    if (c) el.setAttribute(key, JSON.stringify(c));
    else problems.push(key);
  }
  if (params.has('shape')) {
    const shape = shapeFromText(params.get('shape'));
    if (shape) el.setAttribute('shape', JSON.stringify(shape));
    else problems.push('shape');
  }
  for (const key of ['planner', 'segments', 'controls']) {
    if (params.has(key)) el.setAttribute(key, params.get(key));
  }
  el.toggleAttribute('autoplay', params.has('autoplay'));
  if (params.has('camera')) {
    const v = numbers(params.get('camera'), 6);
    // After the first plan, which frames the maneuver, so the shared camera wins.
    if (v) el.ready.then(() => (el.camera = { yaw: v[0] * DEG, pitch: v[1] * DEG, distance: v[2], target: v.slice(3) }));
    else problems.push('camera');
  }
  shareStatus.textContent = problems.length ? `Ignored unreadable ${problems.join(', ')} in the link.` : '';
}

/** The hash describing what the element shows now. */
function currentHash() {
  const params = new URLSearchParams();
  params.set('goal', configurationToText(el.goal));
  const start = el.maneuver?.start;
  if (start) params.set('start', configurationToText(start));
  const shape = el.shape;
  if (!(shape.kind === 'sphere' && shape.radius === 1)) params.set('shape', shapeToText(shape));
  for (const key of ['planner', 'segments', 'controls']) {
    if (el.hasAttribute(key)) params.set(key, el.getAttribute(key));
  }
  const c = el.camera;
  params.set('camera', [c.yaw / DEG, c.pitch / DEG].map((x) => num(x, 1)).concat([num(c.distance, 2)], c.target.map((x) => num(x, 3))).join(','));
  if (el.hasAttribute('autoplay')) params.set('autoplay', '');
  // URLSearchParams escapes commas; they are safe in a fragment and easier to read.
  return '#' + params.toString().replaceAll('%2C', ',').replace(/=(&|$)/g, '$1');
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

window.addEventListener('hashchange', applyHash);
applyHash();
el.ready.then(writeHash);
