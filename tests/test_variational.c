/* The variational family: lgvi (closed-form so(3) and the generic series path) and the
 * Gauss-Legendre collocation methods gauss2/4/6: observed orders, the kept invariants over
 * long runs, time reversibility, CH_ENOCONV on an impossible solve, one potential evaluation
 * per step, and lgvi on R^k by translations against an independent Stormer-Verlet loop. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static const char *const variational[] = {"lgvi", "lgvi-generic", "gauss2", "gauss4", "gauss6"};
#define N_VARIATIONAL 5

static ch_stepper *make(const char *name, const ch_system *sys)
{
    return ch_test_stepper(name, sys);
}

/* Integrates (x, y) from 0 to T with n steps of T/n (ch_step, so t accumulates exactly). */
static void run(ch_stepper *st, double T, long n, double *x, double *y)
{
    ch_test_run_steps(st, T, n, x, y);
}

static double state_diff(const double *x, const double *y, const double *xr, const double *yr)
{
    double a = ch_test_max_diff(4, x, xr), b = ch_test_max_diff(3, y, yr);
    return a > b ? a : b;
}

/* ---- observed orders ------------------------------------------------------------------- */

/* Heavy top with an off-axis centre of mass, I = (1, 2, 3), r_c = (0.3, -0.2, 1), Mg = 1, from
 * the default attitude with omega = (1, 0.5, 1/3). */
static void off_axis_top(ch_rigid_body *rb, double x[4], double y[3])
{
    ch_scene sc;
    ch_scene_default(&sc);
    sc.body.center_of_mass[0] = 0.3;
    sc.body.center_of_mass[1] = -0.2;
    assert_int_equal(ch_rigid_body_init(rb, &sc.body, NULL), CH_OK);
    assert_int_equal(ch_rigid_body_state(rb, sc.quaternion, sc.angular_velocity, x, y, NULL),
                     CH_OK);
}

static void check_order(const char *name, int order, double h0)
{
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3], xr[4], yr[3];
    off_axis_top(rb, x0, y0);
    const double T = 2.0;
    /* Reference: rk4 with h = 1e-4 (2e4 steps); it agrees with gauss6 at h = 1e-3 to 2e-14
     * and with rk4 at h = 5e-5 to 1.2e-13 (round-off): the reference level is ~1e-13. */
    memcpy(xr, x0, sizeof xr);
    memcpy(yr, y0, sizeof yr);
    ch_stepper *ref = make("rk4", &rb->system);
    run(ref, T, 20000, xr, yr);
    ch_stepper_destroy(ref);

    enum { NH = 6 };
    double hs[NH], errs[NH];
    ch_stepper *st = make(name, &rb->system);
    for (int j = 0; j < NH; j++) {
        double x[4], y[3];
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        long n = lround(T / h0) << j;
        hs[j] = T / (double)n;
        ch_stepper_reset(st);
        run(st, T, n, x, y);
        errs[j] = state_diff(x, y, xr, yr);
        print_message("%-12s h = %.5f  error %.3e\n", name, hs[j], errs[j]);
    }
    ch_stepper_destroy(st);
    free(rb);
    /* Points below 1e-12, within 10x of the reference level, are dropped. */
    double slope = ch_test_order_slope(NH, hs, errs, 1e-12);
    print_message("%-12s observed order %.3f (nominal %d)\n", name, slope, order);
    CH_ASSERT_ORDER(slope, order); /* docs/design.md sec. 6.2 */
}

static void test_order_lgvi(void **state)
{
    (void)state;
    check_order("lgvi", 2, 0.1);
}

static void test_order_lgvi_generic(void **state)
{
    (void)state;
    check_order("lgvi-generic", 2, 0.1);
}

static void test_order_gauss2(void **state)
{
    (void)state;
    check_order("gauss2", 2, 0.1);
}

static void test_order_gauss4(void **state)
{
    (void)state;
    check_order("gauss4", 4, 0.2);
}

static void test_order_gauss6(void **state)
{
    (void)state;
    check_order("gauss6", 6, 0.4);
}

/* ---- invariants over long runs ----------------------------------------------------------- */

/* lgvi keeps the area integral y . gamma (the momentum map of rotations about the vertical)
 * for any sigma: only round-off moves it. */
