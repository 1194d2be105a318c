#!/usr/bin/env bash
# cmake --install into a temporary prefix, then a project outside the tree finds the package
# (find_package(liraco), target liraco::liraco), builds against it and calibrates with it.
set -eu
build_dir="$1"
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build_dir" --prefix "$tmp/prefix" >/dev/null
test -f "$tmp/prefix/lib/cmake/liraco/liracoConfig.cmake"
test -f "$tmp/prefix/include/liraco/pipeline/calibrate_dataset.hpp"
test ! -e "$tmp/prefix/include/liraco/app"
cmake -S "$here/downstream" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/build" -j2 >/dev/null
"$tmp/build/downstream" "$tmp/data"
echo "ok: installed, found with find_package(liraco), built and run downstream"
