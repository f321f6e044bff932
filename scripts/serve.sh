#!/usr/bin/env bash
# Build the wasm playground and serve www/ on http://localhost:${PORT:-8000}.
# Tools are installed on first use, so this works on a fresh clone.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/ensure-tools.sh
bash scripts/build-wasm.sh
# exec: Ctrl-C goes straight to the server.
exec node scripts/serve.mjs www
