#!/usr/bin/env bash
# Installs cogexplore from this checkout into ./.venv on a fresh Debian/Ubuntu machine.
#   bash scripts/install.sh          the package (run episodes)
#   bash scripts/install.sh --test   the package with its test dependencies
# torch is pinned to the CPU build 2.13.0 and installed first: an unpinned torch pulls a multi-GB
# CUDA build.
set -euo pipefail
cd "$(dirname "$0")/.."

extras=""
[ "${1:-}" = "--test" ] && extras="[test]"

# Debian packages: open3d's shared libraries; for --test also Chromium, which the HTML replay
# tests drive headless.
packages=()
ldconfig -p 2>/dev/null | grep -q libusb-1.0.so.0 || packages+=(libusb-1.0-0)
ldconfig -p 2>/dev/null | grep -q libgomp.so.1 || packages+=(libgomp1)
[ -n "$extras" ] && ! command -v chromium >/dev/null && packages+=(chromium)
if [ ${#packages[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${packages[@]}" >/dev/null
fi

python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q "torch==2.13.0"
.venv/bin/python -m pip install -q -e ".${extras}"
echo "cogexplore installed in $(pwd)/.venv"
