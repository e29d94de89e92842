# Sourced by the vcan guest scripts: how bins-fw and its platform references
# run (platform_stalls.py and latency_report.py judge with them).
#   BINS_FW_RT_PRIO   bins-fw's SCHED_FIFO priority ([runtime] rt_priority), as in flight
#   BINS_REF_PRIO     the references' SCHED_FIFO priority: one above bins-fw, so
#                     they see every stall that can delay it from outside and
#                     never the firmware's own time
#   probe_start FILE  starts the stall probe (PROBE_PID): cyclictest every 5 ms,
#                     CLOCK_REALTIME (candump's clock), every wake-up more than
#                     1 ms late recorded with its time. Start it before bins-fw
#                     and stop it after bins-fw exited: the judge needs it over
#                     every tick (FILE.span: when it measured). It returns once
#                     the probe's SCHED_FIFO thread has woken PROBE_WARM_WAKES
#                     times, not after a fixed sleep: a program start in UML
#                     takes 0.1-0.3 s idle and over 3 s on a loaded host (seen:
#                     a span begun 0.5 s after launch, the first wake-up 3.3 s
#                     later, and a firmware slip in between judged as having no
#                     stall beside it). Returns 1 (FILE.span without a start)
#                     when the probe is not measuring within PROBE_START_S
#   probe_stop        stops it (SIGINT: it prints its summary and spikes)
BINS_FW_RT_PRIO=50
BINS_REF_PRIO=$((BINS_FW_RT_PRIO + 1))
PROBE_WARM_WAKES=20 PROBE_START_S=30
probe_start() {
  PROBE_FILE=$1
  echo "launch $EPOCHREALTIME" >"$1.span"
  cyclictest -m -p "$BINS_REF_PRIO" -i 5000 -q -c 1 --spike=1000 --spike-nodes=400000 >"$1" 2>&1 &
  PROBE_PID=$!
  local i
  for ((i = 0; i < PROBE_START_S * 20; i++)); do
    _probe_wakes "$PROBE_PID"
    if [ "$PROBE_WAKES" -ge "$PROBE_WARM_WAKES" ]; then
      echo "start $EPOCHREALTIME" >>"$1.span"
      return 0
    fi
    kill -0 "$PROBE_PID" 2>/dev/null || break
    _nap 0.05
  done
  echo "probe_start: cyclictest (pid $PROBE_PID) not measuring after ${PROBE_START_S} s ($PROBE_WAKES wake-ups)" >&2
  echo "nostart $EPOCHREALTIME" >>"$1.span"
  return 1
}
# PROBE_WAKES: wake-ups so far of the SCHED_FIFO thread of process $1 at
# BINS_REF_PRIO (its voluntary context switches: one per sleep), 0 while it
# has none. Builtins only and no command substitution: polling does not fork.
_probe_wakes() {
  local t f k v
  for t in /proc/"$1"/task/*; do
    read -r -a f <"$t/stat" 2>/dev/null || continue
    # stat fields 40 and 41 (rt_priority, policy); comm "cyclictest" has no spaces
    [ "${f[39]:-}" = "$BINS_REF_PRIO" ] && [ "${f[40]:-}" = 1 ] || continue
    while read -r k v; do [ "$k" = voluntary_ctxt_switches: ] && { PROBE_WAKES=$v; return; }; done <"$t/status"
  done
  PROBE_WAKES=0
}
probe_stop() {
  echo "stop $EPOCHREALTIME" >>"$PROBE_FILE.span"
  kill -INT "$PROBE_PID" 2>/dev/null; wait "$PROBE_PID"
}
#   fw_ready ERR_FILE waits (up to 5 s, without forking) until bins-fw has
#                     opened its CAN socket (its "socketcan" line), so the
#                     sensor does not send before the firmware listens: a
#                     start-up takes 0.3-2 s in UML on a loaded host
fw_ready() {
  _await_line "$1" '*: socketcan *' 100 && return 0
  echo "fw_ready: no socketcan line in $1 after 5 s" >&2
  return 1
}
#   sim_started ERR_FILE waits (up to 10 s, without forking) for bins-gyro-sim's
#                     "first sample unix_s=T" line and sets SIM_T0_US = T in us:
#                     actions timed from the first sample, not from the launch
#                     (0.3-3 s in UML on a loaded host: a command meant for
#                     after lift-off otherwise lands on the pad)
sim_started() {
  if ! _await_line "$1" '*: first sample unix_s=*' 200; then
    echo "sim_started: no 'first sample' line in $1 after 10 s" >&2
    return 1
  fi
  local t=${AWAIT_LINE##*unix_s=}
  SIM_T0_US=$(( ${t%.*} * 1000000 + 10#${t#*.} ))
}
# _await_line FILE GLOB N: waits up to N x 50 ms for a line of FILE matching
# GLOB and sets AWAIT_LINE to it; 1 when none came.
_await_line() {
  local i line
  for ((i = 0; i < $3; i++)); do
    if [ -e "$1" ]; then
      while IFS= read -r line; do
        # shellcheck disable=SC2053  # $2 is a glob
        [[ $line == $2 ]] && { AWAIT_LINE=$line; return 0; }
      done <"$1"
    fi
    _nap 0.05
  done
  return 1
}
# nap S: sleeps S s without a fork (a fork+exec costs 0.1-0.3 s in UML and
# would smear injection times): a timed read on a fifo of this shell's own
# that nobody writes; sleep(1) if the fifo cannot be made. The helpers here
# call _nap, so a guest may redefine nap for its own waits.
_nap() {
  [ -n "${_NAP_FD:-}" ] || { mkfifo "/run/probe-nap.$$" 2>/dev/null && exec {_NAP_FD}<>"/run/probe-nap.$$"; } ||
    _NAP_FD=none
  if [ "$_NAP_FD" = none ]; then sleep "$1"; else read -r -t "$1" -u "$_NAP_FD"; fi
}
nap() { _nap "$1"; }
