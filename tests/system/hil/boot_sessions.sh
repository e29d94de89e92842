#!/bin/bash
# Boots the emulated flight computer's sessions side by side, one QEMU each
# (toolchain/vm/run-vm.sh), and keeps each session's console output and exit
# status for its own verdict test (session_verdict.sh: hil.bench,
# hil.systemd.boot).
#   boot_sessions.sh VM_DIR  IMAGE OUT SESSION TIMEOUT_S  [IMAGE OUT SESSION TIMEOUT_S ...]
# Writes OUT.out (run-vm.sh's output) and OUT.rc (its status). Exits 0 when
# every session ran to an end and left its status, whatever its verdict.
set -uo pipefail
vm=${1:?vm dir}; shift
outs=()
while [ $# -ge 4 ]; do
  img=$1 out=$2 session=$3 tmo=$4; shift 4
  rm -rf "$out" "$out.out" "$out.rc"
  mkdir -p "$(dirname "$out")"
  ( BINS_VM_TIMEOUT_S=$tmo "$vm/run-vm.sh" "$img" "$out" "$session" > "$out.out" 2>&1; echo $? > "$out.rc" ) &
  outs+=("$out")
done
[ $# = 0 ] || { echo "boot_sessions.sh: arguments come in fours (IMAGE OUT SESSION TIMEOUT_S)" >&2; exit 2; }
wait
rc=0
for o in "${outs[@]}"; do
  if [ -s "$o.rc" ]; then echo "boot_sessions: $o: run-vm.sh exit $(cat "$o.rc")"
  else echo "boot_sessions: $o: no exit status recorded"; rc=1; fi
done
exit $rc
