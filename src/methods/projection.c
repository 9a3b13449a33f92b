/* Symmetric projection onto the level set of H* and of the declared momenta, around any
 * symmetric base method that keeps the momenta (a splitting): the *-project methods.
 *
 * References: Hairer, Symmetric projection methods for differential equations on manifolds,
 * BIT 40 (2000) 726; Hairer, Lubich & Wanner, Geometric Numerical Integration (2nd ed., 2006),
 * sec. V.4.1 (symmetric projection) and IV.4 (projection methods).
 *
 * Why: a splitting keeps every momentum map and the unit quaternion exactly (to round-off)
 * but H* only to its order, and a high order costs many flows a step; Gauss keeps H* and
 * |lambda|^2 but not the area, which is cubic in (lambda, y). Projecting a cheap splitting
 * onto H* = H0 along a direction that leaves the momenta alone keeps all three, and the
 * symmetric form keeps the base's time symmetry (Hairer 2000), so the method stays
 * reversible and of the base's order.
 *
 * One step from z_n = (x_n, y_n) with H*(z_n) = H0 (Hairer 2000, eq. 2.2, with the
 * perturbation in y only, along d):
 *     y~ = y_n + nu d(z_n),   (x_{n+1}, y^) = Phi_h(x_n, y~),   y_{n+1} = y^ + nu d(z_{n+1}),
 *     H*(x_{n+1}, y_{n+1}) = H0,
 * with Phi_h the base step and d(z) = eta - sum_j (eta . q_j) q_j, eta = dH* / dy and q_j an
 * orthonormal basis of the momenta's rows a_j(t, x): a_j . d = 0, so J_j = a_j . y does not
 * change when y moves along d (J is linear in y), and |lambda| is untouched (x moves only
 * through the base). The scalar nu is found by the secant method from nu of the last step
 * (a Newton slope eta(z_{n+1}) . (d(z_n) + d(z_{n+1})) for the first update), each residual
 * one base step; y_{n+1} = y^ + nu d(z_{n+1}) by fixed point (nu d changes d by O(nu)).
 * Stopping rule: until the residual is zero or its correction stops decreasing below the
 * round-off of H* (as the fixed-point Gauss methods do); failure (CH_ENOCONV, state
 * untouched): PROJECT_MAX_ITER residuals, or no direction left (|d| = 0: the momenta fix y).
 * H0 is H* at the first step's start, kept while each step starts from the state this
 * stepper returned last (reset or a new start takes the new state's H*). */
#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "registry.h"
#include "splitting.h"

#define PROJECT_MAX_ITER 30
#define PROJECT_FIXED_POINT 8

typedef struct project_spec {
    const ch_method *base;
    int symmetric; /* Hairer's symmetric projection; 0: the standard one after the step */
} project_spec;

typedef struct project_state {
    ch_stepper *sub;
    double H0;
    int owned;
    double xl[CH_MAX_N], yl[CH_MAX_K];  /* the state this stepper returned last */
    double xh[CH_MAX_N], yh[CH_MAX_K];  /* the base step's result */
    double yt[CH_MAX_K];                /* y~ */
} project_state;

static void project_destroy(ch_stepper *st)
{
    project_state *p = st->impl;
    if (!p)
        return;
    ch_stepper_destroy(p->sub);
    ch_free(p);
    st->impl = NULL;
}

static ch_status project_create(ch_stepper *st)
{
    const project_spec *spec = st->method->data;
    project_state *p = ch_calloc(1, sizeof *p);
    if (!p)
        return CH_ENOMEM;
    st->impl = p;
    /* ch_stepper_create has checked the needs: H* conserved, n_momenta < k */
    ch_error err = {0, ""};
    ch_status r = ch_stepper_create(spec->base, st->sys, &p->sub, &err);
    if (r)
        return ch_stepper_fail(st, r, "%s: base %s: %s", st->method->name, spec->base->name,
                               err.message);
    return CH_OK;
}

static void project_reset(ch_stepper *st)
{
    project_state *p = st->impl;
    if (!p)
        return;
    p->owned = 0;
    ch_stepper_reset(p->sub);
}

