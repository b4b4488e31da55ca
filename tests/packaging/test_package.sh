#!/usr/bin/env bash
# Builds the Debian package with CPack, unpacks it into a scratch root, checks its metadata
# and contents, and verifies the systemd unit there with systemd-analyze.
# usage: test_package.sh BUILD_DIR      (exit 77 = skipped)
set -euo pipefail
build=$1
for t in cpack dpkg-deb systemd-analyze; do
  command -v "$t" >/dev/null || { echo "SKIP: $t not installed"; exit 77; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$build" && cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/out/lrnav_*.deb)
echo "package: $(basename "$deb")"
dpkg-deb --info "$deb"
# Not `| grep -q`: with pipefail, grep -q may exit at its first match while dpkg-deb is still
# writing, and the SIGPIPE fails the pipeline (seen once in CI).
info=$(dpkg-deb --info "$deb")
grep -q "Package: lrnav" <<<"$info"
root=$work/root
dpkg-deb -x "$deb" "$root"
dpkg-deb -e "$deb" "$work/control"
for f in usr/bin/lrnav usr/lib/systemd/system/lrnav.service; do
  [ -e "$root/$f" ] || { echo "missing from package: $f"; exit 1; }
done
for s in postinst prerm postrm; do
  [ -x "$work/control/$s" ] || { echo "missing maintainer script: $s"; exit 1; }
done
grep -q "adduser --system" "$work/control/postinst" || { echo "postinst does not create the service user"; exit 1; }
grep -q "systemctl enable lrnav.service" "$work/control/postinst" || { echo "postinst does not enable the unit"; exit 1; }
# systemd-analyze needs the system's own units (sysinit.target...) under the root.
mkdir -p "$root/usr/lib/systemd"
cp -r /usr/lib/systemd/system/. "$root/usr/lib/systemd/system/"
cp "$root/usr/lib/systemd/system/lrnav.service" "$work/lrnav.service.orig"
out=$(systemd-analyze verify --root="$root" /usr/lib/systemd/system/lrnav.service 2>&1) || { echo "$out"; exit 1; }
if [ -n "$out" ]; then echo "systemd-analyze verify warned:"; echo "$out"; exit 1; fi
echo "systemd-analyze verify: clean"
# The unit is Type=notify with a watchdog and runs as the dedicated user.
for key in Type=notify WatchdogSec= Restart=on-failure User=lrnav ProtectSystem=strict NoNewPrivileges=yes PrivateTmp=yes DeviceAllow=; do
  grep -q "^$key" "$work/lrnav.service.orig" || { echo "unit lacks $key"; exit 1; }
done
echo "package test passed"
