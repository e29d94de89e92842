# The systemd session of the emulated flight computer, run as root by
# bins-hil-session.service once the boot is done. systemd is PID 1; bins-fw
# runs as the product's bins-fw.service (enabled at boot) on can0, the
# simulated gyro (bins-hil-gyro) and a recorder of the firmware's frames
# (bins-hil-candump, /run/bins-hil/bus.log) on can1.
#
# The session does what the unit must survive, in this order: a hung loop
# (SIGSTOP: only systemd's watchdog can end it), two crashes (SIGSEGV,
# SIGABRT: Restart=on-failure), a crash in flight (lift-off by CAN command,
# SIGKILL 10 s later: the restarted process must resume from its restart
# record), a clean `systemctl stop` (no restart), then
# the real-time config without and with the RT drop-in. It records the
# evidence for the host: phase marks (events.txt: name, CLOCK_REALTIME,
# uptime, pid), `systemctl show` and /proc/<pid>/status|stat per phase, the
# unit's journal (JSON), the bus log, passwd/group. The host judges them
# (tests/system/hil/systemd_hil_check.py, one ctest per claim); the checks here are
# only that the evidence could be exported (what the unit did is the judges'
# call, so a broken unit fails the claim it breaks, not the boot).
#
# To see the judges fail: bins.dropin=KEY=VALUE[,KEY=VALUE...] on the kernel
# command line (BINS_VM_APPEND) adds those [Service] settings to
# bins-fw.service before the session (e.g. WatchdogSec=0, Restart=no).
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
. /etc/bins/vm/session-lib.sh
U=bins-fw.service
D=/run/bins-hil; mkdir -p $D
EV=$D/events.txt; : > $EV
t0=$(uptime_s)
# The host maps guest CLOCK_REALTIME to its own clock (QEMU start) by this line.
echo "BINS-VM-CLOCK realtime=$EPOCHREALTIME uptime=$t0"
mark() { echo "$1 $EPOCHREALTIME $(uptime_s) ${2:-}" >> $EV; echo "== $1 ${2:-} (t=$(uptime_s))"; }
main_pid() { systemctl show $U -p MainPID --value; }
snapshot() {  # NAME: the unit's state and its main process's, for the host
  systemctl show $U -p MainPID -p ActiveState -p SubState -p Result -p NRestarts -p ExecMainCode \
    -p ExecMainStatus -p ExecMainStartTimestampMonotonic -p WatchdogUSec -p RestartUSec \
    -p TimeoutAbortUSec -p TimeoutStopUSec -p WatchdogSignal -p InvocationID > $D/$1.show
  p=$(sed -n 's/^MainPID=//p' $D/$1.show)
  if [ "$p" != 0 ] && [ -r /proc/$p/status ]; then
    cp /proc/$p/status $D/$1.status; cp /proc/$p/stat $D/$1.stat; cp /proc/$p/limits $D/$1.limits
  fi
  sed -n 's/^\(MainPID\|ActiveState\|NRestarts\|Result\)=/\1=/p' $D/$1.show | tr '\n' ' '; echo
}
# Frames of the firmware (BinsStatus, 0x212) on can1: N of them within S
# seconds. Blocks in candump: nothing polls beside the restarting firmware
# on the VM's one emulated CPU.
frames() { [ "$(candump -n "$1" -T $(($2 * 1000)) can1,212:7FF | wc -l)" -ge "$1" ]; }
# Kill the main process with SIG, wait for its successor's first RESUME
# frames, let it publish for a while, record. A frame seen while the unit
# still names the old (or no) main process may be one of the old process's
# still on the bus, so the wait goes on frame by frame until systemd names
# a new main process (it starts one only once the old one is reaped).
# Without a successor after MAX_S, a stopped process is continued so that
# the next phases still have a firmware.
RESUME=10
kill_and_wait() {  # NAME SIG MAX_S
  old=$(main_pid)
  mark "$1" "$old"
  if [ "$old" = 0 ]; then echo "NOTE: $U has no main process"; mark "$1.back" 0; return; fi
  kill -"$2" "$old"
  limit=$(( $(date +%s) + $3 ))
  new=$old
  while [ "$new" = "$old" ] || [ "$new" = 0 ]; do
    left=$(( limit - $(date +%s) ))
    if [ "$left" -le 0 ] || ! frames 1 "$left"; then
      echo "NOTE: no frame of a successor of $old within $3 s"; kill -CONT "$old" 2>/dev/null; break
    fi
    new=$(main_pid)
  done
  if [ "$new" != "$old" ] && [ "$new" != 0 ]; then
    frames $RESUME $(( limit - $(date +%s) + 1 )) ||
      echo "NOTE: successor $new published fewer than $RESUME frames within $3 s"
  fi
  mark "$1.back" "$(main_pid)"
  sleep 2
  snapshot "$1"
}

