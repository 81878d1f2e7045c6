#!/usr/bin/env bash
# Builds the page for release and prints the size of every file of dist/: raw, gzip -9 and
# brotli -q 11 (what a static host serves), and the totals. Budget: the whole page ≤ 300 KB brotli.
set -euo pipefail
cd "$(dirname "$0")/.."
. .ci/setup.sh
scripts/trunk.sh build --release --offline --locked >/dev/null 2>&1 || scripts/trunk.sh build --release --offline --locked
printf "%-34s %10s %10s %10s\n" file raw gzip brotli
total_raw=0; total_gz=0; total_br=0; wasm_br=0
for f in $(cd dist && ls); do
  raw=$(stat -c %s "dist/$f"); gz=$(gzip -9c "dist/$f" | wc -c); br=$(brotli -cq 11 "dist/$f" | wc -c)
  case "$f" in *.wasm) wasm_br=$((wasm_br + br)) ;; esac
  total_raw=$((total_raw + raw)); total_gz=$((total_gz + gz)); total_br=$((total_br + br))
  printf "%-34s %10d %10d %10d\n" "$f" "$raw" "$gz" "$br"
done
printf "%-34s %10d %10d %10d\n" "total" "$total_raw" "$total_gz" "$total_br"
awk -v b="$total_br" 'BEGIN { printf "whole page: %.1f KB brotli (budget 300 KB)\n", b / 1000 }'
# Where the wasm's bytes go, part by part (needs python3 and binutils' c++filt, which the
# Rust toolchain's linker brings).
wasm=target/wasm32-unknown-unknown/wasm-release/app.wasm
if command -v python3 >/dev/null && command -v c++filt >/dev/null && [ -f "$wasm" ]; then
  echo
  python3 scripts/size_parts.py "$wasm" "$wasm_br" "$((total_br - wasm_br))"
fi
