#!/usr/bin/env bash
# Runs clang-tidy (root .clang-tidy, Debian 12's clang-tidy 14) over the
# translation units of firmware/ and hal/ in a build tree's
# compile_commands.json, two at a time; every finding is an error (the ctest
# test lint.clang_tidy). Diagnostics in headers are reported for the
# project's own firmware/ and hal/ headers only.
#
#   toolchain/tidy.sh [build-dir]     default build/host; exit 1 on any finding
#
# RUN_CLANG_TIDY / CLANG_TIDY override the binaries; TIDY_JOBS the parallelism.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$src/build/host}" && pwd)
rct=${RUN_CLANG_TIDY:-run-clang-tidy}
ct=${CLANG_TIDY:-clang-tidy}
for t in "$rct" "$ct"; do
  if ! command -v "$t" >/dev/null; then
    echo "tidy.sh: $t not found (Debian 12: toolchain/setup.sh installs clang-tidy)" >&2
    exit 2
  fi
done
if [ ! -f "$build/compile_commands.json" ]; then
  echo "tidy.sh: $build/compile_commands.json missing (configure with CMAKE_EXPORT_COMPILE_COMMANDS=ON)" >&2
  exit 2
fi

# Path regexes anchored at this source tree (sim_hal/ and tests/ excluded).
esc=$(printf '%s' "$src" | sed 's/[][\.*^$+?(){}|/]/\\&/g')
files="^$esc/(firmware|hal)/"
n=$(python3 - "$build/compile_commands.json" "$files" <<'PY'
import json, os, re, sys
rx = re.compile(sys.argv[2])
db = json.load(open(sys.argv[1]))
print(len({os.path.normpath(os.path.join(e['directory'], e['file'])) for e in db
           if rx.search(os.path.normpath(os.path.join(e['directory'], e['file'])))}))
PY
)
if [ "$n" -eq 0 ]; then
  echo "tidy.sh: no firmware/ or hal/ translation unit in $build/compile_commands.json" >&2
  exit 2
fi

log=$(mktemp); trap 'rm -f "$log"' EXIT
status=0
# -Wno-error: the build's -Werror would make clang's warnings errors that
# .clang-tidy cannot select; WarningsAsErrors makes the selected ones fail.
"$rct" -clang-tidy-binary "$(command -v "$ct")" -p "$build" -j "${TIDY_JOBS:-2}" -quiet -extra-arg=-Wno-error \
  -header-filter "$files" "$files" 2>&1 | sed 's/\x1b\[[0-9;]*m//g' >"$log" || status=$?
# Findings, once each (a header's finding repeats for every unit including it).
mapfile -t found < <(grep -E '^[^ ]+:[0-9]+:[0-9]+: (warning|error): ' "$log" | LC_ALL=C sort -u)
if [ "$status" -ne 0 ] || [ "${#found[@]}" -ne 0 ]; then
  if [ "${#found[@]}" -eq 0 ]; then cat "$log"; echo "tidy.sh: clang-tidy failed" >&2; exit 1; fi
  grep -vE ' -p=|warnings? generated|^Suppressed|^Use -header-filter|^[0-9]+ warnings? treated as errors' "$log" || true
  echo
  echo "tidy.sh: ${#found[@]} finding(s) in $n translation units, by check:"
  printf '%s\n' "${found[@]}" | sed -n 's/.*\[\([^],]*\).*\]$/\1/p' | sort | uniq -c | sort -rn
  exit 1
fi
echo "tidy.sh: no findings in $n translation units"
