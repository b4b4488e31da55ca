#!/usr/bin/env bash
# Boots Debian's kernel under qemu (TCG, no KVM needed) with an initramfs built here from
# busybox-static, the kernel modules asked for (and what they depend on), test binaries with
# their shared libraries, and a test script; prints the console and exits with the script's
# status. Reusable: the V4L2 tests (vivid) and the SocketCAN tests (vcan) both run through it.
#
#   tests/vm/run-vm.sh --cache DIR --work DIR --script SCRIPT
#                      [--module NAME]... [--bin PATH]... [--file SRC[:DST]]...
#                      [--timeout SECONDS] [--mem MB] [--log FILE]
#
# In the VM: /proc, /sys, /dev (devtmpfs) and /tmp are mounted; the binaries are in /test/bin
# (on PATH), files in /test (or DST), the script runs as /test/script.sh with /bin/sh
# (busybox); `modprobe NAME` works for the modules listed. The script's exit status is the
# test's.
# Exit status: the script's (0 pass), 1 boot/harness failure, 77 SKIP (qemu, busybox-static
# or a kernel cannot be had: the message says which).
# Environment: LRNAV_VM_QEMU (qemu binary), LRNAV_VM_KERNEL_DEB (a kernel .deb to use).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cache="" work="" script="" timeout=180 mem=512 log=""
modules=() bins=() files=()
while [ $# -gt 0 ]; do
  case "$1" in
    --cache) cache=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --script) script=$2; shift 2 ;;
    --module) modules+=("$2"); shift 2 ;;
    --bin) bins+=("$2"); shift 2 ;;
    --file) files+=("$2"); shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --mem) mem=$2; shift 2 ;;
    --log) log=$2; shift 2 ;;
    *) echo "run-vm: unknown argument '$1'" >&2; exit 1 ;;
  esac
done
[ -n "$cache" ] && [ -n "$work" ] && [ -n "$script" ] || { echo "run-vm: --cache, --work and --script are required" >&2; exit 1; }
[ -f "$script" ] || { echo "run-vm: script '$script' not found" >&2; exit 1; }
skip() { echo "run-vm: SKIP: $*"; exit 77; }
t_start=$(date +%s)

QEMU=${LRNAV_VM_QEMU:-$(command -v qemu-system-x86_64 || true)}
[ -n "$QEMU" ] && [ -x "$QEMU" ] || skip "qemu-system-x86_64 not found (install the Debian package qemu-system-x86)"
BUSYBOX=""
for b in /bin/busybox /usr/bin/busybox; do
  if [ -x "$b" ] && ! ldd "$b" >/dev/null 2>&1; then BUSYBOX=$b; break; fi  # static only
done
[ -n "$BUSYBOX" ] || skip "a static busybox not found (install the Debian package busybox-static)"
CPIO="cpio"
command -v cpio >/dev/null || CPIO="$BUSYBOX cpio"  # busybox makes newc archives too
DEPMOD=$(command -v depmod || ls /usr/sbin/depmod /sbin/depmod 2>/dev/null | head -1)
MODPROBE=$(command -v modprobe || ls /usr/sbin/modprobe /sbin/modprobe 2>/dev/null | head -1)
[ -n "$DEPMOD" ] && [ -n "$MODPROBE" ] || skip "depmod/modprobe not found (install the Debian package kmod)"

kdir=$(bash "$here/fetch-kernel.sh" "$cache") || { rc=$?; [ $rc -eq 77 ] && skip "no kernel: see the fetch-kernel message above"; exit 1; }
ver=$(ls "$kdir/lib/modules" | head -1)
vmlinuz=$(ls "$kdir"/boot/vmlinuz-* | head -1)
echo "run-vm: kernel $ver ($(basename "$kdir"))"

root="$work/root"
rm -rf "$root"
mkdir -p "$root"/{bin,sbin,etc,proc,sys,dev,tmp,run,test/bin,lib/modules/"$ver"} || exit 1
cp "$BUSYBOX" "$root/bin/busybox"
for a in $("$BUSYBOX" --list); do [ -e "$root/bin/$a" ] || ln -s busybox "$root/bin/$a"; done

