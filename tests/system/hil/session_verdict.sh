#!/bin/bash
# The verdict of one VM session booted by boot_sessions.sh: its console
# output, then run-vm.sh's exit status as this test's.
#   session_verdict.sh OUT
out=${1:?out dir}
[ -s "$out.rc" ] || { echo "session_verdict.sh: $out.rc missing: the session did not run (hil.boot_sessions)"; exit 1; }
cat "$out.out"
exit "$(cat "$out.rc")"
