#!/usr/bin/env bash
# tests/install/bench_test.sh BUILD_DIR: `sinew bench` runs the sinew-bench beside the sinew
# executable, from the build tree and from an install (cmake --install to a fresh prefix,
# run from outside the tree), with its line format "name value unit"; an unknown name exits 2
# with nothing run; a sinew without its sinew-bench says so and exits 1.
set -euo pipefail
build=$(cd "$1" && pwd)
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
check() {  # check SINEW: the spindle benchmark's one line
  out=$(cd / && "$1" bench spindle)
  [[ "$out" =~ ^spindle_step_ns\ [0-9]+\.[0-9]\ ns\  ]] || { echo "bench: $1 printed '$out'"; exit 1; }
  set +e
  (cd / && "$1" bench nosuch) >"$prefix/out" 2>"$prefix/err"
  rc=$?
  set -e
  [ $rc -eq 2 ] && [ ! -s "$prefix/out" ] && grep -q "unknown benchmark 'nosuch'" "$prefix/err" ||
    { echo "bench: $1 bench nosuch: exit $rc"; exit 1; }
}
check "$build/sinew"
cmake --install "$build" --prefix "$prefix/usr" >/dev/null
test -x "$prefix/usr/bin/sinew-bench"
check "$prefix/usr/bin/sinew"
# sinew alone in a folder of its own (its library still found through ../lib)
mkdir "$prefix/usr/alone"
cp "$prefix/usr/bin/sinew" "$prefix/usr/alone/sinew"
set +e
"$prefix/usr/alone/sinew" bench spindle >"$prefix/out" 2>"$prefix/err"
rc=$?
set -e
[ $rc -eq 1 ] && grep -q "sinew-bench is built and installed beside sinew" "$prefix/err" ||
  { echo "bench: without sinew-bench: exit $rc: $(cat "$prefix/err")"; exit 1; }
echo "bench: build tree and install run sinew-bench ($out)"