static void test_lgvi_area_off_axis(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x[4], y[3], inv0[CH_RB_MAX_INVARIANTS], inv[CH_RB_MAX_INVARIANTS];
    off_axis_top(rb, x, y);
    assert_int_equal(ch_system_invariants(&rb->system, 0.0, x, y, inv0), CH_OK);
    ch_stepper *st = make("lgvi", &rb->system);
    const long N = 100000;
    double t = 0.0, worst = 0.0, worst_energy = 0.0;
    for (long i = 0; i < N; i++) {
        assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
        assert_int_equal(ch_system_invariants(&rb->system, t, x, y, inv), CH_OK);
        double d = fabs(inv[CH_RB_AREA] - inv0[CH_RB_AREA]) / fabs(inv0[CH_RB_AREA]);
        double e = fabs(inv[CH_RB_ENERGY] - inv0[CH_RB_ENERGY]);
        worst = d > worst ? d : worst;
        worst_energy = e > worst_energy ? e : worst_energy;
    }
    const ch_counters *c = ch_stepper_counters(st);
    print_message("lgvi area: max relative error %.3e over %ld steps (energy error %.3e, "
                  "%.2f Newton iterations per step)\n",
                  worst, N, worst_energy, (double)c->solver_iterations / (double)c->steps);
    /* Round-off only: ~ 1e5 steps of a few ulps each, as a random walk ~ 1e-14; 1e-12 also
     * covers a systematic drift of 1e-17 per step. */
    CH_ASSERT_LE(worst, 1e-12);
    ch_stepper_destroy(st);
    free(rb);
}

/* Energy of a symplectic method oscillates without drift: the largest error over the last
 * tenth of 1e6 steps is at most twice the largest over the first tenth. */
static void test_lgvi_energy_bounded(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x[4], y[3], inv0[CH_RB_MAX_INVARIANTS], inv[CH_RB_MAX_INVARIANTS];
    ch_test_heavy_top(rb, x, y);
    assert_int_equal(ch_system_invariants(&rb->system, 0.0, x, y, inv0), CH_OK);
    ch_stepper *st = make("lgvi", &rb->system);
    const long N = 1000000, tenth = N / 10;
    double t = 0.0, first = 0.0, last = 0.0;
    for (long i = 1; i <= N; i++) {
        assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
        if (i > tenth && i <= N - tenth && i % 16 != 0)
            continue; /* the middle is sampled only: the assertion is about the ends */
        assert_int_equal(ch_system_invariants(&rb->system, t, x, y, inv), CH_OK);
        double e = fabs(inv[CH_RB_ENERGY] - inv0[CH_RB_ENERGY]);
        if (i <= tenth && e > first)
            first = e;
        if (i > N - tenth && e > last)
            last = e;
    }
    print_message("lgvi energy error over 1e6 steps at h = 0.01: max first tenth %.3e, max "
                  "last tenth %.3e\n",
                  first, last);
    CH_ASSERT_LE(last, 2.0 * first); /* the criterion for "bounded, not drifting" */
    /* the steps were taken: a second-order method's energy oscillates by C h^2 (measured
     * 5e-5 at h = 0.01 in the long runs); a run that left H at round-off (1e-13) would pass
     * the criterion above vacuously */
    CH_ASSERT_LE(1e-7, first);
    ch_stepper_destroy(st);
    free(rb);
}

/* Gauss methods keep the quadratic invariants H* and |lambda|^2 of the heavy top in
 * (lambda, y) up to the solver tolerance and round-off. */
