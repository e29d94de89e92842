#!/bin/bash
# Runs inside UML (toolchain/uml/uml-run.sh): the fault campaign, one short
# bins-fw + bins-gyro-sim run per row of tests/system/vcan/fault_campaign.toml, all in
# this one boot. The host (fault_campaign.py plan) wrote OUT_DIR/plan.tsv:
#   id <TAB> pad_s <TAB> duration_s <TAB> --faults spec <TAB> actions   ('-' = none)
# actions: ';'-separated "T verb [arg]" (T = s after the sim's first sample):
#   down | up | del | add | send ID#DATA (cansend)
# Each row leaves OUT_DIR/<id>/{run.log,fw.err,sim.err,fw.rc,sim.rc,events.txt,
# vcan0_tx_packets.txt}.
#   fault_campaign_guest.sh BIN_DIR OUT_DIR
set -u
. "$(cd "$(dirname "$0")" && pwd)/platform_probe.sh"
B=$(cd "$1" && pwd) O=$(cd "$2" && pwd) || exit 2
cd "$O" || exit 2
# nap (platform_probe.sh): sleeps without a fork.
sleep_until_us() {   # $1 = absolute time, us since the epoch
  local t=$EPOCHREALTIME r s
  r=$(( $1 - ${t/./} ))
  (( r > 0 )) || return 0
  printf -v s '%d.%06d' $((r / 1000000)) $((r % 1000000))
  nap "$s"
}
cat >fw.toml <<TOML
[can]
interface = "vcan0"
[runtime]
lock_memory = true                   # pre-faults every page: no first-touch stalls in the loop
rt_priority = $BINS_FW_RT_PRIO
TOML

run_row() {   # id pad dur faults actions
  local id=$1 pad=$2 dur=$3 faults=$4 actions=$5
  mkdir -p "$O/$id" && cd "$O/$id" || return 2
  rm -f candump-*.log candump.out run.log fw.err sim.err fw.rc sim.rc events.txt vcan0_tx_packets.txt
  : >events.txt
  # Protocol ids only (the flood's 0x555 stays out of the log, as in e2e flood).
  candump -l any,100:7FF,210:7FC,300:7FF >candump.out 2>&1 & local CD=$!
  local TX0 TX1
  read -r TX0 </sys/class/net/vcan0/statistics/tx_packets
  nap 0.3
  "$B/bins-fw" --config "$O/fw.toml" 2>fw.err & local FW=$!
  fw_ready fw.err; nap 0.2
  local fargs=()
  [ -n "$faults" ] && fargs=(--faults "$faults")
  "$B/bins-gyro-sim" --iface vcan0 --profile paper2012 --seed 1 --pad-s "$pad" --duration-s "$dur" \
      "${fargs[@]}" 2>sim.err & local SP=$!
  local t0=0
  sim_started sim.err && t0=$SIM_T0_US
  local a t verb arg us
  IFS=';' read -r -a acts <<<"$actions"
  for a in "${acts[@]}"; do
    [ -n "$a" ] || continue
    read -r t verb arg <<<"$a"
    # T in s with up to 6 decimals -> us
    local ip=${t%.*} fp=000000
    [[ $t == *.* ]] && fp=${t#*.}000000
    us=$(( t0 + 10#$ip * 1000000 + 10#${fp:0:6} ))
    sleep_until_us "$us"
    case "$verb" in
      down) ip link set vcan0 down ;;
      up)   ip link set vcan0 up ;;
      del)  ip link del vcan0 ;;
      add)  ip link add dev vcan0 type vcan && ip link set vcan0 up ;;
      send) cansend vcan0 "$arg" ;;
      *) echo "fault_campaign_guest: unknown action '$a'" >&2 ;;
    esac
    echo "$verb $EPOCHREALTIME $arg" >>events.txt
  done
  wait $SP; echo $? >sim.rc
  nap 0.3
  kill -TERM $FW; wait $FW; echo $? >fw.rc
  kill -INT $CD; wait $CD 2>/dev/null
  read -r TX1 </sys/class/net/vcan0/statistics/tx_packets 2>/dev/null && echo "$TX0 $TX1" >vcan0_tx_packets.txt
  mv candump-*.log run.log
  echo "fault_campaign_guest: row $id done" >&2
  cd "$O"
}

# The stall probe beside the whole campaign: the platform's own stalls, for
# judging a slip or an overrun (platform_stalls.py).
probe_start "$O/probe.txt"
# The plan on fd 7: the programs of a row must not inherit it as stdin.
while IFS=$'\t' read -r -u 7 id pad dur faults actions; do
  [ -n "$id" ] || continue
  [ "$faults" = - ] && faults=       # '-' = empty (tabs are IFS whitespace: empty fields collapse)
  [ "$actions" = - ] && actions=
  run_row "$id" "$pad" "$dur" "$faults" "$actions" </dev/null
done 7<plan.tsv
probe_stop
exit 0
