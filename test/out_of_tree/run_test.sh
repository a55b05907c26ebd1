#!/usr/bin/env bash
# Installs dfg into a temporary prefix, builds a node in a project of its own against the
# installed CMake package, and runs it in a graph with the installed `dfg` command.
set -euo pipefail
build=$1; src=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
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
cmake -S "$src/node" -B "$work/node-build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/node-build" >/dev/null
sed "s|\${OUT}|$work/out.txt|" "$src/node/graph.yaml" > "$work/graph.yaml"
# the installed dfg must find its own plugins (counter, printer) and the new one
DFG_PLUGIN_PATH="$work/node-build/plugins" "$work/prefix/bin/dfg" nodes offset | grep -q "Adds .offset. to every value"
DFG_PLUGIN_PATH="$work/node-build/plugins" "$work/prefix/bin/dfg" run "$work/graph.yaml" --quiet
expected=$'100000000 1 100\n200000000 2 101\n300000000 3 102'
actual=$(cat "$work/out.txt")
if [ "$actual" != "$expected" ]; then echo "FAIL: got"; echo "$actual"; exit 1; fi
echo PASS
