#!/usr/bin/env bash
# Zero heap allocation in steady state, checked from outside (issue 7 item 6): `lrnav sim` for a
# quarter of a simulated minute and for ten minutes (same seed, same world) under the LD_PRELOAD
# counter of tests/alloc must report the same number of allocations (all made at start-up).
#   check_sim_alloc.sh LRNAV LIBALLOC_COUNT
set -euo pipefail
lrnav=$1 lib=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for m in 0.25 10; do
  LD_PRELOAD=$lib LRNAV_ALLOC_COUNT_FILE=$tmp/count_$m "$lrnav" sim --minutes "$m" --seed 1 --json \
    >"$tmp/out_$m.json" 2>"$tmp/err_$m.txt" || { cat "$tmp/err_$m.txt"; echo "FAIL: lrnav sim --minutes $m failed"; exit 1; }
  [ -s "$tmp/count_$m" ] || { echo "FAIL: the counter wrote no count (LD_PRELOAD not effective?)"; exit 1; }
done
a=$(cat "$tmp/count_0.25") b=$(cat "$tmp/count_10")
echo "heap allocations: $a for 0.25 simulated minutes, $b for 10 simulated minutes"
[ "$a" -gt 0 ] || { echo "FAIL: a count of 0 means the counter did not see the program"; exit 1; }
[ "$a" -eq "$b" ] || { echo "FAIL: $((b - a)) more allocations in the longer run: the steady state allocates"; exit 1; }
