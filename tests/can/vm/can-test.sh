#!/bin/sh
# Runs inside the VM (tests/vm/run-vm.sh): the CAN base against simulated CiA 402 drives on
# the kernel's vcan, with candump recording the traffic and cansend injecting frames.
echo "== modules"
modprobe vcan || { echo "modprobe vcan failed"; exit 1; }
modprobe can-raw || { echo "modprobe can-raw failed"; exit 1; }
ip link add dev vcan0 type vcan ||  # busybox ip passes the link kind through
  { echo "ip link add vcan0 failed"; exit 1; }
ip link set vcan0 up || exit 1
ip link show vcan0
rc=0

echo "== candump (background, the whole test)"
candump -L vcan0 >/tmp/candump.log 2>&1 &
dump=$!
sleep 1

echo "== in-process checks: CanBase over SocketCAN vs simulated drives"
lrnav_can_vm_check vcan0 || rc=1

echo "== lrnav base --port can:vcan0 against lrnav_can_sim_drives"
lrnav_can_sim_drives vcan0 1 2 60 >/tmp/sim.log 2>&1 &
sim=$!
sleep 1
lrnav base --port can:vcan0 --forward 0.3 --json >/tmp/base.json 2>/tmp/base.err
brc=$?
cat /tmp/base.json; cat /tmp/base.err
if [ $brc -eq 0 ] && grep -q '"ok": true' /tmp/base.json && grep -q '"class": "CiA402"' /tmp/base.json; then
  echo "PASS: lrnav base moved the CAN base by odometry"
else
  echo "FAIL: lrnav base exit $brc"; rc=1
fi
lrnav base --port can:vcan0 --turn 45 --json >/tmp/turn.json 2>/dev/null && grep -q '"ok": true' /tmp/turn.json \
  && echo "PASS: lrnav base --turn 45 on CAN" || { echo "FAIL: lrnav base --turn"; cat /tmp/turn.json; rc=1; }
cat /tmp/turn.json

echo "== cansend: frames from another node reach the drives"
# An SDO write to an object the simulated drive does not have: it answers with an abort.
cansend vcan0 601#2F00200001000000
# An NMT start for all nodes and a foreign heartbeat.
cansend vcan0 000#0100
cansend vcan0 77F#05
sleep 1
kill $sim 2>/dev/null; wait $sim 2>/dev/null
cat /tmp/sim.log
kill $dump 2>/dev/null; wait $dump 2>/dev/null

echo "== candump: $(wc -l </tmp/candump.log) frames; first 40:"
head -40 /tmp/candump.log
echo "..."
echo "== candump: frames per COB-ID"
sed -n 's/.* vcan0 \([0-9A-F]*\)#.*/\1/p' /tmp/candump.log | sort | uniq -c
grep -q "601#2F00200001000000" /tmp/candump.log && grep -q "581#80002000" /tmp/candump.log \
  && echo "PASS: cansend's SDO write and the drive's abort are in the dump" \
  || { echo "FAIL: cansend traffic missing from candump"; rc=1; }
grep -q " 000#0101" /tmp/candump.log && grep -q " 201#" /tmp/candump.log && grep -q " 181#" /tmp/candump.log \
  && grep -q " 701#05" /tmp/candump.log \
  && echo "PASS: NMT start, RPDO1, TPDO1 and heartbeats seen on the bus" \
  || { echo "FAIL: expected NMT/PDO/heartbeat traffic missing"; rc=1; }
exit $rc
