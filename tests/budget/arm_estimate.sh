#!/usr/bin/env bash
# ARM estimate of the instruction budgets (docs/performance.md): guest instructions per full
# and per gated frame of a cross-built lrnav under qemu-user, counted by qemu_insn_count.c as
# the difference between runs of 20 and 220 frames (start-up and loading cancel out).
#   tests/budget/arm_estimate.sh build/<aarch64 dir>/firmware/lrnav [qemu-aarch64] [sysroot]
set -euo pipefail
lrnav=$1 qemu=${2:-qemu-aarch64} sysroot=${3:-/usr/aarch64-linux-gnu}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
gcc -shared -fPIC -O2 -o "$tmp/qic.so" "$(dirname "$0")/qemu_insn_count.c"
count() { "$qemu" -plugin "$tmp/qic.so" -L "$sysroot" "$lrnav" bench --callgrind-mode "$1" --count "$2" "${@:3}" 2>&1 >/dev/null |
  awk '$1 == "insns:" { print $2 }'; }
for mode in full gated; do
  a=$(count "$mode" 20) b=$(count "$mode" 220)
  echo "$mode frame: $(((b - a) / 200)) guest instructions per frame"
done