/* H*, eta and the direction d at (t, x, y); CH_ENOCONV when d vanishes. */
static ch_status direction(ch_stepper *st, double t, const double *x, const double *y,
                           double *H, double *eta, double *d)
{
    const ch_system *sys = st->sys;
    const ch_first_integrals *fi = ch_first_integrals_in_use(sys);
    const int k = sys->k, m = fi->n_momenta;
    double XH[CH_MAX_K];
    st->counters.hamiltonian_evals++;
    if (sys->hamiltonian(sys->ctx, t, x, y, H, eta, XH))
        return ch_stepper_fail(st, CH_ECALLBACK, "%s: the hamiltonian callback failed at t = "
                               "%.17g", st->method->name, t);
    double q[CH_MAX_K * CH_MAX_K];
    if (m > 0 && fi->momenta(sys->ctx, t, x, q))
        return ch_stepper_fail(st, CH_ECALLBACK, "%s: the momenta callback failed at t = %.17g",
                               st->method->name, t);
    memcpy(d, eta, sizeof(double) * k);
    double eta2 = 0.0;
    for (int s = 0; s < k; s++)
        eta2 += eta[s] * eta[s];
    /* modified Gram-Schmidt on the rows, each removed from d as it is made */
    for (int j = 0; j < m; j++) {
        double *qj = q + j * k;
        for (int i = 0; i < j; i++) {
            const double *qi = q + i * k;
            double c = 0.0;
            for (int s = 0; s < k; s++)
                c += qi[s] * qj[s];
            for (int s = 0; s < k; s++)
                qj[s] -= c * qi[s];
        }
        double norm2 = 0.0;
        for (int s = 0; s < k; s++)
            norm2 += qj[s] * qj[s];
        if (!(norm2 > 0.0))
            continue; /* a dependent row adds no condition */
        const double inv = 1.0 / sqrt(norm2);
        double c = 0.0;
        for (int s = 0; s < k; s++) {
            qj[s] *= inv;
            c += qj[s] * d[s];
        }
        for (int s = 0; s < k; s++)
            d[s] -= c * qj[s];
    }
    double d2 = 0.0;
    for (int s = 0; s < k; s++)
        d2 += d[s] * d[s];
    if (!(d2 > 1e-24 * eta2) || !isfinite(d2))
        return ch_stepper_fail(st, CH_ENOCONV,
                               "%s: at t = %.17g dH* / dy lies in the span of the momenta's "
                               "gradients (|d|^2 = %.3e of |eta|^2 = %.3e): no direction "
                               "corrects H* at fixed momenta here",
                               st->method->name, t, d2, eta2);
    return CH_OK;
}

/* H* and eta at (t, x, y). */
static ch_status energy_at(ch_stepper *st, double t, const double *x, const double *y,
                           double *H, double *eta)
{
    double XH[CH_MAX_K];
    st->counters.hamiltonian_evals++;
    if (st->sys->hamiltonian(st->sys->ctx, t, x, y, H, eta, XH))
        return ch_stepper_fail(st, CH_ECALLBACK,
                               "%s: the hamiltonian callback failed at t = %.17g",
                               st->method->name, t);
    return CH_OK;
}

/* The base step from (x, yin) into (p->xh, p->yh), its work added to the stepper's. */
static ch_status base_step(ch_stepper *st, double t, double h, const double *x,
                           const double *yin)
{
    project_state *p = st->impl;
    const ch_counters before = p->sub->counters;
    ch_status rs = p->sub->method->step(p->sub, t, h, x, yin, p->xh, p->yh);
    const ch_counters *now = &p->sub->counters;
    st->counters.hamiltonian_evals += now->hamiltonian_evals - before.hamiltonian_evals;
    st->counters.operator_evals += now->operator_evals - before.operator_evals;
    st->counters.exp_evals += now->exp_evals - before.exp_evals;
    st->counters.solver_iterations += now->solver_iterations - before.solver_iterations;
    if (rs)
        return ch_stepper_fail(st, rs, "%s: base %s: %s", st->method->name,
                               p->sub->method->name, p->sub->message);
    return CH_OK;
}

/* The secant (or, first, Newton with the given slope) correction of nu; 0: none possible. */
static int next_nu(int it, double r, double r_prev, double nu, double nu_prev, double slope,
                   double *step)
{
    double s = slope;
    if (it > 1 && r != r_prev && nu != nu_prev)
        s = (r - r_prev) / (nu - nu_prev);
    if (!(s != 0.0) || !isfinite(s) || !isfinite(r))
        return 0;
    *step = -r / s;
    return 1;
}

/* Hairer's symmetric projection: each residual is one base step from y + nu d0 and the end
 * point y1 = y^ + nu d1, with d1 = d(x^, y1) carried from the last residual (the fixed point
 * converges with nu, whose d changes d1 by O(nu)). Converged: H* within its round-off of H0
 * and y1 no longer moved by the update of d1. */
