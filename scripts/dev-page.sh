#!/usr/bin/env bash
# Writes index.dev.html: index.html (the site's definition, which scripts/site.sh builds) with
# wasm-opt off and both bundles in the `release` profile that tests and benches share, so a
# development or test build takes no LTO link and no minutes of wasm-opt; and without the service
# worker, which would serve the build before the last from its cache.
set -euo pipefail
cd "$(dirname "$0")/.."
sed -e 's/data-wasm-opt="[^"]*"/data-wasm-opt="0"/g' -e 's/ data-cargo-profile-release="[^"]*"//g' \
  -e '/www\/sw\.js\|motif-service-worker/d' index.html > index.dev.html
