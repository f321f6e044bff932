// What the playground says in words: the controllability verdict in plain
// language, why a maneuver has more segments than were asked for, the
// core's technical text made readable, and a description of the shown
// state for screen readers. Pure functions of the state: no DOM, no wasm.

import { metricRows } from './plans.js';
import { toAxisAngle } from './quat.js';
import { sceneWords } from './scene-model.js';
import { segmentAt } from './state.js';

const DEG = 180 / Math.PI;

/**
 * The core's explanations are ASCII ("psi", "kappa^2", "K^-1", "g1"): shown
 * with the symbols of the page's mathematics, and long numbers rounded.
 */
export function prettyCoreText(text) {
  return roundNumbers(
    String(text)
      .replace(/\bK\^-1\b/g, 'K⁻¹')
      .replace(/\^2\b/g, '²')
      .replace(/\^3\b/g, '³')
      .replace(/\bpsi\b/g, 'ψ')
      .replace(/\bkappa\b/g, 'κ')
      .replace(/\b([gX])([1-5])\b/g, (_, letter, digit) => letter + '₀₁₂₃₄₅'[digit]),
  );
}

/** Numbers with more than four significant digits, rounded to four (1e-16 and the like to 0). */
export function roundNumbers(text) {
  return String(text).replace(/-?\d+\.\d{4,}(?:e[-+]?\d+)?|-?\d+e[-+]?\d+/gi, (m) => {
    const x = Number(m);
    if (!Number.isFinite(x)) return m;
    if (Math.abs(x) < 1e-9) return '0';
    return String(Number(x.toPrecision(4)));
  });
}

/** A number for people: `digits` decimals, without "-0". */
export function fixed(x, digits = 2) {
  const s = x.toFixed(digits);
  return Number(s) === 0 ? (0).toFixed(digits) : s;
}

/** The body's name in a sentence: "the ball", "this spheroid", … */
export function bodyName(shape) {
  switch (shape?.kind) {
    case undefined:
    case 'sphere':
      return 'the ball';
    case 'profile':
      return 'this body';
    default:
      return `this ${shape.kind}`;
  }
}

/**
 * The controllability verdict in plain words: {headline, tone} with tone
 * 'yes' | 'no' | 'unknown'. Leads the panel; the fields, brackets and
 * proposition numbers are behind "details".
 */
export function verdictWords(state) {
  const name = bodyName(state.shape);
  const lie = state.lie;
  if (!lie) return { headline: state.lieError ? `No analysis: ${state.lieError}` : 'Analysing…', tone: 'unknown' };
  if (lie.controllable) {
    return {
      headline: `Rolling, ${name} can reach any position and orientation: every goal has a plan.`,
      tone: 'yes',
    };
  }
  const dims = lie.growth_vector?.at(-1) ?? 2;
  const set = dims === 2 ? 'a two-dimensional set' : `a ${dims}-dimensional set`;
  return {
    headline: `Rolling, ${name} can only reach ${set} of positions and orientations: most goals cannot be reached, so nothing is planned.`,
    tone: 'no',
  };
}

/**
 * Why a maneuver has more segments than the alternating count asked for
 * (null when none was asked for, or none was added): the ball's planner
 * may roll straight first (a transfer), a body's may roll off a tip or
 * tumble towards a far goal.
 */
export function countNote(state) {
  const m = state.maneuver;
  const asked = state.segments;
  if (!m || !Number.isFinite(asked)) return null;
  const total = m.segments.length;
  const added = total - asked;
  if (added <= 0) return null;
  const transfers = m.segments.filter((s) => s.kind === 'transfer').length;
  const plural = (n, word) => `${n} ${word}${n === 1 ? '' : 's'}`;
  if (transfers === added) {
    return `${total} segments: the ${asked} alternating ones asked for, after ${added === 1 ? 'a straight transfer roll' : `${plural(added, 'straight transfer roll')}`} that brings the goal within reach.`;
  }
  return (
    `${total} segments: the ${asked} alternating ones asked for, and ${plural(added, 'segment')} the planner added ` +
    'to roll the body off a tip (where its chart is singular) or to tumble it towards the goal.'
  );
}

/** "turned 90° about (0, 0, 1)" or "not turned". */
function turnText(q) {
  const { axis, angle } = toAxisAngle(q);
  if (angle < 1e-6) return 'not turned';
  return `turned ${Math.round(angle * DEG)}° about (${axis.map((x) => fixed(x, 2)).join(', ')})`;
}

/** A text description of what the view shows now, for screen readers (on demand). */
export function describeState(state) {
  const name = bodyName(state.shape);
  const Name = name[0].toUpperCase() + name.slice(1);
  const at = (p) => `(${fixed(p[0])}, ${fixed(p[1])})`;
  const parts = [];
  const cur = state.current;
  if (cur) parts.push(`${Name} is at ${at(cur.position)}, ${turnText(cur.orientation)}.`);
  parts.push(`The goal is at ${at(state.goal.position)}, ${turnText(state.goal.orientation)}.`);
  const m = state.maneuver;
  if (m) {
    const seg = segmentAt(state, state.t);
    const kind = m.segments[seg]?.kind ?? '';
    parts.push(
      `${state.playing ? 'Playing' : 'Paused'} at time ${fixed(state.t)} of ${fixed(state.duration)}: ` +
        `segment ${seg + 1} of ${m.segments.length}, ${kind === 'arc' ? 'an arc' : `a ${kind}`}.`,
    );
    if (state.plans.length) {
      const rows = metricRows(state.plans).map(
        (r) => `${r.index}, ${r.label}: path ${r.length}, ${r.segments} segments, ${r.stops} plate stops, ${r.time}`,
      );
      parts.push(`Comparing ${state.plans.length} plans of the same goal, rolling at the same speed (${rows.join('; ')}).`);
    }
    if (state.reference && Number.isFinite(state.reference.maneuver.path_length)) {
      parts.push(`Drawn faintly behind it: the alternating plan, path ${fixed(state.reference.maneuver.path_length)} against ${fixed(m.path_length)}.`);
    }
    if (state.t >= state.duration) parts.push('The maneuver is over: the body is on the goal.');
  } else if (state.unplannable) {
    parts.push(`No maneuver: ${state.unplannable}.`);
  }
  const scene = sceneWords(state);
  if (scene) parts.push(scene);
  if (state.error) parts.push(`The last change was refused: ${state.error}`);
  return parts.join(' ');
}