static void check_quadratic(const char *name)
{
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x[4], y[3], inv0[CH_RB_MAX_INVARIANTS], inv[CH_RB_MAX_INVARIANTS];
    off_axis_top(rb, x, y);
    assert_int_equal(ch_system_invariants(&rb->system, 0.0, x, y, inv0), CH_OK);
    ch_stepper *st = make(name, &rb->system);
    const long N = 100000;
    double t = 0.0, de = 0.0, dn = 0.0, da = 0.0;
    for (long i = 0; i < N; i++) {
        assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
        assert_int_equal(ch_system_invariants(&rb->system, t, x, y, inv), CH_OK);
        double e = fabs(inv[CH_RB_ENERGY] - inv0[CH_RB_ENERGY]) / fabs(inv0[CH_RB_ENERGY]);
        double nn = fabs(inv[CH_RB_NORM]);
        double a = fabs(inv[CH_RB_AREA] - inv0[CH_RB_AREA]) / fabs(inv0[CH_RB_AREA]);
        de = e > de ? e : de;
        dn = nn > dn ? nn : dn;
        da = a > da ? a : da;
    }
    const ch_counters *c = ch_stepper_counters(st);
    print_message("%s over %ld steps at h = 0.01: max relative energy error %.3e, max "
                  "||lambda|^2 - 1| %.3e (area, cubic, not kept: %.3e); %.2f iterations and "
                  "%.1f right-hand sides per step\n",
                  name, N, de, dn, da, (double)c->solver_iterations / (double)c->steps,
                  (double)c->operator_evals / (double)c->steps);
    /* Solver tolerance 1e-15 of the state per step and a few ulps of round-off per step:
     * ~ 1e-14 as a random walk over 1e5 steps; 1e-12 covers a bias of 1e-17 per step. */
    CH_ASSERT_LE(de, 1e-12);
    CH_ASSERT_LE(dn, 1e-12);
    ch_stepper_destroy(st);
    free(rb);
}

static void test_gauss4_quadratic_invariants(void **state)
{
    (void)state;
    check_quadratic("gauss4");
}

static void test_gauss6_quadratic_invariants(void **state)
{
    (void)state;
    check_quadratic("gauss6");
}

static void test_gauss2_quadratic_invariants(void **state)
{
    (void)state;
    check_quadratic("gauss2");
}

/* The simplified-Newton variants promise the same (their own stopping tolerance, 1e-15). */
static void test_gauss_newton_quadratic_invariants(void **state)
{
    (void)state;
    check_quadratic("gauss4-newton");
    check_quadratic("gauss6-newton");
}

/* ---- reversibility ------------------------------------------------------------------------ */

static void test_symmetric_reversible(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3];
    off_axis_top(rb, x0, y0);
    for (int m = 0; m < N_VARIATIONAL; m++) {
        ch_stepper *st = make(variational[m], &rb->system);
        assert_true(ch_stepper_method(st)->flags & CH_METHOD_SYMMETRIC);
        const double hs[] = {0.01, 0.1, 0.3};
        for (int j = 0; j < 3; j++) {
            double x[4], y[3], t = 0.0;
            memcpy(x, x0, sizeof x);
            memcpy(y, y0, sizeof y);
            assert_int_equal(ch_step(st, &t, hs[j], x, y), CH_OK);
            assert_int_equal(ch_step(st, &t, -hs[j], x, y), CH_OK);
            double d = state_diff(x, y, x0, y0);
            print_message("%-12s h = %.2f: |Phi_{-h} Phi_h z - z| = %.3e\n", variational[m],
                          hs[j], d);
            /* Two steps, each solved to 1e-15 of the state (size ~ 2) plus a few ulps of
             * round-off (ulp(2) = 4.4e-16): 1e-14. */
            CH_ASSERT_LE(d, 1e-14);
        }
        ch_stepper_destroy(st);
    }
    free(rb);
}

/* ---- failure: an impossible solve ---------------------------------------------------------- */

static void test_impossible_solve(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x[4], y[3];
    off_axis_top(rb, x, y);
    /* A fast top, omega = (50, -40, 40) rad/s, and a step of 10 s (~120 turns). lgvi has no
     * root on its principal branch |sigma| <= pi: there |I sigma / h| <= 3 pi / 10 < 1, while
     * |dexp_sigma^T b| >= (2 / pi) |b| ~ 95. Gauss's simplified Newton contracts only when
     * h |A| |J| < 1, here in the hundreds (|J| ~ |omega|). */
    y[0] = 50.0;
    y[1] = -80.0;
    y[2] = 120.0;
    for (int m = 0; m < N_VARIATIONAL; m++) {
        ch_stepper *st = make(variational[m], &rb->system);
        double xs[4], ys[3], t = 1.5, t0 = t;
        memcpy(xs, x, sizeof xs);
        memcpy(ys, y, sizeof ys);
        ch_status s = ch_step(st, &t, 10.0, xs, ys);
        const char *msg = ch_stepper_message(st);
        print_message("%-12s: %s: %s\n", variational[m], ch_status_string(s), msg);
        assert_int_equal(s, CH_ENOCONV);
        assert_non_null(strstr(msg, "residual"));
        assert_true(t == t0);
        assert_memory_equal(xs, x, sizeof xs);
        assert_memory_equal(ys, y, sizeof ys);
        assert_int_equal(ch_stepper_counters(st)->failed_steps, 1);
        assert_int_equal(ch_stepper_counters(st)->steps, 0);
        /* The stepper still works after the failure. */
        assert_int_equal(ch_step(st, &t, 1e-3, xs, ys), CH_OK);
        ch_stepper_destroy(st);
    }
    free(rb);
}

