/* Explicit Runge-Kutta methods on the Chetayev equations in (x, y), driven by Butcher tableaux
 * held as data (Hairer, Norsett, Wanner, Solving ODEs I, sec. II.1). They move x off the
 * constraint manifold |lambda| = 1 at the rate of their local error; `rk4-normalize` projects
 * back after each step (a projection method, Hairer-Lubich-Wanner GNI IV.4). */
#include <stdint.h>
#include <string.h>

#include "internal.h"
#include "tableaux.h"

typedef struct erk_state {
    /* The stage derivatives and states in one layout of m = n + k entries, (dx, dy) and (x, y)
     * side by side: every combination is then one loop over m, which for the heavy top's
     * constant m = 7 the compiler unrolls and vectorises (the lanes round as the scalar
     * operations do, so the bits are the same). */
    double *K;  /* stages x m stage derivatives */
    double *z;  /* the stage state (m) */
    double *z0; /* the step's start (x, y) (m) */
    /* The tableau's non-zero entries, found once at creation: stage i combines the stage
     * derivatives a_col[a_start[i]] .. a_col[a_start[i + 1] - 1] with weights a_val[...]; the
     * update the b_count non-zero weights b_val of stages b_col. */
    int *a_start, *a_col, *b_col, b_count;
    double *a_val, *b_val;
    /* Compensated update (Kahan; Hairer, Lubich & Wanner GNI sec. VIII.5): the result this
     * stepper returned last (m) and the rounding error of its last addition, carried to the
     * next step when that step starts from the result. Two of each, the accepted one at
     * index cur and the trial of a step not yet accepted at 1 - cur, so that accepting a step
     * is flipping cur rather than copying 2 m entries. */
    double *last[2], *comp[2];
    int cur;
    int owned;
} erk_state;

static ch_status erk_create(ch_stepper *st)
{
    const ch_butcher *tab = st->method->data;
    const int n = st->sys->n, k = st->sys->k, s = tab->stages, m = n + k;
    erk_state *e = ch_calloc(1, sizeof *e);
    if (!e)
        return CH_ENOMEM;
    st->impl = e;
    e->K = ch_calloc((size_t)s * m, sizeof(double));
    e->z = ch_calloc((size_t)m, sizeof(double));
    e->z0 = ch_calloc((size_t)m, sizeof(double));
    e->a_start = ch_calloc((size_t)s + 1, sizeof(int));
    e->a_col = ch_calloc((size_t)s * s + 1, sizeof(int));
    e->a_val = ch_calloc((size_t)s * s + 1, sizeof(double));
    e->b_col = ch_calloc((size_t)s, sizeof(int));
    e->b_val = ch_calloc((size_t)s, sizeof(double));
    for (int i = 0; i < 2; i++) {
        e->last[i] = ch_calloc((size_t)m, sizeof(double));
        e->comp[i] = ch_calloc((size_t)m, sizeof(double));
    }
    if (!e->last[0] || !e->last[1] || !e->comp[0] || !e->comp[1] || !e->K || !e->z || !e->z0 ||
        !e->a_start || !e->a_col || !e->a_val || !e->b_col || !e->b_val)
        return CH_ENOMEM;
    int count = 0;
    for (int i = 0; i < s; i++) {
        e->a_start[i] = count;
        for (int j = 0; j < i; j++)
            if (tab->a[i * s + j] != 0.0) {
                e->a_col[count] = j;
                e->a_val[count++] = tab->a[i * s + j];
            }
    }
    e->a_start[s] = count;
    for (int i = 0; i < s; i++)
        if (tab->b[i] != 0.0) {
            e->b_col[e->b_count] = i;
            e->b_val[e->b_count++] = tab->b[i];
        }
    return CH_OK;
}

/* Forgets the carried compensation term. */
static void erk_reset(ch_stepper *st)
{
    erk_state *e = st->impl;
    if (e)
        e->owned = 0;
}

static void erk_destroy(ch_stepper *st)
{
    erk_state *e = st->impl;
    if (!e)
        return;
    ch_free(e->K);
    ch_free(e->z);
    ch_free(e->z0);
    ch_free(e->a_start);
    ch_free(e->a_col);
    ch_free(e->a_val);
    ch_free(e->b_col);
    ch_free(e->b_val);
    for (int i = 0; i < 2; i++) {
        ch_free(e->last[i]);
        ch_free(e->comp[i]);
    }
    ch_free(e);
    st->impl = NULL;
}

/* out = base + sum_l (h w_l) K[col_l]: the sum in the order of the tableau's columns, as in
 * base + h w_1 K_1 + h w_2 K_2 + ... (so the rounding is that of the textbook loop). */
static inline void erk_combine(const int m, const double *restrict base, double h,
                               const int *col, const double *w, int count,
                               const double *restrict K, double *restrict out)
{
    const double *K0 = K + (size_t)col[0] * m;
    const double f0 = h * w[0];
    for (int q = 0; q < m; q++)
        out[q] = base[q] + f0 * K0[q];
    /* (the common one-term stage, e.g. every stage of rk4, without the set-up of the loop) */
    if (count == 1)
        return;
    for (int l = 1; l < count; l++) {
        const double *Kl = K + (size_t)col[l] * m;
        const double f = h * w[l];
        for (int q = 0; q < m; q++)
            out[q] += f * Kl[q];
    }
}

