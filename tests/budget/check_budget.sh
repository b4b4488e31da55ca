#!/usr/bin/env bash
# Instruction budgets of the per-frame path, independent of the machine's speed (issue 7 item 5):
# counts the instructions of N fully processed frames (Perception::process with the gate off +
# the three-line geometry) and of N gated frames under callgrind, only inside the per-frame
# functions (--toggle-collect), and compares the count per frame with budgets.txt.
#   check_budget.sh LRNAV BUDGETS BUILD_TYPE FRAMES_DIR
# Exit 0 within budget, 1 over budget, 77 (skipped) when valgrind, the frames or a budget for
# this build type are missing.
set -euo pipefail
lrnav=$1 budgets=$2 build_type=$3 frames=$4
count=100
command -v valgrind >/dev/null || { echo "SKIP: valgrind is not installed"; exit 77; }
[ -d "$frames" ] || { echo "SKIP: $frames is absent (the budgets are for those frames)"; exit 77; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
status=0
for mode in full gated; do
  budget=$(awk -v m="$mode" -v b="$build_type" '$1 == m && $2 == b { print $3 }' "$budgets")
  target=$(awk -v m="$mode" '$1 == "target" && $2 == m { print $3 }' "$budgets")
  if [ -z "$budget" ]; then echo "SKIP: no $mode budget for build type '$build_type' in $budgets"; exit 77; fi
  valgrind --tool=callgrind --callgrind-out-file="$tmp/$mode.out" --toggle-collect="lrnav_bench_${mode}_frame" \
    "$lrnav" bench --callgrind-mode "$mode" --count "$count" --frames "$frames" >"$tmp/$mode.log" 2>&1 ||
    { cat "$tmp/$mode.log"; echo "FAIL: lrnav bench --callgrind-mode $mode failed"; exit 1; }
  total=$(awk '$1 == "totals:" { print $2 }' "$tmp/$mode.out")
  [ -n "$total" ] || { echo "FAIL: no totals in the callgrind output"; exit 1; }
  per=$((total / count))
  verdict="within"
  if [ "$per" -gt "$budget" ]; then verdict="OVER"; status=1; fi
  note=""
  [ -n "$target" ] && note=" (issue 7 target $target: $([ "$per" -le "$target" ] && echo met || echo "missed by $((per * 100 / target - 100)) %"))"
  echo "$mode frame: $per instructions per frame, budget $budget: $verdict$note"
done
exit $status
