/* `chetayev bench`: work-precision and invariant drift of every registered method, of the
 * peers (GSL, SUNDIALS) and of the fused kernels, on the built-in scenes and any scene file
 * given (docs/benchmarks.md). This file drives the runs; report.c prints and plots them. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bench.h"
#include "fused.h"
#include "run.h"

double bench_level(int i) { return pow(10.0, -6.0 - i); }

/* ---- scenes -------------------------------------------------------------------------------- */

static int invariant_index(const ch_system *sys, const char *name)
{
    for (int i = 0; i < sys->n_invariants; i++)
        if (sys->invariant_names && sys->invariant_names[i] &&
            !strcmp(sys->invariant_names[i], name))
            return i;
    return -1;
}

#define MAX_INVARIANTS 32

/* Finishes a scene whose rb, x0 and y0 are set: what the hand formula covers, invariants. */
static int scene_finish(bench_scene *sc, char *msg, size_t len)
{
    const ch_system *sys = &sc->rb->system;
    if (sys->n_invariants > MAX_INVARIANTS) {
        snprintf(msg, len, "%d invariants, more than the %d the bench reads", sys->n_invariants,
                 MAX_INVARIANTS);
        return -1;
    }
    sc->hand_ok = bench_body_from_model(sc->rb, &sc->body) == 0;
    sc->free_body = ch_rigid_body_effect_name(sc->rb, 0) == NULL;
    sc->ie = invariant_index(sys, "energy");
    sc->ia = invariant_index(sys, "area");
    sc->in = invariant_index(sys, "norm_error");
    double v[MAX_INVARIANTS];
    if (ch_system_invariants(sys, 0.0, sc->x0, sc->y0, v)) {
        snprintf(msg, len, "the invariants callback failed");
        return -1;
    }
    sc->inv0[0] = sc->ie >= 0 ? v[sc->ie] : NAN;
    sc->inv0[1] = sc->ia >= 0 ? v[sc->ia] : NAN;
    sc->inv0[2] = sc->in >= 0 ? v[sc->in] : NAN;
    return 0;
}

static int scene_from(bench_scene *sc, const ch_scene *s, char *msg, size_t len)
{
    ch_error err = {0, ""};
    sc->rb = malloc(sizeof *sc->rb);
    if (!sc->rb) {
        snprintf(msg, len, "out of memory");
        return -1;
    }
    if (ch_rigid_body_init(sc->rb, &s->body, &err) ||
        ch_rigid_body_state(sc->rb, s->quaternion, s->angular_velocity, sc->x0, sc->y0, &err)) {
        snprintf(msg, len, "%.*s", (int)(len ? len - 1 : 0), err.message);
        return -1;
    }
    return scene_finish(sc, msg, len);
}

static int scene_heavy_top(bench_scene *sc, char *msg, size_t len)
{
    ch_scene s;
    ch_scene_default(&s);
    snprintf(sc->name, sizeof sc->name, "heavy-top");
    snprintf(sc->title, sizeof sc->title,
             "default asymmetric heavy top: I = (1, 2, 3), r_c = (0, 0, 1), Mg = 1, "
             "lambda0 = 0.5 rad about x, y0 = (1, 1, 1)");
    return scene_from(sc, &s, msg, len);
}

static int scene_free_body(bench_scene *sc, char *msg, size_t len)
{
    ch_scene s;
    ch_scene_default(&s);
    s.body.inertia[0] = 2.0;
    s.body.inertia[1] = 1.0;
    s.body.inertia[2] = 2.0 / 3.0;
    s.body.gravity = 0;
    s.body.center_of_mass[2] = 0.0;
    /* 1 + 2/3 < 2: Hairer-Lubich-Wanner's test body breaks the triangle inequality */
    s.body.allow_nonphysical_inertia = 1;
    const double q[4] = {1.0, 0.0, 0.0, 0.0};
    memcpy(s.quaternion, q, sizeof q);
    s.angular_velocity[0] = cos(1.1) / s.body.inertia[0];
    s.angular_velocity[1] = 0.0;
    s.angular_velocity[2] = sin(1.1) / s.body.inertia[2];
    snprintf(sc->name, sizeof sc->name, "free-body");
    snprintf(sc->title, sizeof sc->title,
             "free body: I = (2, 1, 2/3), lambda0 = identity, y0 = (cos 1.1, 0, sin 1.1)");
    if (scene_from(sc, &s, msg, len))
        return -1;
    /* y0 exactly as specified, not via omega = y0 / I and back */
    sc->y0[0] = cos(1.1);
    sc->y0[1] = 0.0;
    sc->y0[2] = sin(1.1);
    return scene_finish(sc, msg, len);
}

static int scene_file(bench_scene *sc, const char *path, char *msg, size_t len)
{
    ch_scene s;
    ch_error err = {0, ""};
    if (ch_scene_load(path, &s, &err)) {
        snprintf(msg, len, "%.*s", (int)(len ? len - 1 : 0), err.message);
        return -1;
    }
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(sc->name, sizeof sc->name, "%s", base);
    char *dot = strrchr(sc->name, '.');
    if (dot && dot != sc->name)
        *dot = '\0';
    const double *I = s.body.inertia, *r = s.body.center_of_mass;
    snprintf(sc->title, sizeof sc->title,
             "scene file %s: I = (%g, %g, %g), r_c = (%g, %g, %g), M = %g, %s", base, I[0], I[1],
             I[2], r[0], r[1], r[2], s.body.mass, s.body.gravity ? "gravity" : "no gravity");
    if (s.normalised)
        fprintf(stderr, "chetayev bench: %s: quaternion had norm %.17g; normalised on load\n",
                path, s.normalisation);
    return scene_from(sc, &s, msg, len);
}

