#!/usr/bin/env bash
# tests/install/pip_test.sh BUILD_DIR: `pip install ./src/python` into a fresh virtual
# environment (with the system's site packages, for NumPy), offline, then import the
# installed package from outside the tree: its version is the library's, and it steps a limb.
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$py" -m venv --system-site-packages "$work/venv"
SINEW_BUILD_DIR="$build" "$work/venv/bin/pip" install -q --no-index --no-cache-dir "$root/src/python"
cd "$work"
out=$(env -u PYTHONPATH "$work/venv/bin/python" -c "
import sinew, os
assert sinew.LIBRARY_PATH.startswith('$work/venv/'), sinew.LIBRARY_PATH
m = sinew.load('$root/limbs/planar_arm.xml')
with sinew.Data(m) as d:
    d.step(100)
    print(sinew.__version__, round(d.time, 6))
")
want=$(sed -n 's/^project(sinew VERSION \([0-9.]*\).*/\1/p' "$root/CMakeLists.txt")
[ "$out" = "$want 0.1" ] || { echo "pip install: got '$out', want '$want 0.1'"; exit 1; }
echo "pip install: sinew $out from $work/venv"
