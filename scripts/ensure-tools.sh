#!/usr/bin/env bash
# Install whatever the build (and, with --test, the test suite) needs and is
# missing. Every step checks first, so a rerun on a ready machine takes about a
# second; a fresh CI machine gets everything from crates.io, Debian and npm
# (no prebuilt downloads: no wasm-pack, no `playwright install`).
#
#   bash scripts/ensure-tools.sh          # wasm32 target, wasm-bindgen-cli, npm ci (wasm-opt)
#   bash scripts/ensure-tools.sh --test   # ... plus rustfmt/clippy and chromium
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

want_test=0
[[ "${1:-}" == "--test" ]] && want_test=1

log() { echo "ensure-tools: $*"; }

# apt-get update is slow and needs the network, so run it only once and only
# when a Debian package is actually missing.
apt_updated=0
apt_install() {
  local sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  if [[ $apt_updated -eq 0 ]]; then
    $sudo apt-get update -qq
    apt_updated=1
  fi
  log "apt-get install $*"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "$@" </dev/null
}

# --- Rust: the wasm target (and the lint components for the test suite) ----
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "adding rustup target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi
if [[ $want_test -eq 1 ]]; then
  cargo fmt --version >/dev/null 2>&1 || rustup component add rustfmt
  cargo clippy --version >/dev/null 2>&1 || rustup component add clippy
fi

# --- wasm-bindgen-cli: must be exactly the wasm-bindgen version in Cargo.lock,
# otherwise wasm-bindgen refuses the module ("schema version mismatch").
[[ -f Cargo.lock ]] || cargo generate-lockfile
want_bg=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, "", $3); print $3; exit }' Cargo.lock)
if [[ -z "$want_bg" ]]; then
  echo "ensure-tools: no wasm-bindgen package in Cargo.lock" >&2
  exit 1
fi
have_bg=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [[ "$have_bg" != "$want_bg" ]]; then
  log "installing wasm-bindgen-cli $want_bg (found: ${have_bg:-none}); takes a few minutes"
  # --locked pins the CLI's own dependencies when they still resolve; on this
  # network it sometimes does not, so fall back to a normal resolve.
  # --force replaces an installed CLI of another version.
  cargo install wasm-bindgen-cli --version "=$want_bg" --locked --force ||
    cargo install wasm-bindgen-cli --version "=$want_bg" --force
fi

# --- npm dev dependencies: binaryen (wasm-opt) and playwright-core ---------
# wasm-opt comes from npm's `binaryen`, not Debian's: bookworm's binaryen 108
# rewrites wasm-bindgen's externref table as anyref and the module then fails
# to instantiate (WebAssembly.Table.set TypeError). npm ci installs exactly the
# committed lockfile; it is skipped when node_modules already matches it
# (npm writes node_modules/.package-lock.json after installing).
if [[ ! -f node_modules/.package-lock.json || package-lock.json -nt node_modules/.package-lock.json ]]; then
  log "npm ci"
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund </dev/null
fi

# --- test-only: a browser for the e2e tests ---------------------------------
# Debian's own Chromium; Playwright drives it via executablePath.
if [[ $want_test -eq 1 && ! -x /usr/bin/chromium ]]; then
  apt_install chromium
fi

log "ok (wasm-bindgen $want_bg, $(node_modules/.bin/wasm-opt --version))"
