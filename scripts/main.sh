#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build, run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh build
cmake --preset default -DLRNAV_BUILD_TESTS=OFF -DLRNAV_BUILD_BENCH=OFF >/dev/null
cmake --build --preset default --target lrnav
exec scripts/main-job.sh build/default/firmware/lrnav