/* The step's result base + h sum_l w_l K[col_l] as base + (increment + comp) with the
 * rounding error of that addition left in comp_out (Kahan's compensated summation,
 * incremental form: the error of a step is then that of the small increment, not of the
 * state), written to (xn, yn) and to last_out. */
/* (gcc otherwise keeps it out of line, as two clones called once a step each) */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void erk_update(const int n, const int k, const double *restrict base, double h,
                              const int *col, const double *w, int count,
                              const double *restrict K, const double *restrict comp,
                              double *restrict comp_out, double *restrict last_out,
                              double *restrict xn, double *restrict yn)
{
    const int m = n + k;
    /* the increment 0 + sum_l f_l K_l: started from its first term (0.0 + keeps the sign of a
     * zero as the sum from 0 gives it) rather than from a zeroed array of CH_MAX_N + CH_MAX_K */
    double inc[CH_MAX_N + CH_MAX_K];
    const double *K0 = K + (size_t)(count > 0 ? col[0] : 0) * m;
    const double f0 = count > 0 ? h * w[0] : 0.0;
    for (int q = 0; q < m; q++)
        inc[q] = 0.0 + f0 * K0[q];
    for (int l = 1; l < count; l++) {
        const double *Kl = K + (size_t)col[l] * m;
        const double f = h * w[l];
        for (int q = 0; q < m; q++)
            inc[q] += f * Kl[q];
    }
    for (int q = 0; q < n; q++) {
        const double a = inc[q] + comp[q], v = base[q] + a;
        comp_out[q] = (base[q] - v) + a;
        last_out[q] = v;
        xn[q] = v;
    }
    for (int q = n; q < m; q++) {
        const double a = inc[q] + comp[q], v = base[q] + a;
        comp_out[q] = (base[q] - v) + a;
        last_out[q] = v;
        yn[q - n] = v;
    }
}

/* Whether a and b hold the same m doubles bit for bit (memcmp's verdict, without its call:
 * the loop over a constant m is unrolled and vectorised). */
static inline int same_bits(const int m, const double *a, const double *b)
{
    uint64_t diff = 0;
    for (int q = 0; q < m; q++) {
        uint64_t u, v;
        memcpy(&u, a + q, sizeof u);
        memcpy(&v, b + q, sizeof v);
        diff |= u ^ v;
    }
    return diff == 0;
}

/* One explicit RK step of the stepper's tableau from (t, x, y) into (xn, yn), for dimensions
 * (n, k): inlined once with the heavy top's (4, 3) as constants (the compiler then unrolls the
 * combinations) and once for any (n, k). The result and its error term go to the trial slot
 * (1 - cur); erk_accept makes them the carried ones. */
static inline ch_status erk_advance_dims(ch_stepper *st, const int n, const int k, double t,
                                         double h, const double *x, const double *y, double *xn,
                                         double *yn)
{
    erk_state *e = st->impl;
    const ch_butcher *tab = st->method->data;
    const int s = tab->stages, m = n + k;
    double *restrict z0 = e->z0, *restrict z = e->z;
    for (int q = 0; q < n; q++)
        z0[q] = x[q];
    for (int q = 0; q < k; q++)
        z0[n + q] = y[q];
    /* ch_stepper_rhs with the choice of path and the counting taken out of the stage loop
     * (the same calls, counted alike: a failing evaluation counts, later ones are not made) */
    const ch_rhs_fn fused = st->fused;
    void *const ctx = st->sys->ctx;
    const int *const a_start = e->a_start, *const a_col = e->a_col;
    const double *const a_val = e->a_val, *const c = tab->c;
    double *const K = e->K;
    for (int i = 0; i < s; i++) {
        const int first = a_start[i], count = a_start[i + 1] - first;
        const double *zi = z0;
        if (count > 0) {
            erk_combine(m, z0, h, a_col + first, a_val + first, count, K, z);
            zi = z;
        }
        double *Ki = K + (size_t)i * m;
        const double ti = t + c[i] * h;
        const ch_status r = fused ? (fused(ctx, ti, zi, zi + n, Ki, Ki + n) ? CH_ECALLBACK : CH_OK)
                                  : st->generic(st, ti, zi, zi + n, Ki, Ki + n);
        if (r) {
            st->counters.operator_evals += (unsigned long)i + 1;
            st->counters.hamiltonian_evals += (unsigned long)i + 1;
            return ch_stepper_rhs_failed(st, r, ti);
        }
    }
    st->counters.operator_evals += (unsigned long)s;
    st->counters.hamiltonian_evals += (unsigned long)s;
    const int cur = e->cur;
    const int continued = e->owned && same_bits(m, z0, e->last[cur]);
    if (!continued)
        memset(e->comp[cur], 0, sizeof(double) * (size_t)m);
    erk_update(n, k, z0, h, e->b_col, e->b_val, e->b_count, e->K, e->comp[cur],
               e->comp[1 - cur], e->last[1 - cur], xn, yn);
    return CH_OK;
}