/* ---- lgvi on R^2 by translations: Stormer-Verlet ------------------------------------------ */

/* Henon-Heiles potential V = (q1^2 + q2^2)/2 + q1^2 q2 - q2^3/3 with a non-diagonal mass
 * matrix M; X_s = d/dq_s, c = 0, exp_action(xi, q) = q + xi. */
typedef struct translation_model {
    double M[4], Minv[4];
    ch_mechanical mech;
    ch_system sys;
} translation_model;

static const double zero_structure[8] = {0};

static void hh_gradient(const double *q, double *g)
{
    g[0] = q[0] + 2.0 * q[0] * q[1];
    g[1] = q[1] + q[0] * q[0] - q[1] * q[1];
}

static int tr_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx, (void)t, (void)x, (void)F0;
    F[0] = 1.0, F[1] = 0.0, F[2] = 0.0, F[3] = 1.0;
    return 0;
}

static int tr_potential(void *ctx, double t, const double *q, double *V, double *XV)
{
    (void)ctx, (void)t;
    *V = 0.5 * (q[0] * q[0] + q[1] * q[1]) + q[0] * q[0] * q[1] - q[1] * q[1] * q[1] / 3.0;
    hh_gradient(q, XV);
    return 0;
}

static int tr_hamiltonian(void *ctx, double t, const double *q, const double *p, double *H,
                          double *eta, double *XH)
{
    translation_model *m = ctx;
    double V;
    tr_potential(ctx, t, q, &V, XH);
    eta[0] = m->Minv[0] * p[0] + m->Minv[1] * p[1];
    eta[1] = m->Minv[2] * p[0] + m->Minv[3] * p[1];
    *H = 0.5 * (eta[0] * p[0] + eta[1] * p[1]) + V;
    return 0;
}

static int tr_exp_action(void *ctx, const double *xi, const double *x, double *out)
{
    (void)ctx;
    out[0] = x[0] + xi[0];
    out[1] = x[1] + xi[1];
    return 0;
}

static void translation_init(translation_model *m)
{
    memset(m, 0, sizeof *m);
    m->M[0] = 2.0, m->M[1] = 0.5, m->M[2] = 0.5, m->M[3] = 1.0;
    double det = m->M[0] * m->M[3] - m->M[1] * m->M[2];
    m->Minv[0] = m->M[3] / det, m->Minv[1] = -m->M[1] / det;
    m->Minv[2] = -m->M[2] / det, m->Minv[3] = m->M[0] / det;
    m->mech.inertia = m->M;
    m->mech.inverse_inertia = m->Minv;
    m->mech.potential = tr_potential;
    m->sys.name = "Henon-Heiles by translations";
    m->sys.n = 2;
    m->sys.k = 2;
    m->sys.ctx = m;
    m->sys.operators = tr_operators;
    m->sys.structure_constants = zero_structure;
    m->sys.hamiltonian = tr_hamiltonian;
    m->sys.exp_action = tr_exp_action;
    m->sys.mechanical = &m->mech;
}

