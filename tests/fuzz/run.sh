#!/usr/bin/env bash
# tests/fuzz/run.sh SECONDS [TARGET...]: build the loader fuzz targets with clang (libFuzzer,
# AddressSanitizer, UndefinedBehaviorSanitizer, LeakSanitizer) and run each for SECONDS, one
# after the other. Exit status 0 only if no target found a crash, leak, timeout or sanitizer
# report. Per target it prints the executions (libFuzzer's stat::number_of_executed_units).
# Build folder: $SINEW_FUZZ_BUILD, else build-fuzz at the repository's top. The corpora start
# from tests/fuzz/corpus/<target>/ (read only: new inputs go to the build folder) and
# crash reproducers land in the build folder as <target>-crash-*. SECONDS 0 only builds.
# Targets: fibre_types, muscle, limb, camera, csv (csv_load, the sinew muscle and sinew
# spindle drives), limb_inputs (excitation, fusimotor and kinematics tables), reflex_sweep (reflex
# files and SWEEP.csv), controller (locomotor controller files), api (C API call sequences with hostile values and states),
# osim (OpenSim models, sinew import-osim).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fibre_types muscle limb camera csv limb_inputs reflex_sweep controller api osim)
build=${SINEW_FUZZ_BUILD:-$root/build-fuzz}
cc=${CC_FUZZ:-clang}
mkdir -p "$build/obj"

# SINEW_VM_LANES: the muscle core's and spindles' 2-lane paths too (the x86 ones need their
# own -m flags, which a one-flag-set build cannot give)
flags=(-g -O1 -std=c11 -D_POSIX_C_SOURCE=200809L -DSINEW_VM_LANES -ffp-contract=off -fno-omit-frame-pointer
       -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
       -DSINEW_ROOT="\"$root\"")
# every library folder of src/ (not the programs: the command line, sinew-bench), so that a new file needs no edit here:
# the targets link a static library, which takes only the objects they use
# (-I: every folder under src/ that holds headers, as the headers move about)
dirs=()
for d in "$root"/src/*/; do
  case "$(basename "$d")" in cli | bench) ;; *) dirs+=("$(basename "$d")") ;; esac
done
while IFS= read -r d; do flags+=(-I"$d"); done < <(find "$root/src" -name '*.h' -printf '%h\n' | sort -u)
[ -d "$root/src/include" ] && flags+=(-I"$root/src/include")   # <sinew/vm.h>
# <sinew/version.h>, which CMake generates from version.h.in: the same substitution here
ver=$(sed -n 's/^project(sinew VERSION \([0-9.]*\).*/\1/p' "$root/CMakeLists.txt")
mkdir -p "$build/include/sinew"
IFS=. read -r vmaj vmin vpat <<<"$ver"
sed -e "s/@PROJECT_VERSION_MAJOR@/$vmaj/" -e "s/@PROJECT_VERSION_MINOR@/$vmin/" -e "s/@PROJECT_VERSION_PATCH@/$vpat/" \
    -e "s/@PROJECT_VERSION@/$ver/" "$root/src/include/sinew/version.h.in" >"$build/include/sinew/version.h"
flags+=(-I"$build/include")
read -r -a xml_cflags <<<"$(pkg-config --cflags libxml-2.0)"
read -r -a xml_libs <<<"$(pkg-config --libs libxml-2.0)"
# HDF5's .pc is hdf5 on some systems and hdf5-serial on Debian (as CMakeLists.txt searches)
h5pc=hdf5
pkg-config --exists hdf5 || h5pc=hdf5-serial
read -r -a gl_cflags <<<"$(pkg-config --cflags osmesa ode cairo "$h5pc")"
read -r -a gl_libs <<<"$(pkg-config --libs osmesa libpng ode cairo "$h5pc")"

# the project sources, each compiled once (again when it or any header is newer than its object)
sources=()
for d in "${dirs[@]}"; do
  for f in "$root/src/$d"/*.c; do if [ -f "$f" ]; then sources+=("$d/$(basename "$f")"); fi; done
done
objs=()
for s in "${sources[@]}"; do
  o="$build/obj/$(echo "$s" | tr / _).o"
  if [ ! -f "$o" ] || [ "$root/src/$s" -nt "$o" ] || [ -n "$(find "$root/src" -name '*.h' -newer "$o" -print -quit)" ]; then
    echo "cc $s"
    # a file that does not compile is left out (and named): a target that needs it fails to link
    if ! "$cc" "${flags[@]}" "${xml_cflags[@]}" "${gl_cflags[@]}" -c "$root/src/$s" -o "$o" 2>"$o.err"; then
      echo "warning: src/$s does not compile, left out: $(grep -m1 error "$o.err")"
      rm -f "$o"
      continue
    fi
  fi
  objs+=("$o")
done
rm -f "$build/libsinew_fuzz.a"
ar rcs "$build/libsinew_fuzz.a" "${objs[@]}" || exit 2

for t in "${targets[@]}"; do
  echo "cc fuzz_$t"
  "$cc" "${flags[@]/fuzzer-no-link/fuzzer}" "${xml_cflags[@]}" "$here/fuzz_$t.c" "$build/libsinew_fuzz.a" \
    "${xml_libs[@]}" "${gl_libs[@]}" -lm -o "$build/fuzz_$t" || exit 2
done

[ "$seconds" = 0 ] && { echo "built in $build"; exit 0; }   # SECONDS 0: build only

status=0
summary=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  mkdir -p "$corpus"
  dict=()
  # a limb's load sweeps every muscle's path over its joints' ranges, so large inputs are
  # slow to load; 8 kB still holds a limb of several bodies, joints and muscles
  max_len=65536
  [ "$t" = limb ] && max_len=8192
  [ "$t" = osim ] && max_len=131072   # the shipped arm26 seed is 90 kB
  # an api input is a program of at most 64 calls, each a few bytes
  [ "$t" = api ] && max_len=1024
  case $t in
    fibre_types|muscle|limb|controller) dict=(-dict="$here/xml.dict") ;;
    csv|limb_inputs) dict=(-dict="$here/csv.dict") ;;
    camera) dict=(-dict="$here/cam.dict") ;;
  esac
  log="$build/fuzz_$t.log"
  scratch=$(mktemp -d "$( [ -w /dev/shm ] && echo /dev/shm || echo "${TMPDIR:-/tmp}")/sinew-fuzz-run-XXXXXX")
  echo "== fuzz_$t for ${seconds} s (log $log)"
  (cd "$build" && SINEW_FUZZ_TMP="$scratch" ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
     UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
     LSAN_OPTIONS=suppressions="$root/.ci/lsan.supp" \
     "$build/fuzz_$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len="$max_len" \
       -print_final_stats=1 -artifact_prefix="$build/$t-" "${dict[@]}" \
       "$corpus" "$here/corpus/$t" >"$log" 2>&1)
  rc=$?
  rm -rf "$scratch"
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  bad=$(grep -cE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|SUMMARY: ' "$log")
  if [ $rc -ne 0 ] || [ "$bad" -ne 0 ]; then
    status=1
    summary+=("fuzz_$t: FAILED (exit $rc), ${execs:-?} executions; see $log")
    grep -E 'ERROR:|runtime error:|SUMMARY:|Test unit written' "$log" | head -5
  else
    summary+=("fuzz_$t: ok, ${execs:-?} executions")
  fi
done
printf '%s\n' "${summary[@]}"
exit $status
