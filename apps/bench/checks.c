/* The bench's own checks (every mode, the smoke test included): every solver produced finite
 * figures, and fixed-step methods of order p show a work-precision slope of at least p - 0.3
 * (p - 0.7 from order 10; docs/design.md sec. 6.2) on the short horizon. */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "run.h"

/* Round-off a step that the slope check allows for: ten roundings, added without compensation
 * (the fused kernels: 1.8e-17 a step on the free body, 2.4e-16 on the fast top, whose spin of
 * 50 rad/s turns the state by h |y| a step: 2.2e-10 after 9.3e5 steps). */
#define BENCH_ROUNDOFF_PER_STEP (10.0 * DBL_EPSILON)

/* Whether a successful run's figures are all finite (those the scene has). */
static int finite_point(const bench_scene *sc, const bench_point *pt)
{
    int finite = isfinite(pt->cpu) && isfinite(pt->err) && isfinite(pt->att) &&
                 isfinite(pt->mom) && pt->r.steps > 0;
    finite &= sc->ie < 0 || isfinite(pt->energy);
    finite &= sc->ia < 0 || isfinite(pt->area);
    finite &= sc->in < 0 || isfinite(pt->norm);
    return finite;
}

/* Finite figures for solver si; returns 1 when it failed (printed), *ok gets the successful
 * runs. */
static int check_finite(const scene_bench *B, int si, FILE *f, int *ok)
{
    const bench_scene *sc = &B->sc;
    const bench_solver *sv = &B->sv[si];
    const bench_series *S = &B->shortw[si];
    *ok = 0;
    for (int i = 0; i < S->n; i++) {
        const bench_point *pt = &S->p[i];
        if (pt->r.status)
            continue;
        ++*ok;
        /* explicit methods may overflow at steps beyond their stability (euler at h = 0.5
         * grows to 1e200 without failing); every method must be finite from h = 0.1 on */
        if (!sv->adaptive && pt->param > 0.1)
            continue;
        if (!finite_point(sc, pt)) {
            fprintf(f,
                    "CHECK FAILED %s %s: non-finite figure at %s = %g (error %g, energy %g, "
                    "area %g, norm %g, cpu %g)\n",
                    sc->name, sv->name, sv->adaptive ? "tol" : "h", pt->param, pt->err,
                    pt->energy, pt->area, pt->norm, pt->cpu);
            return 1;
        }
    }
    if (!*ok) {
        fprintf(f, "CHECK FAILED %s %s: no successful run (%s)\n", sc->name, sv->name,
                S->n ? S->p[S->n - 1].r.message : "no run");
        return 1;
    }
    return 0;
}

/* The work-precision slope of fixed-step solver si; returns 1 when it is too shallow. */
static int check_slope(const scene_bench *B, int si, double floor, FILE *f)
{
    const bench_scene *sc = &B->sc;
    const bench_solver *sv = &B->sv[si];
    const bench_series *S = &B->shortw[si];
    double h[BENCH_MAX_POINTS], e[BENCH_MAX_POINTS];
    /* an error within the round-off its run can have accumulated (BENCH_ROUNDOFF_PER_STEP a
     * step) is left out: --long's budgets sweep to millions of steps, where the uncompensated
     * fused-strang reaches 2.3e-11 on the free body at 1.3e6 steps and read slope 1.26 over
     * its last points, 2.2e-10 on the fast top at 9.3e5 (slope 1.36), while euler on the fast top is asymptotic only from 1e5 steps on
     * (0.11 .. 2.7e-3 over 6e4 .. 2.6e6 steps), so a cap on the steps would not do */
    for (int i = 0; i < S->n; i++) {
        const bench_point *pt = &S->p[i];
        h[i] = pt->param;
        e[i] = pt->r.status || pt->err <= BENCH_ROUNDOFF_PER_STEP * (double)pt->r.steps
                   ? NAN
                   : pt->err;
    }
    int used = 0;
    double slope;
    /* the four smallest steps above the floor (a factor 2.8 in h): high-order compositions are
     * pre-asymptotic at larger steps (split-exact-srkn6b's error falls 25x and then 2.5x per
     * factor sqrt(2) between h = 0.5 and 0.25) */
    int verdict = bench_order_ok(S->n, h, e, floor, 0.3, 4, sv->order, &slope, &used);
    if (verdict < 0) {
        int low = 0;
        for (int i = 0; i < S->n; i++)
            low += e[i] <= floor;
        fprintf(f, "check %s %s: order %d: fewer than 3 errors in (%.1e, 0.3): no slope (%s)\n",
                sc->name, sv->name, sv->order, floor,
                low ? "errors at round-off" : "errors above 0.3 at every step swept");
        return 0;
    }
    if (!verdict) {
        fprintf(f, "CHECK FAILED %s %s: work-precision slope %.2f over %d points, order %d needs "
                   ">= %.1f\n",
                sc->name, sv->name, slope, used, sv->order,
                sv->order - bench_order_slack(sv->order));
        return 1;
    }
    fprintf(f, "check %s %s: order %d, slope %.2f over %d points: ok%s\n", sc->name, sv->name,
            sv->order, slope, used,
            slope > sv->order + 0.7 ? " (steeper than the order: error cancellation)" : "");
    return 0;
}

int bench_check_scene(const scene_bench *B, FILE *f)
{
    if (!B->ref_ok) {
        fprintf(f, "CHECK FAILED %s: %s\n", B->sc.name, B->ref_text);
        return 1;
    }
    /* the slope fit drops points within 100x of the reference's own error or of the methods'
     * round-off at T = 10 (at most ~1e5 flows a run: a random walk of ~3e-14 on states of size
     * ~1 ... 10, so 1e-13); a floor of 1e-10 left only pre-asymptotic steps on the fast top
     * (split-exact-srkn6b 3.20 there, 3.96 over its smaller steps) */
    double floor = 100.0 * (B->ref_agreement > 1e-13 ? B->ref_agreement : 1e-13);
    int failed = 0;
    for (int si = 0; si < B->nsolvers; si++) {
        int ok;
        failed += check_finite(B, si, f, &ok);
        if (!B->sv[si].adaptive && B->sv[si].order > 0 && ok)
            failed += check_slope(B, si, floor, f);
    }
    return failed;
}