static void test_lgvi_translations_is_verlet(void **state)
{
    (void)state;
    translation_model m;
    translation_init(&m);
    double q[2] = {0.1, -0.2}, p[2] = {0.3, 0.25};
    ch_check_report rep;
    assert_int_equal(ch_system_check(&m.sys, 0.0, q, p, &rep, NULL), CH_OK);
    /* central differences with step 1e-5 on O(1) quantities: truncation ~ 1e-10 */
    CH_ASSERT_LE(rep.eta, 1e-8);
    CH_ASSERT_LE(rep.XH, 1e-8);
    /* exp action against the check's RK4 of the flow (2000 steps, as test_lie_group's
     * translations): truncation |xi|^5 / (120 2000^4) < 1e-15, so round-off, 2000 steps of
     * eps (|x| + |xi|) <= 2 eps each; a wrong exp action errs by O(|xi|^2) */
    CH_ASSERT_LE(rep.exp_action, 2000 * DBL_EPSILON * 2.0);

    const char *names[] = {"lgvi", "lgvi-generic"};
    for (int v = 0; v < 2; v++) {
        double x[2] = {q[0], q[1]}, y[2] = {p[0], p[1]}, qv[2] = {q[0], q[1]};
        double pv[2] = {p[0], p[1]}, g[2], t = 0.0, worst = 0.0;
        const double h = 0.05;
        ch_stepper *st = make(names[v], &m.sys);
        for (int i = 0; i < 2000; i++) {
            assert_int_equal(ch_step(st, &t, h, x, y), CH_OK);
            /* Stormer-Verlet: half kick, drift with M^-1, half kick. */
            hh_gradient(qv, g);
            pv[0] -= 0.5 * h * g[0];
            pv[1] -= 0.5 * h * g[1];
            qv[0] += h * (m.Minv[0] * pv[0] + m.Minv[1] * pv[1]);
            qv[1] += h * (m.Minv[2] * pv[0] + m.Minv[3] * pv[1]);
            hh_gradient(qv, g);
            pv[0] -= 0.5 * h * g[0];
            pv[1] -= 0.5 * h * g[1];
            double d = fmax(ch_test_max_diff(2, x, qv), ch_test_max_diff(2, y, pv));
            worst = d > worst ? d : worst;
        }
        print_message("%s on translations vs Stormer-Verlet: max difference %.3e over 2000 "
                      "steps\n",
                      names[v], worst);
        /* The same map up to the rounding of I sigma / h = b (a few ulps of states of size
         * ~ 0.5 per step), carried by a regular (non-chaotic, E = 0.08) orbit: 2000 steps x
         * 1e-16 x modest growth stays below 1e-13. */
        CH_ASSERT_LE(worst, 1e-13);
        ch_stepper_destroy(st);
    }
}

/* ---- lgvi-generic on a non-unimodular algebra: the affine group of the line ------------- */

/* Aff(1) = {g = (a, b), a > 0} (the matrices [[a, b], [0, 1]]) moved by right multiplication:
 * X_1 = a d/da, X_2 = a d/db, [X_1, X_2] = X_2 (c_12^2 = 1). ad is not skew here, so
 * dexp^T differs from dexp of -sigma: a transposition slip in the generic path would make
 * the method inconsistent. V = (ln a)^2 / 2 + b^2 / 2 + 0.3 b ln a, a non-diagonal M. */
typedef struct affine_model {
    double M[4], Minv[4];
    ch_mechanical mech;
    ch_system sys;
} affine_model;

static const double affine_structure[8] = {0, 0, 0, 1, 0, -1, 0, 0};

static int af_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx, (void)t, (void)F0;
    F[0] = x[0], F[1] = 0.0, F[2] = 0.0, F[3] = x[0];
    return 0;
}

static int af_potential(void *ctx, double t, const double *x, double *V, double *XV)
{
    (void)ctx, (void)t;
    if (!(x[0] > 0.0))
        return 1;
    double la = log(x[0]), b = x[1];
    *V = 0.5 * la * la + 0.5 * b * b + 0.3 * b * la;
    XV[0] = la + 0.3 * b;          /* a dV/da */
    XV[1] = x[0] * (b + 0.3 * la); /* a dV/db */
    return 0;
}

static int af_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                          double *eta, double *XH)
{
    affine_model *m = ctx;
    double V;
    if (af_potential(ctx, t, x, &V, XH))
        return 1;
    eta[0] = m->Minv[0] * y[0] + m->Minv[1] * y[1];
    eta[1] = m->Minv[2] * y[0] + m->Minv[3] * y[1];
    *H = 0.5 * (eta[0] * y[0] + eta[1] * y[1]) + V;
    return 0;
}

