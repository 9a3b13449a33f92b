#!/usr/bin/env bash
# The program end to end: CSV shape and rows, overrides, methods listing, and the one-line
# file:line:key error with a non-zero exit for bad scenes and options.
set -u
prog=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { # name, then a command that must succeed
    local name=$1
    shift
    if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: $name"; fi
}

"$prog" run >"$tmp/default.csv" 2>"$tmp/default.err"
check "default run exits 0" test $? -eq 0
check "header" test "$(head -1 "$tmp/default.csv")" = \
    "t,lambda0,lambda1,lambda2,lambda3,p,q,r,energy,area,norm_error"
# T = 10, h = 0.01, every 10: rows at t = 0, 0.1, ..., 10 -> 101 rows plus the header
check "row count" test "$(wc -l <"$tmp/default.csv")" -eq 102
check "last row at T" test "$(tail -1 "$tmp/default.csv" | cut -d, -f1)" = 10
check "11 columns" test "$(tail -1 "$tmp/default.csv" | awk -F, '{print NF}')" -eq 11
check "default run is quiet on stderr" test ! -s "$tmp/default.err"

"$prog" run "$src/scenes/heavy_top.ini" --method rk4-normalize --step 0.02 --duration 1 \
    --every 7 --out "$tmp/o.csv"
check "overrides exit 0" test $? -eq 0
# 50 steps, rows at 0, 7, 14, ..., 49 and the final one: 1 + 7 + 1 = 9 rows
check "override rows" test "$(wc -l <"$tmp/o.csv")" -eq 10
check "final row at overridden T" test "$(tail -1 "$tmp/o.csv" | cut -d, -f1)" = 1

printf '[body]\ninertia = 1 2 3\nmass = lots\n' >"$tmp/bad.ini"
"$prog" run "$tmp/bad.ini" >"$tmp/bad.out" 2>"$tmp/bad.err"
rc=$?
check "bad scene exits non-zero" test $rc -ne 0
check "bad scene: one line" test "$(wc -l <"$tmp/bad.err")" -eq 1
check "bad scene names file:line and key" grep -q "bad.ini:3: \[body\] mass" "$tmp/bad.err"
check "bad scene writes no CSV" test ! -s "$tmp/bad.out"

"$prog" run --method no-such-method >/dev/null 2>"$tmp/m.err"
check "unknown method exits non-zero" test $? -ne 0
check "unknown method named" grep -q "no-such-method" "$tmp/m.err"
"$prog" run --step -1 >/dev/null 2>&1
check "negative step rejected" test $? -ne 0
"$prog" run --every 1.5 >/dev/null 2>&1
check "fractional --every rejected" test $? -ne 0

"$prog" methods >"$tmp/methods.txt"
check "methods exits 0" test $? -eq 0
check "methods lists rk4" grep -q "^rk4 " "$tmp/methods.txt"
"$prog" methods rk4 | grep -q "reference:"
check "methods NAME shows the reference" test $? -eq 0
"$prog" --version | grep -q "^chetayev "
check "version" test $? -eq 0
"$prog" bogus >/dev/null 2>&1
check "unknown command exits non-zero" test $? -ne 0

# every shipped scene runs and checks
for scene in "$src"/scenes/*.ini; do
    name=$(basename "$scene")
    "$prog" run "$scene" --duration 0.5 >"$tmp/s.csv" 2>"$tmp/s.err"
    check "run $name" test $? -eq 0
    check "run $name: rows" test "$(wc -l <"$tmp/s.csv")" -ge 2
    "$prog" check "$scene" >"$tmp/c.txt" 2>&1
    check "check $name" test $? -eq 0
done
# the heavy top declares H* and the area: check prints their rate, a projection runs on it
"$prog" check "$src/scenes/heavy_top.ini" >"$tmp/c.txt" 2>&1
check "check shows the declared first integrals" grep -q "declared first integrals" "$tmp/c.txt"
"$prog" run "$src/scenes/heavy_top.ini" --method split-axes-sproject --duration 1 >"$tmp/p.csv"
check "a projection method runs" test $? -eq 0
printf '[body]\ninertia = 1 2 3\n[rotating_frame]\nomega = 1 x 0\n' >"$tmp/badframe.ini"
"$prog" check "$tmp/badframe.ini" >/dev/null 2>"$tmp/bf.err"
check "check rejects a bad frame" test $? -ne 0
check "bad frame names file:line" grep -q "badframe.ini:4:" "$tmp/bf.err"

echo "cli: $pass passed, $fail failed"
test $fail -eq 0
