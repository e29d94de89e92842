#!/usr/bin/env bash
# Runs one libFuzzer binary for a bounded time on a scratch copy of its seed
# corpus. Usage: run_fuzzer.sh FUZZER SEED_DIR WORK_DIR SECONDS
# Fails (non-zero) on a crash, leak, sanitizer report, timeout or OOM; the
# reproducer (crash-*/leak-*/timeout-*/oom-*) and fuzz.log stay in WORK_DIR.
set -euo pipefail
fuzzer=$1 seeds=$2 work=$3 secs=$4
[[ -x $fuzzer ]] || { echo "missing fuzzer $fuzzer" >&2; exit 1; }
[[ -n $(ls -A "$seeds" 2>/dev/null) ]] || { echo "empty seed corpus $seeds" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work/corpus"
cp "$seeds"/* "$work/corpus/"
cd "$work"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
set +e
"$fuzzer" -max_total_time="$secs" -timeout=10 -rss_limit_mb=1024 -max_len=4096 \
  -print_final_stats=1 "$work/corpus" >fuzz.log 2>&1
rc=$?
set -e
tail -n 12 fuzz.log
if [[ $rc -ne 0 ]] || ls crash-* leak-* timeout-* oom-* >/dev/null 2>&1; then
  echo "FUZZER FAILED (rc=$rc); log and reproducer in $work" >&2
  grep -m 40 -E "ERROR|SUMMARY|runtime error|#[0-9]+ 0x" fuzz.log >&2 || true
  exit 1
fi
runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' fuzz.log | grep -oE '[0-9]+$' || echo 0)
echo "fuzz $(basename "$fuzzer"): $runs executions in ${secs}s, no findings"
[[ $runs -gt 0 ]] || { echo "fuzzer executed nothing" >&2; exit 1; }
