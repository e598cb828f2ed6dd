#!/usr/bin/env bash
# tests/install/install_test.sh BUILD_DIR: cmake --install to a fresh prefix, then build a C
# program against that prefix alone (pkg-config sinew-sim) and run it; check the installed
# header, .pc file, the library's exported sinew_ symbols, and the Python package's paths.
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/include/sinew/sinew.h"
pc=$(ls "$prefix"/lib*/pkgconfig/sinew-sim.pc)
lib=$(ls "$prefix"/lib*/libsinew-sim.so)
nm -D --defined-only "$lib" | grep ' T sinew_step$' >/dev/null  # not -q: nm's SIGPIPE fails the pipefail pipeline
nsyms=$(nm -D --defined-only "$lib" | grep -c ' T sinew_')
export PKG_CONFIG_PATH="$(dirname "$pc")"
cc -std=c11 -Wall -Werror "$here/app.c" -o "$prefix/app" $(pkg-config --cflags --libs sinew-sim)
out=$("$prefix/app" "$root/limbs/planar_arm.xml")
echo "install: $pc; $nsyms sinew_ symbols exported; app: $out"
# the Python package knows where the installed library is
py=$(ls -d "$prefix"/lib/python3/dist-packages/sinew)
grep -q "LIBDIR = '$prefix/lib" "$py/_paths.py"
echo "install: python package at $py"
