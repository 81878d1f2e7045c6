#!/usr/bin/env bash
# Builds the page and the CLI for release and prints the page's figures: sizes (raw, gzip,
# brotli), time to the first chart, and recompute and redraw times after an edit.
set -euo pipefail
cd "$(dirname "$0")/.."
. .ci/setup.sh
scripts/measure-size.sh
cargo build --release --locked --bin damperlab >/dev/null 2>&1
NODE_PATH="$DAMPERLAB_TOOLS/npm/node_modules" DAMPERLAB_CLI="$PWD/target/release/damperlab" node e2e/measure.mjs
