// Plan maneuvers from JSON Lines with the Node build of plateball.
//
//   node examples/plan.mjs < requests.jsonl > maneuvers.jsonl
//
// It writes exactly the lines the native CLI `plateball plan` writes (but
// for solve_time_us): stdin goes to the core as bytes, through the same
// record reader (`PlanBatch`), so that blank lines, a pretty-printed
// document, a byte-order mark, invalid UTF-8, over-long lines and every
// malformed request are classified, and worded, as the CLI does. A line
// that fails writes {"error": "...", "line": n, "id": ...} and the rest
// are still planned; the exit status is 1 if any line failed.
//
// Answers are written as the input arrives, so it can serve a pipe.
//
// Build the Node package first: bash scripts/build-wasm.sh (writes pkg/node/).
import { PlanBatch } from '../pkg/node/plateball.js';

const batch = new PlanBatch();
for await (const chunk of process.stdin) {
  const out = batch.push(chunk);
  if (out) process.stdout.write(out);
}
const rest = batch.finish();
if (rest) process.stdout.write(rest);
process.exitCode = batch.failed ? 1 : 0;
