#!/usr/bin/env bash
# Runs every test: set-up (idempotent), the Rust suite (flex, wgpu on lavapipe, Blender), then the browser suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-test.sh
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/motif-target}"
# wgpu must find Mesa's lavapipe (the only Vulkan device on CI machines).
cargo test --release --locked --workspace
scripts/test-browser.sh
