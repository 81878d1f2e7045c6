#!/usr/bin/env bash
# Serves the page at http://127.0.0.1:8080/ with live rebuilds (trunk serve), installing the
# tools first if they are missing. `scripts/trunk.sh build --release` instead writes the static
# site to dist/, which works from any sub-path and offline after the first visit.
set -euo pipefail
cd "$(dirname "$0")/.."
. .ci/setup.sh
exec scripts/trunk.sh serve --offline --locked "$@"
