#!/usr/bin/env bash
# clang-tidy over core/ with the checks in .clang-tidy, against a build's compile database.
#   scripts/tidy.sh [BUILD_DIR]      (default build/default)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/default}
command -v clang-tidy >/dev/null || { echo "tidy: clang-tidy not installed, skipped"; exit 77; }
[ -f "$build/compile_commands.json" ] || { echo "tidy: no $build/compile_commands.json"; exit 1; }
files=$(ls core/*.cpp core/*/*.cpp 2>/dev/null || true)
n=0
status=0
for f in $files; do
  n=$((n + 1))
  clang-tidy --quiet -p "$build" "$f" 2>/dev/null || status=1
done
echo "tidy: $n core files checked"
exit $status
