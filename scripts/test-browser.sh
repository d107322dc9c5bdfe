#!/usr/bin/env bash
# The browser suite: builds the app's two bundles with trunk (scripts/dev-page.sh: no wasm-opt, no
# LTO, for speed) and prints their sizes, builds the same page again with its service worker into
# dist-offline/ (the compiled bundles are reused: seconds), builds the native `motif` (the specs read
# downloads back with `motif inspect`), then runs tests/browser/*.test.mjs against dist/ (and the
# offline spec against dist-offline/) served on 127.0.0.1 in Debian's Chromium. Screenshots land in
# test-artifacts/.
# `build` or `run` does only that half (scripts/test.sh times them apart); no argument does both.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-app.sh --test
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/motif-target}"
export PATH="$PWD/node_modules/.bin:$HOME/.cargo/bin:$PATH"

if [ "${1:-build}" = build ]; then
  # The development page: no wasm-opt, no LTO (minutes each); the tests do not need smaller files.
  scripts/dev-page.sh
  trunk build --release=true index.dev.html
  trunk build --release=true --dist dist-offline index.offline.html
  cargo build --release --locked --bin motif
  node scripts/bundle-sizes.mjs dist
fi
if [ "${1:-run}" = run ]; then
  node --test --test-concurrency=1 tests/browser/
fi
