#!/usr/bin/env bash
# DamperLab against NumPy/SciPy on the same matrices: the full analysis (assemble + modes + the
# response of every DOF to the model's loads at the sweep's 1000 frequencies) of the generated
# chains of 1 to 100 bodies, with Rayleigh damping and with dashpots, in one run. Prints the
# README's table: criterion's median for DamperLab, the median of repeats for SciPy, and the
# ratio (SciPy's time over DamperLab's: above 1, DamperLab is faster).
#
# SciPy runs single-threaded (OpenBLAS on one thread, as DamperLab uses one), from a virtual
# environment under the tools directory (installed once from PyPI; repeat runs check the
# versions and skip). Each size is measured on both sides one after the other, so that a load
# from elsewhere on a shared machine weighs on both alike.
# Usage: scripts/bench-vs-scipy.sh [sizes, default "1 3 10 30 100"]
set -euo pipefail
cd "$(dirname "$0")/.."
TOOLS=${DAMPERLAB_TOOLS:-$HOME/.cache/damperlab-tools}
VENV="$TOOLS/bench-venv"
NUMPY_VERSION=2.4.6
SCIPY_VERSION=1.17.1
SIZES=${*:-1 3 10 30 100}
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1

have() { "$VENV/bin/python" -c "import numpy, scipy, sys; sys.exit(not (numpy.__version__ == '$NUMPY_VERSION' and scipy.__version__ == '$SCIPY_VERSION'))" 2>/dev/null; }
if ! have; then
  [ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet "numpy==$NUMPY_VERSION" "scipy==$SCIPY_VERSION"
fi

out=target/bench-vs-scipy
mkdir -p "$out"
cargo build --release --locked --bin damperlab >/dev/null 2>&1 || cargo build --release --locked --bin damperlab
cargo bench --locked --bench analysis --no-run >/dev/null 2>&1 || cargo bench --locked --bench analysis --no-run
rm -f "$out/scipy.jsonl"
for n in $SIZES; do
  for kind in rayleigh dashpots; do
    flag=""; [ "$kind" = dashpots ] && flag=--dashpots
    target/release/damperlab example-chain "$n" $flag >"$out/chain-$n-$kind.json"
    target/release/damperlab matrices --json "$out/chain-$n-$kind.json" >"$out/matrices-$n-$kind.json"
    echo "[bench-vs-scipy] $n bodies, $kind" >&2
    cargo bench --locked --bench analysis -- "^full_analysis_$kind/$n\$" >/dev/null 2>&1
    "$VENV/bin/python" scripts/bench_scipy.py "$out/matrices-$n-$kind.json" >>"$out/scipy.jsonl"
  done
done

"$VENV/bin/python" - "$out/scipy.jsonl" $SIZES <<'PY'
import json, pathlib, platform, sys
scipy = {}
for line in open(sys.argv[1]):
    row = json.loads(line)
    name = pathlib.Path(row["file"]).stem.split("-")  # matrices-N-kind
    scipy[(int(name[1]), name[2])] = row
def ours(n, kind):
    est = pathlib.Path(f"target/criterion/full_analysis_{kind}/{n}/new/estimates.json")
    return json.loads(est.read_text())["median"]["point_estimate"] / 1e6
def ms(x):
    return f"{x:.3g} ms" if x < 1000 else f"{x:.0f} ms"
some = next(iter(scipy.values()))
print(f"NumPy {some['numpy']}, SciPy {some['scipy']} (OpenBLAS, one thread); {platform.processor() or platform.machine()}; medians\n")
print("| bodies | Rayleigh: DamperLab | SciPy `eigh` + modal sweep | ratio | dashpots: DamperLab | SciPy, faster of direct solve and state-space modal | ratio |")
print("|---:|---:|---:|---:|---:|---:|---:|")
for n in map(int, sys.argv[2:]):
    cells = [str(n)]
    for kind in ["rayleigh", "dashpots"]:
        d, s = ours(n, kind), scipy[(n, kind)]
        note = "" if kind == "rayleigh" else (" (direct)" if s["method"] == "direct" else " (state space)")
        cells += [ms(d), ms(s["ms"]) + note, f"{s['ms'] / d:.2f}"]
    print("| " + " | ".join(cells) + " |")
PY
