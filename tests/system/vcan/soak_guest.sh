#!/bin/bash
# Runs inside UML (toolchain/uml/uml-run.sh): the soak. bins-fw on vcan0 with
# bins-gyro-sim for DURATION_S seconds, faults sprinkled in (FAULTS), the
# stall probe beside it for the whole run (platform_probe.sh: the platform's
# own stalls, on candump's clock), and every SAMPLE_S seconds
# bins-fw's (and the sim's) VmRSS and open file descriptors from /proc.
#   soak_guest.sh BIN_DIR OUT_DIR DURATION_S FAULTS [SAMPLE_S]
# Leaves in OUT_DIR: run.log (BinsStatus, BinsCounters, commands), fw.err,
# sim.err, fw.rc, sim.rc, proc.tsv, probe.txt, vcan0_stats.txt.
set -u
. "$(cd "$(dirname "$0")" && pwd)/platform_probe.sh"
B=$(cd "$1" && pwd) O=$(cd "$2" && pwd) || exit 2
D=$3 FAULTS=$4 SAMPLE_S=${5:-5}
cd "$O" || exit 2
rm -f candump-*.log run.log fw.err sim.err fw.rc sim.rc proc.tsv probe.txt vcan0_stats.txt
cat >fw.toml <<TOML
[can]
interface = "vcan0"
[runtime]
stats_interval_s = 60.0
lock_memory = true                   # pre-faults every page: no first-touch stalls in the loop
rt_priority = $BINS_FW_RT_PRIO
TOML
stats() {   # tx_packets rx_packets tx_dropped rx_dropped of vcan0
  local a b c d
  read -r a </sys/class/net/vcan0/statistics/tx_packets
  read -r b </sys/class/net/vcan0/statistics/rx_packets
  read -r c </sys/class/net/vcan0/statistics/tx_dropped
  read -r d </sys/class/net/vcan0/statistics/rx_dropped
  echo "$a $b $c $d"
}
# pid -> "VmRSS_kB fds" from /proc, builtins only
sample() {
  local k v u rss=-1
  while read -r k v u; do [ "$k" = VmRSS: ] && { rss=$v; break; }; done <"/proc/$1/status" 2>/dev/null
  local f=("/proc/$1/fd/"*)
  [ -e "${f[0]}" ] || f=()
  echo "$rss ${#f[@]}"
}
probe_start probe.txt
candump -l any,212:7FE,300:7FF & CD=$!
S0=$(stats)
nap 0.3
"$B/bins-fw" --config fw.toml 2>fw.err & FW=$!
fw_ready fw.err; nap 0.2
"$B/bins-gyro-sim" --iface vcan0 --profile paper2012 --seed 7 --pad-s 5 --duration-s "$D" \
    --faults "$FAULTS" 2>sim.err & SP=$!
echo "t_s fw_rss_kB fw_fds sim_rss_kB sim_fds" >proc.tsv
while kill -0 $SP 2>/dev/null; do
  echo "$EPOCHREALTIME $(sample $FW) $(sample $SP)" >>proc.tsv
  nap "$SAMPLE_S"
done
wait $SP; echo $? >sim.rc
nap 0.3
kill -TERM $FW; wait $FW; echo $? >fw.rc
kill -INT $CD; wait $CD 2>/dev/null
probe_stop
echo "$S0 $(stats)" >vcan0_stats.txt
mv candump-*.log run.log
exit 0
