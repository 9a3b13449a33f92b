/* The heavy top written out by hand: the one right-hand side that the peers (GSL, SUNDIALS) and
 * the fused kernels all call, so that every non-chetayev figure is measured on the same
 * function. It is the formula of the library's generic path for the rigid body (Rumyantsev
 * 1998, eqs. 1.4-1.7: lambda' = 1/2 lambda (x) (0, omega), y' = y x omega - M g r_c x gamma,
 * omega = Iinv y), checked against ch_system_rhs by tests/test_bench.c.
 *
 * State s = (lambda0, lambda1, lambda2, lambda3, y1, y2, y3). A body without gravity (a free
 * body) evaluates no gravity term, as the library's model does not. */
#ifndef CH_BENCH_HEAVY_TOP_H
#define CH_BENCH_HEAVY_TOP_H

#include <string.h>

#include "chetayev/rigid_body.h"

typedef struct bench_body {
    double inertia[3];
    double inverse_inertia[3];
    double weight[3]; /* M g r_c */
    int gravity;
    /* Strang's axis palindrome from the outside in: ascending moment, ties by index (the
     * default of the library's split-axes, after Fasso 2003) */
    int axis_order[3];
} bench_body;

/* The body of a rigid-body model whose only effect is gravity (returns 0), or -1 when the
 * model has other effects (moving frames...) that the hand-written formula does not cover. */
static inline int bench_body_from_model(const ch_rigid_body *rb, bench_body *b)
{
    int gravity = 0;
    memset(b, 0, sizeof *b);
    for (int i = 0; ch_rigid_body_effect_name(rb, i); i++) {
        if (strcmp(ch_rigid_body_effect_name(rb, i), "gravity") != 0)
            return -1;
        gravity = 1;
    }
    for (int i = 0; i < 3; i++) {
        b->inertia[i] = rb->params.inertia[i];
        b->inverse_inertia[i] = 1.0 / rb->params.inertia[i];
        b->weight[i] = gravity ? rb->weight_moment[i] : 0.0;
    }
    b->gravity = gravity;
    for (int i = 0; i < 3; i++) {
        int j = i;
        while (j > 0 && b->inertia[b->axis_order[j - 1]] > b->inertia[i]) {
            b->axis_order[j] = b->axis_order[j - 1];
            j--;
        }
        b->axis_order[j] = i;
    }
    return 0;
}

/* gamma(lambda), the upward vertical in body axes (as ch_quat_vertical). */
static inline void bench_vertical(const double *l, double *g)
{
    g[0] = 2.0 * (l[1] * l[3] - l[0] * l[2]);
    g[1] = 2.0 * (l[0] * l[1] + l[2] * l[3]);
    g[2] = l[0] * l[0] + l[3] * l[3] - l[1] * l[1] - l[2] * l[2];
}

/* The gravity torque term X V = M g r_c x gamma(lambda). */
static inline void bench_gravity_xv(const bench_body *b, const double *l, double *xv)
{
    double g[3];
    const double *w = b->weight;
    bench_vertical(l, g);
    xv[0] = w[1] * g[2] - w[2] * g[1];
    xv[1] = w[2] * g[0] - w[0] * g[2];
    xv[2] = w[0] * g[1] - w[1] * g[0];
}

/* ds = f(s) for the state s of 7 values. */
static inline void bench_rhs(const bench_body *b, const double *s, double *ds)
{
    const double *l = s, *y = s + 4;
    const double w0 = b->inverse_inertia[0] * y[0], w1 = b->inverse_inertia[1] * y[1],
                 w2 = b->inverse_inertia[2] * y[2];
    ds[0] = 0.5 * (-l[1] * w0 - l[2] * w1 - l[3] * w2);
    ds[1] = 0.5 * (l[0] * w0 - l[3] * w1 + l[2] * w2);
    ds[2] = 0.5 * (l[3] * w0 + l[0] * w1 - l[1] * w2);
    ds[3] = 0.5 * (-l[2] * w0 + l[1] * w1 + l[0] * w2);
    ds[4] = y[1] * w2 - y[2] * w1;
    ds[5] = y[2] * w0 - y[0] * w2;
    ds[6] = y[0] * w1 - y[1] * w0;
    if (b->gravity) {
        double xv[3];
        bench_gravity_xv(b, l, xv);
        ds[4] -= xv[0];
        ds[5] -= xv[1];
        ds[6] -= xv[2];
    }
}

#endif
