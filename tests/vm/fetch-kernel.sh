#!/usr/bin/env bash
# Fetches and unpacks Debian's own amd64 kernel (the image package that the linux-image-amd64
# meta-package points at, its -unsigned build where the archive has one) into CACHE, once.
#   tests/vm/fetch-kernel.sh CACHE        prints the unpacked kernel's folder on stdout:
#                                         DIR/boot/vmlinuz-VER and DIR/lib/modules/VER (depmod run)
# Exit status 77 (and a message on stderr) when no kernel can be had: no apt, no network,
# no package. Set LRNAV_VM_KERNEL_DEB=/path/to/linux-image-....deb to use a given package.
set -uo pipefail
cache=${1:?usage: fetch-kernel.sh CACHE}
mkdir -p "$cache" || { echo "fetch-kernel: cannot create $cache" >&2; exit 77; }
cache=$(cd "$cache" && pwd)
skip() { echo "fetch-kernel: SKIP: $*" >&2; exit 77; }

command -v dpkg-deb >/dev/null || skip "dpkg-deb not found (not a Debian system)"
command -v depmod >/dev/null || [ -x /usr/sbin/depmod ] || [ -x /sbin/depmod ] || skip "depmod not found (install kmod)"
DEPMOD=$(command -v depmod || ls /usr/sbin/depmod /sbin/depmod 2>/dev/null | head -1)

deb=${LRNAV_VM_KERNEL_DEB:-}
if [ -z "$deb" ]; then
  # Reuse a package fetched before (offline runs keep working).
  deb=$(ls -1t "$cache"/linux-image-*.deb 2>/dev/null | head -1 || true)
fi
if [ -z "$deb" ]; then
  command -v apt-cache >/dev/null || skip "apt-cache not found"
  resolve() { apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/^ *Depends: \(linux-image-[^ ]*\)$/\1/p' | head -1; }
  pkg=$(resolve)
  if [ -z "$pkg" ] && [ "$(id -u)" -eq 0 ]; then
    echo "fetch-kernel: package lists empty, running apt-get update" >&2
    apt-get update -qq >/dev/null 2>&1 || true
    pkg=$(resolve)
  fi
  [ -n "$pkg" ] || skip "cannot resolve linux-image-amd64 (no apt package lists?)"
  tried=""
  for p in "$pkg-unsigned" "$pkg"; do
    echo "fetch-kernel: apt-get download $p" >&2
    if (cd "$cache" && apt-get download -q "$p" >/dev/null 2>"$cache/apt-download.log"); then
      deb=$(ls -1t "$cache"/linux-image-*.deb 2>/dev/null | head -1)
      break
    fi
    tried="$tried $p"
  done
  [ -n "$deb" ] || skip "apt-get download failed for$tried: $(tail -1 "$cache/apt-download.log" 2>/dev/null)"
fi
[ -f "$deb" ] || skip "kernel package $deb not found"

name=$(basename "$deb" .deb)
dir="$cache/$name"
if [ ! -f "$dir/.ok" ]; then
  rm -rf "$dir"
  mkdir -p "$dir"
  dpkg-deb -x "$deb" "$dir" || skip "dpkg-deb -x $deb failed"
  ver=$(ls "$dir/lib/modules" 2>/dev/null | head -1)
  [ -n "$ver" ] || skip "$deb holds no modules"
  ls "$dir"/boot/vmlinuz-* >/dev/null 2>&1 || skip "$deb holds no vmlinuz"
  "$DEPMOD" -b "$dir" "$ver" || skip "depmod failed for $ver"
  touch "$dir/.ok"
fi
echo "$dir"
