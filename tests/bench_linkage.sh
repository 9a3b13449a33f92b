#!/usr/bin/env bash
# Issue 11: `chetayev` needs neither GSL nor SUNDIALS at run time; the peers live in the benchmark
# program chetayev-bench, which `chetayev bench` runs from beside itself (the build tree) or from
# the install's libexec folder, and whose absence it reports instead of failing silently.
# Usage: bench_linkage.sh CHETAYEV CHETAYEV_BENCH BUILD_DIR CMAKE
set -u
prog=$1
bench=$2
build=$3
cmake=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { # name, then a command that must succeed
    local name=$1
    shift
    if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: $name"; fi
}
peer_libs='lib(gsl|gslcblas|sundials_[a-z]+)\.so'

ldd "$prog" >"$tmp/ldd.txt"
check "ldd runs on chetayev" test -s "$tmp/ldd.txt"
check "chetayev links no peer library" bash -c "! grep -E '$peer_libs' '$tmp/ldd.txt'"
# the check above can fail: the benchmark program links the peers when CMake found them
if grep -q 'CH_HAVE_GSL\|CH_HAVE_SUNDIALS' "$build/CMakeFiles/chetayev_bench.dir/flags.make" \
    2>/dev/null; then
    check "chetayev-bench links the peers" bash -c "ldd '$bench' | grep -qE '$peer_libs'"
fi

"$prog" bench --help >"$tmp/help.txt" 2>&1
check "chetayev bench --help runs chetayev-bench" grep -q '^usage: chetayev bench' "$tmp/help.txt"

# a copy of the program with no benchmark beside it or in ../libexec says what it looked for
mkdir -p "$tmp/alone/bin"
cp "$prog" "$tmp/alone/bin/chetayev"
"$tmp/alone/bin/chetayev" bench --help >"$tmp/alone.out" 2>"$tmp/alone.err"
check "missing benchmark: exit 1" test $? -eq 1
check "missing benchmark: says so" grep -q 'benchmark program is not installed' "$tmp/alone.err"
check "missing benchmark: names where it looked" grep -q "$tmp/alone/bin/chetayev-bench" \
    "$tmp/alone.err"
check "chetayev run still works alone" bash -c "'$tmp/alone/bin/chetayev' run --duration 0.1 \
    >/dev/null"

# an installed tree: bin/chetayev finds libexec/chetayev/chetayev-bench, also after a move
"$cmake" --install "$build" --prefix "$tmp/prefix" >/dev/null
check "installed chetayev-bench under libexec" \
    test -x "$tmp/prefix/libexec/chetayev/chetayev-bench"
mv "$tmp/prefix" "$tmp/moved"
"$tmp/moved/bin/chetayev" bench --help >"$tmp/inst.txt" 2>&1
check "installed chetayev bench runs it" grep -q '^usage: chetayev bench' "$tmp/inst.txt"
ldd "$tmp/moved/bin/chetayev" >"$tmp/ldd2.txt"
check "installed chetayev links no peer library" bash -c "! grep -E '$peer_libs' '$tmp/ldd2.txt'"

echo "bench_linkage: $pass passed, $fail failed"
test "$fail" -eq 0
