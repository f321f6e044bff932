// The planners the playground offers, what a body can use, and the compare
// view's logic: the `compare` attribute, the plan requests a wanted state
// needs, and the rows of the metrics table. Pure: no DOM, no wasm.

/** The core's planner names, in the menu's order (docs/wasm-api.md). */
export const PLANNERS = ['auto', 'alternating', 'shortest', 'straight', 'li-canny'];

/** What the menu, the table and the legend call each planner. */
export const PLANNER_LABELS = {
  auto: 'auto',
  alternating: 'alternating',
  shortest: 'shortest',
  straight: 'straight rolls',
  'li-canny': 'Li–Canny',
};

/** What the menu says (short: the menu is narrow in the panel). */
export const PLANNER_OPTIONS = {
  auto: 'auto (the paper’s)',
  alternating: 'alternating',
  shortest: 'shortest, no stops',
  straight: 'straight rolls',
  'li-canny': 'Li–Canny',
};

/** Planners that plan the ball only (the core refuses them with a `shape`, naming `planner`). */
export const BALL_ONLY = ['straight', 'li-canny'];

/** Planners that take a `segments` count (the others choose their own). */
export const SEGMENTED = ['auto', 'alternating'];

/**
 * Planners slow enough that a re-plan while the user drags is made in a
 * worker (the shortest: about 2 ms at the median for the ball, 0.1 s for other bodies).
 */
export const SLOW = ['shortest'];

/**
 * The names a compare list may hold: every planner but auto (which plans
 * with the alternating planner), each naming the plan's maneuver.planner.
 */
export const COMPARE_NAMES = PLANNERS.filter((name) => name !== 'auto');

/** The planners offered in the playground's compare picker, in its order. */
export const COMPARABLE = ['straight', 'li-canny', 'alternating', 'shortest'];

/** Whether `shape` (a shape object, or absent: the unit ball) is the ball. */
export function isBall(shape) {
  return !shape || shape.kind === 'sphere';
}

/** Why `planner` cannot plan for `shape` (null when it can). */
export function plannerRefusal(planner, shape) {
  if (isBall(shape) || !BALL_ONLY.includes(planner)) return null;
  return `${PLANNER_LABELS[planner]} plans the ball only`;
}

/**
 * The planner menu for `shape`: [{name, label, disabled, reason}]; a body
 * other than the ball greys out the planners that plan the ball only.
 */
export function plannerMenu(shape) {
  return PLANNERS.map((name) => {
    const reason = plannerRefusal(name, shape);
    return { name, label: PLANNER_OPTIONS[name] + (reason ? ' — ball only' : ''), disabled: Boolean(reason), reason };
  });
}

/** The note under the menu: why some planners are greyed out (null for the ball). */
export function plannerNote(shape) {
  if (isBall(shape)) return null;
  return 'Straight rolls and Li–Canny plan the ball only: with this body, auto, alternating or shortest.';
}

const quoted = (names) => names.map((n) => `"${n}"`).join(', ');

/**
 * The `compare` attribute (or the `compare` of setState): planner names,
 * space-separated (an array in setState; commas also separate, as in the
 * URL hash). Absent, empty or null: no compare view (null). Unknown,
 * repeated and "auto" names are refused with a message naming `compare`.
 */
export function parseCompare(value) {
  if (value === null || value === undefined) return null;
  let names;
  if (Array.isArray(value)) {
    if (!value.every((n) => typeof n === 'string')) throw new Error('compare: expected planner names (strings)');
    names = value.map((n) => n.trim()).filter(Boolean);
  } else if (typeof value === 'string') {
    names = value.split(/[\s,]+/).filter(Boolean);
  } else {
    throw new Error(`compare: expected planner names separated by spaces, got ${JSON.stringify(value) ?? String(value)}`);
  }
  if (!names.length) return null;
  for (const [i, name] of names.entries()) {
    // auto is not a planner of its own: its plans are the alternating
    // planner's (and say so in detail.planner), so the list names that.
    if (name === 'auto') throw new Error('compare: "auto" plans with "alternating": name "alternating" instead');
    if (!COMPARE_NAMES.includes(name)) {
      throw new Error(`compare: unknown planner ${JSON.stringify(name)}, expected names among ${quoted(COMPARE_NAMES)}`);
    }
    if (names.indexOf(name) !== i) throw new Error(`compare: ${JSON.stringify(name)} is named twice`);
  }
  return names;
}

/** Two compare lists are the same list. */
export function sameCompare(a, b) {
  return (a ?? null) === (b ?? null) || (Array.isArray(a) && Array.isArray(b) && a.length === b.length && a.every((x, i) => x === b[i]));
}

/**
 * A core error about one plan of a compare list, as the element reports
 * it: a refusal of the planner itself names `compare` (the attribute that
 * asked for it); anything else (the goal, the start) is the core's message.
 */
export function compareError(planner, message) {
  const m = /^planner: (.*)$/s.exec(message);
  return m ? `compare: ${m[1]}` : message;
}

/** Metrics of a maneuver as the table shows them (numbers, or null when the document has none). */
export function metricsOf(maneuver) {
  const n = (x) => (Number.isFinite(x) ? x : null);
  return {
    length: n(maneuver.path_length),
    segments: n(maneuver.segment_count) ?? maneuver.segments?.length ?? null,
    stops: n(maneuver.plate_stops),
    time: n(maneuver.execution_time),
  };
}

const shown = (x, digits) => (x === null ? '—' : x.toFixed(digits));

/**
 * The rows of the compare table, in the list's order: {index (1-based, the
 * number on the body and in the legend), planner, label, length, segments,
 * stops, time} as text, and `shortest` on the row(s) with the least path.
 */
export function metricRows(plans) {
  const metrics = plans.map((p) => metricsOf(p.maneuver));
  const least = Math.min(...metrics.map((m) => m.length ?? Infinity));
  return plans.map((p, i) => {
    const m = metrics[i];
    return {
      index: i + 1,
      planner: p.planner,
      label: PLANNER_LABELS[p.planner] ?? p.planner,
      length: shown(m.length, 2),
      segments: m.segments === null ? '—' : String(m.segments),
      stops: m.stops === null ? '—' : String(m.stops),
      time: m.time === null ? '—' : `${m.time.toFixed(1)} s`,
      shortest: m.length !== null && m.length <= least * (1 + 1e-9),
    };
  });
}

/**
 * The limits the execution times assume, in words ("the plate at most 1
 * per s and 1 per s²"), from the first plan that reports them.
 */
export function limitsText(plans) {
  const limits = plans.map((p) => p.maneuver.limits).find((l) => l && Number.isFinite(l.speed) && Number.isFinite(l.acceleration));
  if (!limits) return '';
  return `upper plate at most ${+limits.speed.toPrecision(3)} per s and ${+limits.acceleration.toPrecision(3)} per s², stopping at every corner`;
}

/**
 * The shortest plan against the alternating (auto) plan drawn behind it:
 * "alternating 7.14, 15% longer" (null without a reference).
 */
export function referenceText(maneuver, reference) {
  if (!maneuver || !reference) return null;
  const a = maneuver.path_length;
  const b = reference.maneuver.path_length;
  if (!Number.isFinite(a) || !Number.isFinite(b)) return null;
  const longer = a > 0 ? Math.round(100 * (b / a - 1)) : 0;
  return `alternating ${b.toFixed(2)}, ${longer > 0 ? `${longer}% longer` : 'no longer'}`;
}
