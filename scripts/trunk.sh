#!/usr/bin/env bash
# Runs Trunk (arguments passed on) with the page's compiler flags: the crates' source paths
# that panic locations carry are written relative to the registry ("crates/plotters-0.3.7/
# src/…"), so the page neither ships the build machine's home directory nor pays for its
# bytes. Scoped to the wasm32 target, so native builds keep their cache. Every Trunk build of
# the project goes through here (scripts/test.sh, measure-size.sh, serve.sh).
set -euo pipefail
cargo_home="${CARGO_HOME:-$HOME/.cargo}"
flags=()
for dir in "$cargo_home"/registry/src/*/; do
  [ -d "$dir" ] && flags+=("--remap-path-prefix=${dir%/}=crates")
done
[ -d "$cargo_home/git/checkouts" ] && flags+=("--remap-path-prefix=$cargo_home/git/checkouts=git")
# WebAssembly SIMD (every browser since 2023: Chrome 91, Firefox 89, Safari 16.4): the page
# moves its 16-byte values (complex numbers) in one instruction, 3.5 KB brotli less page.
flags+=("-Ctarget-feature=+simd128")
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="${flags[*]:-} ${CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS:-}"
exec trunk "$@"