/* ---- the invariant monitor ----------------------------------------------------------------- */

typedef struct monitor {
    const bench_scene *sc;
    bench_track tr;
} monitor;

static void monitor_fn(void *ctx, double t, const double *x, const double *y)
{
    monitor *m = ctx;
    const bench_scene *sc = m->sc;
    double v[MAX_INVARIANTS];
    if (ch_system_invariants(&sc->rb->system, t, x, y, v)) {
        bench_track_update(&m->tr, t, NAN, NAN, NAN);
        return;
    }
    bench_track_update(&m->tr, t, sc->ie >= 0 ? v[sc->ie] : NAN, sc->ia >= 0 ? v[sc->ia] : NAN,
                       sc->in >= 0 ? v[sc->in] : NAN);
}

static void monitor_init(monitor *m, const bench_scene *sc, bench_drift *drift)
{
    m->sc = sc;
    /* drift samples from t = 0.01 on, ten per decade, for every solver alike */
    bench_track_init(&m->tr, sc->inv0[0], sc->inv0[1], sc->inv0[2], drift, 0.01, 10);
}

/* CPU seconds of one monitor call, subtracted from the monitored long runs (the fastest of
 * three batches of calls on the initial state: the cost does not depend on the state). */
static double monitor_cost(const bench_scene *sc, int smoke)
{
    const long calls = smoke ? 20000 : 200000;
    double best = INFINITY;
    for (int b = 0; b < 3; b++) {
        monitor m;
        monitor_init(&m, sc, NULL);
        bench_obs obs = {monitor_fn, &m};
        double t0 = bench_cpu_seconds();
        for (long i = 0; i < calls; i++)
            obs.fn(obs.ctx, (double)i, sc->x0, sc->y0);
        double dt = (bench_cpu_seconds() - t0) / (double)calls;
        if (dt < best)
            best = dt;
    }
    return best;
}

/* ---- timing -------------------------------------------------------------------------------- */

/* CPU seconds of one unmonitored run: runs are repeated until a batch lasts min_time, and the
 * fastest of `batches` batches counts (the others absorb interference from other processes). */
static double time_runs(bench_solver *sv, const bench_scene *sc, double T, double param,
                        double min_time, int batches, bench_result *r)
{
    double t0 = bench_cpu_seconds();
    sv->run(sv, sc, T, param, NULL, r);
    double one = bench_cpu_seconds() - t0, best = one;
    if (one >= 10.0 * min_time)
        return one;
    long reps = one >= min_time ? 1 : (long)ceil(min_time / (one > 1e-8 ? one : 1e-8));
    for (int b = 0; b < batches; b++) {
        t0 = bench_cpu_seconds();
        for (long i = 0; i < reps; i++)
            sv->run(sv, sc, T, param, NULL, r);
        double dt = (bench_cpu_seconds() - t0) / (double)reps;
        if (dt < best)
            best = dt;
    }
    return best;
}

/* ---- references ---------------------------------------------------------------------------- */

/* The reference step of a method of order p: local errors near 1e-14 per unit time. */
static double reference_step(int order, double T)
{
    double h = 0.3 * pow(10.0, -14.0 / (order > 0 ? order : 1));
    h = h < 1e-4 ? 1e-4 : (h > 1e-2 ? 1e-2 : h);
    double n = ceil(T / h);
    return T / n;
}

static int find_solver(const scene_bench *B, const char *name)
{
    for (int i = 0; i < B->nsolvers; i++)
        if (!strcmp(B->sv[i].name, name))
            return i;
    return -1;
}

/* The highest-order chetayev method (explicit ones first at equal order: cheaper at small
 * steps), skipping `not` and, when avoid is set, the family of `not` (same create function). */
static int pick_method(const scene_bench *B, int not, int avoid_family)
{
    int best = -1;
    for (int i = 0; i < B->nsolvers; i++) {
        const bench_solver *s = &B->sv[i];
        if (s->kind != BENCH_CHETAYEV || i == not)
            continue;
        if (avoid_family && not >= 0 && s->method->create == B->sv[not].method->create)
            continue;
        if (best < 0 || s->order > B->sv[best].order ||
            (s->order == B->sv[best].order && (s->method->flags & CH_METHOD_EXPLICIT) &&
             !(B->sv[best].method->flags & CH_METHOD_EXPLICIT)))
            best = i;
    }
    return best;
}

static int run_plain(scene_bench *B, int si, double T, double param, bench_result *r)
{
    B->sv[si].run(&B->sv[si], &B->sc, T, param, NULL, r);
    return r->status;
}

/* Runs confirmation c of the reference (a chetayev method at its reference step, or a peer at
 * a tight tolerance) and appends its agreement to text; returns the agreement (NaN: none). */
static double confirm(scene_bench *B, int c, char *text, size_t len)
{
    const double T = BENCH_T_SHORT;
    if (c < 0)
        return NAN;
    /* rk8pd's and ERK8's errors per unit time track the tolerance; 1e-15 is their floor */
    double param = B->sv[c].adaptive ? 1e-15 : reference_step(B->sv[c].order, T);
    bench_result r;
    size_t used = strlen(text);
    if (run_plain(B, c, T, param, &r)) {
        snprintf(text + used, len - used, "; %s at %s = %.3g failed", B->sv[c].name,
                 B->sv[c].adaptive ? "tol" : "h", param);
        return NAN;
    }
    double a = bench_state_error(r.x, r.y, B->ref_x, B->ref_y);
    snprintf(text + used, len - used, "; %s at %s = %.3g agrees to %.2e", B->sv[c].name,
             B->sv[c].adaptive ? "tol" : "h", param, a);
    return a;
}

