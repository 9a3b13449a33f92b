#!/usr/bin/env bash
# `chetayev sweep` and `chetayev section` end to end: the same CSV byte for byte with 1 and 2
# threads and (when mpirun is given) 1 and 2 ranks, timings only in timing.txt, a failed cell
# recorded while the sweep goes on, and each kind of bad input refused naming its flag.
# Usage: sweep.sh PROGRAM SOURCE_DIR [MPIRUN]
set -u
prog=$1
src=$2
mpirun=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { # name, then a command that must succeed
    local name=$1
    shift
    if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: $name"; fi
}
# Open MPI refuses root without these; --oversubscribe lets 2 ranks start on a 1-core runner.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
scene=$src/scenes/vibrating_support.ini
grid=(--vary accelerating_frame.amplitude=0:1600:4 --vary accelerating_frame.frequency=50:200:3
      --measure max_tilt --measure megno --measure final --duration 0.5)

"$prog" sweep "$scene" "${grid[@]}" --threads 1 --out "$tmp/t1" 2>"$tmp/t1.err"
check "sweep exits 0" test $? -eq 0
check "12 cells + header" test "$(wc -l <"$tmp/t1/sweep.csv")" -eq 13
check "header" grep -q "^accelerating_frame.amplitude,accelerating_frame.frequency,status,steps," \
    "$tmp/t1/sweep.csv"
check "cells in order" test \
    "$(sed -n '2p;3p;5p' "$tmp/t1/sweep.csv" | cut -d, -f1,2 | tr '\n' ' ')" \
    = "0,50 0,125 533.33333333333337,50 "
check "all cells ok" test "$(cut -d, -f3 "$tmp/t1/sweep.csv" | sort | uniq -c | awk '{print $2}' \
    | tr '\n' ' ')" = "ok status "
check "summary names ranks x threads" grep -q "1 rank x 1 thread" "$tmp/t1.err"
check "timings in timing.txt" grep -q "cells/s" "$tmp/t1/timing.txt"
check "no timing in the CSV" test -z "$(grep -l 'cells/s' "$tmp/t1/sweep.csv")"
if command -v gnuplot >/dev/null; then
    check "heat map for two keys" grep -q "<svg" "$tmp/t1/heatmap.svg"
fi

"$prog" sweep "$scene" "${grid[@]}" --threads 2 --out "$tmp/t2" 2>"$tmp/t2.err"
check "2 threads: same CSV" cmp -s "$tmp/t1/sweep.csv" "$tmp/t2/sweep.csv"
check "2 threads named" grep -q "1 rank x 2 threads" "$tmp/t2.err"
# Open MPI's runtime keeps allocations to the end that LeakSanitizer reports as leaks (not ours:
# the same code without MPI runs above with leak detection on), so ranks run without it.
mpi() { ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 "$mpirun" "$@"; }
if [ -n "$mpirun" ]; then
    for r in 1 2; do
        for t in 1 2; do
            mpi -np $r "$prog" sweep "$scene" "${grid[@]}" --threads $t \
                --out "$tmp/r${r}t$t" 2>"$tmp/r${r}t$t.err"
            check "$r ranks x $t threads: exits 0" test $? -eq 0
            check "$r ranks x $t threads: same CSV" cmp -s "$tmp/t1/sweep.csv" \
                "$tmp/r${r}t$t/sweep.csv"
        done
    done
    check "2 ranks named" grep -q "2 ranks x 2 threads" "$tmp/r2t2.err"
fi

# Progress: none for a short run (only the summary), a line per cell with --progress 0.
check "short run: summary only" test "$(wc -l <"$tmp/t1.err")" -eq 1
"$prog" sweep "$scene" --vary gravity.g=0:9.81:4 --duration 0.1 --threads 1 --progress 0 \
    >/dev/null 2>"$tmp/progress.err"
check "progress lines: cells, rate, time left" test \
    "$(grep -cE '^chetayev sweep: [123]/4 cells, [0-9.]+ cells/s, ~[0-9]+ s left$' \
    "$tmp/progress.err")" -eq 3

# A cell that cannot be built (negative inertia) is a row with its status and message.
"$prog" sweep "$scene" --vary "body.inertia[0]=-1:1.25:2" --measure max_tilt --duration 0.1 \
    >"$tmp/failed.csv" 2>"$tmp/failed.err"
check "failed cell: sweep exits 0" test $? -eq 0
check "failed cell recorded" grep -q "^-1,.*inertia" "$tmp/failed.csv"
check "failed cell counted" grep -q "2 cells, 1 failed" "$tmp/failed.err"
check "other cell ran" grep -q "^1.25,ok,200," "$tmp/failed.csv"

