/* Lie-group integrators (src/methods/rkmk.c, src/methods/commutator_free.c): observed orders on
 * the asymmetric heavy top and on the affine group of the line, |lambda|^2 - 1 at round-off
 * over 1e6 steps against the measured drift of rk4, reduction to the underlying Runge-Kutta
 * method on R^k acting by translations, the closed-form so(3) dexp^{-1} against the generic
 * series, the scheme tables, the method flags and the rejection of unsupported systems. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#include "chetayev/algebra.h"
#include "internal.h"
#include "lie_group.h"
#include "registry.h"

static const char *const lie_methods[] = {"rkmk1", "rkmk2", "rkmk3", "rkmk4", "cf3", "cf4"};
#define N_LIE ((int)(sizeof lie_methods / sizeof lie_methods[0]))

static const ch_method *find(const char *name)
{
    const ch_method *m = ch_method_find(name);
    assert_non_null(m);
    return m;
}

static int is_cf(const ch_method *m) { return m->create == ch_method_cf4.create; }

/* The explicit RK tableau a Lie-group method reduces to on an abelian algebra. */
static void underlying_tableau(const ch_method *m, ch_butcher *tab, double *a, double *b,
                               double *c)
{
    if (is_cf(m)) {
        const ch_cf_scheme *cf = m->data;
        ch_cf_abelian_tableau(cf, a, b);
        memcpy(c, cf->c, sizeof(double) * cf->stages);
        *tab = (ch_butcher){cf->name, cf->stages, cf->order, 1, a, b, c};
    } else {
        *tab = *((const ch_rkmk_scheme *)m->data)->tableau;
    }
}

/* Runs a stepper for N steps of T / N from (x, y) in place. */
static void run(const ch_method *m, const ch_system *sys, double T, long N, double *x, double *y)
{
    ch_stepper *st = NULL;
    ch_error err;
    ch_status s = ch_stepper_create(m, sys, &st, &err);
    if (s)
        print_error("%s: %s\n", m->name, err.message);
    assert_int_equal(s, CH_OK);
    double t = 0.0;
    s = ch_integrate(st, &t, T, T / N, x, y, NULL);
    if (s)
        print_error("%s: %s\n", m->name, ch_stepper_message(st));
    assert_int_equal(s, CH_OK);
    ch_stepper_destroy(st);
}

static double state_error(int n, int k, const double *x, const double *y, const double *xr,
                          const double *yr)
{
    double ex = ch_test_max_diff(n, x, xr), ey = ch_test_max_diff(k, y, yr);
    return ex > ey ? ex : ey;
}

/* Observed order of m by step halving on sys from (x0, y0) over [0, T], against a reference
 * (xr, yr): N = N0, 2 N0, ... (count points), errors above `floor` fitted. */
static double observed_order(const ch_method *m, const ch_system *sys, const double *x0,
                             const double *y0, double T, long N0, int count, const double *xr,
                             const double *yr, double floor)
{
    double hs[16], errs[16];
    const int n = sys->n, k = sys->k;
    for (int i = 0; i < count; i++) {
        double x[CH_MAX_N], y[CH_MAX_K];
        memcpy(x, x0, sizeof(double) * n);
        memcpy(y, y0, sizeof(double) * k);
        long N = N0 << i;
        run(m, sys, T, N, x, y);
        hs[i] = T / N;
        errs[i] = state_error(n, k, x, y, xr, yr);
    }
    double p = ch_test_order_slope(count, hs, errs, floor);
    print_message("  %-6s on %-24s order %d: errors %.2e .. %.2e, slope %.3f\n", m->name,
                  sys->name, m->order, errs[0], errs[count - 1], p);
    return p;
}

/* ---- descriptors, tables, unsupported systems ------------------------------------------ */

static void test_descriptors(void **state)
{
    (void)state;
    static const int orders[N_LIE] = {1, 2, 3, 4, 3, 4};
    for (int i = 0; i < N_LIE; i++) {
        const ch_method *m = find(lie_methods[i]);
        assert_int_equal(m->order, orders[i]);
        assert_true(m->flags & CH_METHOD_EXPLICIT);
        assert_true(m->flags & CH_METHOD_GROUP);
        /* RKMK and CF methods are not symmetric: Phi_{-h} o Phi_h != id */
        assert_false(m->flags & CH_METHOD_SYMMETRIC);
        assert_false(m->flags & CH_METHOD_PROJECTION);
        assert_int_equal(m->needs, CH_NEED_EXP_ACTION | CH_NEED_CONSTANT_STRUCTURE |
                                       CH_NEED_LIE_ALGEBRA | CH_NEED_EXP_FLOW);
        assert_non_null(m->reference);
        if (!is_cf(m)) {
            const ch_rkmk_scheme *sc = m->data;
            assert_int_equal(sc->tableau->order, m->order);
            assert_int_equal(sc->tableau->stages, m->stages);
            /* order p needs the dexp^{-1} series to ad^(p-2) (Munthe-Kaas 1999), and only
             * methods that use it take the so(3) closed form */
            assert_int_equal(sc->dexpinv_terms, m->order > 2 ? m->order - 2 : 0);
            assert_int_equal(sc->so3_closed_form, sc->dexpinv_terms > 0);
        }
    }
}

/* Classical order conditions up to order 4 (Butcher trees) of an explicit tableau: returns
 * the largest residual of the conditions of order <= p. */
