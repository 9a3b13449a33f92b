/* The benchmark's error measures, kept free of timing and I/O so that tests/test_bench.c can
 * check them: final-state errors (attitude as a rotation distance), invariant errors tracked
 * along a run with their drift against t, work-precision slopes and the cheapest
 * configuration reaching an accuracy level. */
#ifndef CH_BENCH_METRICS_H
#define CH_BENCH_METRICS_H

/* Attitude error in radians: the angle of the rotation between lambda / |lambda| and
 * ref / |ref| (ch_quat_distance), so lambda and -lambda are the same attitude and a norm drift
 * (reported separately as |lambda|^2 - 1) does not count as a rotation. */
double bench_attitude_error(const double lambda[4], const double ref[4]);

/* Relative error |v - ref| / |ref| of n values (absolute when ref = 0); NaN when not finite. */
double bench_vector_error(int n, const double *v, const double *ref);

/* Relative momentum error |y - ref| / |ref| (absolute when ref = 0): bench_vector_error of 3. */
double bench_momentum_error(const double y[3], const double ref[3]);

/* Final-state error: the larger of the attitude error and the relative momentum error. */
double bench_state_error(const double lambda[4], const double y[3], const double lambda_ref[4],
                         const double y_ref[3]);

/* |v - v0| / |v0| (absolute when v0 = 0); NaN when v is not finite. */
double bench_relative_error(double v, double v0);

/* Samples kept for a drift plot: log-spaced in t, each the largest error since the last. */
#define BENCH_DRIFT_MAX 160
typedef struct bench_drift {
    int n;
    double t[BENCH_DRIFT_MAX];
    double energy[BENCH_DRIFT_MAX], area[BENCH_DRIFT_MAX], norm[BENCH_DRIFT_MAX];
    double next_t, factor;         /* next sample time; ratio of consecutive sample times */
    double win_e, win_a, win_n;    /* maxima since the last sample */
} bench_drift;

/* Invariant errors along a run: relative energy error, absolute area error |A - A0| and
 * ||lambda|^2 - 1|, each as the maximum over every state seen. A NaN invariant (not provided
 * by the scene) stays NaN; a non-finite value of a provided one makes its maximum infinite. */
typedef struct bench_track {
    double e0, a0;
    double max_energy, max_area, max_norm;
    unsigned long updates;
    bench_drift *drift; /* NULL: no drift samples */
} bench_track;

/* Starts tracking from the initial invariants; drift (may be NULL) is sampled from t_first
 * on, per_decade samples per decade of t. */
void bench_track_init(bench_track *tr, double energy0, double area0, double norm0,
                      bench_drift *drift, double t_first, int per_decade);

/* Records the invariants of the state at time t. */
void bench_track_update(bench_track *tr, double t, double energy, double area, double norm);

/* Closes the last drift window at the final time t (call once at the end of a run). */
void bench_track_finish(bench_track *tr, double t);

/* Least-squares slope of log(err) against log(h) over the points with lo < err < hi
 * (finite, positive h): points at the round-off floor (<= lo) and outside the asymptotic range
 * (>= hi) are dropped, and of the rest only the `tail` with the smallest h are fitted (all when
 * tail <= 0). Returns NaN with fewer than three points left; *used (may be NULL) gets the
 * number of points fitted. At most 64 points are considered. */
double bench_slope(int n, const double *h, const double *err, double lo, double hi, int tail,
                   int *used);

/* The slope shortfall below its order a method may show (0.3; 0.7 from order 10 on). */
double bench_order_slack(int order);

/* The order check of the smoke test: 1 when the slope (bench_slope over the same arguments)
 * is at least order - bench_order_slack(order) (docs/design.md sec. 6.2), 0 when it is below, -1 when fewer than three
 * points leave no slope. *slope and *used (may be NULL) get the fit. */
int bench_order_ok(int n, const double *h, const double *err, double lo, double hi, int tail,
                   int order, double *slope, int *used);

/* Index of the configuration with the smallest cost among those with err <= level (both
 * finite), or -1 when none reaches the level. */
int bench_cheapest(int n, const double *cost, const double *err, double level);

#endif
