#!/bin/bash
# ctest driver (host) of the soak: bins-fw + bins-gyro-sim on vcan0 inside one
# UML boot for DURATION_S (argument, else $SOAK_S, else 600) with faults
# sprinkled in, then the checks (soak.py) on the host.
#   soak.sh BIN_DIR OUT_DIR SRC_DIR [DURATION_S]
#   1 hour:  SOAK_S=3600 ctest --test-dir build/host -L soak    (or bash tests/can/soak.sh ... 3600)
set -u
B=$1 O=$2 SRC=$3 D=${4:-${SOAK_S:-600}}
PY=/usr/bin/python3
rm -rf "$O"; mkdir -p "$O"
F=$($PY "$SRC/tests/can/soak.py" faults "$D") || exit 1
echo "$F" >"$O/faults.txt"
echo "soak: $D s, faults $F"
start=$(date +%s)
UML_TIMEOUT=$((D + 90)) bash "$SRC/toolchain/uml/uml-run.sh" bash "$SRC/tests/can/soak_guest.sh" "$B" "$O" "$D" "$F" </dev/null
rc=$?
echo "soak: UML session $(( $(date +%s) - start )) s (rc $rc)"
[ $rc = 0 ] || { echo "soak: UML run failed (rc $rc)"; exit 1; }
exec $PY "$SRC/tests/can/soak.py" check "$O" --dbc "$SRC/firmware/protocol/bins.dbc"
