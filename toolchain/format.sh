#!/usr/bin/env bash
# Formats every C/C++ source and header under firmware/, hal/, sim_hal/ and
# tests/ in place with the root .clang-format (Debian 12's clang-format 14).
# With --check it changes nothing and fails listing the files that are not
# formatted (the ctest test lint.clang_format).
#
#   toolchain/format.sh            reformat the tree (then review and commit)
#   toolchain/format.sh --check    list unformatted files, exit 1 if any
#
# CLANG_FORMAT overrides the binary. There are no generated or third-party
# sources under these directories; a file that must keep its own layout gets
# `// clang-format off` / `// clang-format on` around the part concerned.
set -euo pipefail
cd "$(dirname "$0")/.."

check=0
case "${1:-}" in
  --check) check=1 ;;
  "") ;;
  *) echo "format.sh: unknown option '$1' (usage: format.sh [--check])" >&2; exit 2 ;;
esac

cf=${CLANG_FORMAT:-clang-format}
if ! command -v "$cf" >/dev/null; then
  echo "format.sh: $cf not found (Debian 12: toolchain/setup.sh installs clang-format)" >&2
  exit 2
fi

mapfile -t files < <(find firmware hal sim_hal tests -type f \
  \( -name '*.cpp' -o -name '*.hpp' -o -name '*.c' -o -name '*.h' \) | LC_ALL=C sort)
if [ "${#files[@]}" -eq 0 ]; then
  echo "format.sh: no sources found" >&2
  exit 2
fi

if [ "$check" = 0 ]; then
  printf '%s\0' "${files[@]}" | xargs -0 -n 16 -P 2 "$cf" -i --style=file
  echo "format.sh: formatted ${#files[@]} files"
  exit 0
fi

# --dry-run --Werror reports every unformatted line as file:line:col: error;
# the summary keeps one line per file.
log=$(mktemp); trap 'rm -f "$log"' EXIT
status=0
printf '%s\0' "${files[@]}" | xargs -0 -n 16 -P 2 "$cf" --dry-run --Werror --style=file 2>"$log" || status=$?
mapfile -t bad < <(sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: .*/\1/p' "$log" | LC_ALL=C sort -u)
if [ "$status" -ne 0 ] || [ "${#bad[@]}" -ne 0 ]; then
  if [ "${#bad[@]}" -eq 0 ]; then cat "$log" >&2; echo "format.sh: clang-format failed" >&2; exit 1; fi
  echo "format.sh: ${#bad[@]} of ${#files[@]} files are not formatted (toolchain/format.sh fixes them):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "format.sh: all ${#files[@]} files formatted"
