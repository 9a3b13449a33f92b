/* chetayev-bench: the benchmark program, which `chetayev bench` runs (apps/cli/bench.c). It is a
 * program of its own because it alone links the peer libraries (GSL, SUNDIALS). */
#include "bench.h"

int main(int argc, char **argv) { return ch_bench_command(argc - 1, argv + 1); }
