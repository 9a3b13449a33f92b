/* The benchmark's measurements of one scene, shared by the driver (bench.c) and the report
 * (report.c: table, ratios, CSV, plots). */
#ifndef CH_BENCH_RUN_H
#define CH_BENCH_RUN_H

#include <stdio.h>

#include "metrics.h"
#include "solver.h"

#define BENCH_MAX_SOLVERS 64
#define BENCH_MAX_POINTS 48
#define BENCH_MAX_SKIPPED 64
#define BENCH_LEVELS 7 /* final-state error levels 1e-6 .. 1e-12 */

/* Horizons: short, long, and the very long one that --long adds. */
#define BENCH_T_SHORT 10.0
#define BENCH_T_LONG 1e4
#define BENCH_T_VLONG 1e6

/* The long-horizon accuracy goal (issue 7): relative energy error <= 1e-10 throughout, with
 * |lambda|^2 - 1 and the area error <= 1e-12 for chetayev's method. */
#define BENCH_ENERGY_GOAL 1e-10
#define BENCH_CONSTRAINT_GOAL 1e-12

/* One configuration (a step or a tolerance) of one solver over one horizon. */
typedef struct bench_point {
    double param;
    double cpu;       /* CPU seconds of one run, without the invariant monitor */
    double raw_cpu;   /* CPU seconds of the monitored run (predicts the next one's cost) */
    bench_result r;
    double err, att, mom;          /* final-state errors (NaN: no reference at this T) */
    double energy, area, norm;     /* maximum invariant errors over the run */
    bench_drift *drift;            /* long horizons only */
} bench_point;

typedef struct bench_series {
    double T;
    int n;
    bench_point p[BENCH_MAX_POINTS];
    char stop[120]; /* why the sweep ended */
} bench_series;

typedef struct bench_config {
    int smoke;      /* quick self-check: small sweeps, single runs, no long horizon */
    int vlong;      /* --long: T = 1e6 as well, larger budgets, long sweeps on every scene */
    const char *out;
    double min_time;    /* a timed batch lasts at least this long (s) */
    int batches;        /* timed batches per configuration; the fastest counts */
    double short_cap;   /* largest single short-horizon run (s) */
    double short_budget; /* CPU seconds per solver and scene for the T = 10 sweep */
    long short_steps;   /* most steps of a short-horizon run */
    double short_stop;  /* the T = 10 sweep ends below this final-state error */
    double long_budget; /* CPU seconds per solver for the T = 1e4 sweep: peers and
                         * bounded-energy methods ... */
    double long_budget_other; /* ... and the others */
    double vlong_cap;   /* largest predicted T = 1e6 run (s) */
} bench_config;

typedef struct scene_bench {
    bench_scene sc;
    int nsolvers;
    bench_solver sv[BENCH_MAX_SOLVERS];
    int nskipped;
    char skipped[BENCH_MAX_SKIPPED][320];
    char peers_line[240];
    /* reference at T_SHORT */
    double ref_x[4], ref_y[3];
    int ref_ok;
    double ref_agreement;
    char ref_text[600];
    double monitor_cost; /* CPU seconds per monitor call, subtracted from long runs */
    double ns_per_step[BENCH_MAX_SOLVERS], evals_per_step[BENCH_MAX_SOLVERS];
    double timing_param[BENCH_MAX_SOLVERS];
    bench_series *shortw, *longw, *vlongw; /* one per solver; longw/vlongw may be NULL */
    int run_long;
    char cost_text[200]; /* where the bench's own time went */
} scene_bench;

/* Generic methods and the fused kernel of the same scheme: their per-step cost ratio is a
 * target (issue 7: <= 1.5). */
#define BENCH_FUSED_PAIRS(X) X("rk4", "fused-rk4") X("split-axes", "fused-strang")

/* The accuracy levels 1e-6 .. 1e-12. */
double bench_level(int i);

/* Writes the summary table and the ratios of every scene to f, and CSV files and gnuplot
 * plots (when gnuplot is on PATH) to cfg->out. Returns 0, or -1 when a file could not be
 * written (a message went to stderr). */
int bench_report(FILE *f, scene_bench *const *scenes, int n, const bench_config *cfg,
                 const char *machine);

#endif
