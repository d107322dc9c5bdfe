#!/usr/bin/env bash
# Runs every check, cheapest first: formatting, native lints, set-up (idempotent), wasm lints, the
# Rust suite (release: flex, wgpu on lavapipe, Blender; dev profile: the burn-free crates, for
# overflow checks and debug_assert!s), a fuzz smoke run, licences and advisories, then the browser
# suite. Ends with where the time went, also when a step fails.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/motif-target}"
export PATH="$HOME/.cargo/bin:$PATH"

declare -A spent=()
# timed STEP COMMAND...: runs COMMAND, adding its wall seconds to STEP (also when it fails).
timed() {
  local step=$1 start=$SECONDS status=0
  shift
  "$@" || status=$?
  spent[$step]=$((${spent[$step]:-0} + SECONDS - start))
  return "$status"
}
split() {
  echo "time split:"
  for step in lints installs native-build wasm-build tests fuzz browser; do
    printf '  %-12s %5d s\n' "$step" "${spent[$step]:-0}"
  done
}
trap split EXIT

timed lints cargo fmt --all --check
# The fuzz target and the wasm benches are workspaces of their own, outside `--all`.
timed lints rustfmt --check --edition 2024 fuzz/fuzz_targets/*.rs benches/wasm-*/lib.rs
# --release: build scripts and proc macros are then the ones the release build uses, built once.
timed lints cargo clippy --release --locked --workspace --all-targets --keep-going -- -D warnings

timed installs scripts/setup-test.sh

wasm=(--release --locked --target wasm32-unknown-unknown)
timed lints cargo clippy "${wasm[@]}" -p motif -p motif-worker -- -D warnings
for dir in benches/wasm-methods benches/wasm-reader; do
  timed lints cargo clippy "${wasm[@]}" --manifest-path "$dir/Cargo.toml" -- -D warnings
done
timed lints cargo deny --locked check licenses bans sources

# wgpu must find Mesa's lavapipe (the only Vulkan device on CI machines).
timed native-build cargo test --release --locked --workspace --no-run
timed tests cargo test --release --locked --workspace
burn_free=(-p motif-bvh -p motif-motion -p motif-metrics -p motif-methods -p motif-demo -p motif-testdata -p motif-export -p motif-protocol)
timed native-build cargo test --locked "${burn_free[@]}" --no-run
timed tests cargo test --locked "${burn_free[@]}"

# Seconds of fuzzing over the committed seeds; README: Fuzzing has the long run.
mkdir -p fuzz/corpus/read
timed fuzz env RUSTC_BOOTSTRAP=1 cargo fuzz run read fuzz/corpus/read fuzz/seeds -- -dict=fuzz/bvh.dict -max_total_time=20

timed wasm-build scripts/test-browser.sh build
timed browser scripts/test-browser.sh run
