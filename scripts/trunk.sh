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
# The released page (--release) compiles its own standard library (cargo's build-std, with the
# rust-src that .ci/setup.sh installs), for size: optimised like the page, with std's
# size-optimised algorithms, and with panics that stop at once instead of formatting a message
# and its source location. 33 KB brotli less page. Panics are defects, never input's fault
# (every input error is a message), and a student never saw a panic's message: Yew's hook
# wrote it to the console, where a released page now shows only the trap ("unreachable"); a
# developer who needs the message runs the debug build, which keeps it.
# build-std is stable cargo's unstable feature: RUSTC_BOOTSTRAP lets this stable toolchain use
# it, for this build only; a debug build (`trunk serve`) uses the shipped standard library.
if [[ " $* " == *" --release "* ]]; then
  export RUSTC_BOOTSTRAP=1
  export CARGO_UNSTABLE_BUILD_STD=std,panic_abort
  export CARGO_UNSTABLE_BUILD_STD_FEATURES=optimize_for_size
  flags+=("-Zunstable-options" "-Cpanic=immediate-abort")
fi
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="${flags[*]:-} ${CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS:-}"
exec trunk "$@"
