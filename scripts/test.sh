#!/usr/bin/env bash
# Quick start, part 2: install what is missing, build everything, run every test.
# The last line printed is ctest's summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh test
cmake --preset default >/dev/null
cmake --build --preset default
ctest --preset default
