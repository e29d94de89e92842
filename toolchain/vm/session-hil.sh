# The HIL bench session (sourced by /init after session-base.sh, which left
# can0/can1 up at 500 kbit/s, vcan0 up and the platform's jitter line in
# /tmp/jitter.txt): bins-fw on can0, bins-bench on can1 playing the hil-vm
# scenario (gyro + faults, lift-off via PL061 line 3 from the host, flags read
# back through debugfs), then the bench's bad-input cases.
CFG=${BINS_HIL_CONFIG:-/etc/bins/vm/bins-hil.toml}
if [ -z "${BINS_HIL_SCENARIO:-}" ]; then
  if grep -q '^\[gpio\]' "$CFG"; then SCN=/usr/share/bins/bench/hil-vm.toml
  else
    SCN=/usr/share/bins/bench/hil-vm-can.toml
    echo "NOTE: $CFG has no [gpio] section: lift-off by CAN command, no GPIO read-back"
  fi
else SCN=$BINS_HIL_SCENARIO; fi

step "bins-fw on can0"
chk test -x /usr/bin/bins-fw -a -x /usr/bin/bins-bench
metric bins_fw_stripped_bytes "$(stat -c %s /usr/bin/bins-fw)"
# UTC of the flight: the visibility flags of toolchain/vm/etc/bins-hil.toml
# have four scheduled edges 12-47 s after this instant (bins-bench recomputes
# and judges them). Both programs read this same clock.
chk date -u -s "${BINS_HIL_UTC:-2026-12-15 01:28:16}"
fw_t0=$(uptime_s)
bins-fw --config "$CFG" --iface can0 > /tmp/fw.log 2>&1 & fw=$!
# Up when it holds its GPIO lines (gpio configured) or after 1 s.
n=0; until gpioinfo gpiochip0 2>/dev/null | grep -q '"bins-fw"' || [ $n -ge 10 ]; do sleep 0.1; n=$((n+1)); done
chk kill -0 $fw
if grep -q '^\[gpio\]' "$CFG"; then
  gpioinfo gpiochip0
  chk sh -c "gpioinfo gpiochip0 | grep -q 'line   3:.*\"bins-fw\".*input'"
  chk sh -c "gpioinfo gpiochip0 | grep -q 'line   0:.*\"bins-fw\".*output'"
fi

step "bins-bench on can1: scenario $(basename "$SCN")"
bins-bench run --iface can1 --config "$CFG" --scenario "$SCN" --out /tmp/bench \
  --floor-from /tmp/jitter.txt --floor-concurrent -q > /tmp/bench.txt 2>/tmp/bench.err; rc=$?
cat /tmp/bench.err /tmp/bench.txt
chk test "$rc" = 0
fw_t1=$(uptime_s)
rss=$(awk '/^VmRSS/ {print $2}' /proc/$fw/status 2>/dev/null)
metric bins_fw_rss_kb "${rss:-none} after_s=$(echo "$fw_t1 $fw_t0" | awk '{printf "%.0f", $1-$2}')"
metric bins_fw_hwm_kb "$(awk '/^VmHWM/ {print $2}' /proc/$fw/status 2>/dev/null)"
chk kill -TERM $fw
wait $fw; fwrc=$?
tail -3 /tmp/fw.log
chk test "$fwrc" = 0
for f in report.json report.md errors.svg period.svg ticks.csv samples.csv; do
  [ -e /tmp/bench/$f ] && export_file "$f" /tmp/bench/$f
done

step "bad input: no firmware answering"
expect_bench_fail() {  # name pattern max_s args...
  name=$1 pat=$2 max=$3; shift 3
  s0=$(uptime_s)
  timeout 60 bins-bench run --config "$CFG" --scenario "$SCN" --out /tmp/bad-$name -q "$@" > /tmp/bad.txt 2>&1; r=$?
  s=$(echo "$(uptime_s) $s0" | awk '{printf "%.1f", $1-$2}')
  grep -m1 -E 'bins-bench: |BENCH' /tmp/bad.txt
  echo "bench exit $r after ${s}s (limit ${max}s)"
  [ "$r" = 2 ] && grep -q "$pat" /tmp/bad.txt && awk -v s="$s" -v m="$max" 'BEGIN { exit !(s <= m) }'
}
chk expect_bench_fail nofw 'no firmware answering' 15 --iface can1

step "bad input: wrong interface name"
chk expect_bench_fail noif "interface 'can7' does not exist" 5 --iface can7

step "bad input: interface down"
ip link set can1 down
chk expect_bench_fail down "interface 'can1' is down" 5 --iface can1
ip link set can1 up

step "bad input: bitrate mismatch (error frames, controller error-passive)"
# QEMU's CAN bus does not model bit timing, so a wrong bitrate cannot produce
# error frames here; they are injected on vcan0 as a mismatched controller
# reports them (CAN_ERR_CRTL, RX/TX error-passive), while no firmware answers.
( while :; do cansend vcan0 20000004#0030000000000000; sleep 0.05; done ) & inj=$!
chk expect_bench_fail bitrate 'bitrate mismatch' 10 --iface vcan0
kill $inj; wait $inj 2>/dev/null
