#!/usr/bin/env bash
# The browser suite: builds the app with trunk (no wasm-opt, for speed), builds the native `motif`
# (the specs read downloads back with `motif inspect`), then runs tests/browser/*.test.mjs against
# dist/ served on 127.0.0.1 in Debian's Chromium. Screenshots land in test-artifacts/.
# `build` or `run` does only that half (scripts/test.sh times them apart); no argument does both.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-app.sh --test
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/motif-target}"
export PATH="$PWD/node_modules/.bin:$HOME/.cargo/bin:$PATH"

if [ "${1:-build}" = build ]; then
  # Same page, wasm-opt skipped: it takes minutes and the tests do not need a smaller file.
  sed 's/data-wasm-opt="[^"]*"/data-wasm-opt="0"/' index.html > index.test.html
  trunk build --release=true index.test.html
  cargo build --release --locked --bin motif
  ls -l dist/*.wasm | awk '{ printf "wasm size (no wasm-opt): %.1f MB\n", $5 / 1e6 }'
fi
if [ "${1:-run}" = run ]; then
  node --test --test-concurrency=1 tests/browser/
fi