static ch_status symmetric_step(ch_stepper *st, double t, double h, const double *x,
                                const double *y, const double *d0, double floor, double *y1,
                                int *iterations, double *res, double *corr)
{
    project_state *p = st->impl;
    const int k = st->sys->k;
    double nu = 0.0, r = NAN, nu_prev = NAN, r_prev = NAN, dprev = INFINITY, dn = NAN;
    double d1[CH_MAX_K], dnew[CH_MAX_K], eta[CH_MAX_K], yscale = 0.0;
    for (int s = 0; s < k; s++)
        yscale = fmax(yscale, fabs(y[s]));
    int it = 0, have_d1 = 0;
    double H = NAN;
    ch_status e;
    while (it < PROJECT_MAX_ITER) {
        it++;
        for (int s = 0; s < k; s++)
            p->yt[s] = y[s] + nu * d0[s];
        if ((e = base_step(st, t, h, x, p->yt)))
            return e;
        /* y1 = y^ + nu d(x^, y1) by fixed point from the last residual's d1 (nu moved by
         * the last correction only, so one or two passes settle it) */
        double moved = INFINITY;
        int pass = 0;
        if (!have_d1) {
            memcpy(y1, p->yh, sizeof(double) * k);
            if ((e = direction(st, t + h, p->xh, y1, &H, eta, d1)))
                return e;
            have_d1 = 1;
            moved = nu == 0.0 ? 0.0 : INFINITY;
        }
        while (moved > DBL_EPSILON * yscale && pass++ < PROJECT_FIXED_POINT) {
            for (int s = 0; s < k; s++)
                y1[s] = p->yh[s] + nu * d1[s];
            if ((e = direction(st, t + h, p->xh, y1, &H, eta, dnew)))
                return e;
            moved = 0.0;
            for (int s = 0; s < k; s++)
                moved = fmax(moved, fabs(nu * (dnew[s] - d1[s])));
            memcpy(d1, dnew, sizeof d1);
        }
        r = H - p->H0;
        const int settled = !(moved > DBL_EPSILON * yscale);
        if (settled && (r == 0.0 || fabs(r) <= floor))
            break;
        double slope = 0.0, step;
        for (int s = 0; s < k; s++)
            slope += eta[s] * (d0[s] + d1[s]);
        if (!next_nu(it, r, r_prev, nu, nu_prev, slope, &step)) {
            it = PROJECT_MAX_ITER + 1;
            break;
        }
        dn = fabs(step);
        if (settled && dn >= dprev && fabs(r) <= 64.0 * floor)
            break; /* the corrections have reached H*'s round-off */
        dprev = dn;
        nu_prev = nu;
        r_prev = r;
        nu += step;
    }
    *iterations = it;
    *res = r;
    *corr = dn;
    return CH_OK;
}

/* The standard projection (Hairer, Lubich & Wanner sec. IV.4): one base step, then y1 =
 * y^ + nu d(x^, y^) with H*(x^, y1) = H0 by Newton's method on nu, one H* a correction. */
static ch_status standard_step(ch_stepper *st, double t, double h, const double *x,
                               const double *y, double floor, double *y1, int *iterations,
                               double *res, double *corr)
{
    project_state *p = st->impl;
    const int k = st->sys->k;
    double d[CH_MAX_K], eta[CH_MAX_K], H, nu = 0.0, dprev = INFINITY, dn = NAN;
    ch_status e;
    if ((e = base_step(st, t, h, x, y)) || (e = direction(st, t + h, p->xh, p->yh, &H, eta, d)))
        return e;
    memcpy(y1, p->yh, sizeof(double) * k);
    int it = 0;
    double r = H - p->H0;
    while (it < PROJECT_MAX_ITER && r != 0.0 && !(fabs(r) <= floor)) {
        it++;
        double slope = 0.0;
        for (int s = 0; s < k; s++)
            slope += eta[s] * d[s];
        double step;
        if (!next_nu(1, r, r, nu, nu, slope, &step)) {
            it = PROJECT_MAX_ITER + 1;
            break;
        }
        dn = fabs(step);
        if (dn >= dprev && fabs(r) <= 64.0 * floor)
            break;
        dprev = dn;
        nu += step;
        for (int s = 0; s < k; s++)
            y1[s] = p->yh[s] + nu * d[s];
        if ((e = energy_at(st, t + h, p->xh, y1, &H, eta)))
            return e;
        r = H - p->H0;
    }
    *iterations = it;
    *res = r;
    *corr = dn;
    return CH_OK;
}

