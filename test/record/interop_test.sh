#!/usr/bin/env bash
# Interop: files written by dfg, read by Foxglove's own JavaScript libraries.
#   interop_test.sh SAMPLE_WRITER SOURCE_DIR WORK_DIR
# Installs @mcap/core, @foxglove/omgidl-parser, @foxglove/omgidl-serialization and fzstd with npm
# into WORK_DIR/npm (once). Exits 77 (ctest: skipped) when node/npm are missing or the packages
# cannot be installed (no network), saying so.
set -euo pipefail
writer=$1; src=$2; work=$3
mkdir -p "$work"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "SKIP: node and npm are not installed (apt-get install nodejs npm)"; exit 77
fi
npmdir="$work/npm"
if [ ! -f "$npmdir/node_modules/@mcap/core/package.json" ] || [ ! -f "$npmdir/node_modules/fzstd/package.json" ] ||
   [ ! -f "$npmdir/node_modules/@foxglove/omgidl-serialization/package.json" ]; then
  mkdir -p "$npmdir"
  [ -f "$npmdir/package.json" ] || echo '{"name":"dfg-mcap-interop","private":true}' > "$npmdir/package.json"
  if ! (cd "$npmdir" && timeout 300 npm install --no-audit --no-fund --loglevel=error \
          @mcap/core @foxglove/omgidl-parser @foxglove/omgidl-serialization fzstd >"$npmdir/install.log" 2>&1); then
    echo "SKIP: npm could not install the Foxglove packages (no network?); see $npmdir/install.log"
    tail -5 "$npmdir/install.log" || true
    exit 77
  fi
fi
export NODE_PATH="$npmdir/node_modules"
for comp in zstd none; do
  "$writer" "$work/sample_$comp.mcap" "$work/sample_$comp.json" "$comp"
  node "$src/interop_test.js" "$work/sample_$comp.mcap" "$work/sample_$comp.json"
done
