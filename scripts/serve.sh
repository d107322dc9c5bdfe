#!/usr/bin/env bash
# Installs the app's toolchain once, then builds and serves the app on http://127.0.0.1:8080.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-app.sh
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/motif-target}"
# trunk takes wasm-bindgen and wasm-opt from PATH (pinned in Trunk.toml) and never downloads them.
export PATH="$PWD/node_modules/.bin:$HOME/.cargo/bin:$PATH"
exec trunk serve --release "$@"
