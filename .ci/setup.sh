#!/usr/bin/env bash
# Installs, once, every tool the build and the tests need, and puts them on PATH.
# Idempotent: each tool is skipped after a version check, so a repeat run takes seconds.
# Source it (`. .ci/setup.sh`) to get the PATH; run it to just install.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TOOLS=${TOOLS:-$HOME/.cache/damperlab-tools}    # cargo-installed binaries and npm tools
WB_VERSION=0.2.130                                 # must equal wasm-bindgen in Cargo.lock
TRUNK_VERSION=0.21.14                              # 0.22.x needs a newer rustc than 1.95
BINARYEN_VERSION=132.0.0                           # npm wasm-opt; Debian's 108 cannot read our wasm
PLAYWRIGHT_VERSION=1.66.0                          # playwright-core downloads no browser
JSQR_VERSION=1.4.0                                 # reads the page's QR code back in the browser tests
AXE_VERSION=4.14.1                                 # the accessibility audit in the browser tests
TERSER_VERSION=5.51.4                              # minifies the wasm-bindgen glue (www/sw-manifest.mjs)
NUMPY_VERSION=2.4.6                                # PyPI, in a venv: runs the exported NumPy script
export PATH="$TOOLS/bin:$TOOLS/npm/node_modules/.bin:$HOME/.cargo/bin:$PATH"
t() { local s=$SECONDS; "$@"; echo "[setup] $* : $((SECONDS - s))s" >&2; }
ver() { "$@" 2>/dev/null | head -1 || true; }

if [ -f Cargo.lock ] && ! grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | grep -q "\"$WB_VERSION\""; then
  echo "[setup] Cargo.lock's wasm-bindgen differs from $WB_VERSION: pin both together" >&2
  exit 1
fi

apt_pkgs=(chromium brotli)
missing=()
for p in "${apt_pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  t $SUDO apt-get update -qq
  t $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
rustup target list --installed | grep -qx wasm32-unknown-unknown || t rustup target add wasm32-unknown-unknown
# The standard library's source: the released page compiles its own std, small and without
# panic messages (scripts/trunk.sh). Its crates are fetched here so that builds run offline.
rustup component list --installed | grep -qx rust-src || t rustup component add rust-src
std_manifest="$(rustc --print sysroot)/lib/rustlib/src/rust/library/Cargo.toml"
RUSTC_BOOTSTRAP=1 cargo fetch --locked --offline --manifest-path "$std_manifest" >/dev/null 2>&1 \
  || t env RUSTC_BOOTSTRAP=1 cargo fetch --locked --manifest-path "$std_manifest"
if [ "$(ver wasm-bindgen --version)" != "wasm-bindgen $WB_VERSION" ]; then
  # no --locked: the registry snapshot lacks some of the CLI's locked dependencies
  t cargo install wasm-bindgen-cli --version "$WB_VERSION" --root "$TOOLS"
fi
if [ "$(ver trunk --version)" != "trunk $TRUNK_VERSION" ]; then
  t env CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
    cargo install trunk --version "$TRUNK_VERSION" --locked --root "$TOOLS"
fi
npm_ver() { node -p "require('$TOOLS/npm/node_modules/$1/package.json').version" 2>/dev/null || true; }
if [ "$(npm_ver binaryen)" != "$BINARYEN_VERSION" ] || [ "$(npm_ver playwright-core)" != "$PLAYWRIGHT_VERSION" ] \
   || [ "$(npm_ver jsqr)" != "$JSQR_VERSION" ] || [ "$(npm_ver axe-core)" != "$AXE_VERSION" ] \
   || [ "$(npm_ver terser)" != "$TERSER_VERSION" ]; then
  mkdir -p "$TOOLS/npm"
  t npm install --prefix "$TOOLS/npm" --no-audit --no-fund --no-save \
    "binaryen@$BINARYEN_VERSION" "playwright-core@$PLAYWRIGHT_VERSION" "jsqr@$JSQR_VERSION" "axe-core@$AXE_VERSION" \
    "terser@$TERSER_VERSION"
fi
# A Python with NumPy from PyPI, for the test that runs the exported NumPy script.
py_ver() { "$TOOLS/python/bin/python" -c 'import numpy; print(numpy.__version__)' 2>/dev/null || true; }
if [ "$(py_ver)" != "$NUMPY_VERSION" ]; then
  if ! python3 -m venv --clear "$TOOLS/python" 2>/dev/null; then
    # Debian's own python3 keeps venv in a separate package.
    SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    t $SUDO apt-get update -qq
    t $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3-venv
    t python3 -m venv --clear "$TOOLS/python"
  fi
  t "$TOOLS/python/bin/python" -m pip install --quiet --disable-pip-version-check "numpy==$NUMPY_VERSION"
fi
export DAMPERLAB_TOOLS="$TOOLS"
echo "[setup] $(wasm-bindgen --version); $(trunk --version); $(wasm-opt --version); node $(node --version); $(chromium --version 2>/dev/null); numpy $(py_ver)" >&2
