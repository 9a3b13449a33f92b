#!/usr/bin/env bash
# Every symbol the library exports carries the ch_ prefix (docs/design.md sec. 8): a private helper
# that lost its `static` fails here. Usage: exported_names.sh LIBRARY
set -euo pipefail
lib=$1
# AddressSanitizer adds an __odr_asan.<name> twin of every global (its one-definition check)
names=$(nm -g --defined-only "$lib" | awk 'NF == 3 && $2 ~ /^[TDRBV]$/ {print $3}' |
        grep -v '^__odr_asan\.' || true)
[ -n "$names" ] || { echo "no exported symbols found in $lib"; exit 1; }
bad=$(printf '%s\n' "$names" | grep -v '^ch_' || true)
if [ -n "$bad" ]; then
  echo "exported without the ch_ prefix:"
  printf '  %s\n' $bad
  exit 1
fi
echo "$(printf '%s\n' "$names" | wc -l) exported symbols, all ch_*"