static double order_residual(const ch_butcher *t, int p)
{
    const int s = t->stages;
    double r = 0.0, ac[8] = {0}, ac2[8] = {0}, aac[8] = {0};
    for (int i = 0; i < s; i++) {
        for (int j = 0; j < s; j++) {
            ac[i] += t->a[i * s + j] * t->c[j];
            ac2[i] += t->a[i * s + j] * t->c[j] * t->c[j];
        }
    }
    for (int i = 0; i < s; i++)
        for (int j = 0; j < s; j++)
            aac[i] += t->a[i * s + j] * ac[j];
    double c1 = 0, c2 = 0, c3 = 0, c4 = 0, c5 = 0, c6 = 0, c7 = 0, c8 = 0;
    for (int i = 0; i < s; i++) {
        double rs = 0.0;
        for (int j = 0; j < s; j++)
            rs += t->a[i * s + j];
        r = fmax(r, fabs(rs - t->c[i])); /* c_i = sum_j a_ij */
        const double b = t->b[i], c = t->c[i];
        c1 += b;
        c2 += b * c;
        c3 += b * c * c;
        c4 += b * ac[i];
        c5 += b * c * c * c;
        c6 += b * c * ac[i];
        c7 += b * ac2[i];
        c8 += b * aac[i];
    }
    r = fmax(r, fabs(c1 - 1.0));
    if (p >= 2)
        r = fmax(r, fabs(c2 - 0.5));
    if (p >= 3)
        r = fmax(r, fmax(fabs(c3 - 1.0 / 3.0), fabs(c4 - 1.0 / 6.0)));
    if (p >= 4)
        r = fmax(fmax(r, fabs(c5 - 0.25)),
                 fmax(fabs(c6 - 0.125), fmax(fabs(c7 - 1.0 / 12.0), fabs(c8 - 1.0 / 24.0))));
    return r;
}

static void test_cf_tables(void **state)
{
    (void)state;
    const ch_cf_scheme *schemes[] = {&ch_cf_scheme_cf3, &ch_cf_scheme_cf4};
    const ch_butcher *reduces_to[] = {&ch_tableau_heun3, &ch_tableau_rk4};
    for (int q = 0; q < 2; q++) {
        const ch_cf_scheme *cf = schemes[q];
        const int s = cf->stages;
        int exps = 0;
        for (int i = 0; i <= s; i++) {
            /* explicit: a point is built only from the start point or earlier stages */
            assert_true(cf->point[i].base < i || cf->point[i].base == -1);
            assert_true(cf->point[i].base < s);
            exps += cf->point[i].n_exp;
            for (int l = 0; l < cf->point[i].n_exp; l++)
                for (int j = (i < s ? i : s); j < s; j++)
                    assert_true(cf->point[i].alpha[l * s + j] == 0.0);
        }
        assert_int_equal(exps, cf->exponentials);
        assert_int_equal(cf->point[0].n_exp, 0);
        double a[64], b[8], c[8];
        ch_butcher tab;
        const ch_method *m = find(cf->name);
        assert_ptr_equal(m->data, cf);
        underlying_tableau(m, &tab, a, b, c);
        /* The abelian reduction satisfies the classical conditions to round-off of sums of
         * a few coefficients of size <= 1 (cf. c_i = sum_j a_ij: the time nodes agree). */
        CH_ASSERT_SMALL(order_residual(&tab, cf->order), 4 * DBL_EPSILON);
        /* and those of the next order fail (order exactly p; the checker stops at 4) */
        if (cf->order < 4)
            assert_true(order_residual(&tab, cf->order + 1) > 1e-3);
        /* ... and is the named tableau (CMO 2003 build cf3 on Heun 3 and cf4 on RK4) */
        const ch_butcher *ref = reduces_to[q];
        assert_int_equal(ref->stages, s);
        for (int i = 0; i < s * s; i++)
            CH_ASSERT_NEAR(a[i], ref->a[i], 2 * DBL_EPSILON);
        for (int i = 0; i < s; i++) {
            CH_ASSERT_NEAR(b[i], ref->b[i], 2 * DBL_EPSILON);
            CH_ASSERT_NEAR(c[i], ref->c[i], 0.0);
        }
    }
    /* the RKMK tableaux are the registered ones; their conditions are checked here too */
    for (int i = 0; i < N_LIE; i++) {
        const ch_method *m = find(lie_methods[i]);
        if (is_cf(m))
            continue;
        const ch_butcher *t = ((const ch_rkmk_scheme *)m->data)->tableau;
        CH_ASSERT_SMALL(order_residual(t, m->order), 4 * DBL_EPSILON);
    }
}

static int so3_structure_cb(void *ctx, double t, const double *x, const double *eta, double *c,
                            double *c0)
{
    (void)t;
    (void)x;
    (void)eta;
    (void)c0;
    memcpy(c, ((ch_rigid_body *)ctx)->system.structure_constants, 27 * sizeof(double));
    return 0;
}

