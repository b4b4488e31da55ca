#!/usr/bin/env bash
# clang-tidy over core/ with the checks in .clang-tidy, against a build's compile database.
#   scripts/tidy.sh [BUILD_DIR]      (default build/default)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/default}
command -v clang-tidy >/dev/null || { echo "tidy: clang-tidy not installed, skipped"; exit 77; }
[ -f "$build/compile_commands.json" ] || { echo "tidy: no $build/compile_commands.json"; exit 1; }
files=$(ls core/*.cpp core/*/*.cpp 2>/dev/null || true)
n=$(echo "$files" | wc -w)
status=0
# Two at a time (the machines have two cores); a file with findings prints them.
echo "$files" | tr ' ' '\n' | xargs -P 2 -I{} sh -c 'clang-tidy --quiet --extra-arg=-Wno-unknown-warning-option -p "$0" "{}" 2>/dev/null || { echo "tidy: findings in {}"; exit 1; }' "$build" || status=1
echo "tidy: $n core files checked"
exit $status