# Modules and their dependencies, in load order (kmod resolves them from modules.dep).
for m in "${modules[@]}"; do
  deps=$("$MODPROBE" -d "$kdir" -S "$ver" --show-depends "$m" 2>&1) || { echo "run-vm: module '$m' not in $ver: $deps"; exit 1; }
  while read -r kind path _; do
    [ "$kind" = insmod ] || continue
    rel=${path#"$kdir"}
    dst="$root$rel"
    mkdir -p "$(dirname "$dst")"
    case "$path" in
      *.ko.xz) xz -dc "$path" >"${dst%.xz}" ;;
      *.ko.zst) zstd -qdc "$path" >"${dst%.zst}" ;;
      *.ko.gz) gzip -dc "$path" >"${dst%.gz}" ;;
      *) cp "$path" "$dst" ;;
    esac
  done <<<"$deps"
done
for f in modules.order modules.builtin modules.builtin.modinfo; do
  [ -f "$kdir/lib/modules/$ver/$f" ] && cp "$kdir/lib/modules/$ver/$f" "$root/lib/modules/$ver/"
done
"$DEPMOD" -b "$root" "$ver" 2>/dev/null || { echo "run-vm: depmod on the initramfs failed"; exit 1; }
echo "run-vm: modules: $(cd "$root/lib/modules/$ver" && find . -name '*.ko' | sed 's|.*/||; s|\.ko$||' | sort | tr '\n' ' ')"

# Binaries (debug info stripped to keep the image small) and every shared library they load.
copy_lib() {
  local src=$1
  [ -e "$root$src" ] && return
  mkdir -p "$root$(dirname "$src")"
  cp -L "$src" "$root$src"
}
for b in "${bins[@]}"; do
  [ -x "$b" ] || { echo "run-vm: binary '$b' not found"; exit 1; }
  dst="$root/test/bin/$(basename "$b")"
  if command -v strip >/dev/null; then strip --strip-debug -o "$dst" "$b" 2>/dev/null || cp "$b" "$dst"; else cp "$b" "$dst"; fi
  while read -r line; do
    lib=$(echo "$line" | sed -n 's/.*=> \(\/[^ ]*\).*/\1/p; t; s/^[[:space:]]*\(\/[^ ]*\).*/\1/p')
    [ -n "$lib" ] && [ -e "$lib" ] && copy_lib "$lib"
  done < <(ldd "$b" 2>/dev/null)
done
for spec in "${files[@]}"; do
  src=${spec%%:*}
  dst=/test/$(basename "$src")
  [ "$spec" != "$src" ] && dst=${spec#*:}
  mkdir -p "$root$(dirname "$dst")"
  cp -r "$src" "$root$dst"
done
cp "$script" "$root/test/script.sh"

cat >"$root/init" <<'INIT'
#!/bin/sh
export PATH=/test/bin:/bin:/sbin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mount -t tmpfs tmpfs /tmp
echo "lrnav-vm: $(uname -sr) up after $(cut -d' ' -f1 /proc/uptime) s"
cd /test
sh /test/script.sh
rc=$?
echo "LRNAV_VM_RESULT rc=$rc"
sync
poweroff -f
INIT
chmod +x "$root/init" "$root/test/script.sh"
initrd="$work/initrd.cpio.gz"
(cd "$root" && find . | $CPIO -o -H newc 2>/dev/null | gzip -1) >"$initrd" || { echo "run-vm: building the initramfs failed"; exit 1; }
echo "run-vm: initramfs $(du -h "$initrd" | cut -f1), booting (timeout ${timeout} s)"

console="${log:-$work/console.log}"
t_boot=$(date +%s)
timeout -k 5 "$timeout" "$QEMU" -accel tcg -cpu max -m "$mem" -smp 1 -nodefaults -no-reboot \
  -display none -monitor none -serial stdio \
  -kernel "$vmlinuz" -initrd "$initrd" \
  -append "console=ttyS0 rdinit=/init panic=-1 loglevel=4 mitigations=off" </dev/null 2>&1 | tee "$console"
qrc=${PIPESTATUS[0]}
t_end=$(date +%s)
rc=$(sed -n 's/.*LRNAV_VM_RESULT rc=\([0-9]*\).*/\1/p' "$console" | tail -1)
echo "run-vm: qemu exit $qrc, VM $((t_end - t_boot)) s, total $((t_end - t_start)) s"
if [ -z "$rc" ]; then
  [ "$qrc" -eq 124 ] && echo "run-vm: FAIL: the VM did not finish within ${timeout} s" || echo "run-vm: FAIL: the test script reported no result"
  exit 1
fi
[ "$rc" -eq 0 ] && echo "run-vm: PASS" || echo "run-vm: FAIL: the test script exited $rc"
exit "$rc"
