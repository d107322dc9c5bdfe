#!/usr/bin/env bash
# Installs the web app's toolchain when missing: the wasm32 target, trunk 0.21.14, the wasm-bindgen-cli
# that equals Cargo.lock's wasm-bindgen, and npm's binaryen 132 (wasm-opt) and playwright-core.
# With --test it also installs Chromium for the browser tests. A second run only checks.
set -euo pipefail
cd "$(dirname "$0")/.."

sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
apt_install() {
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "$@"
}

export PATH="$HOME/.cargo/bin:$PATH"
# The tools build outside the project's target dir, so they never invalidate or lock it.
tools_target="${MOTIF_TOOLS_TARGET:-$HOME/.cache/motif-tools-target}"

rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown

trunk_version=0.21.14
if [ "$(trunk --version 2>/dev/null)" != "trunk $trunk_version" ]; then
  cargo install trunk --version "$trunk_version" --locked --target-dir "$tools_target"
fi

# wasm-bindgen-cli must match the library version exactly. Its own lock file does not build on
# current rustc, hence no --locked.
bindgen_version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
if [ "$(wasm-bindgen --version 2>/dev/null)" != "wasm-bindgen $bindgen_version" ]; then
  cargo install wasm-bindgen-cli --version "$bindgen_version" --target-dir "$tools_target"
fi

command -v npm >/dev/null || apt_install nodejs npm
if [ "$(node_modules/.bin/wasm-opt --version 2>/dev/null)" != "wasm-opt version 132 (version_132)" ] \
  || [ ! -d node_modules/playwright-core ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  # playwright-core never downloads a browser; the tests use the system Chromium.
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund
fi

if [ "${1:-}" = "--test" ]; then
  command -v chromium >/dev/null || apt_install chromium
fi
