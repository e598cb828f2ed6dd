#!/usr/bin/env bash
# tests/install/consumer_test.sh PREFIX: what a program sees of the sinew installed in PREFIX
# (a fresh prefix from install_test.sh, or /usr/local in .ci/run after cmake --install):
#  - the libraries export the public API and nothing else: libsinew-sim.so the functions
#    sinew.h marks SINEW_API, every one of them (the Python package calls them through
#    ctypes); libsinew.a, linked whole into a shared object, the vm_/spindle_/gto_ functions
#    that vm.h and spindle.h declare;
#  - a C program (app.c) and a C++ program (app.cpp) build against the installed headers and
#    libraries with pkg-config sinew-sim and with find_package(sinew-sim) (consumer/), link,
#    and run: they load the planar arm, step it and check a muscle force.
set -euo pipefail
prefix=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
limb=$root/limbs/planar_arm.xml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
inc=$prefix/include/sinew
libdir=$(dirname "$(ls "$prefix"/lib*/libsinew-sim.so | head -n 1)")
fail() { echo "consumer: $*" >&2; exit 1; }

# 1. exported symbols. Only what nm -D lists as defined counts (undefined ones are imports).
grep -v '^#' "$inc/sinew.h" | grep -o 'SINEW_API[^(]*(' | sed -E 's/.*[^A-Za-z0-9_]([A-Za-z0-9_]+)\($/\1/' \
  | sort -u >"$work/sim.api"
nm -D --defined-only "$libdir/libsinew-sim.so" | awk '{print $NF}' | sort -u >"$work/sim.exported"
if ! cmp -s "$work/sim.api" "$work/sim.exported"; then
  echo "consumer: libsinew-sim.so exports (>) other than sinew.h's SINEW_API functions (<):" >&2
  diff "$work/sim.api" "$work/sim.exported" | grep '^[<>]' | head -n 40 >&2
  exit 1
fi
# the core's API: the functions its headers declare (comments stripped by the preprocessor)
printf '#include <sinew/vm.h>\n#include <sinew/spindle.h>\n' | cc -E -P -I"$prefix/include" -x c - \
  | grep -oE '\b(vm|spindle|gto)_[A-Za-z0-9_]+ *\(' | tr -d ' (' | sort -u >"$work/core.api"
cc -shared -o "$work/libcore.so" -Wl,--whole-archive "$libdir/libsinew.a" -Wl,--no-whole-archive -lm
nm -D --defined-only "$work/libcore.so" | awk '{print $NF}' | sort -u >"$work/core.exported"
extra=$(comm -13 "$work/core.api" "$work/core.exported")
[ -z "$extra" ] || fail "libsinew exports what vm.h and spindle.h do not declare: $(echo $extra)"
[ -s "$work/core.exported" ] || fail "libsinew exports nothing"
echo "consumer: libsinew-sim.so exports $(wc -l <"$work/sim.exported") functions (sinew.h's SINEW_API)," \
     "libsinew $(wc -l <"$work/core.exported") (declared in vm.h, spindle.h)"

# 2. pkg-config: include/ is the include path, and nothing else of sinew's
export PKG_CONFIG_PATH="$libdir/pkgconfig"
for pc in sinew-sim sinew; do
  for dir in $(pkg-config --cflags-only-I "$pc" | sed 's/-I//g'); do
    case "$(cd "$dir" && pwd)" in "$prefix/include") ;; "$prefix"*) fail "$pc.pc: include path $dir, not include/" ;; esac
  done
done
cc -std=c11 -Wall -Wextra -Wpedantic -Werror "$here/app.c" -o "$work/app_pc_c" $(pkg-config --cflags --libs sinew-sim) -lm
c++ -std=c++17 -Wall -Wextra -Wpedantic -Werror "$here/app.cpp" -o "$work/app_pc_cxx" $(pkg-config --cflags --libs sinew-sim)
echo "consumer: pkg-config, C: $("$work/app_pc_c" "$limb")"
echo "consumer: pkg-config, $("$work/app_pc_cxx" "$limb")"

# 3. find_package(sinew-sim)
cmake -S "$here/consumer" -B "$work/cmake" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DSINEW_EXPECT_INCLUDE="$prefix/include" >"$work/cmake.log" 2>&1 || { cat "$work/cmake.log" >&2; fail "find_package configure"; }
cmake --build "$work/cmake" >"$work/build.log" 2>&1 || { cat "$work/build.log" >&2; fail "find_package build"; }
echo "consumer: find_package, C: $("$work/cmake/app_c" "$limb")"
echo "consumer: find_package, $("$work/cmake/app_cxx" "$limb")"
