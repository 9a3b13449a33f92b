/* The reference solution at T = 10 every final-state error is measured against, and how it is
 * confirmed by independent methods (docs/benchmarks.md, "References"). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fused.h"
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
    double a = bench_state_error(r.x, r.y, B->ref_x, B->ref_y);
    append(text, len, "; %s at %s = %.3g agrees to %.2e", B->sv[c].name, param, a, kind);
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

/* The model's exact solution at T from the scene's start. */
static int exact_at(const bench_scene *sc, double T, double x[4], double y[3])
{
    memcpy(x, sc->x0, 4 * sizeof(double));
    memcpy(y, sc->y0, 3 * sizeof(double));
    return ch_euler_top_flow(sc->rb->params.inertia, T, x, y) == CH_OK;
}

/* The exact solution, checked by its flow property phi_T = phi_{T/2} o phi_{T/2}, and the
 * compensated RK4 when the hand formula covers the scene; returns the latter's agreement. */
static double reference_exact(scene_bench *B, double T, char *text, size_t len)
{
    double x[4], y[3], a0 = NAN;
    exact_at(&B->sc, T / 2, x, y);
    ch_euler_top_flow(B->sc.rb->params.inertia, T / 2, x, y);
    double self = bench_state_error(x, y, B->ref_x, B->ref_y);
    snprintf(text, len,
             "reference: the exact Euler top (ch_euler_top_flow) at every T (flow property at "
             "T = %g: %.2e)",
             T, self);
    if (B->sc.hand_ok) {
        double s1[7], selfc;
        long n = compensated_reference(&B->sc, T, s1, &selfc);
        a0 = bench_state_error(s1, s1 + 4, B->ref_x, B->ref_y);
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
    *self = bench_state_error(r2.x, r2.y, r1.x, r1.y);
    snprintf(text, len, "reference at T = %g: %s at h = %.4g (%ld steps; at 2h it differs by %.2e)",
             T, B->sv[p].name, h, r1.steps, *self);
    return p;
}

/* A free body: the exact Euler top. Otherwise computed by the suite itself: for scenes the
 * hand-written formula covers, RK4 with compensated summation at a small step (truncation
 * ~1e-15, round-off ~1e-16); else the highest-order registered method at a small step.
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
    if (B->sc.free_body && exact_at(&B->sc, T, B->ref_x, B->ref_y)) {
        a0 = reference_exact(B, T, text, len);
    } else if (B->sc.hand_ok) {
        double s1[7];
        long n = compensated_reference(&B->sc, T, s1, &self);
        memcpy(B->ref_x, s1, sizeof B->ref_x);
        memcpy(B->ref_y, s1 + 4, sizeof B->ref_y);
        snprintf(text, len,
                 "reference at T = %g: RK4 with compensated summation on the hand-written "
                 "formula, h = %.3g (%ld steps; at 2h it differs by %.2e)",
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

int bench_reference_at(const scene_bench *B, double T, double x[4], double y[3])
{
    if (B->sc.free_body && B->ref_ok)
        return exact_at(&B->sc, T, x, y);
    if (T != BENCH_T_SHORT || !B->ref_ok)
        return 0;
    memcpy(x, B->ref_x, 4 * sizeof(double));
    memcpy(y, B->ref_y, 3 * sizeof(double));
    return 1;
}