/* The compensated RK4 reference at T from the scene's start: steps doubled from 1e5 until h
 * and 2h agree to 1e-14 (the update's round-off is compensated, so only truncation is left,
 * and it falls 16-fold per halving). Returns the steps used; *self gets the h/2h agreement. */
static long compensated_reference(const bench_scene *sc, double T, double *s1, double *self)
{
    long n = 100000;
    double s2[7];
    for (;;) {
        memcpy(s1, sc->x0, 4 * sizeof(double));
        memcpy(s1 + 4, sc->y0, 3 * sizeof(double));
        memcpy(s2, s1, 7 * sizeof(double));
        bench_rk4_compensated(&sc->body, T / (double)n, n, s1);
        bench_rk4_compensated(&sc->body, 2.0 * T / (double)n, n / 2, s2);
        *self = bench_state_error(s2, s2 + 4, s1, s1 + 4);
        if (!(*self > 1e-14) || n >= 6400000L)
            return n;
        n *= 2;
    }
}

/* The exact free rigid body at T from the scene's start (ch_euler_top_flow). */
static int exact_at(const bench_scene *sc, double T, double x[4], double y[3])
{
    memcpy(x, sc->x0, 4 * sizeof(double));
    memcpy(y, sc->y0, 3 * sizeof(double));
    return ch_euler_top_flow(sc->rb->params.inertia, T, x, y) == CH_OK;
}

/* The reference at T_SHORT. A free body: the exact Euler top. Otherwise computed by the suite
 * itself: for scenes the hand-written formula covers, RK4 with compensated summation at a small
 * step (truncation ~1e-15, round-off ~1e-16); else the highest-order registered method at a
 * small step. Confirmed by the highest-order registered method of another family and by a peer
 * at a tight tolerance. */
static void make_reference(scene_bench *B)
{
    const double T = BENCH_T_SHORT;
    char *text = B->ref_text;
    const size_t len = sizeof B->ref_text;
    double self, a0 = NAN;
    int p = -1;
    B->ref_ok = 0;
    B->ref_agreement = NAN;
    if (B->sc.free_body && exact_at(&B->sc, T, B->ref_x, B->ref_y)) {
        /* the flow property phi_T = phi_{T/2} o phi_{T/2} checks the closed form */
        double x[4], y[3];
        exact_at(&B->sc, T / 2, x, y);
        ch_euler_top_flow(B->sc.rb->params.inertia, T / 2, x, y);
        self = bench_state_error(x, y, B->ref_x, B->ref_y);
        snprintf(text, len,
                 "reference: the exact Euler top (ch_euler_top_flow) at every T (flow property "
                 "at T = %g: %.2e)",
                 T, self);
        if (B->sc.hand_ok) {
            double s1[7], selfc;
            long n = compensated_reference(&B->sc, T, s1, &selfc);
            double a = a0 = bench_state_error(s1, s1 + 4, B->ref_x, B->ref_y);
            size_t used = strlen(text);
            snprintf(text + used, len - used,
                     "; compensated RK4 at h = %.3g (%ld steps) agrees to %.2e", T / (double)n,
                     n, a);
        }
    } else if (B->sc.hand_ok) {
        double s1[7];
        long n = compensated_reference(&B->sc, T, s1, &self);
        memcpy(B->ref_x, s1, sizeof B->ref_x);
        memcpy(B->ref_y, s1 + 4, sizeof B->ref_y);
        snprintf(text, len,
                 "reference at T = %g: RK4 with compensated summation on the hand-written "
                 "formula, h = %.3g (%ld steps; at 2h it differs by %.2e)",
                 T, T / (double)n, n, self);
    } else {
        p = pick_method(B, -1, 0);
        if (p < 0) {
            snprintf(text, len, "no reference: no method supports the scene");
            return;
        }
        bench_result r1, r2;
        double h = reference_step(B->sv[p].order, T);
        if (run_plain(B, p, T, h, &r1) || run_plain(B, p, T, 2.0 * h, &r2)) {
            snprintf(text, len, "no reference: %s at h = %g failed: %s", B->sv[p].name, h,
                     r1.status ? r1.message : r2.message);
            return;
        }
        memcpy(B->ref_x, r1.x, sizeof B->ref_x);
        memcpy(B->ref_y, r1.y, sizeof B->ref_y);
        self = bench_state_error(r2.x, r2.y, r1.x, r1.y);
        snprintf(text, len, "reference at T = %g: %s at h = %.4g (%ld steps; at 2h it differs "
                            "by %.2e)",
                 T, B->sv[p].name, h, r1.steps, self);
    }
    B->ref_ok = 1;
    /* Another family than the reference's: a computed reference's method, or explicit RK for
     * the compensated RK4 and the exact flow (rk8 shares their tableau-driven code path). */
    const int family = p >= 0 ? p : find_solver(B, "rk4");
    double a1 = confirm(B, pick_method(B, family, family >= 0), text, len);
    int peer = find_solver(B, "gsl-rk8pd");
    double a2 = confirm(B, peer >= 0 ? peer : find_solver(B, "arkode-erk8"), text, len);
    /* the reference is confirmed to the closest of the independent methods */
    B->ref_agreement = NAN;
    const double agree[3] = {a0, a1, a2};
    for (int i = 0; i < 3; i++)
        if (!isnan(agree[i]) && !(agree[i] >= B->ref_agreement))
            B->ref_agreement = agree[i];
    size_t used = strlen(text);
    if (isnan(B->ref_agreement)) {
        /* no second method: the step-doubling difference bounds the error instead */
        B->ref_agreement = self;
        snprintf(text + used, len - used, "; no second method: step-doubling agreement only");
    } else {
        snprintf(text + used, len - used, ": confirmed to %.2e", B->ref_agreement);
    }
}

