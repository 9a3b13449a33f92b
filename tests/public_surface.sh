#!/usr/bin/env bash
# The shared library exports exactly the functions the public headers declare (and no data):
# a private helper that lost its `static`, or a public header without the
# chetayev/api_begin.h ... chetayev/api_end.h pair, fails here (docs/style.md, "Public
# surface"). Headers are found by glob, so a new header under include/chetayev/ is covered.
# Usage: public_surface.sh LIBRARY INCLUDE_DIR CC
set -euo pipefail
lib=$1 inc=$(cd "$2" && pwd) cc=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# AddressSanitizer adds an __odr_asan.<name> twin of every global (its one-definition check);
# sanitizer runtime hooks are not the library's either
# (an archive has no dynamic table: its global symbols, what an archive would export, for the
# check's _fail twin)
case $lib in *.a) dyn=-g ;; *) dyn=-D ;; esac
nm $dyn --defined-only "$lib" 2>/dev/null | awk 'NF == 3 && $2 ~ /^[TWiDRBVG]$/ {print $3}' |
    grep -Ev '^_{2,3}(odr_asan|asan|ubsan|sancov)' | grep -v '^_init$' | grep -v '^_fini$' | sort -u > "$tmp/exported"
[ -s "$tmp/exported" ] || { echo "no exported symbols found in $lib"; exit 1; }
# The declarations, as the compiler reads them (gcc's -aux-info lists every prototype with the
# file it came from); static inline functions in headers are not exported and are left out.
(cd "$inc" && find chetayev -name '*.h' ! -name 'api_begin.h' ! -name 'api_end.h' | sort) |
    sed 's/.*/#include "&"/' > "$tmp/all.c"
"$cc" -std=c11 -I"$inc" -fsyntax-only -aux-info "$tmp/aux" "$tmp/all.c"
grep -F "$inc/chetayev/" "$tmp/aux" | grep ':NC \*/' | grep -v ' static ' |
    sed -E 's/^\/\*[^*]*\*\/ *//; s/^([^(]*[^A-Za-z0-9_])?([A-Za-z_][A-Za-z0-9_]*) \(.*/\2/' |
    sort -u > "$tmp/declared"
[ -s "$tmp/declared" ] || { echo "no declarations found under $inc"; exit 1; }
extra=$(comm -23 "$tmp/exported" "$tmp/declared")
missing=$(comm -13 "$tmp/exported" "$tmp/declared")
status=0
if [ -n "$extra" ]; then
    echo "exported but declared in no public header (make them static, or declare them):"
    printf '  %s\n' $extra
    status=1
fi
if [ -n "$missing" ]; then
    echo "declared in a public header but not exported (is the header missing the"
    echo "api_begin.h / api_end.h pair, or the function its definition?):"
    printf '  %s\n' $missing
    status=1
fi
[ $status -eq 0 ] && echo "$(wc -l < "$tmp/exported") exported functions, exactly the public headers' $(wc -l < "$tmp/declared")"
exit $status
