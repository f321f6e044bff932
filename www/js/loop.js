// One animation loop for every playground on a page, and the page's list of
// instances (for `exclusive` playback and for print).
//
// An instance is woken when something about it changed (its state became
// dirty, it plays, its camera glides); each frame calls the woken
// instances' frame(now), and an instance that answers false sleeps until it
// is woken again. With nothing to do there is no requestAnimationFrame at
// all: a page of paused instances costs nothing.
//
// Load shedding: when the page misses frames (several gaps between frames
// well over the display's interval) while more than one instance draws,
// the instances take turns: with `level` n each one draws every n-th frame
// (its clock, and so its playback and its end, are not affected). The level
// goes back down after a while without missed frames. A machine that keeps
// up never sheds: each instance then draws every frame.
//
// No DOM here: the frame scheduler is passed in, so Node tests drive it.

/** A gap between frames longer than this (ms) is a missed frame (60 Hz: 16.7 ms). */
export const LATE_MS = 24;
/**
 * Missed frames among the last WINDOW frames that raise the level: a
 * single slow frame (another process, a collection) is no reason to shed.
 */
const LATE_COUNT = 5;
const WINDOW = 30;
/** Frames without a missed one after which the level is lowered again. */
const CALM_FRAMES = 90;
const MAX_LEVEL = 3;

/**
 * A loop over `scheduler` = {request(callback) → id, cancel(id)}; in a page,
 * requestAnimationFrame and cancelAnimationFrame.
 */
export function createLoop(scheduler) {
  const instances = new Set(); // every registered instance
  const awake = new Set();
  let pending = 0;
  let last = null; // the previous frame's time
  let late = []; // times of the recent missed frames
  let calm = 0; // frames since the last missed one
  let level = 1;
  let turn = 0;

  function schedule() {
    if (!pending && awake.size) pending = scheduler.request(tick);
  }

  function shed(now) {
    const gap = last === null ? 0 : now - last;
    last = now;
    if (gap > LATE_MS && gap < 1000) {
      late.push(now);
      calm = 0;
    } else {
      calm++;
    }
    late = late.filter((t) => now - t < WINDOW * 16.7);
    if (late.length >= LATE_COUNT && level < MAX_LEVEL) {
      level++;
      late = [];
    } else if (calm >= CALM_FRAMES && level > 1) {
      level--;
      calm = 0;
    }
  }

  function tick(now) {
    pending = 0;
    shed(now);
    turn++;
    // A frame may wake others (exclusive pauses them): iterate over a copy.
    const list = [...awake];
    list.forEach((instance, i) => {
      let again = false;
      try {
        // With one instance there is nothing to share.
        again = instance.frame(now, list.length < 2 || (i + turn) % level === 0);
      } finally {
        if (!again) awake.delete(instance);
      }
    });
    if (!awake.size) last = null; // a pause is no missed frame
    schedule();
  }

  return {
    /** Add an instance ({frame(now) → wants another frame}); returns its handle. */
    register(instance) {
      instances.add(instance);
      return {
        wake() {
          if (!instances.has(instance)) return;
          awake.add(instance);
          schedule();
        },
        unregister() {
          instances.delete(instance);
          awake.delete(instance);
          if (!awake.size && pending) {
            scheduler.cancel(pending);
            pending = 0;
          }
        },
      };
    },
    /** Every registered instance, in registration order. */
    instances() {
      return [...instances];
    },
    /** How many frames each instance waits between drawings (1: it draws every frame). */
    get level() {
      return level;
    },
    /** Whether a frame is scheduled (for tests: an idle page has none). */
    get scheduled() {
      return pending !== 0;
    },
    /** Run one frame now (when frames stopped: a hidden tab shown again). */
    runNow(now) {
      if (pending) scheduler.cancel(pending);
      pending = 0;
      tick(now);
    },
  };
}
