// Preset goals, each chosen to show one thing about rolling without spin.
// Offsets and turns are relative to the start: the goal position is the start
// position plus `offset` (in radii), its orientation is `turn` applied (in the
// world frame) after the start orientation.

import { fromAxisAngle, IDENTITY, multiply, random as randomRotation } from './quat.js';

const DEG = Math.PI / 180;

export const PRESETS = [
  {
    id: 'spin-in-place',
    label: 'Turn 90° about the vertical, in place',
    // The one motion the ball can never make directly: it needs a loop.
    offset: [0, 0],
    turn: fromAxisAngle([0, 0, 1], 90 * DEG),
  },
  {
    id: 'roll-and-flip',
    label: 'Roll 3 radii and flip upside down',
    // Rolling straight 3 radii turns the ball 3 rad (172°), almost a flip.
    offset: [3, 0],
    turn: fromAxisAngle([0, 1, 0], 180 * DEG),
  },
  {
    id: 'sidestep',
    label: 'Sidestep 2 radii, same orientation',
    // Parallel parking: displaced, but every body point where it was.
    offset: [0, 2],
    turn: IDENTITY,
  },
  {
    id: 'tip-over',
    label: 'Tip over a quarter turn, in place',
    offset: [0, 0],
    turn: fromAxisAngle([1, 0, 0], 90 * DEG),
  },
  {
    id: 'half-turn-home',
    label: 'Half turn about the vertical, in place',
    offset: [0, 0],
    turn: fromAxisAngle([0, 0, 1], 180 * DEG),
  },
  {
    id: 'far-corner',
    label: 'Far corner, tilted 60°',
    offset: [4, -3],
    turn: fromAxisAngle([1, 1, 0], 60 * DEG),
  },
];

/** The goal configuration of a preset, for a given start and ball radius. */
export function presetGoal(preset, start, radius = 1) {
  return {
    position: [start.position[0] + radius * preset.offset[0], start.position[1] + radius * preset.offset[1]],
    orientation: multiply(preset.turn, start.orientation),
  };
}

/** A random goal within 3 radii of the start, in a uniformly random orientation. */
export function randomGoal(start, radius = 1, rand = Math.random) {
  const distance = 3 * radius * Math.sqrt(rand()); // uniform over the disc
  const heading = 2 * Math.PI * rand();
  return {
    position: [start.position[0] + distance * Math.cos(heading), start.position[1] + distance * Math.sin(heading)],
    orientation: randomRotation(rand),
  };
}
