#!/usr/bin/env bash
# Build the WebAssembly module twice from one cargo build:
#   www/pkg/   --target web     for the browser playground (size-optimised)
#   pkg/node/  --target nodejs  for Node (examples/, tests/node/, bench/)
# Tools come from scripts/ensure-tools.sh (serve.sh and test-all.sh run it first).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

# Size budget for what the page downloads (bytes). The ball and body
# planners, the exact-AD Lie analysis and the request reader came to about
# 253 KB / 112 KB gzipped; the canonical seed tables, shipped built so that
# the first plan is as fast as any, add 57 KB / 36 KB
# (src/planner/canonical/seed_table.bin); the shortest, straight and
# Li–Canny planners and the plate metrics about 130 KB / 54 KB more; the
# execution layer (trajectories, the disturbed plant, its filter and
# controllers, and their formats: wasm `trajectory` and `simulate`) about
# 105 KB / 48 KB more (measured 532 KB / 249 KB in all); the shortest
# planner for bodies (integrated arcs with their variational equations,
# curvature tables) about 45 KB / 9 KB more (measured 577 KB / 258 KB in
# all after wasm-opt -Oz); the scene planner (free space, exact path
# checks, the tangent roadmap, corrections and trains of loops) about 94 KB /
# 37 KB more (measured 688 KB / 305 KB in all); bodies in scenes (their
# trains of loops solved on the executed turn) about 13 KB / 4 KB more
# (measured 701 KB / 309 KB in all); the straight planner's pruned search
# and the bodies' far-goal leads about 9 KB / 7 KB more (measured 710 KB /
# 316 KB in all).
MAX_RAW=720000
MAX_GZIP=320000

target_dir="${CARGO_TARGET_DIR:-target}/wasm32-unknown-unknown"

# The page's module is built with Cargo.toml's size-optimised [profile.wasm]
# when there is one; the Node module always with [profile.release], for speed.
web_profile=release
grep -q '^\[profile\.wasm\]' Cargo.toml && web_profile=wasm

echo "build-wasm: cargo build (release, wasm32, with the text API) for Node"
cargo build --release --target wasm32-unknown-unknown --lib --features wasm-text
if [[ $web_profile != release ]]; then
  echo "build-wasm: cargo build (profile $web_profile, wasm32) for the page"
  cargo build --profile "$web_profile" --target wasm32-unknown-unknown --lib
fi

echo "build-wasm: wasm-bindgen --target web -> www/pkg"
rm -rf www/pkg
wasm-bindgen --target web --out-dir www/pkg "$target_dir/$web_profile/plateball.wasm"

# wasm-opt from npm's binaryen (see ensure-tools.sh for why not Debian's).
# -Oz: what the page downloads matters most; -O3 was measured no faster than
# -Oz or than no wasm-opt at all (bench/wasm-bench.mjs, within noise), so the
# Node build is left as wasm-bindgen writes it.
wasm_opt=node_modules/.bin/wasm-opt
if [[ -x $wasm_opt ]]; then
  echo "build-wasm: wasm-opt -Oz ($($wasm_opt --version))"
  "$wasm_opt" -Oz --converge www/pkg/plateball_bg.wasm -o www/pkg/plateball_bg.wasm
else
  echo "build-wasm: $wasm_opt not found (run scripts/ensure-tools.sh); web build left unoptimised"
fi

echo "build-wasm: wasm-bindgen --target nodejs -> pkg/node"
rm -rf pkg/node
wasm-bindgen --target nodejs --out-dir pkg/node "$target_dir/release/plateball.wasm"
# The nodejs target is CommonJS; this marker keeps it CommonJS even under a
# package.json with "type":"module", so `import { plan } from '../pkg/node/plateball.js'`
# works from any ES module.
echo '{ "type": "commonjs" }' >pkg/node/package.json

raw=$(wc -c <www/pkg/plateball_bg.wasm)
gz=$(gzip -9 -c www/pkg/plateball_bg.wasm | wc -c)
echo "build-wasm: www/pkg/plateball_bg.wasm: $raw bytes raw, $gz bytes gzipped (budget $MAX_RAW / $MAX_GZIP)"
# Over budget: a warning for local builds (serve.sh must still serve), a
# failure under WASM_SIZE_STRICT=1, which test-all.sh (and so CI) sets.
if ((raw > MAX_RAW || gz > MAX_GZIP)); then
  echo "build-wasm: OVER the size budget" >&2
  if [[ "${WASM_SIZE_STRICT:-0}" == 1 ]]; then exit 1; fi
fi