static void test_unsupported_systems(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    for (int i = 0; i < N_LIE; i++) {
        const ch_method *m = find(lie_methods[i]);
        ch_stepper *st = (ch_stepper *)&rb; /* must be reset to NULL on failure */
        ch_error err;

        ch_system no_exp = rb.system;
        no_exp.exp_action = NULL;
        assert_int_equal(ch_method_supports(m, &no_exp, &err), CH_EUNSUPPORTED);
        assert_int_equal(ch_stepper_create(m, &no_exp, &st, &err), CH_EUNSUPPORTED);
        assert_null(st);
        assert_int_equal(err.status, CH_EUNSUPPORTED);
        assert_non_null(strstr(err.message, "exp action"));
        assert_non_null(strstr(err.message, m->name));
        assert_non_null(strstr(err.message, rb.system.name));

        ch_system closed = rb.system;
        closed.structure_constants = NULL;
        closed.structure = so3_structure_cb;
        st = (ch_stepper *)&rb;
        assert_int_equal(ch_stepper_create(m, &closed, &st, &err), CH_EUNSUPPORTED);
        assert_null(st);
        assert_non_null(strstr(err.message, "constant structure"));
        assert_non_null(strstr(err.message, m->name));

        ch_system timed = rb.system;
        timed.time_operator = 1;
        st = (ch_stepper *)&rb;
        assert_int_equal(ch_stepper_create(m, &timed, &st, &err), CH_EUNSUPPORTED);
        assert_null(st);
        assert_non_null(strstr(err.message, "time operator"));
        assert_non_null(strstr(err.message, m->name));

        /* and the heavy top itself is supported */
        assert_int_equal(ch_method_supports(m, &rb.system, &err), CH_OK);
        assert_int_equal(ch_stepper_create(m, &rb.system, &st, &err), CH_OK);
        ch_stepper_destroy(st);
    }
}

/* ---- so(3) closed form against the generic series -------------------------------------- */

static const double eps3[27] = {0, 0, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0, 0,
                                0, 1, 0,  0, 0, 1, 0, -1, 0, 0, 0, 0, 0};

/* dexp_sigma(w) = sum_j ad^j w / (j+1)! on so(3) in closed form (the inverse of dexp^{-1}). */
static void so3_dexp(const double s[3], const double w[3], double out[3])
{
    double th2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2], th = sqrt(th2);
    double a[3], b[3];
    ch_bracket(3, eps3, s, w, a);
    ch_bracket(3, eps3, s, a, b);
    /* 1 - cos = 2 sin^2(theta/2) avoids cancellation; theta - sin theta loses eps theta,
     * which costs eps |w| after the division by theta^3 and the factor theta^2 in b */
    double sh = sin(0.5 * th), f1 = 2.0 * sh * sh / th2, f2 = (th - sin(th)) / (th2 * th);
    for (int i = 0; i < 3; i++)
        out[i] = w[i] + f1 * a[i] + f2 * b[i];
}

static void test_so3_dexpinv_closed_form(void **state)
{
    (void)state;
    assert_true(ch_structure_is_so3(3, eps3));
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    assert_true(ch_structure_is_so3(3, rb.system.structure_constants));
    double neg[27];
    for (int i = 0; i < 27; i++)
        neg[i] = -eps3[i];
    assert_false(ch_structure_is_so3(3, neg));

    ch_test_seed(7);
    double worst_small = 0.0, worst_inverse = 0.0;
    for (int trial = 0; trial < 2000; trial++) {
        double s[3], v[3], closed[3], series[3], back[3];
        /* |sigma| <= 0.1: typical h |omega|; both branches of the closed form (theta^2 below
         * and above 1e-2) */
        double r = trial < 1000 ? 0.1 * ch_test_uniform(0, 1) : ch_test_uniform(0.1, 3.0);
        double dir[3] = {ch_test_uniform(-1, 1), ch_test_uniform(-1, 1), ch_test_uniform(-1, 1)};
        double nd = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        for (int i = 0; i < 3; i++) {
            s[i] = r * dir[i] / nd;
            v[i] = ch_test_uniform(-1, 1);
        }
        ch_so3_dexpinv(s, v, closed);
        if (trial < 1000) {
            /* The series to ad^8 omits |B_10/10!| theta^10 |v| (geometric tail) < 3e-18 |v| at
             * theta <= 0.1: what is left is the round-off of ~10 terms, a few eps |v|. */
            ch_dexpinv(3, eps3, s, v, 8, series);
            double d = ch_test_max_diff(3, closed, series);
            worst_small = fmax(worst_small, d);
            CH_ASSERT_LE(d, 4 * DBL_EPSILON);
        } else {
            /* At theta in [0.1, 3] the series is useless; dexp undoes the closed form to round-off:
             * the terms sigma x v and sigma x (sigma x v) reach theta |v| and theta^2 |v|, so
             * the ~8 roundings of the two maps cost eps (1 + theta)^2 |v| at most apiece. */
            so3_dexp(s, closed, back);
            double d = ch_test_max_diff(3, back, v);
            double vmax = fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
            worst_inverse = fmax(worst_inverse, d / ((1 + r) * (1 + r) * vmax));
            CH_ASSERT_LE(d, 8 * DBL_EPSILON * (1 + r) * (1 + r) * vmax);
        }
    }
    print_message("  closed-form so(3) dexp^-1: |closed - series(ad^8)| <= %.2e (theta <= 0.1), "
                  "|dexp(closed) - v| <= %.2f eps (1 + theta)^2 |v| (0.1 <= theta <= 3)\n",
                  worst_small, worst_inverse / DBL_EPSILON);
}