/* g exp(xi), exp([[u, v], [0, 0]]) = [[e^u, v (e^u - 1)/u], [0, 1]] */
static int af_exp_action(void *ctx, const double *xi, const double *x, double *out)
{
    (void)ctx;
    double u = xi[0], phi = fabs(u) > 1e-8 ? expm1(u) / u : 1.0 + 0.5 * u;
    double a = x[0] * exp(u), b = x[0] * xi[1] * phi + x[1];
    out[0] = a;
    out[1] = b;
    return 0;
}

static void affine_init(affine_model *m)
{
    memset(m, 0, sizeof *m);
    m->M[0] = 1.5, m->M[1] = 0.3, m->M[2] = 0.3, m->M[3] = 0.8;
    double det = m->M[0] * m->M[3] - m->M[1] * m->M[2];
    m->Minv[0] = m->M[3] / det, m->Minv[1] = -m->M[1] / det;
    m->Minv[2] = -m->M[2] / det, m->Minv[3] = m->M[0] / det;
    m->mech.inertia = m->M;
    m->mech.inverse_inertia = m->Minv;
    m->mech.potential = af_potential;
    m->sys.name = "affine group of the line";
    m->sys.n = 2;
    m->sys.k = 2;
    m->sys.ctx = m;
    m->sys.operators = af_operators;
    m->sys.structure_constants = affine_structure;
    m->sys.hamiltonian = af_hamiltonian;
    m->sys.exp_action = af_exp_action;
    m->sys.mechanical = &m->mech;
}

static void test_lgvi_generic_affine_group(void **state)
{
    (void)state;
    affine_model m;
    affine_init(&m);
    const double x0[2] = {1.2, -0.3}, y0[2] = {0.4, -0.7};
    ch_check_report rep;
    assert_int_equal(ch_system_check(&m.sys, 0.0, x0, y0, &rep, NULL), CH_OK);
    print_message("affine model check: commutator %.1e, eta %.1e, XH %.1e, exp %.1e\n",
                  rep.commutator, rep.eta, rep.XH, rep.exp_action);
    /* central differences with step 1e-5 on O(1) quantities: truncation ~ 1e-10 */
    CH_ASSERT_LE(rep.commutator, 1e-8);
    CH_ASSERT_LE(rep.XH, 1e-8);
    /* exp action against the check's RK4 (2000 steps): truncation < 1e-15 for |A xi| < 1,
     * then round-off, 2000 steps of <= 2 eps (measured 4.9e-15) */
    CH_ASSERT_LE(rep.exp_action, 2000 * DBL_EPSILON * 2.0);

    const double T = 2.0;
    double xr[2] = {x0[0], x0[1]}, yr[2] = {y0[0], y0[1]};
    ch_stepper *ref = make("rk4", &m.sys);
    double t = 0.0;
    for (int i = 0; i < 20000; i++) /* rk4, h = 1e-4: error ~ 1e-16 C */
        assert_int_equal(ch_step(ref, &t, T / 20000, xr, yr), CH_OK);
    ch_stepper_destroy(ref);

    ch_stepper *st = make("lgvi", &m.sys);
    enum { NH = 5 };
    double hs[NH], errs[NH];
    for (int j = 0; j < NH; j++) {
        double x[2] = {x0[0], x0[1]}, y[2] = {y0[0], y0[1]};
        long n = 20L << j;
        hs[j] = T / (double)n;
        t = 0.0;
        ch_stepper_reset(st);
        for (long i = 0; i < n; i++)
            assert_int_equal(ch_step(st, &t, hs[j], x, y), CH_OK);
        errs[j] = fmax(ch_test_max_diff(2, x, xr), ch_test_max_diff(2, y, yr));
        print_message("lgvi on Aff(1): h = %.5f error %.3e\n", hs[j], errs[j]);
    }
    double slope = ch_test_order_slope(NH, hs, errs, 1e-12); /* below: reference level */
    print_message("lgvi on Aff(1): observed order %.3f\n", slope);
    CH_ASSERT_ORDER(slope, 2.0); /* docs/design.md sec. 6.2 */

    double x[2] = {x0[0], x0[1]}, y[2] = {y0[0], y0[1]};
    t = 0.0;
    assert_int_equal(ch_step(st, &t, 0.2, x, y), CH_OK);
    assert_int_equal(ch_step(st, &t, -0.2, x, y), CH_OK);
    double d = fmax(ch_test_max_diff(2, x, x0), ch_test_max_diff(2, y, y0));
    print_message("lgvi on Aff(1): |Phi_{-h} Phi_h z - z| = %.3e at h = 0.2\n", d);
    CH_ASSERT_LE(d, 1e-14); /* two solves to 1e-15 relative plus a few ulps of O(1) states */
    ch_stepper_destroy(st);
}

