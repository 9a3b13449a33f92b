#!/usr/bin/env bash
# Throughput of `chetayev sweep` on the default sweep (the Kapitza map of
# scenes/vibrating_support.ini, 16 x 12 cells, T = 2, max tilt): cells per second with 1 and 2
# OpenMP threads and with 1 and 2 MPI ranks (1 thread each), best of REPEATS runs each (the best
# is the least disturbed by other load). Not a test: a measurement (docs/sweeps.md).
# Usage: sweep_throughput.sh PROGRAM SOURCE_DIR [REPEATS]
set -eu
prog=$1
src=$2
repeats=${3:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
grid=(sweep "$src/scenes/vibrating_support.ini" --vary accelerating_frame.amplitude=0:1600:16
      --vary accelerating_frame.frequency=50:250:12 --measure max_tilt --duration 2)
# On a loaded machine the wall-clock rate says how much CPU the run was given; the rate per
# CPU second (user + system of all threads and ranks) says what the parallel run costs, so it
# is printed too: equal per-CPU rates mean no parallel overhead, and the speed-up on idle cores
# would be the core count.
TIMEFORMAT='%U %S'
best() { # label, command...: the best cells/s of $repeats runs, and cells per CPU second
    local label=$1 b=0 r c cpu=0
    shift
    for _ in $(seq "$repeats"); do
        c=$( { time "$@" --out "$tmp/o" 2>/dev/null >/dev/null; } 2>&1 )
        r=$(sed -n 's/.* \([0-9.]*\) cells\/s.*/\1/p' "$tmp/o/timing.txt")
        n=$(sed -n 's/.*: \([0-9]*\) cells,.*/\1/p' "$tmp/o/timing.txt")
        cpu=$(awk -v a="$cpu" -v n="$n" -v u="${c% *}" -v s="${c#* }" \
            'BEGIN {v = n / (u + s); print (v > a) ? v : a}')
        b=$(awk -v a="$b" -v c="$r" 'BEGIN {print (c > a) ? c : a}')
    done
    printf '%s %s (per CPU second: %.1f)\n' "$label" "$b" "$cpu"
}
t1=$(best "1 rank x 1 thread " "$prog" "${grid[@]}" --threads 1)
t2=$(best "1 rank x 2 threads" "$prog" "${grid[@]}" --threads 2)
echo "$t1"
echo "$t2"
if command -v mpirun >/dev/null; then
    r1=$(best "1 rank x 1 thread (mpirun)" mpirun -np 1 "$prog" "${grid[@]}" --threads 1)
    r2=$(best "2 ranks x 1 thread " mpirun -np 2 "$prog" "${grid[@]}" --threads 1)
    echo "$r1"
    echo "$r2"
fi
rate() { echo "$1" | sed 's/.* \([0-9.]*\) (per CPU.*/\1/'; }
awk -v a="$(rate "$t1")" -v b="$(rate "$t2")" 'BEGIN {printf "threads: speed-up %.2f\n", b / a}'
if [ -n "${r2:-}" ]; then
    awk -v a="$(rate "$r1")" -v b="$(rate "$r2")" 'BEGIN {printf "ranks: speed-up %.2f\n", b / a}'
fi
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