/* rkmk4's so(3) fast path against the generic path with the full series inside the method. */
static void test_so3_fast_path_in_method(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3], inv[CH_RB_MAX_INVARIANTS];
    ch_test_heavy_top(&rb, x0, y0);
    assert_int_equal(ch_system_invariants(&rb.system, 0.0, x0, y0, inv), CH_OK);
    /* h = 0.1 puts theta = h |omega| above 0.1, in the closed form's trigonometric branch */
    const double h = 0.1;
    const long N = 20;
    static const ch_rkmk_scheme generic = {&ch_tableau_rk4, 8, 0};
    ch_method m = ch_method_rkmk4;
    m.data = &generic;
    double xa[4], ya[3], xb[4], yb[3];
    memcpy(xa, x0, sizeof xa);
    memcpy(ya, y0, sizeof ya);
    memcpy(xb, x0, sizeof xb);
    memcpy(yb, y0, sizeof yb);
    run(&ch_method_rkmk4, &rb.system, h * N, N, xa, ya);
    run(&m, &rb.system, h * N, N, xb, yb);
    double d = state_error(4, 3, xa, ya, xb, yb);
    /* Bound: the kinetic energy is at most E0 + max|V| = E0 + 1 (M g |r_c| = 1), so
     * |omega| <= sqrt(2 (E0 + 1) / min I); the ad^8 series then omits at most
     * |B_10 / 10!| theta^10 |eta| per stage, theta = h |omega|, times h in sigma; and both
     * paths round a few eps of |state| <= 3 per step. */
    const double wmax = sqrt(2.0 * (inv[CH_RB_ENERGY] + 1.0) / 1.0), th = h * wmax;
    const double tail = h * (1.0 / 47900160.0) * pow(th, 10) * wmax;
    const double bound = N * (8 * 3 * DBL_EPSILON + tail);
    print_message("  rkmk4 so(3) closed form vs generic series (ad^8), %ld steps of %g: %.2e "
                  "(bound %.2e)\n",
                  N, h, d, bound);
    CH_ASSERT_LE(d, bound);
    /* the truncated generic path (ad^2) is a different order-4 method, differing at its
     * truncation error: the comparison above can fail */
    static const ch_rkmk_scheme truncated = {&ch_tableau_rk4, 2, 0};
    m.data = &truncated;
    memcpy(xb, x0, sizeof xb);
    memcpy(yb, y0, sizeof yb);
    run(&m, &rb.system, h * N, N, xb, yb);
    double dt = state_error(4, 3, xa, ya, xb, yb);
    print_message("  rkmk4 so(3) closed form vs truncated series (ad^2): %.2e\n", dt);
    assert_true(dt > 100 * bound);
}

/* ---- heavy top: orders, counters, failures --------------------------------------------- */

/* A time-dependent force on the heavy top, to exercise the stage times. */
static int heavy_top_force(void *ctx, double t, const double *x, const double *y, double *Q)
{
    (void)ctx;
    Q[0] = 0.3 * sin(2.0 * t) - 0.05 * y[0];
    Q[1] = 0.2 * cos(t) * x[0];
    Q[2] = -0.1 * y[2];
    return 0;
}

static void test_heavy_top_order(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    ch_system forced = rb.system;
    forced.name = "forced heavy top";
    forced.forces = heavy_top_force;
    const ch_system *systems[2] = {&rb.system, &forced};
    const double T = 2.0;
    for (int q = 0; q < 2; q++) {
        /* Reference: classical rk4 with h = 5e-5, error ~ 3e-11 (rk4 at h = 2/512) times
         * (512/40000)^4 ~ 1e-18, with round-off ~ sqrt(40000) eps |state| ~ 1e-13. */
        double xr[4], yr[3];
        memcpy(xr, x0, sizeof xr);
        memcpy(yr, y0, sizeof yr);
        run(&ch_method_rk4, systems[q], T, 40000, xr, yr);
        for (int i = 0; i < N_LIE; i++) {
            const ch_method *m = find(lie_methods[i]);
            /* h = 0.25 .. 0.0078; errors below 1e-10 (1000x the reference's round-off) are
             * dropped from the fit */
            double p = observed_order(m, systems[q], x0, y0, T, 8, 6, xr, yr, 1e-10);
            CH_ASSERT_ORDER(p, m->order);
            /* and not higher: the descriptor states the true order */
            CH_ASSERT_LE(p, m->order + 0.5);
        }
    }
}

static void test_counters(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    for (int i = 0; i < N_LIE; i++) {
        const ch_method *m = find(lie_methods[i]);
        ch_stepper *st = NULL;
        assert_int_equal(ch_stepper_create(m, &rb.system, &st, NULL), CH_OK);
        double t = 0.0;
        for (int j = 0; j < 10; j++)
            assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
        const ch_counters *c = ch_stepper_counters(st);
        int exps = is_cf(m) ? ((const ch_cf_scheme *)m->data)->exponentials : m->stages;
        assert_int_equal(c->steps, 10);
        assert_int_equal(c->hamiltonian_evals, 10ul * m->stages);
        assert_int_equal(c->exp_evals, 10ul * (unsigned long)exps);
        ch_stepper_destroy(st);
    }
}

/* A heavy top whose exp action fails on its n-th call, to check that a failed step leaves
 * the state untouched. */
typedef struct failing_exp {
    ch_rigid_body *rb;
    int calls, fail_at;
} failing_exp;

static int failing_exp_action(void *ctx, const double *xi, const double *x, double *x_out)
{
    failing_exp *f = ctx;
    if (++f->calls == f->fail_at)
        return 1;
    return f->rb->system.exp_action(f->rb, xi, x, x_out);
}

static int failing_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                               double *eta, double *XH)
{
    failing_exp *f = ctx;
    return f->rb->system.hamiltonian(f->rb, t, x, y, H, eta, XH);
}

static int failing_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    failing_exp *f = ctx;
    return f->rb->system.operators(f->rb, t, x, F, F0);
}

