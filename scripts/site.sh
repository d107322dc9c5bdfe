#!/usr/bin/env bash
# Builds the optimised static site into dist/ once: both bundles in the wasm-release profile (LTO,
# one codegen unit) and through wasm-opt -Oz, then prints their sizes. dist/ is then ready for any
# static host, from its root or a sub-path such as /motif/ (the paths are relative); README: The
# site says which cache headers to send. scripts/serve.sh serves a fast development build instead.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-app.sh
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/motif-target}"
export PATH="$PWD/node_modules/.bin:$HOME/.cargo/bin:$PATH"
start=$SECONDS
trunk build --release=true index.html
echo "site built in $((SECONDS - start)) s"
node scripts/bundle-sizes.mjs dist --check site
