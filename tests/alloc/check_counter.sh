#!/usr/bin/env bash
# The counter itself: a program that allocates N more times reports exactly N more.
set -euo pipefail
lib=$1 probe=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
LD_PRELOAD=$lib LRNAV_ALLOC_COUNT_FILE=$tmp/a "$probe" 10
LD_PRELOAD=$lib LRNAV_ALLOC_COUNT_FILE=$tmp/b "$probe" 1010
a=$(cat "$tmp/a") b=$(cat "$tmp/b")
echo "allocations: $a with 10, $b with 1010"
[ $((b - a)) -eq 1000 ]
