#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run execs this). Stops at the first
# failing stage and names it; exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
# CI has no terminal: keep cargo's output plain and test output uncoloured.
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"

start_all=$SECONDS
timings=()

# stage NAME CMD...: run one command under a header; on failure say which stage.
stage() {
  local name=$1 t0=$SECONDS rc=0
  shift
  printf '\n==================== %s ====================\n' "$name"
  "$@" || rc=$?
  if ((rc != 0)); then
    printf '\n!!! stage FAILED: %s (exit %d)\n' "$name" "$rc" >&2
    exit "$rc"
  fi
  timings+=("$(printf '%5ds  %s' $((SECONDS - t0)) "$name")")
}

stage "tools" bash scripts/ensure-tools.sh --test
stage "cargo fmt" cargo fmt --all -- --check --color never
stage "cargo clippy" cargo clippy --all-targets -- -D warnings
stage "cargo doc" env RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
stage "cargo test (native)" cargo test
# wasm-bindgen-test-runner runs the #[wasm_bindgen_test]s under Node.
stage "cargo test (wasm32, node)" env CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
  cargo test --target wasm32-unknown-unknown
# WASM_SIZE_STRICT: the size budget of the page's wasm is a failure here.
stage "build wasm" env WASM_SIZE_STRICT=1 bash scripts/build-wasm.sh
# bench/ and the CLI comparison in tests/node use the native release binary.
stage "cargo build --release" cargo build --release --bin plateball
stage "node tests (pkg/node, examples)" node --test tests/node/
stage "browser e2e tests" node --test tests/e2e/

printf '\n==================== summary ====================\n'
printf '%s\n' "${timings[@]}"
echo "all stages passed in $((SECONDS - start_all))s"
