/* The reference solution at T = 10 every final-state error is measured against, and how it is
 * confirmed by independent methods (docs/benchmarks.md, "References"). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "run.h"

/* The reference step of a method of order p: local errors near 1e-14 per unit time. */
static double reference_step(int order, double T)
{
    double h = 0.3 * pow(10.0, -14.0 / (order > 0 ? order : 1));
    h = h < 1e-4 ? 1e-4 : (h > 1e-2 ? 1e-2 : h);
    double n = ceil(T / h);
    return T / n;
}

static int run_plain(scene_bench *B, int si, double T, double param, bench_result *r)
{
    B->sv[si].run(&B->sv[si], &B->sc, T, param, NULL, r);
    return r->status;
}

/* Appends to text at most len bytes in all. */
static void append(char *text, size_t len, const char *fmt, const char *name, double param,
                   double a, const char *kind)
{
    size_t used = strlen(text);
    snprintf(text + used, len - used, fmt, name, kind, param, a);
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
    const char *kind = B->sv[c].adaptive ? "tol" : "h";
    bench_result r;
    if (run_plain(B, c, T, param, &r)) {
        append(text, len, "; %s at %s = %.3g failed", B->sv[c].name, param, 0.0, kind);
        return NAN;
    }
    double a = bench_scene_error(&B->sc, r.x, r.y, B->ref_x, B->ref_y, NULL, NULL);
    append(text, len, "; %s at %s = %.3g agrees to %.2e", B->sv[c].name, param, a, kind);
    return a;
}

/* d = the RK4 increment (Kutta 1901) of bench_scene_rhs from s for a step h at time t. */
static int rk4_increment(const bench_scene *sc, double t, double h, const double *s, double *d)
{
    double k[4][BENCH_MAX_DIM], u[BENCH_MAX_DIM];
    static const double c[4] = {0.0, 0.5, 0.5, 1.0};
    const int dim = sc->n + sc->k;
    int bad = bench_scene_rhs(sc, t, s, k[0]);
    for (int j = 1; j < 4; j++) {
        for (int i = 0; i < dim; i++)
            u[i] = s[i] + c[j] * h * k[j - 1][i];
        bad |= bench_scene_rhs(sc, t + c[j] * h, u, k[j]);
    }
    for (int i = 0; i < dim; i++)
        d[i] = h / 6.0 * (k[0][i] + 2.0 * (k[1][i] + k[2][i]) + k[3][i]);
    return bad;
}

/* n RK4 steps of size h from the start with compensated summation of the update (Kahan 1965;
 * Hairer, Lubich, Wanner, Geometric Numerical Integration, sec. VIII.5): the round-off of many
 * small steps stays near one rounding instead of growing like sqrt(n). Times are i h from the
 * step count. Returns non-zero when the right-hand side failed. */
static int rk4_compensated(const bench_scene *sc, double h, long n, double *s)
{
    double d[BENCH_MAX_DIM], c[BENCH_MAX_DIM] = {0};
    const int dim = sc->n + sc->k;
    memcpy(s, sc->x0, (size_t)sc->n * sizeof(double));
    memcpy(s + sc->n, sc->y0, (size_t)sc->k * sizeof(double));
    for (long k = 0; k < n; k++) {
        if (rk4_increment(sc, (double)k * h, h, s, d))
            return 1;
        /* c carries the part of each increment that the addition rounded away */
        for (int i = 0; i < dim; i++) {
            double a = d[i] + c[i], t = s[i] + a;
            c[i] = (s[i] - t) + a;
            s[i] = t;
        }
    }
    return 0;
}

/* The compensated RK4 reference at T: steps doubled from 1e5 until h and 2h agree to 1e-14
 * (only truncation is left, and it falls 16-fold per halving). Returns the steps used (0: the
 * right-hand side failed); *self gets the h/2h agreement. */
static long compensated_reference(const bench_scene *sc, double T, double *s1, double *self)
{
    long n = 100000;
    double s2[BENCH_MAX_DIM];
    for (;;) {
        if (rk4_compensated(sc, T / (double)n, n, s1) ||
            rk4_compensated(sc, 2.0 * T / (double)n, n / 2, s2))
            return 0;
        *self = bench_scene_error(sc, s2, s2 + sc->n, s1, s1 + sc->n, NULL, NULL);
        if (!(*self > 1e-14) || n >= 6400000L)
            return n;
        n *= 2;
    }
}

/* The model's exact solution at T from the scene's start. */
static int exact_at(const bench_scene *sc, double T, double *x, double *y)
{
    double xx[CH_MAX_N], yy[CH_MAX_K];
    if (!sc->exact || ch_model_reference(&sc->inst, T, xx, yy) != CH_OK)
        return 0;
    memcpy(x, xx, (size_t)sc->n * sizeof(double));
    memcpy(y, yy, (size_t)sc->k * sizeof(double));
    return 1;
}

