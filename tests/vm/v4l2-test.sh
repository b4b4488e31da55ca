# The V4L2 test inside the VM (run by tests/vm/run-vm.sh with busybox sh). The kernel's vivid
# driver is the camera: capture in every format it offers that lrnav decodes, stop and restart,
# then remove the module mid-stream and load it again.
fail=0
VIVID="vivid node_types=1 n_devs=1"
modprobe $VIVID || { echo "modprobe vivid failed"; exit 1; }
for i in 1 2 3 4 5 6 7 8 9 10; do [ -e /dev/video0 ] && break; sleep 0.2; done
echo "=== lrnav camera --device /dev/video0"
lrnav camera --device /dev/video0 | sed -n '1,5p;/^choice/p;/^formats/p'
lrnav camera --device /dev/video0 | grep -E '^  (GREY|YUYV|MJPG|JPEG) ' -A3 | head -20
formats=$(lrnav_v4l2_vm_check formats --device /dev/video0)
echo "=== formats offered by vivid that lrnav decodes: $(echo $formats)"
[ -n "$formats" ] || { echo "CHECK formats: FAIL - vivid offers none of GREY/YUYV/MJPG"; exit 1; }
for f in $formats; do
  echo "=== capture $f"
  lrnav_v4l2_vm_check capture --device /dev/video0 --format $f --frames 30 || fail=$((fail + 1))
done
echo "=== lrnav record"
if lrnav record --device /dev/video0 --frames 5 --out /tmp/rec && [ -f /tmp/rec/frame_000004.pgm ] && [ "$(wc -l < /tmp/rec/frames.csv)" -eq 6 ]; then
  echo "CHECK record: ok - $(head -c 15 /tmp/rec/frame_000000.pgm | head -2 | tr '\n' ' ')/ $(sed -n 2p /tmp/rec/frames.csv) ... $(tail -1 /tmp/rec/frames.csv)"
else
  echo "CHECK record: FAIL"; fail=$((fail + 1))
fi
if lrnav record --device /dev/video0 --frames 2 --full --formats YUYV --out /tmp/recfull &&
   [ "$(head -c 15 /tmp/recfull/frame_000001.pgm | sed -n 2p)" = "640 480" ]; then
  echo "CHECK record --full: ok - YUYV luma, $(head -c 15 /tmp/recfull/frame_000001.pgm | sed -n 2p), $(wc -c < /tmp/recfull/frame_000001.pgm) bytes"
else
  echo "CHECK record --full: FAIL"; fail=$((fail + 1))
fi
# The recorded folder must be what lrnav replay reads as it is.
if lrnav replay /tmp/rec >/tmp/replay.out 2>/tmp/replay.err; then
  echo "CHECK replay of the recording: ok - $(wc -l < /tmp/replay.out) lines"
elif grep -q "not available in this build" /tmp/replay.err; then
  echo "NOTE replay of the recording: lrnav replay is not in this build yet"
else
  echo "CHECK replay of the recording: FAIL - $(head -3 /tmp/replay.err)"; fail=$((fail + 1))
fi
echo "=== stalled stream (vivid drops every buffer)"
lrnav_v4l2_vm_check stall --device /dev/video0 --format YUYV || fail=$((fail + 1))
echo "=== unload vivid mid-stream"
# rmmod while streaming. The kernel refuses while the device node is open (an open node pins
# its module), so then the device is unbound from vivid first, which is what a USB unplug
# does; the driver sees ENODEV, lets go of the node, and the module is removed (--unload).
UNPLUG='if rmmod vivid 2>/tmp/rmmod.err; then echo "  rmmod vivid: done while streaming"; else
  echo "  rmmod vivid refused while the node is open ($(cat /tmp/rmmod.err)): unbinding vivid.0 (a hot unplug)";
  echo vivid.0 > /sys/bus/platform/drivers/vivid/unbind; fi'
UNLOAD='if grep -q "^vivid " /proc/modules; then rmmod vivid && echo "  rmmod vivid: done"; else echo "  vivid already unloaded"; fi;
  grep -q "^vivid " /proc/modules && exit 1; [ -e /dev/video0 ] && exit 1; echo "  vivid is not loaded, /dev/video0 is gone"'
lrnav_v4l2_vm_check unplug --device /dev/video0 --format YUYV --unplug "$UNPLUG" --unload "$UNLOAD" \
  --replug "modprobe $VIVID && echo '  modprobe vivid: done'" || fail=$((fail + 1))
echo "=== $fail failed test groups"
exit $fail
