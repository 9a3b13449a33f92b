#!/usr/bin/env bash
# Issue 11 item 2: `chetayev bench SCENE` goes through the model descriptor, so a scene with a
# rotating frame is benchmarked with its frame: the start the bench reports is the one
# `chetayev run` writes for the same scene (the Jacobi integral with its frame term), not the
# inertial top's; the fused kernels (written for the inertial heavy top) are left out, and the
# peers integrate the scene's own system. The spherical pendulum (another model, (n, k) = (3, 3))
# runs through the same path.
# Usage: bench_scene.sh CHETAYEV SOURCE_DIR OUT_DIR
set -u
prog=$1
src=$2
out=$3
scene=$src/scenes/gyroscope_rotating_platform.ini
pendulum=$src/scenes/spherical_pendulum.ini
rm -rf "$out"
mkdir -p "$out"
fail=0
energy_of() { # the energy column of a CSV's first data row
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "energy") c = i }
               NR == 2 { print $c }' "$1"
}
check() { # name, then a command that must succeed
    local name=$1
    shift
    if ! "$@"; then fail=1; echo "FAILED: $name"; fi
}

"$prog" bench --smoke --no-builtin --out "$out" "$scene" "$pendulum" >"$out/stdout" \
    2>"$out/stderr"
check "bench --smoke on the rotating platform and the pendulum exits 0" test $? -eq 0
check "the two scenes only (--no-builtin)" test "$(grep -c '^  model: ' "$out/stdout")" -eq 2
check "the model's system is the rotating-frame one" \
    grep -q '^  model: rigid_body; system heavy rigid body in a rotating frame;' "$out/stdout"

# the energy at the start as the bench reports it and as `chetayev run` writes it (%.17g both)
bench_e=$(sed -n 's/^  start: energy \([^,]*\),.*/\1/p' "$out/stdout" | sed -n 1p)
"$prog" run "$scene" --duration 0.002 >"$out/run.csv"
run_e=$(energy_of "$out/run.csv")
check "bench start energy ($bench_e) is run's ($run_e)" test -n "$bench_e" -a "$bench_e" = "$run_e"
# ... and not the inertial top's: the same scene without its [rotating_frame] section
awk '/^\[/ { skip = ($0 == "[rotating_frame]") } !skip' "$scene" >"$out/inertial.ini"
"$prog" run "$out/inertial.ini" --duration 0.002 >"$out/inertial.csv"
inertial_e=$(energy_of "$out/inertial.csv")
check "the inertial top's energy ($inertial_e) differs" \
    test -n "$inertial_e" -a "$bench_e" != "$inertial_e"

check "fused kernels left out, with why" grep -q \
    '^  skipped fused kernels: written for the rigid body with gravity as its only effect' \
    "$out/stdout"
check "no fused solver ran" \
    bash -c "! grep -q '^check gyroscope_rotating_platform fused-' '$out/stdout'"
check "peers on the scene's own system" \
    grep -q 'peers through ch_system_rhs of the scene.s system' "$out/stdout"
check "reference computed by a method (the model has none for this scene)" \
    grep -Eq '^  reference at T = 10: [a-z0-9-]+ at h = ' "$out/stdout"
# the pendulum: its own model, state and invariants, every phase checked by the bench itself
check "pendulum's model" grep -q '^  model: spherical_pendulum; system spherical pendulum;' \
    "$out/stdout"
tracked='vertical_momentum (absolute; the "area" columns), norm_error (absolute); '
tracked+='state (n, k) = (3, 3)'
check "pendulum's second invariant is its vertical momentum" grep -qF "$tracked" "$out/stdout"
pend_e=$(sed -n 's/^  start: energy \([^,]*\),.*/\1/p' "$out/stdout" | sed -n 2p)
"$prog" run "$pendulum" --duration 0.005 >"$out/pendulum.csv"
check "pendulum start energy ($pend_e) is run's" test -n "$pend_e" -a \
    "$pend_e" = "$(energy_of "$out/pendulum.csv")"
check "pendulum: rk8 at its order" grep -q '^check spherical_pendulum rk8: order 8, slope .*: ok' \
    "$out/stdout"
check "pendulum: peers on the model's hand-written right-hand side" \
    grep -q "peers through the model's hand-written right-hand side" "$out/stdout"
exit $fail