# Any model through its descriptor: the spherical pendulum's keys, invariants and columns.
"$prog" sweep "$src/scenes/spherical_pendulum.ini" --vary pendulum.g=1:3:3 --measure max:x3 \
    --duration 0.5 >"$tmp/sp.csv" 2>/dev/null
check "second model: exits 0" test $? -eq 0
check "second model: its header" test "$(head -1 "$tmp/sp.csv")" = \
    "pendulum.g,status,steps,drift_energy,drift_vertical_momentum,drift_norm_error,max_x3,message"
check "second model: 3 cells ok" test "$(grep -c ',ok,100,' "$tmp/sp.csv")" -eq 3

# Bad input: exit 2, one message naming the flag, nothing run.
bad() { # name, expected text, arguments...
    local name=$1 text=$2
    shift 2
    "$prog" "$@" >"$tmp/bad.out" 2>"$tmp/bad.err"
    local rc=$?
    check "$name: exit 2" test $rc -eq 2
    check "$name: names it" grep -qF -- "$text" "$tmp/bad.err"
    check "$name: no output" test ! -s "$tmp/bad.out"
}
bad "unknown section" "--vary gravityy.g: override gravityy.g=0" sweep "$scene" \
    --vary gravityy.g=0:1:2
bad "unknown key" "--vary gravity.gg" sweep "$scene" --vary gravity.gg=0:1:2
bad "empty range" "--vary gravity.g=2:1:3: empty range" sweep "$scene" --vary gravity.g=2:1:3
bad "N = 0" "--vary gravity.g=0:1:0: N = 0" sweep "$scene" --vary gravity.g=0:1:0
bad "N not whole" "N must be a whole number" sweep "$scene" --vary gravity.g=0:1:2.5
bad "not a range" "the range must be LO:HI:N" sweep "$scene" --vary gravity.g=0:1
bad "grid too large" "the grid has 1000000000000 cells (1000000 x 1000000)" sweep "$scene" \
    --vary gravity.g=0:1:1000000 --vary body.mass=1:2:1000000
bad "integrator keys" "the integrator is one for the whole sweep" sweep "$scene" \
    --vary integrator.step=0.1:0.2:2
bad "unknown measure" "--measure wobble" sweep "$scene" --vary gravity.g=0:1:2 --measure wobble
bad "unknown column" "--measure max:zz" sweep "$scene" --vary gravity.g=0:1:2 --measure max:zz
bad "no --vary" "--vary is required" sweep "$scene"
bad "bad threads" "--threads" sweep "$scene" --vary gravity.g=0:1:2 --threads 0
bad "component of an absent key" "--vary rotating_frame.omega[2]" sweep "$scene" \
    --vary "rotating_frame.omega[2]=0:1:2"
bad "section without plane" "--plane is required" section "$scene"
bad "section bad column" "--plane zz=0" section "$scene" --plane zz=0
bad "section bad direction" "direction must be up, down or both" section "$scene" \
    --plane q=0:sideways

# Sections: the same crossings with 1 and 2 threads (and ranks), a crossing per half turn.
ko=$src/scenes/hard/kovalevskaya.ini
sec=(--plane q=0:up --vary "initial.angular_velocity[2]=0.5:1.5:3" --duration 30 --plot p,r)
"$prog" section "$ko" "${sec[@]}" --threads 1 --out "$tmp/s1" 2>"$tmp/s1.err"
check "section exits 0" test $? -eq 0
check "section has crossings of all 3 cells" test "$(tail -n +2 "$tmp/s1/section.csv" \
    | cut -d, -f1 | sort -u | wc -l)" -eq 3
# q (field 9) at a crossing is the root of the interpolant: zero to rounding
check "crossings on the plane" awk -F, 'NR > 1 && ($9 > 1e-12 || $9 < -1e-12) {bad = 1}
    END {exit bad}' "$tmp/s1/section.csv"
check "cells file" grep -q "^2,1.5,ok,3000," "$tmp/s1/cells.csv"
"$prog" section "$ko" "${sec[@]}" --threads 2 --out "$tmp/s2" 2>/dev/null
check "section, 2 threads: same CSV" cmp -s "$tmp/s1/section.csv" "$tmp/s2/section.csv"
if [ -n "$mpirun" ]; then
    mpi -np 2 "$prog" section "$ko" "${sec[@]}" --threads 1 --out "$tmp/s3" 2>/dev/null
    check "section, 2 ranks: same CSV" cmp -s "$tmp/s1/section.csv" "$tmp/s3/section.csv"
fi
if command -v gnuplot >/dev/null; then
    check "section scatter plot" grep -q "<svg" "$tmp/s1/section.svg"
fi

echo "sweep.sh: $pass passed, $fail failed"
test $fail -eq 0
