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
for f in "${files[@]}"; do
  if ! "$fmt" --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "not formatted: $f (tools/check_format.sh --fix)"
    bad=1
  fi
done
long=$(awk 'length > 100 { print FILENAME ":" FNR ": " length " columns" }' "${files[@]}")
if [ -n "$long" ]; then
  echo "$long"
  echo "lines over 100 columns (wrap them by hand: clang-format leaves raw strings alone)"
  bad=1
fi
[ $bad = 0 ] && echo "format: ${#files[@]} files clean"
exit $bad