/* The reference state at T, when one exists: the exact flow of a free body at any T, the
 * computed reference at T_SHORT. */
static int reference_at(const scene_bench *B, double T, double x[4], double y[3])
{
    if (B->sc.free_body && B->ref_ok)
        return exact_at(&B->sc, T, x, y);
    if (T != BENCH_T_SHORT || !B->ref_ok)
        return 0;
    memcpy(x, B->ref_x, 4 * sizeof(double));
    memcpy(y, B->ref_y, 3 * sizeof(double));
    return 1;
}

/* ---- one configuration ------------------------------------------------------------------- */

enum { TIME_REPEAT, TIME_MONITORED };

static void measure(scene_bench *B, int si, double T, double param, int timing,
                    const bench_config *cfg, bench_point *pt)
{
    bench_solver *sv = &B->sv[si];
    monitor m;
    monitor_init(&m, &B->sc, pt->drift);
    bench_obs obs = {monitor_fn, &m};
    pt->param = param;
    double t0 = bench_cpu_seconds();
    sv->run(sv, &B->sc, T, param, &obs, &pt->r);
    pt->raw_cpu = bench_cpu_seconds() - t0;
    bench_track_finish(&m.tr, T);
    pt->energy = m.tr.max_energy;
    pt->area = m.tr.max_area;
    pt->norm = m.tr.max_norm;
    double xr[4], yr[3];
    pt->err = pt->att = pt->mom = NAN;
    if (!pt->r.status && reference_at(B, T, xr, yr)) {
        pt->att = bench_attitude_error(pt->r.x, xr);
        pt->mom = bench_momentum_error(pt->r.y, yr);
        pt->err = bench_state_error(pt->r.x, pt->r.y, xr, yr);
    }
    if (pt->r.status) {
        pt->energy = pt->area = pt->norm = NAN;
        pt->cpu = pt->raw_cpu;
        return;
    }
    double sub = pt->raw_cpu - (double)m.tr.updates * B->monitor_cost;
    /* the subtraction cannot remove more than the monitor's share; 1 ns stands for "nothing
     * left" so that logarithms stay defined */
    pt->cpu = sub > 1e-9 ? sub : 1e-9;
    if (timing == TIME_REPEAT && !cfg->smoke) {
        bench_result r;
        pt->cpu = time_runs(sv, &B->sc, T, param, cfg->min_time, cfg->batches, &r);
    }
}

/* ---- sweeps -------------------------------------------------------------------------------- */

static double min_prev(const bench_series *S, int k, int field_energy)
{
    double m = INFINITY;
    for (int i = S->n - 1 - k; i < S->n - 1; i++) {
        if (i < 0)
            continue;
        double v = field_energy ? S->p[i].energy : S->p[i].err;
        if (v < m)
            m = v;
    }
    return m;
}

/* Short horizon: steps T/N with N = 20 * 2^(k/2) (tolerances 10^(-3 - k/3) for adaptive
 * peers), refined until the final-state error is below every level, stops improving
 * (round-off), or the next run would exceed the cap or the solver's budget. */
static void sweep_short(scene_bench *B, int si, const bench_config *cfg)
{
    bench_series *S = &B->shortw[si];
    const bench_solver *sv = &B->sv[si];
    S->T = BENCH_T_SHORT;
    S->n = 0;
    double spent = 0.0, t0 = bench_cpu_seconds();
    snprintf(S->stop, sizeof S->stop, "point limit");
    for (int k = 0; S->n < BENCH_MAX_POINTS; k++) {
        double param;
        if (sv->adaptive) {
            param = pow(10.0, -3.0 - k / 3.0);
            if (param < 0.999e-15) {
                snprintf(S->stop, sizeof S->stop, "tolerance floor 1e-15");
                break;
            }
        } else {
            double n = floor(20.0 * pow(2.0, k / 2.0) + 0.5);
            if (n > (double)cfg->short_steps) {
                snprintf(S->stop, sizeof S->stop, "step cap %ld", cfg->short_steps);
                break;
            }
            param = S->T / n;
        }
        bench_point *pt = &S->p[S->n++];
        measure(B, si, S->T, param, TIME_REPEAT, cfg, pt);
        if (pt->err < cfg->short_stop) {
            snprintf(S->stop, sizeof S->stop, "error below %.0e", cfg->short_stop);
            break;
        }
        /* adaptive errors do not fall monotonically with the tolerance: no stall rule */
        if (!sv->adaptive && S->n >= 4 && pt->err < 1e-7 && pt->err >= 0.8 * min_prev(S, 3, 0)) {
            snprintf(S->stop, sizeof S->stop, "round-off floor");
            break;
        }
        spent += bench_cpu_seconds() - t0;
        t0 = bench_cpu_seconds();
        if (pt->raw_cpu * 1.5 > cfg->short_cap) {
            snprintf(S->stop, sizeof S->stop, "run cap %.2g s", cfg->short_cap);
            break;
        }
        /* a configuration costs its run and its timing: about four runs */
        if (spent + 4.0 * 1.5 * pt->raw_cpu > cfg->short_budget) {
            snprintf(S->stop, sizeof S->stop, "budget %.2g s", cfg->short_budget);
            break;
        }
    }
}

