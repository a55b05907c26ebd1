#!/usr/bin/env bash
# Installs dfg into a temporary prefix, builds a node in a project of its own against the
# installed CMake package (plugin, an include folder of its own, a unit test with
# dfg_add_node_test), runs its test, runs it in a graph with the installed `dfg` command from the
# build tree (DFG_PLUGIN_PATH), then installs it with a plain `cmake --install` and runs it again
# with no DFG_PLUGIN_PATH: the default destination is the installed dfg's plugin folder.
set -euo pipefail
build=$1; src=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# one version everywhere: the package's (project(dfg VERSION ...)), the installed header's, dfg's
config_version=$(find "$work/prefix" -name dfgConfigVersion.cmake | head -1)
version=$(sed -n 's/^set(PACKAGE_VERSION "\(.*\)")$/\1/p' "$config_version")
[ -n "$version" ] || { echo "FAIL: no PACKAGE_VERSION in $config_version"; exit 1; }
grep -q "#define DFG_VERSION_STRING \"$version\"" "$work/prefix/include/dfg/version.hpp" ||
  { echo "FAIL: installed dfg/version.hpp is not version $version"; exit 1; }
[ ! -e "$work/prefix/include/dfg/version.hpp.in" ] || { echo "FAIL: the template was installed"; exit 1; }
[ "$("$work/prefix/bin/dfg" --version)" = "dfg $version" ] ||
  { echo "FAIL: dfg --version says '$("$work/prefix/bin/dfg" --version)', not 'dfg $version'"; exit 1; }
dfg="$work/prefix/bin/dfg"
sed "s|\${OUT}|$work/out.txt|" "$src/node/graph.yaml" > "$work/graph.yaml"
# before the node exists: the error names the folders searched and DFG_PLUGIN_PATH
unset DFG_PLUGIN_PATH
"$dfg" validate "$work/graph.yaml" > "$work/unknown.txt" 2>&1 && fail "validated a graph with an unknown node type"
grep -q "unknown node type 'offset'" "$work/unknown.txt" || fail "no unknown-type error: $(cat "$work/unknown.txt")"
grep -qF "plugin folders searched: $(realpath "$work/prefix")/lib/dfg/plugins" "$work/unknown.txt" \
  || fail "the error does not name the installed plugin folder: $(cat "$work/unknown.txt")"
grep -q "DFG_PLUGIN_PATH" "$work/unknown.txt" || fail "the error does not name DFG_PLUGIN_PATH"

cmake -S "$src/node" -B "$work/node-build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/node-build" >/dev/null
ctest --test-dir "$work/node-build" --output-on-failure > "$work/ctest.txt" 2>&1 || { cat "$work/ctest.txt"; fail "the node's own test failed"; }
grep -q "100% tests passed, 0 tests failed out of 1" "$work/ctest.txt" || { cat "$work/ctest.txt"; fail "the node's test did not run"; }
"$work/node-build/test_offset" --gtest_brief=1 | grep -q "2 tests" || fail "test_offset does not run 2 tests"

expected=$'100000000 1 100\n200000000 2 101\n300000000 3 102'
# the installed dfg must find its own plugins (counter, printer) and the new one
DFG_PLUGIN_PATH="$work/node-build/plugins" "$dfg" nodes offset | grep -q "Adds .offset. to every value"
DFG_PLUGIN_PATH="$work/node-build/plugins" "$dfg" run "$work/graph.yaml" --quiet
[ "$(cat "$work/out.txt")" = "$expected" ] || { echo "got:"; cat "$work/out.txt"; fail "wrong output from the build tree's plugin"; }

rm -f "$work/out.txt"
# the default destination, checked before installing anything (never outside $work)
dest=$(sed -n 's/^DFG_NODE_INSTALL_DIR:PATH=//p' "$work/node-build/CMakeCache.txt")
[ "$dest" = "$work/prefix/lib/dfg/plugins" ] || fail "DFG_NODE_INSTALL_DIR is '$dest', not the installed dfg's plugin folder"
cmake --install "$work/node-build" > "$work/install.txt"
[ -f "$work/prefix/lib/dfg/plugins/libdfg_offset.so" ] || { cat "$work/install.txt"; fail "the plugin was not installed into dfg's plugin folder"; }
"$dfg" run "$work/graph.yaml" --quiet
[ "$(cat "$work/out.txt")" = "$expected" ] || { echo "got:"; cat "$work/out.txt"; fail "wrong output from the installed plugin"; }

# the installed simulator finds the shipped scenes in <prefix>/share/dfg, not in the source tree
# (the graph lies in a folder of its own, run from another one)
if [ -f "$work/prefix/lib/dfg/plugins/libdfg_drone_source.so" ]; then
  [ -f "$work/prefix/share/dfg/scenes/assisted_weak_pylon.yaml" ] || fail "the scenes were not installed"
  mkdir -p "$work/sim" "$work/elsewhere"
  cat > "$work/sim/graph.yaml" <<'EOG'
graph: installed_sim
clock: deterministic
nodes:
  source:
    type: drone_source
    params: {scene: scenes/assisted_weak_pylon.yaml, duration: 0.5, fps: 2}
EOG
  (cd "$work/elsewhere" && "$dfg" run "$work/sim/graph.yaml" > "$work/sim.txt" 2>&1) ||
    { cat "$work/sim.txt"; fail "the installed drone_source did not find a shipped scene"; }
  grep -Eq "^source +drone_source" "$work/sim.txt" || { cat "$work/sim.txt"; fail "no metrics of the simulated source"; }
  sed 's|scenes/assisted_weak_pylon.yaml|scenes/no_such_scene.yaml|' "$work/sim/graph.yaml" > "$work/sim/bad.yaml"
  "$dfg" run "$work/sim/bad.yaml" > "$work/bad.txt" 2>&1 && fail "ran with a missing scene"
  grep -qF "$(realpath "$work/prefix")/share/dfg/scenes/no_such_scene.yaml" "$work/bad.txt" ||
    { cat "$work/bad.txt"; fail "the missing scene's error does not list the installed scene folder"; }
fi
echo PASS
