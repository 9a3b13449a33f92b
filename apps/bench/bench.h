/* `chetayev bench`: what accuracy costs in time (docs/benchmarks.md). */
#ifndef CH_BENCH_H
#define CH_BENCH_H

/* The subcommand: argv holds its own arguments [SCENE...] [--long] [--smoke] [--out DIR].
 * Returns the exit code: 0, 1 when a check failed or a run could not be set up, 2 on bad
 * usage. */
int ch_bench_command(int argc, char **argv);

#endif
