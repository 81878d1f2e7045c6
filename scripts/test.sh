#!/usr/bin/env bash
# Runs every test: native unit, integration and property tests (with the CLI), the same core
# tests compiled to wasm32 and run in Node, and (once the page exists) the real-browser tests.
# Installs whatever is missing first (.ci/setup.sh checks versions, so repeat runs are quick).
set -euo pipefail
cd "$(dirname "$0")/.."
. .ci/setup.sh
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner
export RUST_BACKTRACE=0
step() { local s=$SECONDS; echo "::: $*"; "$@"; echo "::: $1 done in $((SECONDS - s))s"; }
step cargo fmt --check
step cargo clippy --locked --all-targets -- -D warnings
step cargo test --locked
step cargo test --locked --target wasm32-unknown-unknown --tests