dropin=$(sed -n 's/.*bins\.dropin=\([^ ]*\).*/\1/p' /proc/cmdline)
if [ -n "$dropin" ]; then
  step "fault injection: $dropin"
  mkdir -p /etc/systemd/system/bins-fw.service.d
  { echo "[Service]"; echo "$dropin" | tr ',' '\n'; } > /etc/systemd/system/bins-fw.service.d/zz-inject.conf
  systemctl daemon-reload; systemctl restart $U
fi

step "boot: bins-fw.service started by systemd"
echo "$U: $(systemctl is-active $U)"
systemctl --no-pager --failed --plain > $D/failed.txt 2>&1; cat $D/failed.txt
sleep 2
snapshot boot

step "hung loop: SIGSTOP, systemd's watchdog ends and restarts it"
kill_and_wait wd STOP 30

step "crash: SIGSEGV, Restart=on-failure"
kill_and_wait segv SEGV 20
step "crash: SIGABRT, Restart=on-failure"
kill_and_wait abrt ABRT 20

step "crash in flight: lift-off (CAN command), SIGKILL 10 s later, resumed from the restart record"
# BinsCommand: code 1 (lift-off), key 0xB1, ~code, CRC-8/SAE-J1850 over data id 0x04 and bytes 0..2.
# The fifth start of the unit in the session: StartLimitBurst=5 still allows it.
mark liftoff "$(main_pid)"
cansend can1 300#01B1FE05
sleep 10
cp /run/bins-fw/restart.rec $D/restart.rec 2>/dev/null || echo "NOTE: no /run/bins-fw/restart.rec"
kill_and_wait flight KILL 20

step "clean stop: systemctl stop, no restart"
mark stop "$(main_pid)"
systemctl stop $U
mark stopped
sleep 2.5   # RestartSec (1 s) + 1.5 s: a restart would have begun by now
snapshot stop

step "the same bins-fw started bare (no systemd, no sandbox): exec to exit after one tick"
# How much of the service's exec-to-READY time is bins-fw's own start-up
# (three runs: the host's load makes single figures noisy).
for i in 1 2 3; do
  mark bare$i ""
  bins-fw --config /etc/bins/bins.toml --once 1 2> $D/bare.err
  mark bare$i.end "$?"
done

step "real-time config, no drop-in: warned, normal scheduling, no capability"
# The session's own starts (4 so far) must not meet StartLimitBurst=5.
systemctl reset-failed $U
printf '\n[runtime]\nrt_priority = 50\nlock_memory = true\n' >> /etc/bins/bins.toml
mark rt0 ""
systemctl start $U
sleep 1.5
snapshot rt0

step "real-time config with the RT drop-in: SCHED_FIFO 50, memory locked, CAP_SYS_NICE only"
mkdir -p /etc/systemd/system/bins-fw.service.d
cp /usr/share/bins/systemd/bins-fw-rt.conf /etc/systemd/system/bins-fw.service.d/rt.conf
systemctl daemon-reload
systemctl reset-failed $U
mark rt1 ""
systemctl restart $U
sleep 1.5
snapshot rt1
mark rt1.stop "$(main_pid)"
systemctl stop $U

step "evidence to the host"
systemctl stop bins-hil-candump.service   # candump flushes the log on SIGTERM
journalctl -u $U -o json --output-fields=MESSAGE,PRIORITY,_PID,_COMM,SYSLOG_IDENTIFIER,UNIT,_SYSTEMD_UNIT,MESSAGE_ID,EXIT_CODE,EXIT_STATUS,INVOCATION_ID,_SYSTEMD_INVOCATION_ID \
  > $D/journal.json
journalctl -u $U -o short-monotonic --no-pager > $D/journal.txt
journalctl -b -o short-monotonic --no-pager > $D/boot-journal.txt
cp /etc/passwd /etc/group $D/
chk test -s $D/bus.log
chk grep -q MESSAGE $D/journal.json
gzip -f $D/bus.log $D/journal.json $D/boot-journal.txt
for f in $D/*; do export_file "$(basename "$f")" "$f"; done
echo "BINS-VM-DONE fails=$fail session=systemd session_s=$(echo "$(uptime_s) $t0" | awk '{print $1-$2}') uptime=$(uptime_s)"
poweroff -f
