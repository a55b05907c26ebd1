#!/usr/bin/env bash
# The repository's C++ against its .clang-format (Google style, 100 columns).
#
#   tools/check_format.sh          list every file clang-format would change; exit 1 if any
#   tools/check_format.sh --fix    reformat them in place
#
# Files: every tracked .cpp/.hpp/.h (git ls-files; fuzz corpora are data). A line that stays over
# 100 columns after formatting (a raw string clang-format must not break) is reported too.
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=${CLANG_FORMAT:-$(command -v clang-format || command -v clang-format-14 || true)}
if [ -z "$fmt" ]; then
  echo "check_format: clang-format not found (Debian: apt-get install clang-format)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' | grep -v '/corpus/')
if [ "${1:-}" = "--fix" ]; then
  "$fmt" -i "${files[@]}"
  exit 0
fi
bad=0
# one clang-format for all files (a process per file took 45 s): it names each violation
# `file:line:col: error: code should be clang-formatted`
unformatted=$({ "$fmt" --dry-run -Werror "${files[@]}" 2>&1 || true; } |
              sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' | sort -u)
for f in $unformatted; do
  echo "not formatted: $f (tools/check_format.sh --fix)"
  bad=1
done
long=$(awk 'length > 100 { print FILENAME ":" FNR ": " length " columns" }' "${files[@]}")
if [ -n "$long" ]; then
  echo "$long"
  echo "lines over 100 columns (wrap them by hand: clang-format leaves raw strings alone)"
  bad=1
fi
[ $bad = 0 ] && echo "format: ${#files[@]} files clean"
exit $bad