/* Long horizon: h = 0.4 * 2^(-k/2) (tolerances 10^(-6 - k/2)), refined until the energy
 * error is below the goal with a margin, stops improving, or the solver's budget is spent. */
static void sweep_long(scene_bench *B, int si, const bench_config *cfg)
{
    bench_series *S = &B->longw[si];
    const bench_solver *sv = &B->sv[si];
    S->T = BENCH_T_LONG;
    S->n = 0;
    double spent = 0.0;
    /* the long-horizon goal is within reach of bounded-energy methods, and the peers are
     * what they are measured against: those get the larger budget */
    const double budget = sv->kind == BENCH_PEER || (sv->kind == BENCH_CHETAYEV &&
                                                     sv->bounded_energy)
                              ? cfg->long_budget
                              : cfg->long_budget_other;
    int failures = 0;
    snprintf(S->stop, sizeof S->stop, "point limit");
    for (int k = 0; S->n < BENCH_MAX_POINTS; k++) {
        double param = sv->adaptive ? pow(10.0, -6.0 - k / 2.0) : 0.4 * pow(2.0, -k / 2.0);
        if (sv->adaptive && param < 0.999e-15) {
            snprintf(S->stop, sizeof S->stop, "tolerance floor 1e-15");
            break;
        }
        bench_point *pt = &S->p[S->n++];
        pt->drift = calloc(1, sizeof *pt->drift);
        measure(B, si, S->T, param, TIME_MONITORED, cfg, pt);
        spent += pt->raw_cpu;
        /* failures at large steps are instability, not the end of the sweep; three in a row
         * at h <= 0.02 (or at tight tolerances) mean the method cannot do this horizon */
        failures = pt->r.status && (sv->adaptive || param <= 0.02) ? failures + 1 : 0;
        if (failures >= 3) {
            snprintf(S->stop, sizeof S->stop, "three failed runs in a row");
            break;
        }
        /* with --long, drifting solvers go on to the margin T = 1e6 will need (error ~ T) */
        double enough = (cfg->vlong && !sv->bounded_energy ? 1e-3 : 0.1) * BENCH_ENERGY_GOAL;
        if (pt->energy <= enough) {
            snprintf(S->stop, sizeof S->stop, "energy error below %.0e", enough);
            break;
        }
        if (!sv->adaptive && S->n >= 4 && pt->energy < 1e-9 &&
            pt->energy >= 0.8 * min_prev(S, 3, 1)) {
            snprintf(S->stop, sizeof S->stop, "energy error stopped improving");
            break;
        }
        double next = pt->raw_cpu * (sv->adaptive ? 2.0 : 1.5);
        if (spent + next > budget) {
            snprintf(S->stop, sizeof S->stop, "budget %.3g s", budget);
            break;
        }
    }
}

/* Whether a run keeps the long-horizon goal: energy, and for chetayev's target also area and
 * norm (constraints). */
static int keeps_goal(const bench_point *p, int constraints)
{
    if (p->r.status || !(p->energy <= BENCH_ENERGY_GOAL))
        return 0;
    return !constraints ||
           (p->area <= BENCH_CONSTRAINT_GOAL && p->norm <= BENCH_CONSTRAINT_GOAL);
}

/* The T = 1e4 configuration most likely to keep the goal at T = 1e6 cheaply: bounded-error
 * methods keep their error, drifting ones grow ~ T and need a hundredfold margin; failing
 * that, the most accurate configuration that kept the goal at T = 1e4. -1: none did. */
static int vlong_candidate(const scene_bench *B, int si, int constraints)
{
    const bench_series *L = &B->longw[si];
    double margin = B->sv[si].bounded_energy ? 0.5 : 1e-2;
    int cand = -1, best = -1;
    for (int i = 0; i < L->n; i++) {
        if (!keeps_goal(&L->p[i], constraints))
            continue;
        if (L->p[i].energy <= margin * BENCH_ENERGY_GOAL &&
            (cand < 0 || L->p[i].cpu < L->p[cand].cpu))
            cand = i;
        if (best < 0 || L->p[i].energy < L->p[best].energy)
            best = i;
    }
    return cand >= 0 ? cand : best;
}

/* --long, for one group of solvers (chetayev's methods with the constraints, or the peers):
 * T = 1e6 runs of each solver's candidate in the order of their predicted cost (cost is linear
 * in T), each with a second, finer try if it misses, until one keeps the goal: that one is the
 * group's fastest, and the rest need not run. */