static void test_failed_step_leaves_state(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    for (int i = 0; i < N_LIE; i++) {
        const ch_method *m = find(lie_methods[i]);
        failing_exp f = {&rb, 0, 0};
        ch_system sys = rb.system;
        sys.ctx = &f;
        sys.exp_action = failing_exp_action;
        sys.hamiltonian = failing_hamiltonian;
        sys.operators = failing_operators;
        ch_stepper *st = NULL;
        assert_int_equal(ch_stepper_create(m, &sys, &st, NULL), CH_OK);
        double t = 0.0, xs[4], ys[3];
        assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
        /* fail on the last exponential of the next step: every stage has been written */
        unsigned long per = ch_stepper_counters(st)->exp_evals;
        f.fail_at = f.calls + (int)per;
        memcpy(xs, x, sizeof xs);
        memcpy(ys, y, sizeof ys);
        double ts = t;
        assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_ECALLBACK);
        assert_memory_equal(x, xs, sizeof xs);
        assert_memory_equal(y, ys, sizeof ys);
        assert_true(t == ts);
        assert_int_equal(ch_stepper_counters(st)->failed_steps, 1);
        assert_non_null(strstr(ch_stepper_message(st), "exp_action"));
        ch_stepper_destroy(st);
    }
}

/* The group action keeps |lambda| = 1 at any step size, accurate or not; rk4 does not. */
static void test_norm_any_step(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    static const double hs[] = {0.3, 1.0, 2.5, -1.7};
    for (int i = 0; i < N_LIE; i++) {
        const ch_method *m = find(lie_methods[i]);
        ch_stepper *st = NULL;
        assert_int_equal(ch_stepper_create(m, &rb.system, &st, NULL), CH_OK);
        for (int j = 0; j < 4; j++) {
            double x[4], y[3], t = 0.0;
            memcpy(x, x0, sizeof x);
            memcpy(y, y0, sizeof y);
            assert_int_equal(ch_step(st, &t, hs[j], x, y), CH_OK);
            /* a product of unit quaternions: a few roundings of eps */
            CH_ASSERT_SMALL(ch_quat_norm2(x) - 1.0, 8 * DBL_EPSILON);
        }
        ch_stepper_destroy(st);
    }
    ch_stepper *st = NULL;
    assert_int_equal(ch_stepper_create(&ch_method_rk4, &rb.system, &st, NULL), CH_OK);
    double x[4], y[3], t = 0.0;
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    assert_int_equal(ch_step(st, &t, 1.0, x, y), CH_OK);
    /* rk4's one-step norm error at h |omega| ~ 1.7 is of order theta^6 / 72 ~ 1e-4 */
    assert_true(fabs(ch_quat_norm2(x) - 1.0) > 1e-6);
    ch_stepper_destroy(st);
}

/* ---- long runs: |lambda|^2 - 1 ---------------------------------------------------------- */

#define LONG_STEPS 1000000L
#define LONG_H 0.01

/* Max ||lambda|^2 - 1| over LONG_STEPS steps of LONG_H from (x0, y0). */
static double norm_long_run(const ch_method *m, const ch_system *sys, const double *x0,
                            const double *y0)
{
    ch_stepper *st = NULL;
    assert_int_equal(ch_stepper_create(m, sys, &st, NULL), CH_OK);
    double x[4], y[3], t = 0.0, worst = 0.0;
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    for (long n = 0; n < LONG_STEPS; n++) {
        ch_status r = ch_step(st, &t, LONG_H, x, y);
        if (r)
            print_error("%s, step %ld: %s\n", m->name, n + 1, ch_stepper_message(st));
        assert_int_equal(r, CH_OK);
        worst = fmax(worst, fabs(ch_quat_norm2(x) - 1.0));
    }
    ch_stepper_destroy(st);
    print_message("  %-6s on %-20s max ||lambda|^2 - 1| over 1e6 steps of 0.01: %.2e\n",
                  m->name, sys->name, worst);
    return worst;
}

static void test_norm_long_run(void **state)
{
    (void)state;
    ch_rigid_body top, sym;
    double xt[4], yt[3];
    ch_test_heavy_top(&top, xt, yt);
    /* Lie-Euler's momenta take explicit Euler steps, which amplify the heavy top's
     * oscillations (|1 + i h w| > 1) until they overflow near t = 351 at h = 0.01. It runs
     * on the free symmetric top I = (1, 1, 2), y = (1, 0, 0.2) instead: there y3 is exact
     * and (y1, y2) turns at nu = 0.1, so Euler grows it by (1 + h^2 nu^2)^(N/2) = e^0.5,
     * while the body turns at |omega| ~ 1 (some 10^4 radians in all). */
    ch_rigid_body_params sp = {{1.0, 1.0, 2.0}, 1.0, {0, 0, 0}, 0, 0.0};
    assert_int_equal(ch_rigid_body_init(&sym, &sp, NULL), CH_OK);
    sym.system.name = "free symmetric top";
    const double xs[4] = {1, 0, 0, 0}, ys[3] = {1.0, 0.0, 0.2};
    for (int i = 0; i < N_LIE; i++) {
        const ch_method *m = find(lie_methods[i]);
        int euler = !strcmp(m->name, "rkmk1");
        double worst = euler ? norm_long_run(m, &sym.system, xs, ys)
                             : norm_long_run(m, &top.system, xt, yt);
        /* Round-off only: each step rounds a few eps into |lambda|^2, without bias, so the
         * error walks like sqrt(N) eps = 2.2e-13 per unit of rounding per step; 1e-12 (the
         * issue's bound) is 4.5 such units. */
        CH_ASSERT_LE(worst, 1e-12);
    }
}

