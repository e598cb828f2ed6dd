#!/usr/bin/env bash
# tests/cli_public_headers.sh SOURCE_DIR: the sinew command's sources include only the public
# headers (sinew/sinew.h, sinew/vm.h, sinew/spindle.h, sinew/units.h) and their own cli.h:
# a command is option parsing plus library calls.
set -euo pipefail
bad=$(grep -Hn '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$1"/src/cli/*.c "$1"/src/cli/*.h |
      grep -Ev '"(cli\.h|sinew/sinew\.h|sinew/vm\.h|sinew/spindle\.h|sinew/units\.h)"' || true)
if [ -n "$bad" ]; then
  echo "src/cli includes internal headers:"
  echo "$bad"
  exit 1
fi
echo "src/cli: public headers only ($(ls "$1"/src/cli/*.[ch] | wc -l) files)"
