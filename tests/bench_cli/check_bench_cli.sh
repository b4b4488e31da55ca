#!/usr/bin/env bash
# The `lrnav bench` contract (issue 7 item 4): --json prints one object with the required keys
# and plausible values, the table names Table 8.1's lines, bad options exit 2 with a message.
set -euo pipefail
lrnav=$1
fail() { echo "FAIL: $*"; exit 1; }
out=$($lrnav bench --synthetic --json --passes 1 --max-frames 20)
echo "$out"
[ "$(echo "$out" | wc -l)" -eq 1 ] || fail "--json must print one line"
for k in full_us full_p99_us gated_us stages fps cpu_percent_at_30hz; do
  echo "$out" | grep -q "\"$k\": " || fail "--json lacks \"$k\""
done
for s in decimate entropy_gate col_entropy col_symmetry col_phase col_vp col_lights dist_ttc dist_entropy \
         dist_jeffrey filter geometry explorer scheduler; do
  echo "$out" | grep -Eq "\"stages\": \{[^}]*\"$s\": [0-9]" || fail "stages lacks a number for \"$s\""
done
num() { echo "$out" | sed -E "s/.*\"$1\": ([-0-9.e+]+).*/\1/"; }
awk -v f="$(num full_us)" -v g="$(num gated_us)" -v p="$(num full_p99_us)" -v fps="$(num fps)" -v c="$(num cpu_percent_at_30hz)" \
  'BEGIN { ok = f > 0 && g > 0 && g < f && p >= f && fps > 0 && c > 0 && c < 100; exit ok ? 0 : 1 }' ||
  fail "implausible figures (full, gated, p99, fps, cpu)"
table=$($lrnav bench --synthetic --passes 1 --max-frames 20)
for line in "Downsampling" "Maximum Entropy" "Maximum Symmetry" "Aggregate Phase" "Vanishing point (self-similarity)" \
            "Median of bright pixels" "Time-to-collision" "Jeffrey divergence" "Total"; do
  echo "$table" | grep -qF "$line" || fail "the table lacks Table 8.1's line '$line'"
done
for bad in "--passes 0" "--frames /nonexistent/dir" "--callgrind-mode half" "--synthetic --frames /tmp" "extra"; do
  set +e; err=$($lrnav bench $bad 2>&1 >/dev/null); rc=$?; set -e
  [ "$rc" -eq 2 ] || fail "'lrnav bench $bad' exited $rc, expected 2"
  [ -n "$err" ] || fail "'lrnav bench $bad' printed no message"
done
echo "lrnav bench contract: ok"
