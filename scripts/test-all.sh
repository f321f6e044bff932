#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run execs this). Stops at the first
# failing stage and names it; exits non-zero on any failure.
# KEEP_GOING=1 runs every stage anyway and lists the failed ones at the end
# (for seeing all problems at once while developing).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
# CI has no terminal: keep cargo's output plain and test output uncoloured.
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"

start_all=$SECONDS
timings=()
failed=()

# stage NAME CMD...: run one command under a header; on failure say which stage.
stage() {
  local name=$1 t0=$SECONDS rc=0
  shift
  printf '\n==================== %s ====================\n' "$name"
  "$@" || rc=$?
  timings+=("$(printf '%5ds  %s%s' $((SECONDS - t0)) "$name" "$( ((rc == 0)) || echo '  FAILED')")")
  if ((rc != 0)); then
    printf '\n!!! stage FAILED: %s (exit %d)\n' "$name" "$rc" >&2
    [[ "${KEEP_GOING:-0}" == 1 ]] || exit "$rc"
    failed+=("$name")
  fi
}

stage "tools" bash scripts/ensure-tools.sh --test
stage "cargo fmt" cargo fmt --all -- --check --color never
stage "cargo clippy" cargo clippy --all-targets -- -D warnings
# src/wasm.rs compiles only for wasm32: lint what ships, both builds of it.
stage "cargo clippy (wasm32, page)" cargo clippy --target wasm32-unknown-unknown --lib -- -D warnings
stage "cargo clippy (wasm32, Node)" cargo clippy --target wasm32-unknown-unknown --lib --features wasm-text -- -D warnings
# No module imports one above it; no file over its size (tests/architecture.rs
# runs with the native tests, this names the stage when it fails).
stage "cargo doc" env RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
stage "cargo test (native)" cargo test
# wasm-bindgen-test-runner runs the #[wasm_bindgen_test]s under Node.
stage "cargo test (wasm32, node)" env CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
  cargo test --target wasm32-unknown-unknown
# WASM_SIZE_STRICT: the size budget of the page's wasm is a failure here.
stage "build wasm" env WASM_SIZE_STRICT=1 bash scripts/build-wasm.sh
# bench/ and the CLI comparison in tests/node use the native release binary.
stage "cargo build --release" cargo build --release --bin plateball
# Timeouts turn a hung test (a browser that never answers, say) into a named
# failure instead of a CI run that sits until its 90-minute limit:
# --test-timeout per test, `timeout` around the whole runner.
stage "node tests (pkg/node, examples)" timeout -k 10 600 node --test --test-timeout=120000 tests/node/
stage "browser e2e tests" timeout -k 10 1200 node --test --test-timeout=300000 tests/e2e/

printf '\n==================== summary ====================\n'
printf '%s\n' "${timings[@]}"
if ((${#failed[@]} > 0)); then
  echo "FAILED stages: ${failed[*]} ($((SECONDS - start_all))s)" >&2
  exit 1
fi
echo "all stages passed in $((SECONDS - start_all))s"
