#!/usr/bin/env bash
# Two runs of different length must allocate the same number of times (steady state: none).
#   check_alloc.sh COUNTER_LIB PROBE MODE SHORT LONG
set -euo pipefail
lib=$1 probe=$2 mode=$3 short=$4 long=$5
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
set +e
LD_PRELOAD=$lib LRNAV_ALLOC_COUNT_FILE=$tmp/a "$probe" "$mode" "$short"; ra=$?
LD_PRELOAD=$lib LRNAV_ALLOC_COUNT_FILE=$tmp/b "$probe" "$mode" "$long"; rb=$?
set -e
if [ $ra -eq 77 ] || [ $rb -eq 77 ]; then echo "SKIP: no pseudo-terminals"; exit 77; fi
[ $ra -eq 0 ] && [ $rb -eq 0 ] || { echo "probe failed ($ra, $rb)"; exit 1; }
a=$(cat "$tmp/a") b=$(cat "$tmp/b")
echo "$mode: $a allocations with $short, $b with $long"
[ "$a" -eq "$b" ]
