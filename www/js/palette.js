// Colours shared by the 3D view and the timeline, so a segment looks the same
// on the plate, on the ball and in the controls.

// Arcs (g1 segments: the contact point runs along a latitude of the ball) are
// warm, straight lines (g2: along a meridian) are cool. Consecutive segments
// of the same kind alternate in lightness, so they stay apart too.
const ARC = ['#e8590c', '#f08c00'];
const LINE = ['#1971c2', '#4c9be8'];

export function segmentColour(segment, index) {
  const family = segment.kind === 'arc' ? ARC : LINE;
  return family[Math.floor(index / 2) % 2];
}

export const KIND_COLOUR = { arc: ARC[0], line: LINE[0] };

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
