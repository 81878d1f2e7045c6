#!/usr/bin/env bash
# Runs the app. For now: the command-line analyser on the demo model (the page comes next).
set -euo pipefail
cd "$(dirname "$0")/.."
. .ci/setup.sh
cargo run --release --locked --bin damperlab -- modes models/paper-block-damper.json
