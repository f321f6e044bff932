// Colours shared by the 3D view and the timeline, so a segment looks the same
// on the plate, on the ball and in the controls.

// Arcs (g1 segments: the contact point runs along a latitude of the ball) are
// warm, straight lines (g2: along a meridian) are cool, and the straight
// transfer roll that may bring a far goal within reach first is violet.
// Consecutive segments of one kind alternate in lightness, to stay apart.
const FAMILIES = {
  arc: ['#e8590c', '#f08c00'],
  line: ['#1971c2', '#4c9be8'],
  transfer: ['#7048e8', '#9775fa'],
};

export function segmentColour(segment, index) {
  const family = FAMILIES[segment.kind] ?? FAMILIES.line;
  return family[Math.floor(index / 2) % 2];
}

/** The legend colour of a segment kind. */
export function kindColour(kind) {
  return (FAMILIES[kind] ?? FAMILIES.line)[0];
}

// The compare view: each planner in a colour and a dash of its own, the
// same on the plate, on the body's ring, in the legend, the table and the
// timeline. Colours of the Okabe–Ito set (told apart with every common
// colour-vision deficiency), dashes that differ in print and in grey.
const PLAN_STYLES = {
  shortest: { light: '#009e73', dark: '#3fd0a4', dash: [] }, // solid
  alternating: { light: '#d55e00', dark: '#ff8c42', dash: [12, 5] }, // long dashes
  straight: { light: '#0072b2', dark: '#56b4e9', dash: [5, 4] }, // short dashes
  'li-canny': { light: '#cc79a7', dark: '#e7a3cb', dash: [1, 5] }, // dots (round caps)
};

/** The compare view's style of `planner`: {light, dark, dash}. */
export function planStyle(planner) {
  return PLAN_STYLES[planner] ?? PLAN_STYLES.alternating;
}

/** The colour of `planner`'s plan in `theme` ('light' | 'dark'). */
export function planColour(planner, theme = 'light') {
  const style = planStyle(planner);
  return theme === 'dark' ? style.dark : style.light;
}

// The ball's eight octants (by the signs of the body coordinates) each get
// their own colour: no rotation maps the painting onto itself, so every
// orientation looks different. Index = (x>0) + 2·(y>0) + 4·(z>0).
export const OCTANT_COLOURS = [
  '#f4f1ea', // -x -y -z
  '#5bc0be', // +x -y -z
  '#7f6bc4', // -x +y -z
  '#4f9dde', // +x +y -z
  '#f5d547', // -x -y +z
  '#8cc084', // +x -y +z
  '#f2a541', // -x +y +z
  '#e8554e', // +x +y +z
];

/**
 * The colours of the 3D view per theme ('light' | 'dark'). The panel's
 * colours are CSS (playground.css); these are the canvas's, which CSS
 * does not reach.
 */
export const SCENE_THEMES = {
  light: {
    sky: ['#fbfcfd', '#e4e9ef'],
    plate: '#f3f1ec',
    grid: 'rgba(90,100,120,0.16)',
    axes: 'rgba(90,100,120,0.38)',
    start: '#495057',
    goal: '#c2255c',
    text: '#343a40',
    shadow: '20,30,50',
    casing: 'rgba(255,255,255,0.85)',
    knotFill: '#fff',
    knotStroke: '#495057',
    ghostOutline: 'rgba(60,60,80,0.75)',
    frame: 'rgba(40,44,52,0.55)',
    upperSide: 'rgba(70,120,180,0.30)',
    upperEdge: 'rgba(50,90,140,0.65)',
    upperGrid: 'rgba(60,100,150,0.12)',
    marker: 'rgba(28,95,168,0.75)',
    markerRing: 'rgba(255,255,255,0.9)',
    reference: 'rgba(52,58,64,0.6)',
    tagText: '#fff',
  },
  dark: {
    sky: ['#1c2127', '#0f1215'],
    plate: '#262b31',
    grid: 'rgba(200,210,225,0.12)',
    axes: 'rgba(200,210,225,0.32)',
    start: '#ced4da',
    goal: '#f783ac',
    text: '#e9ecef',
    shadow: '0,0,0',
    casing: 'rgba(16,18,22,0.85)',
    knotFill: '#212529',
    knotStroke: '#dee2e6',
    ghostOutline: 'rgba(225,228,240,0.8)',
    frame: 'rgba(235,238,245,0.6)',
    upperSide: 'rgba(120,170,230,0.28)',
    upperEdge: 'rgba(150,190,240,0.7)',
    upperGrid: 'rgba(150,190,240,0.12)',
    marker: 'rgba(116,192,252,0.85)',
    markerRing: 'rgba(16,18,22,0.9)',
    reference: 'rgba(233,236,239,0.55)',
    tagText: '#111',
  },
};
