#!/usr/bin/env bash
# Installs the Debian bookworm packages lrnav needs that are missing. Safe to run again.
#   scripts/install-deps.sh [build|test|cross]
# build: compiler, CMake, Eigen, TurboJPEG, toml++.  test: also GoogleTest/GoogleMock,
# Google Benchmark, valgrind and what the VM, fuzz and browser tests use (listed in
# scripts/test-packages.txt).  cross: Debian's arm64/armhf cross compilers, qemu-user and the
# target libraries from Debian's multiarch archive.
set -euo pipefail
what=${1:-build}
pkgs=(build-essential cmake pkg-config libeigen3-dev libturbojpeg0-dev libtomlplusplus-dev)
if [ "$what" = test ]; then
  pkgs+=(googletest libgtest-dev libgmock-dev libbenchmark-dev valgrind python3)
  # Extra test packages are listed, one a line, in scripts/test-packages.txt (drivers' VM
  # tests, fuzzing, browser tests add theirs there).
  if [ -f "$(dirname "$0")/test-packages.txt" ]; then
    while read -r p _; do [ -n "$p" ] && [ "${p#\#}" = "$p" ] && pkgs+=("$p"); done <"$(dirname "$0")/test-packages.txt"
  fi
fi
if [ "$what" = cross ]; then
  for arch in arm64 armhf; do
    dpkg --print-foreign-architectures | grep -qx "$arch" || {
      [ "$(id -u)" -eq 0 ] && dpkg --add-architecture "$arch" || sudo dpkg --add-architecture "$arch"
    }
  done
  pkgs=(g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user
        libturbojpeg0-dev:arm64 libtomlplusplus-dev:arm64 libgtest-dev:arm64 libgmock-dev:arm64 libbenchmark-dev:arm64
        libturbojpeg0-dev:armhf libtomlplusplus-dev:armhf)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
