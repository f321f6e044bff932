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
