#!/usr/bin/env bash
# Bad input to `chetayev run` (issue 11): each refused with the real cause and the flag, before
# any output is written; a failed run leaves no file behind --out; scene-key overrides.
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
heavy=$src/scenes/heavy_top.ini

# 1e300 / 0.01 steps: more than the driver counts; the message names the flag and the count
"$prog" run --duration 1e300 --out "$tmp/a.csv" 2>"$tmp/a.err"
check "huge duration exits non-zero" test $? -ne 0
check "huge duration names --duration" grep -q -- "--duration" "$tmp/a.err"
check "huge duration says too many steps" grep -q "steps, more than" "$tmp/a.err"
check "huge duration: not the step-size message" bash -c "! grep -q 'step size is zero' '$tmp/a.err'"
check "huge duration: no file" test ! -e "$tmp/a.csv"

# 1e12 at h = 0.01, every 10: 1e13 rows; refused before starting, with the size and the flag
"$prog" run --duration 1e12 --out "$tmp/b.csv" 2>"$tmp/b.err"
check "enormous output exits non-zero" test $? -ne 0
check "enormous output gives the size" grep -q "MB" "$tmp/b.err"
check "enormous output says how to allow it" grep -q -- "--max-output" "$tmp/b.err"
check "enormous output: no file" test ! -e "$tmp/b.csv"
"$prog" run --duration 1 --max-output 0.0001 >/dev/null 2>"$tmp/b2.err"
check "a lowered --max-output refuses a small run" test $? -ne 0
"$prog" run --duration 1 --max-output 1 >/dev/null 2>&1
check "the same run within the limit runs" test $? -eq 0

# a run that fails at its first step (Newton cannot converge at h = 10) leaves the previous
# file as it was and no temporary beside it
echo "previous contents" >"$tmp/c.csv"
"$prog" run "$heavy" --method gauss4 --step 100 --out "$tmp/c.csv" 2>"$tmp/c.err"
check "failed run exits non-zero" test $? -ne 0
check "failed run leaves the old file" test "$(cat "$tmp/c.csv")" = "previous contents"
check "failed run leaves no temporary" test "$(ls "$tmp" | grep -c 'c.csv.tmp')" -eq 0
"$prog" run "$heavy" --method gauss4 --step 100 --out "$tmp/d.csv" 2>/dev/null
check "failed run creates no file" test ! -e "$tmp/d.csv"
"$prog" run "$heavy" --duration 1 --out "$tmp/e.csv"
check "successful run writes --out" test "$(wc -l <"$tmp/e.csv")" -eq 12
check "successful run leaves no temporary" test "$(ls "$tmp" | grep -c 'tmp')" -eq 0
"$prog" run "$heavy" --duration 1 --out "$tmp" 2>"$tmp/f.err"
check "--out DIRECTORY refused" test $? -ne 0
check "--out DIRECTORY says so" grep -q "is a directory" "$tmp/f.err"

"$prog" run "$src/scenes" >"$tmp/g.out" 2>"$tmp/g.err"
check "run DIRECTORY exits non-zero" test $? -ne 0
check "run DIRECTORY says it is a directory" grep -q "is a directory" "$tmp/g.err"
check "run DIRECTORY writes nothing" test ! -s "$tmp/g.out"

# overrides: a scene key through --set equals the flag; unknown sections and keys are named
"$prog" run "$heavy" --duration 1 --step 0.02 >"$tmp/h1.csv"
"$prog" run "$heavy" --set integrator.duration=1 --set integrator.step=0.02 >"$tmp/h2.csv"
check "--set integrator.step equals --step" cmp -s "$tmp/h1.csv" "$tmp/h2.csv"
"$prog" run "$heavy" --duration 1 --set body.mass=2 >"$tmp/h3.csv"
check "--set body.mass changes the run" bash -c "! cmp -s '$tmp/h1.csv' '$tmp/h3.csv'"
"$prog" run "$heavy" --set body.colour=red 2>"$tmp/i.err" >/dev/null
check "unknown key refused" test $? -ne 0
check "unknown key named" grep -q "colour" "$tmp/i.err"
"$prog" run "$heavy" --set magnet.B=1 2>"$tmp/j.err" >/dev/null
check "unknown section refused" test $? -ne 0
check "unknown section named" grep -q "magnet" "$tmp/j.err"
"$prog" run "$heavy" --set body.mass=heavy 2>"$tmp/k.err" >/dev/null
check "bad override value refused" test $? -ne 0
check "bad override value names its key" grep -q "\[body\] mass" "$tmp/k.err"

echo "cli_input: $pass passed, $fail failed"
test $fail -eq 0