/* The model's exact solution at T (ch_model_reference), and the compensated RK4 on the hand
 * formula when the model has one; returns the latter's agreement. */
static double reference_exact(scene_bench *B, double T, char *text, size_t len)
{
    double a0 = NAN, s1[BENCH_MAX_DIM], selfc;
    snprintf(text, len, "reference: the model's exact solution (ch_model_reference; the rigid "
                        "body's: the exact Euler top) at every T");
    long n = B->sc.hand_rhs ? compensated_reference(&B->sc, T, s1, &selfc) : 0;
    if (n) {
        a0 = bench_scene_error(&B->sc, s1, s1 + B->sc.n, B->ref_x, B->ref_y, NULL, NULL);
        size_t used = strlen(text);
        snprintf(text + used, len - used,
                 "; compensated RK4 at h = %.3g (%ld steps) agrees to %.2e", T / (double)n, n,
                 a0);
    }
    return a0;
}

/* The highest-order registered method at its reference step and at twice it; -1 (with why in
 * text) when no method supports the scene or a run failed. */
static int reference_method(scene_bench *B, double T, double *self, char *text, size_t len)
{
    int p = bench_pick_method(B, -1, 0);
    if (p < 0) {
        snprintf(text, len, "no reference: no method supports the scene");
        return -1;
    }
    bench_result r1, r2;
    double h = reference_step(B->sv[p].order, T);
    if (run_plain(B, p, T, h, &r1) || run_plain(B, p, T, 2.0 * h, &r2)) {
        snprintf(text, len, "no reference: %s at h = %g failed: %s", B->sv[p].name, h,
                 r1.status ? r1.message : r2.message);
        return -1;
    }
    memcpy(B->ref_x, r1.x, sizeof B->ref_x);
    memcpy(B->ref_y, r1.y, sizeof B->ref_y);
    *self = bench_scene_error(&B->sc, r2.x, r2.y, r1.x, r1.y, NULL, NULL);
    snprintf(text, len, "reference at T = %g: %s at h = %.4g (%ld steps; at 2h it differs by %.2e)",
             T, B->sv[p].name, h, r1.steps, *self);
    return p;
}

/* The model's exact solution when it has one (the free body: the exact Euler top). Otherwise
 * computed by the suite itself: for scenes with a hand-written right-hand side, RK4 with
 * compensated summation at a small step (truncation ~1e-15, round-off ~1e-16); else the
 * highest-order registered method at a small step.
 * Confirmed by the highest-order registered method of another family and by a peer at a tight
 * tolerance. */
void bench_make_reference(scene_bench *B)
{
    const double T = BENCH_T_SHORT;
    char *text = B->ref_text;
    const size_t len = sizeof B->ref_text;
    double self = NAN, a0 = NAN;
    int p = -1;
    B->ref_ok = 0;
    B->ref_agreement = NAN;
    double s1[BENCH_MAX_DIM];
    long n = 0;
    if (exact_at(&B->sc, T, B->ref_x, B->ref_y)) {
        a0 = reference_exact(B, T, text, len);
    } else if (B->sc.hand_rhs && (n = compensated_reference(&B->sc, T, s1, &self)) > 0) {
        memcpy(B->ref_x, s1, (size_t)B->sc.n * sizeof(double));
        memcpy(B->ref_y, s1 + B->sc.n, (size_t)B->sc.k * sizeof(double));
        snprintf(text, len,
                 "reference at T = %g: RK4 with compensated summation on the model's "
                 "hand-written formula, h = %.3g (%ld steps; at 2h it differs by %.2e)",
                 T, T / (double)n, n, self);
    } else if ((p = reference_method(B, T, &self, text, len)) < 0) {
        return;
    }
    B->ref_ok = 1;
    /* Another family than the reference's: a computed reference's method, or explicit RK for
     * the compensated RK4 and the exact flow (rk8 shares their tableau-driven code path). */
    const int family = p >= 0 ? p : bench_find_solver(B, "rk4");
    double a1 = confirm(B, bench_pick_method(B, family, family >= 0), text, len);
    int peer = bench_find_solver(B, "gsl-rk8pd");
    double a2 = confirm(B, peer >= 0 ? peer : bench_find_solver(B, "arkode-erk8"), text, len);
    /* the reference is confirmed to the closest of the independent methods */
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

int bench_reference_at(const scene_bench *B, double T, double *x, double *y)
{
    if (B->sc.exact && B->ref_ok)
        return exact_at(&B->sc, T, x, y);
    if (T != BENCH_T_SHORT || !B->ref_ok)
        return 0;
    memcpy(x, B->ref_x, sizeof B->ref_x);
    memcpy(y, B->ref_y, sizeof B->ref_y);
    return 1;
}
