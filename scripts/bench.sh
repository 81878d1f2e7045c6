#!/usr/bin/env bash
# Runs the criterion benchmarks and prints the median of each (this machine is shared and
# noisy: medians, not means). Usage: scripts/bench.sh [criterion filter], e.g. designer
set -euo pipefail
cd "$(dirname "$0")/.."
cargo bench --locked --bench analysis --bench designer -- "$@" >/dev/null
python3 - <<'PY'
import json, pathlib
root = pathlib.Path("target/criterion")
rows = []
for est in sorted(root.glob("*/*/new/estimates.json")):
    group, bench = est.parts[-4], est.parts[-3]
    median_ns = json.loads(est.read_text())["median"]["point_estimate"]
    rows.append((group, bench, median_ns))
def key(r):
    return (r[0], int(r[1]) if r[1].isdigit() else r[1])
for group, bench, ns in sorted(rows, key=key):
    print(f"{group:24} {bench:18} median {ns / 1e6:9.3f} ms")
PY