/* Makes the step just computed (the trial slot, whose result is what the step wrote to
 * (xn, yn)) the one the next step continues from. */
static inline void erk_accept(erk_state *e)
{
    e->cur = 1 - e->cur;
    e->owned = 1;
}

static ch_status erk_trial(ch_stepper *st, double t, double h, const double *x, const double *y,
                           double *xn, double *yn)
{
    if (st->sys->n == 4 && st->sys->k == 3)
        return erk_advance_dims(st, 4, 3, t, h, x, y, xn, yn);
    return erk_advance_dims(st, st->sys->n, st->sys->k, t, h, x, y, xn, yn);
}

static ch_status erk_advance(ch_stepper *st, double t, double h, const double *x,
                             const double *y, double *xn, double *yn)
{
    ch_status r = erk_trial(st, t, h, x, y, xn, yn);
    if (!r)
        erk_accept(st->impl);
    return r;
}

ch_status ch_erk_embedded_step(ch_stepper *st, double t, double h, const double *x,
                               const double *y, double *xn, double *yn, const double *e5,
                               const double *e3, double *err5, double *err3)
{
    ch_status r = erk_trial(st, t, h, x, y, xn, yn);
    if (r)
        return r;
    const erk_state *e = st->impl;
    const int m = st->sys->n + st->sys->k,
              s = ((const ch_butcher *)st->method->data)->stages;
    for (int q = 0; q < m; q++) {
        double v5 = 0.0, v3 = 0.0;
        for (int i = 0; i < s; i++) {
            v5 += e5[i] * e->K[i * m + q];
            v3 += e3[i] * e->K[i * m + q];
        }
        err5[q] = v5;
        err3[q] = v3;
    }
    return CH_OK;
}

void ch_erk_embedded_accept(ch_stepper *st, const double *xn, const double *yn)
{
    (void)xn; /* the trial slot holds the result the trial wrote to (xn, yn) */
    (void)yn;
    erk_accept(st->impl);
}

static ch_status erk_step(ch_stepper *st, double t, double h, const double *x, const double *y,
                          double *xn, double *yn)
{
    return erk_advance(st, t, h, x, y, xn, yn);
}

static ch_status erk_step_project(ch_stepper *st, double t, double h, const double *x,
                                  const double *y, double *xn, double *yn)
{
    ch_status r = erk_advance(st, t, h, x, y, xn, yn);
    if (r)
        return r;
    /* an overflowed step is a non-finite state, not a failure of the projection */
    if (!ch_all_finite(st->sys->n, xn) || !ch_all_finite(st->sys->k, yn))
        return ch_stepper_fail(st, CH_ENONFINITE,
                               "%s step of h = %g from t = %.17g produced a non-finite state",
                               st->method->name, h, t);
    if (st->sys->project(st->sys->ctx, xn))
        return ch_stepper_fail(st, CH_ECALLBACK, "projection onto the constraints failed");
    return CH_OK;
}

const ch_method ch_method_euler = {
    "euler", "explicit Euler (first-order reference, not for production)",
    "Euler 1768; Hairer-Norsett-Wanner, Solving ODEs I, sec. I.7", 1, 1, CH_METHOD_EXPLICIT, 0,
    &ch_tableau_euler, erk_create, erk_step, erk_reset, erk_destroy};

const ch_method ch_method_rk4 = {
    "rk4", "classical Runge-Kutta, 4 stages", "Kutta 1901; Hairer-Norsett-Wanner I, table II.1.2",
    4, 4, CH_METHOD_EXPLICIT, 0, &ch_tableau_rk4, erk_create, erk_step, erk_reset, erk_destroy};

const ch_method ch_method_rk4_normalize = {
    "rk4-normalize", "classical RK4, then projection of x onto the constraints (|lambda| = 1)",
    "Hairer-Lubich-Wanner, Geometric Numerical Integration, sec. IV.4 (projection methods)", 4,
    4, CH_METHOD_EXPLICIT | CH_METHOD_PROJECTION, CH_NEED_PROJECTION, &ch_tableau_rk4,
    erk_create, erk_step_project, erk_reset, erk_destroy};

const ch_method ch_method_rk8 = {
    "rk8", "Cooper-Verner eighth-order Runge-Kutta, 11 stages (fixed steps)",
    "Cooper, Verner, SIAM J. Numer. Anal. 9 (1972) 389-405", 8, 11, CH_METHOD_EXPLICIT, 0,
    &ch_tableau_cooper_verner8, erk_create, erk_step, erk_reset, erk_destroy};

const ch_method ch_method_dop853 = {
    "dop853", "Dormand-Prince 8(5,3) eighth-order Runge-Kutta, 12 stages (fixed steps here; "
    "ch_integrate_adaptive controls the step by its embedded estimates)",
    "Hairer, Norsett, Wanner, Solving ODEs I (2nd ed., 1993), sec. II.10 (DOP853)", 8, 12,
    CH_METHOD_EXPLICIT, 0, &ch_tableau_dop853, erk_create, erk_step, erk_reset, erk_destroy};