static ch_status project_step(ch_stepper *st, double t, double h, const double *x,
                              const double *y, double *xn, double *yn)
{
    project_state *p = st->impl;
    const project_spec *spec = st->method->data;
    const int n = st->sys->n, k = st->sys->k;
    const int continued = p->owned && !memcmp(x, p->xl, sizeof(double) * n) &&
                          !memcmp(y, p->yl, sizeof(double) * k);
    double H, eta[CH_MAX_K], d0[CH_MAX_K], y1[CH_MAX_K];
    ch_status e = spec->symmetric ? direction(st, t, x, y, &H, eta, d0)
                                  : energy_at(st, t, x, y, &H, eta);
    if (e)
        return e;
    const double keep_H0 = p->H0;
    p->H0 = continued ? p->H0 : H;
    /* round-off of H*: a few units in the last place of its larger terms */
    double ey = 0.0;
    for (int s = 0; s < k; s++)
        ey += fabs(eta[s] * y[s]);
    const double floor = 8.0 * DBL_EPSILON * (fabs(p->H0) + ey);
    int it = 0;
    double r = NAN, dn = NAN;
    e = spec->symmetric ? symmetric_step(st, t, h, x, y, d0, floor, y1, &it, &r, &dn)
                        : standard_step(st, t, h, x, y, floor, y1, &it, &r, &dn);
    if (e || it > PROJECT_MAX_ITER || (it == PROJECT_MAX_ITER && !(fabs(r) <= 64.0 * floor))) {
        const double target = p->H0;
        p->H0 = keep_H0;
        if (e)
            return e;
        return ch_stepper_fail(st, CH_ENOCONV,
                               "%s: the projection onto H* = %.17g did not converge in %d "
                               "iterations at t = %.17g, h = %g (residual %.3e, last "
                               "correction of nu %.3e): a smaller h",
                               st->method->name, target, it, t, h, r, dn);
    }
    st->counters.solver_iterations += (unsigned long)it;
    p->owned = 1;
    memcpy(p->xl, p->xh, sizeof(double) * n);
    memcpy(p->yl, y1, sizeof(double) * k);
    memcpy(xn, p->xh, sizeof(double) * n);
    memcpy(yn, y1, sizeof(double) * k);
    return CH_OK;
}

static const char project_reference[] =
    "Hairer, BIT 40 (2000) 726; Hairer, Lubich, Wanner, Geometric Numerical Integration "
    "(2006), sec. V.4.1";

/* P(descriptor, base descriptor, "base name", order, base's flags, symmetric): the symmetric
 * projection "<base name>-sproject" keeps the base's symmetry, the standard "<base
 * name>-project" does not */
#define PROJECT_METHODS(P)                                                                     \
    P(ch_method_split_axes_project, ch_method_split_axes, "split-axes", 2,                    \
      CH_SPLIT_STRANG_FLAGS, 0)                                                                \
    P(ch_method_split_axes_sproject, ch_method_split_axes, "split-axes", 2,                   \
      CH_SPLIT_STRANG_FLAGS, 1)                                                                \
    P(ch_method_split_sym_yoshida4_project, ch_method_split_sym_yoshida4, "split-sym-yoshida4", \
      4, CH_SPLIT_STRANG_FLAGS, 0)                                                             \
    P(ch_method_split_sym_yoshida4_sproject, ch_method_split_sym_yoshida4,                    \
      "split-sym-yoshida4", 4, CH_SPLIT_STRANG_FLAGS, 1)

#define PROJECT_DESCRIPTOR(desc, base, base_name, order, base_flags, symmetric)                \
    static const project_spec desc##_spec = {&base, symmetric};                                \
    const ch_method desc = {                                                                   \
        symmetric ? base_name "-sproject" : base_name "-project",                              \
        symmetric ? "symmetric projection of " base_name " onto H* and the momenta"            \
                  : "projection of " base_name " onto H* and the momenta after each step",     \
        project_reference,                                                                     \
        order,                                                                                 \
        1,                                                                                     \
        ((base_flags) & ((symmetric ? CH_METHOD_SYMMETRIC : 0u) | CH_METHOD_GROUP |            \
                         CH_METHOD_MOMENTUM)) |                                                \
            CH_METHOD_ENERGY,                                                                  \
        CH_SPLIT_NEEDS | CH_NEED_FIRST_INTEGRALS,                                              \
        &desc##_spec,                                                                          \
        project_create,                                                                        \
        project_step,                                                                          \
        project_reset,                                                                         \
        project_destroy};
PROJECT_METHODS(PROJECT_DESCRIPTOR)
#undef PROJECT_DESCRIPTOR