static void vlong_group(scene_bench *B, bench_kind kind, int constraints, const bench_config *cfg)
{
    int idx[BENCH_MAX_SOLVERS], cand[BENCH_MAX_SOLVERS], n = 0;
    double pred[BENCH_MAX_SOLVERS];
    for (int si = 0; si < B->nsolvers; si++) {
        if (B->sv[si].kind != kind)
            continue;
        bench_series *S = &B->vlongw[si];
        S->T = BENCH_T_VLONG;
        int c = vlong_candidate(B, si, constraints);
        if (c < 0) {
            snprintf(S->stop, sizeof S->stop, "no T = 1e4 run kept energy <= 1e-10%s",
                     constraints ? " with area, norm <= 1e-12" : "");
            continue;
        }
        /* insertion by predicted cost */
        double p = B->longw[si].p[c].raw_cpu * (BENCH_T_VLONG / BENCH_T_LONG);
        int j = n++;
        for (; j > 0 && pred[j - 1] > p; j--) {
            idx[j] = idx[j - 1];
            cand[j] = cand[j - 1];
            pred[j] = pred[j - 1];
        }
        idx[j] = si;
        cand[j] = c;
        pred[j] = p;
    }
    const char *winner = NULL;
    for (int k = 0; k < n; k++) {
        const int si = idx[k];
        bench_series *S = &B->vlongw[si];
        const bench_solver *sv = &B->sv[si];
        if (winner) {
            snprintf(S->stop, sizeof S->stop, "not run: %s keeps the goal more cheaply", winner);
            continue;
        }
        double param = B->longw[si].p[cand[k]].param;
        snprintf(S->stop, sizeof S->stop, "goal missed at both configurations tried");
        for (int tries = 0; tries < 2; tries++) {
            double predicted = pred[k] * (tries ? 1.5 : 1.0);
            if (predicted > cfg->vlong_cap) {
                snprintf(S->stop, sizeof S->stop, "predicted %.0f s > cap %.0f s", predicted,
                         cfg->vlong_cap);
                break;
            }
            bench_point *pt = &S->p[S->n++];
            pt->drift = calloc(1, sizeof *pt->drift);
            measure(B, si, S->T, param, TIME_MONITORED, cfg, pt);
            if (keeps_goal(pt, constraints)) {
                snprintf(S->stop, sizeof S->stop, "goal kept");
                winner = sv->name;
                break;
            }
            /* a finer step helps the energy; the constraints' round-off only grows with it */
            if (keeps_goal(pt, 0) || pt->r.status) {
                snprintf(S->stop, sizeof S->stop, "%s",
                         pt->r.status ? "the run failed"
                                      : "energy kept; area or norm error above 1e-12");
                break;
            }
            param = sv->adaptive ? param / sqrt(10.0) : param / sqrt(2.0);
        }
    }
}

/* ns per step and evaluations per step at h = 0.01 (tolerance 1e-10 for adaptive peers). */
static void per_step_cost(scene_bench *B, int si, const bench_config *cfg)
{
    bench_solver *sv = &B->sv[si];
    double param = sv->adaptive ? 1e-10 : 0.01;
    double min_time = cfg->smoke ? 0.0 : cfg->min_time * 3.0;
    int batches = cfg->smoke ? 1 : cfg->batches + 1;
    /* the generic/fused pairs are a target: time them longer */
#define PAIR_NAME(g, f) || !strcmp(sv->name, g) || !strcmp(sv->name, f)
    if (!cfg->smoke && (0 BENCH_FUSED_PAIRS(PAIR_NAME))) {
        min_time = 0.05;
        batches = 7;
    }
#undef PAIR_NAME
    bench_result r;
    double cpu = time_runs(sv, &B->sc, BENCH_T_SHORT, param, min_time, batches, &r);
    B->timing_param[si] = param;
    if (r.status || r.steps <= 0) {
        B->ns_per_step[si] = B->evals_per_step[si] = NAN;
        return;
    }
    B->ns_per_step[si] = cpu * 1e9 / (double)r.steps;
    B->evals_per_step[si] = (double)r.evals / (double)r.steps;
}

/* ---- checks -------------------------------------------------------------------------------- */

/* Every solver produced finite figures, and fixed-step methods of order p show a
 * work-precision slope of at least p - 0.3 (DESIGN.md sec. 6) on the short horizon. */
static int check_scene(const scene_bench *B, FILE *f)
{
    int failed = 0;
    const bench_scene *sc = &B->sc;
    if (!B->ref_ok) {
        fprintf(f, "CHECK FAILED %s: %s\n", sc->name, B->ref_text);
        return 1;
    }
    /* the slope fit drops points within 100x of the reference's own error */
    double floor = 100.0 * (B->ref_agreement > 1e-12 ? B->ref_agreement : 1e-12);
    for (int si = 0; si < B->nsolvers; si++) {
        const bench_solver *sv = &B->sv[si];
        const bench_series *S = &B->shortw[si];
        int ok = 0, bad = 0;
        double h[BENCH_MAX_POINTS], e[BENCH_MAX_POINTS];
        for (int i = 0; i < S->n; i++) {
            const bench_point *pt = &S->p[i];
            h[i] = pt->param;
            e[i] = pt->r.status ? NAN : pt->err;
            if (pt->r.status)
                continue;
            ok++;
            /* explicit methods may overflow at steps beyond their stability (euler at h = 0.5
             * grows to 1e200 without failing); every method must be finite from h = 0.1 on */
            if (!sv->adaptive && pt->param > 0.1)
                continue;
            int finite = isfinite(pt->cpu) && isfinite(pt->err) && isfinite(pt->att) &&
                         isfinite(pt->mom) && pt->r.steps > 0;
            finite &= sc->ie < 0 || isfinite(pt->energy);
            finite &= sc->ia < 0 || isfinite(pt->area);
            finite &= sc->in < 0 || isfinite(pt->norm);
            if (!finite && !bad) {
                fprintf(f,
                        "CHECK FAILED %s %s: non-finite figure at %s = %g (error %g, energy %g, "
                        "area %g, norm %g, cpu %g)\n",
                        sc->name, sv->name, sv->adaptive ? "tol" : "h", pt->param, pt->err,
                        pt->energy, pt->area, pt->norm, pt->cpu);
                bad = 1;
            }
        }
        if (!ok) {
            fprintf(f, "CHECK FAILED %s %s: no successful run (%s)\n", sc->name, sv->name,
                    S->n ? S->p[S->n - 1].r.message : "no run");
            bad = 1;
        }
        failed += bad;
        if (sv->adaptive || sv->order <= 0 || !ok)
            continue;
        int used = 0;
        double slope;
        /* the four smallest steps above the floor (a factor 2.8 in h): high-order
         * compositions are pre-asymptotic at larger steps (split-exact-srkn6b's error falls 25x
         * and then 2.5x per factor sqrt(2) between h = 0.5 and 0.25) */
        int verdict = bench_order_ok(S->n, h, e, floor, 0.3, 4, sv->order, &slope, &used);
        if (verdict < 0) {
            fprintf(f, "check %s %s: order %d: fewer than 3 errors in (%.1e, 0.3): no slope "
                       "(errors at round-off)\n",
                    sc->name, sv->name, sv->order, floor);
        } else if (!verdict) {
            fprintf(f, "CHECK FAILED %s %s: work-precision slope %.2f over %d points, order %d "
                       "needs >= %.1f\n",
                    sc->name, sv->name, slope, used, sv->order, sv->order - 0.3);
            failed++;
        } else {
            fprintf(f, "check %s %s: order %d, slope %.2f over %d points: ok%s\n", sc->name,
                    sv->name, sv->order, slope, used,
                    slope > sv->order + 0.7 ? " (steeper than the order: error cancellation)"
                                             : "");
        }
    }
    return failed;
}