/* One step of classical RK4 on lambda' = A lambda with A^2 = -(theta/h)^2, A skew, multiplies
 * |lambda|^2 by |R(i theta)|^2 = 1 + delta, delta = -theta^6/72 + theta^8/576 (R the RK4
 * polynomial): the value of delta. */
static double rk4_norm_delta(double theta)
{
    double t2 = theta * theta, t6 = t2 * t2 * t2;
    return -t6 / 72.0 + t6 * t2 / 576.0;
}

static void test_rk4_norm_drift(void **state)
{
    (void)state;
    /* (a) The law is exact for a spherical free body: omega is constant and y is constant to
     * the bit (y x omega = 0), so |lambda_N|^2 = |R(i theta)|^(2N) with theta = h |omega| / 2. */
    ch_rigid_body sphere;
    ch_rigid_body_params p = {{1.0, 1.0, 1.0}, 1.0, {0, 0, 0}, 0, 0.0};
    assert_int_equal(ch_rigid_body_init(&sphere, &p, NULL), CH_OK);
    double x[4] = {1, 0, 0, 0}, y[3] = {1.0, 1.0, 1.0}, t = 0.0;
    ch_stepper *st = NULL;
    assert_int_equal(ch_stepper_create(&ch_method_rk4, &sphere.system, &st, NULL), CH_OK);
    for (long n = 0; n < LONG_STEPS; n++)
        assert_int_equal(ch_step(st, &t, LONG_H, x, y), CH_OK);
    ch_stepper_destroy(st);
    double theta = 0.5 * LONG_H * sqrt(3.0);
    /* (1 + d)^N - 1 through log1p / expm1: d ~ 6e-15 would lose 2% in 1 + d */
    double predicted = expm1((double)LONG_STEPS * log1p(rk4_norm_delta(theta)));
    double measured = ch_quat_norm2(x) - 1.0;
    print_message("  rk4 sphere: |lambda|^2 - 1 = %.4e, predicted %.4e\n", measured, predicted);
    /* the same round-off walk as the Lie-group methods, 1e-12 */
    CH_ASSERT_NEAR(measured, predicted, 1e-12);

    /* (b) The heavy top: the same law along rk4's own trajectory gives the frozen-omega drift;
     * omega's variation adds terms of the same order h^6 per step that it does not model, so
     * it is an estimate, not a bound. */
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    t = 0.0;
    assert_int_equal(ch_stepper_create(&ch_method_rk4, &rb.system, &st, NULL), CH_OK);
    double frozen = 0.0;
    for (long n = 0; n < LONG_STEPS; n++) {
        double w[3];
        ch_rigid_body_omega(&rb, t, x, y, w);
        frozen += rk4_norm_delta(0.5 * LONG_H * sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]));
        assert_int_equal(ch_step(st, &t, LONG_H, x, y), CH_OK);
    }
    ch_stepper_destroy(st);
    measured = ch_quat_norm2(x) - 1.0;
    print_message("  rk4 heavy top: |lambda|^2 - 1 = %.4e after 1e6 steps (frozen-omega "
                  "estimate %.4e, ratio %.2f)\n",
                  measured, frozen, measured / frozen);
    /* The estimate is 40x above 1e-10 and 4000x above the Lie-group methods' 1e-12 ... */
    CH_ASSERT_LE(1e-10, -frozen);
    /* ... and rk4 drifts visibly, inward (|R(i theta)| < 1): at least 1e-10, 100x the bound
     * the Lie-group methods meet on the same run. */
    CH_ASSERT_LE(measured, -1e-10);
}

/* ---- R^k by translations: RKMK and CF reduce to their Runge-Kutta method ---------------- */

/* x in R^3, X_s = d/dx_s (c = 0), exp_action x + xi; H = |y|^2/2 + V(t, x) with
 * V = r^4/4 + x1 x2 x3 / 2 + 0.2 sin(t) x1 and a damping force Q = -0.1 y. */
static const double zero_c[27];

static int tr_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx;
    (void)t;
    (void)x;
    (void)F0;
    for (int i = 0; i < 9; i++)
        F[i] = (i % 4 == 0) ? 1.0 : 0.0;
    return 0;
}

static int tr_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                          double *eta, double *XH)
{
    (void)ctx;
    double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    *H = 0.5 * (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) + 0.25 * r2 * r2 +
         0.5 * x[0] * x[1] * x[2] + 0.2 * sin(t) * x[0];
    for (int s = 0; s < 3; s++)
        eta[s] = y[s];
    XH[0] = r2 * x[0] + 0.5 * x[1] * x[2] + 0.2 * sin(t);
    XH[1] = r2 * x[1] + 0.5 * x[0] * x[2];
    XH[2] = r2 * x[2] + 0.5 * x[0] * x[1];
    return 0;
}

static int tr_forces(void *ctx, double t, const double *x, const double *y, double *Q)
{
    (void)ctx;
    (void)t;
    (void)x;
    for (int s = 0; s < 3; s++)
        Q[s] = -0.1 * y[s];
    return 0;
}

static int tr_exp_action(void *ctx, const double *xi, const double *x, double *x_out)
{
    (void)ctx;
    for (int i = 0; i < 3; i++)
        x_out[i] = x[i] + xi[i];
    return 0;
}

