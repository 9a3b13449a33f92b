#!/usr/bin/env bash
# Every shipped scene (and the built-in default) gives the CSV it gave before: the SHA-256 of
# `chetayev run SCENE` at the scene's own settings, in tests/scene_csv.sha256 (same compiler
# flags, -ffp-contract=off; a different libm may change the last bits of sin/cos and so these
# sums). First recorded from the program before the model descriptor, which left every CSV
# bit-identical; recorded again after the explicit RK update became compensated (issue 13),
# which moves rk4's last bits: largest change 2e-14 on the default top, 1.2e-8 on the
# separatrix, where the motion amplifies round-off. A change of these sums must be explained.
set -u
prog=$1
src=$2
fail=0
n=0
while read -r sum what; do
    n=$((n + 1))
    if [ "$what" = default ]; then
        got=$("$prog" run | sha256sum | cut -d' ' -f1)
    else
        got=$("$prog" run "$src/$what" | sha256sum | cut -d' ' -f1)
    fi
    if [ "$got" != "$sum" ]; then
        echo "FAILED: $what: CSV differs from the recorded one"
        fail=$((fail + 1))
    fi
done <"$src/tests/scene_csv.sha256"
echo "scene_csv: $n scenes, $fail differ"
test "$fail" -eq 0