/* ---- lgvi: closed-form so(3) against the generic series -------------------------------- */

static void test_lgvi_closed_form_matches_generic(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3];
    off_axis_top(rb, x0, y0);
    ch_stepper *a = make("lgvi", &rb->system), *b = make("lgvi-generic", &rb->system);
    ch_stepper *walk = make("lgvi", &rb->system);
    const double hs[] = {0.01, 0.2, 1.0};
    for (int j = 0; j < 3; j++) {
        double x[4], y[3], t = 0.0, worst = 0.0;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        /* One step of each from 50 states along an orbit, each from a cold start: the maps
         * are compared, not trajectories (which the flow's chaos would pull apart). */
        for (int i = 0; i < 50; i++) {
            double xa[4], ya[3], xb[4], yb[3], ta = t, tb = t;
            memcpy(xa, x, sizeof xa);
            memcpy(ya, y, sizeof ya);
            memcpy(xb, x, sizeof xb);
            memcpy(yb, y, sizeof yb);
            ch_stepper_reset(a);
            ch_stepper_reset(b);
            assert_int_equal(ch_step(a, &ta, hs[j], xa, ya), CH_OK);
            assert_int_equal(ch_step(b, &tb, hs[j], xb, yb), CH_OK);
            double d = state_diff(xa, ya, xb, yb);
            worst = d > worst ? d : worst;
            assert_int_equal(ch_step(walk, &t, hs[j], x, y), CH_OK);
        }
        print_message("lgvi vs lgvi-generic, h = %.2f: max one-step difference %.3e over 50 "
                      "states\n",
                      hs[j], worst);
        /* The same equation solved to 1e-15 |sigma| (|sigma| <= 1.5 at h = 1), with different
         * rounding (closed forms against series and 3 squarings): ~ 10 ulps of states of size
         * ~ 2, i.e. 1e-14. */
        CH_ASSERT_LE(worst, 1e-14);
    }
    ch_stepper_destroy(a);
    ch_stepper_destroy(b);
    ch_stepper_destroy(walk);
    free(rb);
}

/* ---- work counters: one potential evaluation per step; reset forgets the warm start ------ */

static void test_lgvi_counters_and_reset(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3];
    off_axis_top(rb, x0, y0);
    for (int v = 0; v < 2; v++) {
        const char *name = v ? "lgvi-generic" : "lgvi";
        double x[4], y[3], t = 2.0; /* where run() below ends */
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        ch_stepper *st = make(name, &rb->system);
        const int N = 200;
        run(st, 2.0, N, x, y);
        const ch_counters *c = ch_stepper_counters(st);
        /* X V at the start of the first step, then once per step at its end. */
        assert_int_equal(c->hamiltonian_evals, N + 1);
        assert_int_equal(c->exp_evals, N);
        assert_int_equal(c->steps, N);
        assert_true(c->solver_iterations >= (unsigned long)N);
        unsigned long warm_iters = c->solver_iterations;
        print_message("%s: %lu Newton iterations over %d warm-started steps\n", name,
                      warm_iters, N);

        /* After a reset the stepper forgets the warm start and the kept X V: its next step
         * is bit for bit the step of a fresh stepper, with the same work. */
        ch_stepper_reset(st);
        assert_int_equal(c->hamiltonian_evals, 0);
        double xf[4], yf[3], tf = t;
        memcpy(xf, x, sizeof xf);
        memcpy(yf, y, sizeof yf);
        assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
        ch_stepper *fresh = make(name, &rb->system);
        assert_int_equal(ch_step(fresh, &tf, 0.01, xf, yf), CH_OK);
        assert_memory_equal(x, xf, sizeof x);
        assert_memory_equal(y, yf, sizeof y);
        const ch_counters *cf = ch_stepper_counters(fresh);
        assert_int_equal(c->hamiltonian_evals, 2);
        assert_int_equal(cf->hamiltonian_evals, 2);
        assert_int_equal(c->solver_iterations, cf->solver_iterations);
        ch_stepper_destroy(fresh);
        ch_stepper_destroy(st);
    }
    free(rb);
}

