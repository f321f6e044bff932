// The URL hash of embed.html: the element's getState() object and the
// page's options as short, readable text. Example:
//
//   embed.html#goal=2,1,0.707107,0,0,0.707107&start=0,0,1,0,0,0&planner=auto
//             &segments=5&compare=straight,shortest&camera=-60,32,12,1,0.5,1&t=2.5&shape=spheroid,1,1.6
//             &controls=minimal&autoplay&share=0&theme=dark
//
// goal, start: x,y,w,qx,qy,qz (position, then the quaternion [w,x,y,z]);
// camera: yaw°,pitch°,distance (body sizes),targetX,targetY,targetZ;
// shape: the kind, then its numbers in the order of the element's shape JSON:
//   sphere,r  spheroid,a,c  egg,a,c,e  cylinder,r,h  cone,r,h  profile,r0,r1,…,rN
// (absent: the ball of radius 1); compare: planner names joined by commas
// (the compare view); t: the maneuver time shown.
// The scene (scene-edit.js): workspace=box,x0,y0,x1,y1 or disc,cx,cy,r;
// obstacles=disc,x,y,r;poly,x1,y1,x2,y2,… (`;` between obstacles);
// margin=m (absent: the body's default).
// disturbance, controller, seed: the execution panel's settings, once it
// has executed (disturb.js executionToHash has their form).
// Page options: controls (full | minimal | none), autoplay, share=0 (no
// share row), theme (light | dark | auto), locked.
// Numbers are written with 6 significant digits: only links are rounded,
// getState()/setState() in memory are exact. Pure: no DOM.

import { executionFromHash, executionToHash } from './disturb.js';
import { sceneFromHashParams, sceneToHashEntries } from './scene-edit.js';

/** Numbers in the hash: short, but exact enough to reproduce the plan. */
export function num(x, digits = 6) {
  return String(Number(x.toPrecision(digits)));
}

function numbers(text, count) {
  const values = (text ?? '').split(',').map((s) => (s.trim() === '' ? NaN : Number(s)));
  return (count === undefined || values.length === count) && values.every(Number.isFinite) ? values : null;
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

export function shapeToText(shape) {
  const values = shape.kind === 'profile' ? shape.radii : SHAPE_FIELDS[shape.kind].map((k) => shape[k]);
  return [shape.kind, ...values.map((x) => num(x))].join(',');
}

export function shapeFromText(text) {
  const [kind, ...rest] = (text ?? '').split(',');
  const values = rest.map(Number);
  if (!values.every(Number.isFinite)) return null;
  if (kind === 'profile') return values.length >= 3 ? { kind, radii: values } : null;
  const fields = SHAPE_FIELDS[kind];
  if (!fields || fields.length !== values.length) return null;
  return Object.fromEntries([['kind', kind], ...fields.map((k, i) => [k, values[i]])]);
}

const PAGE_OPTIONS = ['controls', 'theme'];

/**
 * The hash for a getState() object and the page's options
 * ({controls, autoplay, share, theme, locked}; absent ones are left out).
 */
export function stateToHash(state, options = {}) {
  const params = [];
  const put = (key, value) => params.push(value === '' ? key : `${key}=${value}`);
  put('goal', configurationToText(state.goal));
  put('start', configurationToText(state.start));
  const shape = state.shape;
  if (shape && !(shape.kind === 'sphere' && shape.radius === 1)) put('shape', shapeToText(shape));
  if (state.planner && state.planner !== 'auto') put('planner', encodeURIComponent(state.planner));
  if (state.segments !== null && state.segments !== undefined) put('segments', num(state.segments));
  if (state.compare?.length) put('compare', state.compare.map(encodeURIComponent).join(','));
  for (const [key, text] of sceneToHashEntries(state)) put(key, text);
  const c = state.camera;
  if (c) put('camera', [c.yaw, c.pitch, c.distance, ...c.target].map((x) => num(x)).join(','));
  if (state.t) put('t', num(state.t));
  for (const [key, text] of executionToHash(state)) put(key, text);
  for (const key of PAGE_OPTIONS) if (options[key]) put(key, encodeURIComponent(options[key]));
  if (options.autoplay) put('autoplay', '');
  if (options.locked) put('locked', '');
  if (options.share === false) put('share', '0');
  return '#' + params.join('&');
}

/**
 * Read a hash: {state (a setState() object), options, problems (keys that
 * could not be read, to report; the rest is used)}.
 */
export function hashToState(hash) {
  const params = new URLSearchParams(String(hash).replace(/^#/, ''));
  const state = {};
  const options = {};
  const problems = [];
  for (const key of ['start', 'goal']) {
    if (!params.has(key)) continue;
    const c = configurationFromText(params.get(key));
    if (c) state[key] = c;
    else problems.push(key);
  }
  if (params.has('shape')) {
    const shape = shapeFromText(params.get('shape'));
    if (shape) state.shape = shape;
    else problems.push('shape');
  }
  if (params.has('planner')) state.planner = params.get('planner') || 'auto';
  if (params.has('segments')) {
    const text = params.get('segments');
    const n = text === '' ? null : Number(text);
    if (n === null || Number.isFinite(n)) state.segments = n;
    else problems.push('segments');
  }
  // The names are the element's to check (setState names a bad one).
  if (params.has('compare')) {
    const names = params.get('compare').split(',').filter(Boolean);
    state.compare = names.length ? names : null;
  }
  sceneFromHashParams(params, state, problems);
  if (params.has('camera')) {
    const v = numbers(params.get('camera'), 6);
    if (v) state.camera = { yaw: v[0], pitch: v[1], distance: v[2], target: v.slice(3) };
    else problems.push('camera');
  }
  if (params.has('t')) {
    const t = numbers(params.get('t'), 1);
    if (t && t[0] >= 0) state.t = t[0];
    else problems.push('t');
  }
  executionFromHash(params, state, problems);
  for (const key of PAGE_OPTIONS) if (params.has(key)) options[key] = params.get(key);
  options.autoplay = params.has('autoplay');
  options.locked = params.has('locked');
  options.share = !['0', 'no', 'off', 'false'].includes(params.get('share') ?? '');
  return { state, options, problems };
}