static ch_system translations(void)
{
    ch_system s = {0};
    s.name = "R^3 by translations";
    s.n = s.k = 3;
    s.operators = tr_operators;
    s.structure_constants = zero_c;
    s.hamiltonian = tr_hamiltonian;
    s.forces = tr_forces;
    s.exp_action = tr_exp_action;
    return s;
}

static void test_translations_reduce_to_rk(void **state)
{
    (void)state;
    ch_system sys = translations();
    ch_check_report rep;
    double cx[3] = {0.3, -0.2, 0.5}, cy[3] = {0.1, 0.4, -0.3};
    assert_int_equal(ch_system_check(&sys, 0.0, cx, cy, &rep, NULL), CH_OK);
    /* exp action against the check's RK4 of the flow, exact for a translation but for the
     * 2000 steps' roundings of eps/2 (|x| + |xi|) <= eps each */
    CH_ASSERT_LE(rep.exp_action, 2000 * DBL_EPSILON);
    /* Each method's underlying explicit RK method, run by explicit_rk.c: the registered euler
     * and rk4, and its descriptor on the midpoint and Heun tableaux (test_cf_tables shows
     * the CF schemes reduce to Heun 3 and RK4). */
    ch_method midpoint = ch_method_rk4, heun3 = ch_method_rk4;
    midpoint.name = "midpoint";
    midpoint.data = &ch_tableau_midpoint;
    heun3.name = "heun3";
    heun3.data = &ch_tableau_heun3;
    const ch_method *under[N_LIE] = {&ch_method_euler, &midpoint, &heun3,
                                     &ch_method_rk4,   &heun3,    &ch_method_rk4};
    ch_test_seed(11);
    for (int i = 0; i < N_LIE; i++) {
        const ch_method *m = find(lie_methods[i]), *rk = under[i];
        double a[64], b[8], c[8];
        ch_butcher tab;
        underlying_tableau(m, &tab, a, b, c);
        assert_int_equal(((const ch_butcher *)rk->data)->stages, tab.stages);
        ch_stepper *sl = NULL, *sr = NULL;
        assert_int_equal(ch_stepper_create(m, &sys, &sl, NULL), CH_OK);
        assert_int_equal(ch_stepper_create(rk, &sys, &sr, NULL), CH_OK);
        double worst = 0.0;
        for (int trial = 0; trial < 50; trial++) {
            double xl[3], yl[3], xr[3], yr[3], tl = ch_test_uniform(0, 3), tr = tl;
            for (int j = 0; j < 3; j++) {
                xl[j] = xr[j] = ch_test_uniform(-1, 1);
                yl[j] = yr[j] = ch_test_uniform(-1, 1);
            }
            assert_int_equal(ch_step(sl, &tl, 0.1, xl, yl), CH_OK);
            assert_int_equal(ch_step(sr, &tr, 0.1, xr, yr), CH_OK);
            double d = state_error(3, 3, xl, yl, xr, yr);
            worst = fmax(worst, d);
            /* The two differ only in summation order: x + (sum of <= 4 terms) against
             * sequential sums, <= 5 roundings of eps/2 of |x| + |h dx| <= 2 each; the stage
             * differences pass through h L <= 0.6 per stage: 8 eps |state| bounds it. */
            CH_ASSERT_LE(d, 8 * DBL_EPSILON * 2.0);
        }
        print_message("  %-6s vs %-9s on R^3 (c = 0): max one-step difference %.2e\n", m->name,
                      rk->name, worst);
        ch_stepper_destroy(sl);
        ch_stepper_destroy(sr);
    }
}

/* ---- the affine group of the line ------------------------------------------------------- */

/* Aff(1) acting on R: X1 = -x d/dx, X2 = d/dx, [X1, X2] = X2 (c_12^2 = 1, c_21^2 = -1).
 * exp_action(xi) is the time-1 flow of x' = -xi1 x + xi2. H = y1^2/2 + (1 + x^2/2) y2^2/2 +
 * (1 + d sin(3t)) x^2/2 with optional force Q = (-0.1 y1, 0.2 cos(1.3 t)). */
typedef struct affine {
    double d;   /* time dependence of H */
    int forced; /* Q present */
} affine;

static const double aff_c[8] = {0, 0, 0, 1, 0, -1, 0, 0};

static int aff_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx;
    (void)t;
    (void)F0;
    F[0] = -x[0];
    F[1] = 1.0;
    return 0;
}

static int aff_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                           double *eta, double *XH)
{
    const affine *a = ctx;
    double q = x[0], w = 1.0 + a->d * sin(3.0 * t);
    *H = 0.5 * y[0] * y[0] + 0.5 * (1.0 + 0.5 * q * q) * y[1] * y[1] + 0.5 * w * q * q;
    eta[0] = y[0];
    eta[1] = (1.0 + 0.5 * q * q) * y[1];
    double Hx = 0.5 * q * y[1] * y[1] + w * q;
    XH[0] = -q * Hx;
    XH[1] = Hx;
    return 0;
}

static int aff_forces(void *ctx, double t, const double *x, const double *y, double *Q)
{
    (void)ctx;
    (void)x;
    Q[0] = -0.1 * y[0];
    Q[1] = 0.2 * cos(1.3 * t);
    return 0;
}

static int aff_exp_action(void *ctx, const double *xi, const double *x, double *x_out)
{
    (void)ctx;
    double a = xi[0];
    /* (1 - e^-a) / a, accurate near a = 0 through expm1 */
    double phi = fabs(a) < 1e-300 ? 1.0 : -expm1(-a) / a;
    x_out[0] = x[0] * exp(-a) + xi[1] * phi;
    return 0;
}

