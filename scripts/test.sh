#!/usr/bin/env bash
# Runs every test: formatting and lints, the native unit, integration and property tests
# (with the CLI), the same core tests compiled to wasm32 and run in Node, and the
# real-browser tests of the built page in Debian's Chromium.
# Installs whatever is missing first (.ci/setup.sh checks versions, so repeat runs are quick).
set -euo pipefail
cd "$(dirname "$0")/.."
. .ci/setup.sh
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner
export RUST_BACKTRACE=0
# The exported NumPy script is run by the venv's Python (tests/exports.rs); Octave, if
# installed, runs the .m script too (DAMPERLAB_OCTAVE, else `octave`).
export DAMPERLAB_PYTHON="${DAMPERLAB_PYTHON:-$DAMPERLAB_TOOLS/python/bin/python}"
step() { local s=$SECONDS; echo "::: $*"; "$@"; echo "::: done in $((SECONDS - s))s: $*"; }
step cargo fmt --check
step cargo clippy --locked --all-targets -- -D warnings
step cargo clippy --locked --target wasm32-unknown-unknown --lib --bins -- -D warnings
step cargo test --locked
step cargo test --locked --target wasm32-unknown-unknown --tests
step cargo build --locked --bin damperlab
step trunk build --release --offline --locked
export NODE_PATH="$DAMPERLAB_TOOLS/npm/node_modules"
export DAMPERLAB_CLI="$PWD/target/debug/damperlab"
export SHOTS="${SHOTS:-$PWD/e2e/screenshots}"
step node --test --test-concurrency=1 e2e/
echo "screenshots for review: $SHOTS"
