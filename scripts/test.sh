#!/usr/bin/env bash
# Quick start, part 2: install what is missing, build everything, run every test:
#   1. the aarch64 cross build, its whole suite under qemu-aarch64, and the armhf build;
#   2. the host build and its whole suite (unit, contract, closed-loop, VM, package tests).
# The last line printed is ctest's summary of the host suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh test
scripts/install-deps.sh cross

echo "== aarch64 cross build, tests under qemu-aarch64"
cmake --preset aarch64 >/dev/null
cmake --build --preset aarch64
log=build/aarch64/ctest.log
ctest --preset aarch64 >"$log" 2>&1 || { cat "$log"; echo "aarch64 tests failed"; exit 1; }
tail -n 3 "$log"

echo "== armhf cross build"
cmake --preset armhf >/dev/null
cmake --build --preset armhf

echo "== host build and tests"
cmake --preset default >/dev/null
cmake --build --preset default
ctest --preset default
