#!/usr/bin/env bash
# Installs everything the test suite needs on a fresh Debian-like machine; a second run skips what is there.
set -euo pipefail
cd "$(dirname "$0")/.."

need_apt=()
command -v blender >/dev/null || need_apt+=(blender)
# Blender's glTF importer imports numpy (Debian's Blender runs on the system Python).
dpkg -s python3-numpy >/dev/null 2>&1 || need_apt+=(python3-numpy)
[ -e /usr/share/vulkan/icd.d/lvp_icd.x86_64.json ] || ls /usr/share/vulkan/icd.d/lvp_icd*.json >/dev/null 2>&1 || need_apt+=(mesa-vulkan-drivers)
ldconfig -p | grep -q libvulkan.so.1 || need_apt+=(libvulkan1)
if [ ${#need_apt[@]} -gt 0 ]; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need_apt[@]}"
fi

# cargo-fuzz for the fuzz smoke run, cargo-deny for the licence check; built like the app's tools.
export PATH="$HOME/.cargo/bin:$PATH"
tools_target="${MOTIF_TOOLS_TARGET:-$HOME/.cache/motif-tools-target}"
[ "$(cargo fuzz --version 2>/dev/null)" = "cargo-fuzz 0.13.2" ] \
  || cargo install cargo-fuzz --version 0.13.2 --locked --target-dir "$tools_target"
[ "$(cargo deny --version 2>/dev/null)" = "cargo-deny 0.20.2" ] \
  || cargo install cargo-deny --version 0.20.2 --locked --target-dir "$tools_target"

# The browser tests need the app's wasm toolchain and Chromium.
scripts/setup-app.sh --test