static void test_gauss_counters(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x[4], y[3];
    off_axis_top(rb, x, y);
    for (int s = 1; s <= 3; s++) {
        char name[16];
        snprintf(name, sizeof name, "gauss%d-newton", 2 * s);
        ch_stepper *st = make(name, &rb->system);
        double xs[4], ys[3];
        memcpy(xs, x, sizeof xs);
        memcpy(ys, y, sizeof ys);
        run(st, 1.0, 100, xs, ys);
        const ch_counters *c = ch_stepper_counters(st);
        /* per step: f(z) and 7 differences for the Jacobian, then s evaluations per sweep */
        assert_int_equal(c->operator_evals, 100 * 8 + (unsigned long)s * c->solver_iterations);
        assert_true(c->solver_iterations >= 200); /* one sweep cannot meet 1e-15 */
        print_message("%s: %.2f iterations per step at h = 0.01\n", name,
                      (double)c->solver_iterations / 100.0);
        ch_stepper_destroy(st);
    }
    free(rb);
}

/* ---- lgvi declines what it cannot integrate ----------------------------------------------- */

static int some_force(void *ctx, double t, const double *x, const double *y, double *Q)
{
    (void)ctx, (void)t, (void)x;
    Q[0] = -0.1 * y[0];
    Q[1] = -0.1 * y[1];
    return 0;
}

static void test_lgvi_unsupported(void **state)
{
    (void)state;
    translation_model m;
    translation_init(&m);
    ch_system no_split = m.sys, forced = m.sys;
    no_split.mechanical = NULL;
    forced.forces = some_force;
    ch_stepper *st = NULL;
    ch_error err;
    assert_int_equal(ch_stepper_create_by_name("lgvi", &no_split, &st, &err), CH_EUNSUPPORTED);
    assert_null(st);
    assert_non_null(strstr(err.message, "mechanical"));
    assert_int_equal(ch_stepper_create_by_name("lgvi", &forced, &st, &err), CH_EUNSUPPORTED);
    assert_null(st);
    assert_non_null(strstr(err.message, "forces"));
    ch_system moving = m.sys;
    moving.time_operator = 1;
    assert_int_equal(ch_stepper_create_by_name("lgvi", &moving, &st, &err), CH_EUNSUPPORTED);
    assert_null(st);
    assert_non_null(strstr(err.message, "time operator"));
    /* Gauss integrates any system, forces included. */
    assert_int_equal(ch_stepper_create_by_name("gauss4", &forced, &st, &err), CH_OK);
    ch_stepper_destroy(st);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_lgvi),
        cmocka_unit_test(test_order_lgvi_generic),
        cmocka_unit_test(test_order_gauss2),
        cmocka_unit_test(test_order_gauss4),
        cmocka_unit_test(test_order_gauss6),
        cmocka_unit_test(test_lgvi_area_off_axis),
        cmocka_unit_test(test_lgvi_energy_bounded),
        cmocka_unit_test(test_gauss2_quadratic_invariants),
        cmocka_unit_test(test_gauss_newton_quadratic_invariants),
        cmocka_unit_test(test_gauss4_quadratic_invariants),
        cmocka_unit_test(test_gauss6_quadratic_invariants),
        cmocka_unit_test(test_symmetric_reversible),
        cmocka_unit_test(test_impossible_solve),
        cmocka_unit_test(test_lgvi_translations_is_verlet),
        cmocka_unit_test(test_lgvi_generic_affine_group),
        cmocka_unit_test(test_lgvi_closed_form_matches_generic),
        cmocka_unit_test(test_lgvi_counters_and_reset),
        cmocka_unit_test(test_gauss_counters),
        cmocka_unit_test(test_lgvi_unsupported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
