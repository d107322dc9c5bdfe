#!/usr/bin/env bash
# Writes the development and test pages from index.html (the site's definition, which
# scripts/site.sh builds), with wasm-opt off and both bundles in the `release` profile that tests and
# benches share, so their builds take no LTO link and no minutes of wasm-opt:
# - index.dev.html, without the service worker, which would serve the build before the last from its
#   cache (scripts/serve.sh and the browser suite's dist/);
# - index.offline.html, with it (the browser suite's dist-offline/, for the offline spec).
set -euo pipefail
cd "$(dirname "$0")/.."
fast=(-e 's/data-wasm-opt="[^"]*"/data-wasm-opt="0"/g' -e 's/ data-cargo-profile-release="[^"]*"//g')
sed "${fast[@]}" -e '/www\/sw\.js\|motif-service-worker/d' index.html > index.dev.html
sed "${fast[@]}" index.html > index.offline.html
