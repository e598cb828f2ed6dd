#!/usr/bin/env bash
# tests/cli_public_headers.sh SOURCE_DIR SINEW_BIN LIBSINEW_SIM: the sinew command's sources include only
# the public headers (sinew/sinew.h, sinew/vm.h, sinew/spindle.h, sinew/units.h) and their own
# cli.h, and the executable takes from sinew's libraries only their public calls (sinew_, and
# the muscle core's vm_, spindle_, gto_): a command is option parsing plus library calls.
set -euo pipefail
bad=$(grep -Hn '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$1"/src/cli/*.c "$1"/src/cli/*.h |
      grep -Ev '"(cli\.h|sinew/sinew\.h|sinew/vm\.h|sinew/spindle\.h|sinew/units\.h)"' || true)
if [ -n "$bad" ]; then
  echo "src/cli includes internal headers:"
  echo "$bad"
  exit 1
fi
# what it takes from libsinew-sim (which holds libsinew too): every symbol it needs that the
# library defines
comm -12 <(nm -D --undefined-only "$2" | awk '{print $2}' | sed 's/@.*//' | sort -u) \
         <(nm -D --defined-only "$3" | awk '{print $3}' | sed 's/@.*//' | sort -u) >"${TMPDIR:-/tmp}/cli-syms.$$"
syms=$(cat "${TMPDIR:-/tmp}/cli-syms.$$")
rm -f "${TMPDIR:-/tmp}/cli-syms.$$"
bad=$(echo "$syms" | grep -Ev '^(sinew_|vm_|spindle_|gto_)' | grep . || true)
if [ -n "$bad" ]; then
  echo "$2 calls internals of the library:"
  echo "$bad"
  exit 1
fi
echo "src/cli: public headers only ($(ls "$1"/src/cli/*.[ch] | wc -l) files); $(echo "$syms" | grep -c .) public calls"
