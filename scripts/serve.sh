#!/usr/bin/env bash
# Installs the app's toolchain once, then builds and serves a development build of the app on
# http://127.0.0.1:8080, rebuilt on every change: no wasm-opt and no LTO (scripts/dev-page.sh), so a
# rebuild takes the compile alone. scripts/site.sh builds the optimised site instead.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-app.sh
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/motif-target}"
# trunk takes wasm-bindgen and wasm-opt from PATH (pinned in Trunk.toml) and never downloads them.
export PATH="$PWD/node_modules/.bin:$HOME/.cargo/bin:$PATH"
scripts/dev-page.sh
exec trunk serve --release=true index.dev.html "$@"