static ch_system affine_system(affine *a, const char *name)
{
    ch_system s = {0};
    s.name = name;
    s.n = 1;
    s.k = 2;
    s.ctx = a;
    s.operators = aff_operators;
    s.structure_constants = aff_c;
    s.hamiltonian = aff_hamiltonian;
    s.forces = a->forced ? aff_forces : NULL;
    s.exp_action = aff_exp_action;
    return s;
}

static void test_affine_system_is_consistent(void **state)
{
    (void)state;
    affine a = {0.3, 1};
    ch_system sys = affine_system(&a, "affine");
    ch_check_report rep;
    double x[1] = {0.5}, y[2] = {0.8, -0.6};
    assert_int_equal(ch_system_check(&sys, 0.7, x, y, &rep, NULL), CH_OK);
    print_message("  affine system check: commutator %.1e, eta %.1e, XH %.1e, exp %.1e\n",
                  rep.commutator, rep.eta, rep.XH, rep.exp_action);
    /* central differences with e = 1e-5: truncation e^2 |f'''| ~ 1e-10, round-off
     * eps / e ~ 1e-11 */
    CH_ASSERT_LE(rep.commutator, 1e-8);
    CH_ASSERT_LE(rep.eta, 1e-8);
    CH_ASSERT_LE(rep.XH, 1e-8);
    /* RK4 with 2000 steps on the flow: |xi|^5 / 2000^4 ~ 1e-14 */
    CH_ASSERT_LE(rep.exp_action, 1e-12);
}

static void test_affine_order(void **state)
{
    (void)state;
    affine plain = {0.0, 0}, timed = {0.3, 1};
    ch_system systems[2] = {affine_system(&plain, "affine group"),
                            affine_system(&timed, "affine, H(t) and Q(t)")};
    const double x0[1] = {0.5}, y0[2] = {0.8, -0.6}, T = 2.0;
    for (int q = 0; q < 2; q++) {
        /* Reference: classical rk4 (which uses the operators, not exp_action or c) with
         * h = 1e-4: error ~ 1e-17, round-off ~ sqrt(20000) eps ~ 3e-14. */
        double xr[1], yr[2];
        memcpy(xr, x0, sizeof xr);
        memcpy(yr, y0, sizeof yr);
        run(&ch_method_rk4, &systems[q], T, 20000, xr, yr);
        for (int i = 0; i < N_LIE; i++) {
            const ch_method *m = find(lie_methods[i]);
            /* h = 0.25 .. 0.0078; errors below 1e-10 (1000x the reference's round-off) are
             * dropped from the fit */
            double p = observed_order(m, &systems[q], x0, y0, T, 8, 6, xr, yr, 1e-10);
            CH_ASSERT_ORDER(p, m->order);
            CH_ASSERT_LE(p, m->order + 0.5);
        }
    }
}

/* The series really is needed: cut below ad^(p-2), RKMK loses order on Aff(1). This is the
 * order test's failing twin: it shows the slope fit tells the orders apart. */
static void test_affine_truncation_matters(void **state)
{
    (void)state;
    affine plain = {0.0, 0};
    ch_system sys = affine_system(&plain, "affine group");
    const double x0[1] = {0.5}, y0[2] = {0.8, -0.6}, T = 2.0;
    /* reference: rk4 with h = 5e-5, error ~ 1e-19, round-off ~ sqrt(40000) eps ~ 5e-14 */
    double xr[1], yr[2];
    memcpy(xr, x0, sizeof xr);
    memcpy(yr, y0, sizeof yr);
    run(&ch_method_rk4, &sys, T, 40000, xr, yr);
    static const ch_rkmk_scheme cut[] = {{&ch_tableau_rk4, 1, 0},
                                         {&ch_tableau_rk4, 0, 0},
                                         {&ch_tableau_heun3, 0, 0}};
    /* the leading omitted term B_(q+1)/(q+1)! ad^(q+1)_sigma eta is O(h^(q+2)) per stage, so
     * order q + 2 remains; its constant is small, so the steps are short (h = 0.016 ..
     * 0.001) to reach the asymptotic slope */
    static const int expect[] = {3, 2, 2};
    for (int i = 0; i < 3; i++) {
        ch_method m = ch_method_rkmk4;
        m.name = cut[i].tableau == &ch_tableau_rk4 ? "rkmk4-cut" : "rkmk3-cut";
        m.order = expect[i];
        m.data = &cut[i];
        /* errors below 1e-11 dropped: 200x the reference's round-off and 20x the method's
         * own (2048 steps of a few eps) */
        double p = observed_order(&m, &sys, x0, y0, T, 128, 5, xr, yr, 1e-11);
        CH_ASSERT_ORDER(p, expect[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_descriptors),
        cmocka_unit_test(test_cf_tables),
        cmocka_unit_test(test_unsupported_systems),
        cmocka_unit_test(test_so3_dexpinv_closed_form),
        cmocka_unit_test(test_so3_fast_path_in_method),
        cmocka_unit_test(test_heavy_top_order),
        cmocka_unit_test(test_counters),
        cmocka_unit_test(test_failed_step_leaves_state),
        cmocka_unit_test(test_translations_reduce_to_rk),
        cmocka_unit_test(test_affine_system_is_consistent),
        cmocka_unit_test(test_affine_order),
        cmocka_unit_test(test_affine_truncation_matters),
        cmocka_unit_test(test_norm_any_step),
        cmocka_unit_test(test_norm_long_run),
        cmocka_unit_test(test_rk4_norm_drift),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
