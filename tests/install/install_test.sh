#!/usr/bin/env bash
# tests/install/install_test.sh BUILD_DIR: cmake --install to a fresh prefix, then build a C
# and a C++ program against that prefix alone (consumer_test.sh: pkg-config and find_package)
# and run them; check the installed header, the libraries' exported symbols (the public API
# alone), and the Python package's paths.
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/include/sinew/sinew.h"
# the exported symbols, and C and C++ programs built against the prefix alone (pkg-config
# and find_package)
bash "$here/consumer_test.sh" "$prefix"
# the Python package, in the interpreter's package folder for the prefix, knows where the
# installed library is, and imports from outside the tree
py=$(ls -d "$prefix"/lib/python3*/*-packages/sinew)
grep -q "LIBDIR = '$prefix/lib" "$py/_paths.py"
ver=$(cd / && env PYTHONPATH="$(dirname "$py")" /usr/bin/python3 -c "import sinew; print(sinew.__version__, sinew.LIBRARY_PATH)")
case "$ver" in "0."*" $prefix/lib"*) ;; *) echo "install: import gave '$ver'"; exit 1 ;; esac
echo "install: python package at $py ($ver)"
