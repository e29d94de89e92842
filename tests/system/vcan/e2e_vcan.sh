#!/bin/bash
# ctest driver (host): one UML boot per scenario, then the independent
# analysis of the recorded log on the host.
#   e2e_vcan.sh SCENARIO BIN_DIR OUT_ROOT SRC_DIR BINS_REPLAY
set -u
S=$1 B=$2 R=$3 SRC=$4 REPLAY=$5
O=$R/$S
rm -rf "$O"; mkdir -p "$O"
if [ "$S" = qemu ]; then
  # aarch64 bins-fw of the cross build (tests/system/cross) under qemu-user inside UML
  export E2E_FW_PREFIX="qemu-aarch64 -L /usr/aarch64-linux-gnu" E2E_FW_BIN=${6:?aarch64 bins-fw path}
  [ -x "$E2E_FW_BIN" ] || { echo "e2e_vcan: $E2E_FW_BIN missing (cross build not run?)"; exit 1; }
fi
UML_TIMEOUT=${UML_TIMEOUT:-120} bash "$SRC/toolchain/uml/uml-run.sh" bash "$SRC/tests/system/vcan/e2e_guest.sh" "$S" "$B" "$O" </dev/null
rc=$?
[ $rc = 0 ] || { echo "e2e_vcan: UML run failed (rc $rc)"; exit 1; }
args=()
if [ "$S" = nominal ] || [ "$S" = faults ]; then
  # Exact replay of the candump log from the log alone (no option but the
  # config): exit 0 exact, 3 differs (analyze_run.py reports and fails then).
  "$REPLAY" "$O/run.log" --config "$O/fw.toml" --out "$O/replay.csv" --frames-out "$O/replay.log" 2>"$O/replay.err"
  rc=$?
  cat "$O/replay.err"
  [ $rc = 0 ] || [ $rc = 3 ] || { echo "bins-replay failed (rc $rc)"; exit 1; }
  args=(--replay-frames "$O/replay.log" --replay-report "$O/replay.err")
fi
# The verdict stays beside the run's evidence, pass or fail: $O/report.txt
# (toolchain/make-results.py reads it).
/usr/bin/python3 "$SRC/tests/system/vcan/analyze_run.py" "$S" "$O" --dbc "$SRC/firmware/protocol/bins.dbc" "${args[@]}" 2>&1 \
  | tee "$O/report.txt"
exit "${PIPESTATUS[0]}"