/* ---- the command --------------------------------------------------------------------------- */

static void machine_line(char *buf, size_t len)
{
    char model[160] = "unknown CPU";
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (f) {
        char line[256];
        while (fgets(line, sizeof line, f)) {
            if (!strncmp(line, "model name", 10)) {
                char *c = strchr(line, ':');
                if (c) {
                    c += 1 + (c[1] == ' ');
                    c[strcspn(c, "\n")] = '\0';
                    snprintf(model, sizeof model, "%s", c);
                }
                break;
            }
        }
        fclose(f);
    }
    snprintf(buf, len, "%ld CPUs online, %s", sysconf(_SC_NPROCESSORS_ONLN), model);
}

/* Creates dir and its parents (like mkdir -p); prints why on failure. */
static int mkdir_p(const char *dir)
{
    char path[1024];
    if (snprintf(path, sizeof path, "%s", dir) >= (int)sizeof path) {
        fprintf(stderr, "chetayev bench: output path too long\n");
        return -1;
    }
    for (char *p = path + 1;; p++) {
        char c = *p;
        if (c == '/' || c == '\0') {
            *p = '\0';
            if (mkdir(path, 0777) && errno != EEXIST) {
                fprintf(stderr, "chetayev bench: cannot create %s: %s\n", path, strerror(errno));
                return -1;
            }
            *p = c;
        }
        if (!c)
            break;
    }
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: chetayev bench [SCENE...] [--long] [--smoke] [--out DIR]\n"
               "  built-in scenes: the default heavy top and the free body; SCENE files add more\n"
               "  --long   adds T = 1e6 and larger budgets (takes long)\n"
               "  --smoke  quick self-check: short sweeps only (a few seconds)\n"
               "  --out    output folder for CSV and plots (default bench-out)\n");
}

static void scene_free(scene_bench *B)
{
    if (!B)
        return;
    for (int i = 0; i < B->nsolvers; i++)
        if (B->sv[i].destroy)
            B->sv[i].destroy(&B->sv[i]);
    bench_series *all[3] = {B->shortw, B->longw, B->vlongw};
    for (int a = 0; a < 3; a++) {
        if (!all[a])
            continue;
        for (int i = 0; i < B->nsolvers; i++)
            for (int j = 0; j < all[a][i].n; j++)
                free(all[a][i].p[j].drift);
        free(all[a]);
    }
    free(B->sc.rb);
    free(B);
}

/* Builds the solvers of a scene: every registered method it supports, the peers, the fused
 * kernels. */
static int scene_solvers(scene_bench *B)
{
    char msg[240];
    for (int i = 0; i < ch_method_count() && B->nsolvers < BENCH_MAX_SOLVERS; i++) {
        const ch_method *m = ch_method_at(i);
        if (bench_chetayev_solver(m, &B->sc, &B->sv[B->nsolvers], msg, sizeof msg) == 0)
            B->nsolvers++;
        else if (B->nskipped < BENCH_MAX_SKIPPED)
            snprintf(B->skipped[B->nskipped++], sizeof B->skipped[0], "%.60s: %.250s", m->name,
                     msg);
    }
    B->nsolvers += bench_peer_solvers(&B->sc, B->sv + B->nsolvers,
                                      BENCH_MAX_SOLVERS - B->nsolvers, B->peers_line,
                                      sizeof B->peers_line);
    if (B->nsolvers + 2 <= BENCH_MAX_SOLVERS)
        B->nsolvers += bench_fused_solvers(&B->sc, B->sv + B->nsolvers);
    if (!B->sc.hand_ok && B->nskipped < BENCH_MAX_SKIPPED)
        snprintf(B->skipped[B->nskipped++], sizeof B->skipped[0],
                 "peers and fused kernels: the scene has effects beyond gravity, which the "
                 "hand-written right-hand side does not cover");
    B->shortw = calloc((size_t)B->nsolvers + 1, sizeof *B->shortw);
    if (B->run_long)
        B->longw = calloc((size_t)B->nsolvers + 1, sizeof *B->longw);
    return B->shortw && (!B->run_long || B->longw) ? 0 : -1;
}

