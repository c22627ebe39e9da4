#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, builds tests/consumer against it and runs it.
#   run.sh BUILD_DIR SOURCE_DIR [CXX_FLAGS]   CXX_FLAGS: the build's CMAKE_CXX_FLAGS (e.g. the
#   sanitizer flags, without which the consumer could not link the instrumented libraries)
set -euo pipefail
build="$1"; src="$2"; flags="${3:-}"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$flags" >/dev/null
cmake --build "$work/build" -j 2 >/dev/null
# Installed headers only: no peer header, the generated version header.
test ! -e "$work/prefix/include/mortonplan/peers"
test -f "$work/prefix/include/mortonplan/version.hpp"
"$work/build/consumer"
