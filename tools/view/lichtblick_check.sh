#!/usr/bin/env bash
# Opens dfg's live view and a view recording in Lichtblick itself (the web build, in headless
# Chromium) and takes a screenshot of each: the check that the channels display in the app, not
# only in Foxglove's libraries (test/view). Not part of CI: it needs the network (Lichtblick's
# sources and about 1.3 GB of npm packages) and takes about 6 minutes on the 2-core VM.
#
#   tools/view/lichtblick_check.sh [OUT_DIR]      (default /tmp/dfg_lichtblick)
#
# Environment: LICHTBLICK_DIR (a Lichtblick checkout; cloned into OUT_DIR when unset), GRAPH
# (default graphs/collision_avoidance.yaml), BUILD_DIR (default build).
# Needs: node and npm (Debian's nodejs npm), git, chromium, woff2 and fonts-inter (Debian), and
# a built dfg. Writes OUT_DIR/live.png and OUT_DIR/recording.png.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=$(realpath -m "${1:-/tmp/dfg_lichtblick}")
build=${BUILD_DIR:-build}
graph=${GRAPH:-graphs/collision_avoidance.yaml}
mkdir -p "$out"
lb=${LICHTBLICK_DIR:-$out/lichtblick}
if [ ! -d "$lb" ]; then
  git clone --depth 1 https://github.com/Lichtblick-Suite/lichtblick.git "$lb"
fi
# Yarn 3 through corepack, fetched from the npm registry
export COREPACK_NPM_REGISTRY=${COREPACK_NPM_REGISTRY:-https://registry.npmjs.org}
export COREPACK_ENABLE_DOWNLOAD_PROMPT=0 ELECTRON_SKIP_BINARY_DOWNLOAD=1 PUPPETEER_SKIP_DOWNLOAD=1
corepack enable
(
  cd "$lb"
  # A snapshot without Git LFS has pointer files in place of the yarn plugins and the fonts:
  # install without the (optional) plugins, and put real fonts in place of the pointers (Inter
  # from Debian; DejaVu Sans Mono for IBM Plex Mono, which Debian does not package), or the app
  # stops at its first font load ("NetworkError").
  if head -c 40 .yarn/plugins/@yarnpkg/plugin-typescript.cjs 2>/dev/null | grep -q git-lfs; then
    python3 - <<'PY'
s = open('.yarnrc.yml').read()
if 'plugins:' in s:
    s = s[:s.index('plugins:')] + s[s.index('yarnPath:'):]
    open('.yarnrc.yml', 'w').write(s)
PY
  fi
  for f in packages/suite-base/src/styles/assets/*.woff2; do
    head -c 40 "$f" | grep -q git-lfs || continue
    b=$(basename "$f" .woff2)
    case $b in
      PlexMono*) src=/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf ;;
      *) src=/usr/share/fonts/opentype/inter/$b.otf ;;
    esac
    tmp=$(mktemp -d)
    cp "$src" "$tmp/$b.${src##*.}"
    woff2_compress "$tmp/$b.${src##*.}" >/dev/null
    cp "$tmp/$b.woff2" "$f"
    rm -rf "$tmp"
  done
  [ -d node_modules ] || yarn install
  [ -f web/.webpack/index.html ] || yarn run web:build:prod
)
# The app with dfg's layout as its default (the placeholder Lichtblick's Docker image fills)
site=$out/site
rm -rf "$site" && cp -r "$lb/web/.webpack" "$site"
python3 - "$site/index.html" tools/view/dfg_layout.json <<'PY'
import sys
page, layout = sys.argv[1], open(sys.argv[2]).read()
s = open(page).read()
s = s.replace('/*LICHTBLICK_SUITE_DEFAULT_LAYOUT_PLACEHOLDER*/', layout)
open(page, 'w').write(s)
PY
[ -d "$out/npm/node_modules/playwright-core" ] ||
  (mkdir -p "$out/npm" && cd "$out/npm" && npm install --silent --no-audit --no-fund playwright-core@1)
"$build/bin/dfg" run "$graph" --duration 20 --record "$site/flight.mcap" --profile view >/dev/null
python3 tools/view/serve_ranges.py "$site" 8090 &
server=$!
"$build/bin/dfg" run "$graph" --view 8765 --clock wall --view-wait 60 --duration 45 >"$out/live.log" 2>&1 &
run=$!
trap 'kill $server $run 2>/dev/null || true' EXIT
sleep 1
NODE_PATH="$out/npm/node_modules" node tools/view/screenshot.js \
  "http://127.0.0.1:8090/index.html?ds=foxglove-websocket&ds.url=ws://127.0.0.1:8765" "$out/live.png" 30
NODE_PATH="$out/npm/node_modules" node tools/view/screenshot.js \
  "http://127.0.0.1:8090/index.html?ds=remote-file&ds.url=http://127.0.0.1:8090/flight.mcap" \
  "$out/recording.png" 15 play
echo "screenshots: $out/live.png $out/recording.png"