int ch_bench_command(int argc, char **argv)
{
    bench_config cfg = {0,   0,   "bench-out", 0.003, 2, 0.08, 0.3, 10000000L, 1e-13,
                        1.2, 0.3, 0.0};
    const char *files[64];
    int nfiles = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--long")) {
            cfg.vlong = 1;
        } else if (!strcmp(a, "--smoke")) {
            cfg.smoke = 1;
        } else if (!strcmp(a, "--out") && i + 1 < argc) {
            cfg.out = argv[++i];
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "chetayev bench: unknown option or missing value: %s\n", a);
            usage(stderr);
            return 2;
        } else if (nfiles < (int)(sizeof files / sizeof files[0])) {
            files[nfiles++] = a;
        } else {
            fprintf(stderr, "chetayev bench: too many scene files\n");
            return 2;
        }
    }
    if (cfg.smoke && cfg.vlong) {
        fprintf(stderr, "chetayev bench: --smoke and --long exclude each other\n");
        return 2;
    }
    if (cfg.smoke) {
        /* enough for the slope fit, which stops 100x above the reference's agreement */
        cfg.short_cap = 0.1;
        cfg.short_budget = 0.3;
        cfg.short_steps = 100000L;
        cfg.short_stop = 1e-11;
    }
    if (cfg.vlong) {
        cfg.short_cap = 0.5;
        cfg.short_budget = 2.0;
        cfg.long_budget = 5.0;
        cfg.long_budget_other = 2.0;
        cfg.vlong_cap = 200.0;
    }
    if (mkdir_p(cfg.out))
        return 1;

    char machine[240];
    machine_line(machine, sizeof machine);
    printf("chetayev bench%s: %s\n", cfg.smoke ? " --smoke" : (cfg.vlong ? " --long" : ""),
           machine);

    int nscenes = 2 + nfiles, failed = 0, rc = 0;
    scene_bench **scenes = calloc((size_t)nscenes, sizeof *scenes);
    if (!scenes) {
        fprintf(stderr, "chetayev bench: out of memory\n");
        return 1;
    }
    /* every scene is set up (files read and checked) before anything runs */
    for (int s = 0; s < nscenes && !rc; s++) {
        char msg[240] = "";
        scene_bench *B = scenes[s] = calloc(1, sizeof *B);
        int bad = !B;
        if (!bad) {
            bad = s == 0   ? scene_heavy_top(&B->sc, msg, sizeof msg)
                  : s == 1 ? scene_free_body(&B->sc, msg, sizeof msg)
                           : scene_file(&B->sc, files[s - 2], msg, sizeof msg);
            /* the long horizon is for the default heavy top unless --long asks for all */
            B->run_long = !cfg.smoke && (s == 0 || cfg.vlong);
        }
        if (!bad && scene_solvers(B))
            bad = 1, snprintf(msg, sizeof msg, "out of memory");
        if (!bad && cfg.vlong && !(B->vlongw = calloc((size_t)B->nsolvers + 1, sizeof *B->vlongw)))
            bad = 1, snprintf(msg, sizeof msg, "out of memory");
        if (bad) {
            fprintf(stderr, "chetayev bench: %s%s%s\n", s < 2 ? "built-in scene: " : "", msg,
                    B ? "" : "out of memory");
            rc = 1;
        }
    }
    for (int s = 0; s < nscenes && !rc; s++) {
        scene_bench *B = scenes[s];
        B->monitor_cost = monitor_cost(&B->sc, cfg.smoke);
        make_reference(B);
        printf("scene %s: %s\n  %s\n", B->sc.name, B->sc.title, B->ref_text);
        fflush(stdout);
        double phase[4] = {0, 0, 0, 0};
        for (int si = 0; si < B->nsolvers; si++) {
            double t0 = bench_cpu_seconds();
            per_step_cost(B, si, &cfg);
            double t1 = bench_cpu_seconds();
            sweep_short(B, si, &cfg);
            double t2 = bench_cpu_seconds();
            if (B->run_long)
                sweep_long(B, si, &cfg);
            double t3 = bench_cpu_seconds();
            phase[0] += t1 - t0;
            phase[1] += t2 - t1;
            phase[2] += t3 - t2;
        }
        if (B->vlongw) {
            double t3 = bench_cpu_seconds();
            for (int si = 0; si < B->nsolvers; si++)
                if (B->sv[si].kind == BENCH_FUSED)
                    snprintf(B->vlongw[si].stop, sizeof B->vlongw[si].stop,
                             "fused kernels run to T = 1e4 only");
            vlong_group(B, BENCH_CHETAYEV, 1, &cfg);
            vlong_group(B, BENCH_PEER, 0, &cfg);
            phase[3] = bench_cpu_seconds() - t3;
        }
        snprintf(B->cost_text, sizeof B->cost_text,
                 "bench CPU time: per-step timing %.1f s, T = 10 sweeps %.1f s, T = 1e4 sweeps "
                 "%.1f s%s",
                 phase[0], phase[1], phase[2], B->vlongw ? ", T = 1e6 runs " : "");
        if (B->vlongw) {
            size_t u = strlen(B->cost_text);
            snprintf(B->cost_text + u, sizeof B->cost_text - u, "%.1f s", phase[3]);
        }
        printf("  %s\n", B->cost_text);
        failed += check_scene(B, stdout);
    }
    if (!rc && bench_report(stdout, scenes, nscenes, &cfg, machine))
        rc = 1;
    for (int s = 0; s < nscenes; s++)
        scene_free(scenes[s]);
    free(scenes);
    if (failed) {
        printf("chetayev bench: %d check%s failed\n", failed, failed == 1 ? "" : "s");
        return 1;
    }
    return rc;
}
