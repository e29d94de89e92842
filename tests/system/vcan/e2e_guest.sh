#!/bin/bash
# Runs inside UML (toolchain/uml/uml-run.sh): bins-fw + bins-gyro-sim on
# vcan0, everything on the bus recorded with `candump -l any`.
#   e2e_guest.sh SCENARIO BIN_DIR OUT_DIR
# Scenarios: nominal, faults, flood, updown (+ the stall probe beside, probe.txt),
# qemu. Leaves run.log, truth.csv, fw.toml, fw.err, sim.err, fw.rc (and
# probe.txt, cyclictest.txt) in OUT_DIR.
set -u
. "$(cd "$(dirname "$0")" && pwd)/platform_probe.sh"
S=$1 B=$2 O=$3
mkdir -p "$O" && cd "$O" || exit 2
rm -f candump-*.log run.log truth.csv fw.err sim.err fw.rc cyclictest.txt probe.txt
nap() { sleep "$1"; }
# SCHED_FIFO as in flight (platform_probe.sh); not the qemu scenario's
# emulated build, which this run checks for its fallbacks only.
rt=$BINS_FW_RT_PRIO; [ "$S" = qemu ] && rt=0
cat >fw.toml <<TOML
[can]
interface = "vcan0"
[runtime]
stats_interval_s = 5.0
lock_memory = true                   # pre-faults every page: no first-touch stalls in the loop
rt_priority = $rt
TOML
# The simulated sensor is the paper's gyro (bins-gyro-sim's default [sim]):
# the filter is told so, as an integrator pastes bins-allan's keys for a unit.
sed -n '/^\[filter.flight\]/,$p' "$(cd "$(dirname "$0")/../../.." && pwd)/firmware/config/sensor-paper2012.toml" >>fw.toml
# The stall probe over the firmware's whole run (not qemu's): a slip is the
# platform's when the probe stalled with it (platform_stalls.py).
probed() { [ "$S" != qemu ]; }
probed && probe_start probe.txt
# Kernel-side filters: only the protocol's frames are logged (0x210-0x217: the
# estimates and the replay records BinsTick/BinsStart), so a flood does not
# make candump itself (a system call per frame in UML) eat the guest's CPU.
candump -l any,100:7FF,210:7F8,300:7FF & CD=$!
read -r TX0 </sys/class/net/vcan0/statistics/tx_packets
nap 0.3
# E2E_FW_PREFIX / E2E_FW_BIN: run another build of bins-fw (qemu scenario:
# the aarch64 build under qemu-user, which refuses every CAN_RAW option).
${E2E_FW_PREFIX:-} "${E2E_FW_BIN:-$B/bins-fw}" --config fw.toml 2>fw.err & FW=$!
fw_ready fw.err
# The sensor starts after the firmware, as on the bench: the log then holds
# the phase lock acquiring it, which the exact replay must reproduce.
nap 0.5
SIM=("$B/bins-gyro-sim" --iface vcan0 --profile paper2012 --seed 1 --truth-out truth.csv)
case "$S" in
  nominal) "${SIM[@]}" --pad-s 20 --duration-s 40 2>sim.err ;;
  faults)  "${SIM[@]}" --pad-s 8 --duration-s 26 \
             --faults crc:0.02,dlc:0.02,gap:0.02,dup:0.02,nan:0.02,sat:0.02,silence:16+1 2>sim.err ;;
  qemu)    "${SIM[@]}" --pad-s 4 --duration-s 14 2>sim.err ;;
  flood)   "${SIM[@]}" --pad-s 4 --duration-s 13 --faults flood:6+5@4000 2>sim.err ;;
  updown)  "${SIM[@]}" --pad-s 4 --duration-s 20 2>sim.err & SP=$!
           sim_started sim.err   # the actions count from the first sample, not the launch
           nap 7;  ip link set vcan0 down; echo "down $(date +%s.%N)" >events.txt
           nap 1.5; ip link set vcan0 up;  echo "up $(date +%s.%N)" >>events.txt
           nap 3.5; ip link del vcan0;     echo "del $(date +%s.%N)" >>events.txt
           nap 1.5; ip link add dev vcan0 type vcan && ip link set vcan0 up
           echo "add $(date +%s.%N)" >>events.txt
           wait $SP ;;
  *) echo "unknown scenario $S" >&2; exit 2 ;;
esac
echo $? >sim.rc
nap 0.3
kill -TERM $FW; wait $FW; echo $? >fw.rc
probed && probe_stop
kill -INT $CD; wait $CD 2>/dev/null
read -r TX1 </sys/class/net/vcan0/statistics/tx_packets 2>/dev/null && echo "$TX0 $TX1" >vcan0_tx_packets.txt
mv candump-*.log run.log
if [ "$S" = nominal ]; then cyclictest -m -i 40000 -l 250 -q >cyclictest.txt 2>&1; fi
exit 0
