/* Progress of a bench run on stderr (issue 13): which scene and phase, which solver, how many
 * solvers and runs are done, the time elapsed and an estimate of the time left. A line is
 * written at most every `every` seconds of wall time, so a run of a few seconds stays quiet. */
#ifndef CH_BENCH_PROGRESS_H
#define CH_BENCH_PROGRESS_H

/* Starts the clock; every <= 0 writes a line at every event (tests). */
void bench_progress_start(double every);

/* A new phase of a scene over `units` solvers or candidate runs. */
void bench_progress_phase(const char *scene, const char *phase, int units);

/* Unit `index` (0-based) of the phase starts: solver `name`. `predicted` is its expected wall
 * seconds when known (T = 1e6 candidates), else NaN. */
void bench_progress_unit(int index, const char *name, double predicted);

/* A run finished (runs done are counted per phase). */
void bench_progress_run(void);

/* Within a long run: it has reached time t of T (called from the invariant monitor). */
void bench_progress_tick(double t, double T);

/* The phase is over: one last line when the phase took longer than `every`. */
void bench_progress_end(void);

#endif
