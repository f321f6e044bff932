// Plan maneuvers from JSON Lines with the Node build of plateball.
//
//   node examples/plan.mjs < requests.jsonl > maneuvers.jsonl
//
// It behaves like the native CLI `plateball plan`:
//   - one plan request per input line, one maneuver JSON line out per request;
//   - blank lines are skipped and write nothing;
//   - a single pretty-printed JSON object spanning several lines, as the whole
//     input, is one request;
//   - a line that fails (bad JSON, bad request, no plan) writes
//     {"error": "...", "line": n, "id": ...} instead (n counts from 1; id is
//     copied when the line parsed as an object with an "id", else null), and
//     the remaining lines are still planned;
//   - the exit status is 1 if any line failed, else 0.
//
// Build the Node package first: bash scripts/build-wasm.sh (writes pkg/node/).
// pkg/node is CommonJS (wasm-bindgen --target nodejs); Node lets an ES module
// import its named exports directly. It needs no init(): the wasm is loaded
// synchronously on import.
import { plan } from '../pkg/node/plateball.js';

/** Split the input into [lineNumber, text] records, following the rules above. */
function records(input) {
  if (input.trim() === '') return [];
  // The whole input is one JSON value (e.g. a pretty-printed request): one
  // record, reported as line 1. Several one-line requests never parse as one
  // value, so this is unambiguous.
  try {
    JSON.parse(input);
    return [[1, input]];
  } catch {
    // Not a single value: one record per non-blank line.
  }
  return input
    .split('\n')
    .map((text, i) => [i + 1, text.replace(/\r$/, '')])
    .filter(([, text]) => text.trim() !== '');
}

/** Plan one request given as JSON text; returns the output object. */
function planOne(text, line) {
  let request;
  try {
    request = JSON.parse(text);
  } catch (e) {
    return { error: `invalid JSON: ${e.message}`, line, id: null };
  }
  // Copy the id into error records so callers can match them up
  // (null when there is none, as the CLI writes it).
  const isObject = request !== null && typeof request === 'object' && !Array.isArray(request);
  const id = isObject && request.id !== undefined ? request.id : null;
  try {
    // plan() takes the parsed object and returns a plain JS object; on bad
    // input it throws an Error whose message is the planner's.
    return plan(request);
  } catch (e) {
    return { error: e instanceof Error ? e.message : String(e), line, id };
  }
}

// Read all of stdin (needed to recognise a pretty-printed single request).
let input = '';
process.stdin.setEncoding('utf8');
for await (const chunk of process.stdin) input += chunk;

let failed = 0;
const out = [];
for (const [line, text] of records(input)) {
  const result = planOne(text, line);
  if ('error' in result) failed++;
  out.push(JSON.stringify(result));
}
if (out.length > 0) process.stdout.write(out.join('\n') + '\n');
process.exitCode = failed > 0 ? 1 : 0;
