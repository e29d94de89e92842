#!/bin/bash
# ctest driver (host) of the soak: bins-fw + bins-gyro-sim on vcan0 inside one
# UML boot for DURATION_S (argument, else $SOAK_S, else 600) with faults
# sprinkled in, then the checks (soak.py) on the host.
#   soak.sh BIN_DIR OUT_DIR SRC_DIR [DURATION_S]          run it, then check
#   soak.sh --start BIN_DIR OUT_DIR SRC_DIR [DURATION_S]  run it in the background
#   soak.sh --check BIN_DIR OUT_DIR SRC_DIR [DURATION_S]  wait for it, then check
# The suite uses --start / --check (ctest soak.start, soak.vcan): the UML
# session runs beside the rest of the suite without holding a ctest slot, so
# the RUN_SERIAL tests are not held back for ten minutes.
#   1 hour:  bash tests/system/vcan/soak.sh build/host/bin /tmp/soak-1h . 3600
set -u
mode=run
case "${1:-}" in --start) mode=start; shift ;; --check) mode=check; shift ;; --session) mode=session; shift ;; esac
B=$1 O=$2 SRC=$3 D=${4:-${SOAK_S:-600}}
PY=/usr/bin/python3
session() {
  F=$($PY "$SRC/tests/system/vcan/soak.py" faults "$D") || return 1
  echo "$F" >"$O/faults.txt"
  echo "soak: $D s, faults $F"
  start=$(date +%s)
  UML_TIMEOUT=$((D + 90)) bash "$SRC/toolchain/uml/uml-run.sh" bash "$SRC/tests/system/vcan/soak_guest.sh" "$B" "$O" "$D" "$F" </dev/null
  rc=$?
  echo "soak: UML session $(( $(date +%s) - start )) s (rc $rc)"
  return $rc
}
case $mode in
  start)
    rm -rf "$O"; mkdir -p "$O"
    # Detached from ctest's process group and output pipe; bounded by UML_TIMEOUT.
    setsid bash "$0" --session "$B" "$O" "$SRC" "$D" </dev/null >/dev/null 2>&1 &
    echo "soak: started in the background ($D s), output in $O"
    exit 0 ;;
  check)
    limit=$(( $(date +%s) + D + 300 ))
    until [ -e "$O/session.rc" ]; do
      [ "$(date +%s)" -lt "$limit" ] || { echo "soak: no session result in $O after the time limit"; cat "$O/session.log" 2>/dev/null; exit 1; }
      [ -d "$O" ] || { echo "soak: $O missing (soak.start not run?)"; exit 1; }
      sleep 2
    done
    cat "$O/session.log"
    rc=$(cat "$O/session.rc") ;;
  session)
    session >"$O/session.log" 2>&1; echo $? >"$O/session.rc"
    exit 0 ;;
  run)
    rm -rf "$O"; mkdir -p "$O"
    session; rc=$? ;;
esac
[ "$rc" = 0 ] || { echo "soak: UML run failed (rc $rc)"; exit 1; }
# The check lines also go to $O/report.txt (toolchain/make-results.py reads it).
$PY "$SRC/tests/system/vcan/soak.py" check "$O" --dbc "$SRC/firmware/protocol/bins.dbc" | tee "$O/report.txt"
exit "${PIPESTATUS[0]}"
