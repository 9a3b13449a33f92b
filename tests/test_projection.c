/* The projection methods (src/methods/projection.c): the base's order, H* and the momenta kept
 * to their round-off over long runs, the symmetric variant symmetric, the declarations
 * verified by ch_system_check, and refusals that name their reason. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "splitting_util.h"

static const char *const projections[] = {"split-axes-project", "split-axes-sproject",
                                          "split-sym-yoshida4-project",
                                          "split-sym-yoshida4-sproject"};
#define N_PROJECTIONS (int)(sizeof projections / sizeof projections[0])

static double energy(const ch_system *sys, const double *x, const double *y)
{
    double v[8];
    assert_int_equal(ch_system_invariants(sys, 0.0, x, y, v), CH_OK);
    return v[CH_RB_ENERGY];
}

static double area(const ch_system *sys, const double *x, const double *y)
{
    double v[8];
    assert_int_equal(ch_system_invariants(sys, 0.0, x, y, v), CH_OK);
    return v[CH_RB_AREA];
}

/* H* at (x0, y0) into *H0, and the widest residual the projection's stopping rule accepts
 * there: 64 x its floor 8 eps (|H0| + sum |eta_s y_s|), the latter doubled for the states
 * along the run. */
static double acceptance(ch_rigid_body *rb, const double *x0, const double *y0, double *H0)
{
    double eta[3], XH[3];
    assert_int_equal(rb->system.hamiltonian(rb, 0.0, x0, y0, H0, eta, XH), 0);
    double ey = 0.0;
    for (int s = 0; s < 3; s++)
        ey += fabs(eta[s] * y0[s]);
    return 64.0 * 8.0 * DBL_EPSILON * (fabs(*H0) + 2.0 * ey);
}

/* Symmetric projection keeps the base's order (Hairer 2000, Theorem 2.1); so does the
 * standard projection (Hairer, Lubich & Wanner sec. IV.4: the projection moves by the local
 * error). Observed by step halving against rk4 at h = 1e-4, as the splittings' orders. */
static void orders_are_the_bases(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    for (int i = 0; i < N_PROJECTIONS; i++) {
        const ch_method *m = ch_method_find(projections[i]);
        assert_non_null(m);
        double p = observed_order(m, &rb.system, x0, y0, first_steps(m->order));
        print_message("  %-28s order %d, observed %.2f\n", m->name, m->order, p);
        CH_ASSERT_ORDER(p, m->order);
    }
}

/* Over 1e5 steps of h = 0.1 on the default top: each step ends within the stopping rule's
 * acceptance of H0 (64 x the floor 8 eps (|H0| + sum |eta_s y_s|), the widest residual the
 * rule accepts), while the bases alone are off by their error (1e-4 .. 1e-7 here: the guard
 * that the projection runs). The area: the base keeps it and the projection moves y along a
 * direction orthogonal to gamma, so only round-off remains: 100 roundings a step of eps,
 * as a random walk over 1e5 steps, 100 eps sqrt(1e5) = 7e-12; a direction not orthogonal to
 * gamma moves it by nu |eta . gamma|, 1e-6 a step and more. The norm is the base's. */
static void long_run_keeps_energy_area_norm(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    const long N = 100000;
    const double h = 0.1;
    for (int i = 0; i < N_PROJECTIONS; i++) {
        const ch_method *m = ch_method_find(projections[i]);
        double x[4], y[3], H0;
        const double accept = acceptance(&rb, x0, y0, &H0);
        const double A0 = area(&rb.system, x0, y0);
        ch_stepper *st = make_stepper(m, &rb.system);
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        double t = 0.0, worst_H = 0.0;
        for (long n = 0; n < N; n++) {
            assert_int_equal(ch_step(st, &t, h, x, y), CH_OK);
            if (n % 97 == 0)
                worst_H = fmax(worst_H, fabs(energy(&rb.system, x, y) - H0));
        }
        const double dA = fabs(area(&rb.system, x, y) - A0);
        const double dN = fabs(ch_quat_norm2(x) - 1.0);
        const ch_counters *c = ch_stepper_counters(st);
        print_message("  %-28s |dH| %.2e (accept %.1e)  |dA| %.2e  |norm| %.2e  %.2f "
                      "iterations a step\n",
                      m->name, worst_H, accept, dA, dN,
                      (double)c->solver_iterations / (double)c->steps);
        CH_ASSERT_LE(worst_H, accept);
        CH_ASSERT_LE(dA, 100.0 * DBL_EPSILON * sqrt((double)N));
        CH_ASSERT_LE(dN, 100.0 * DBL_EPSILON * sqrt((double)N));
        ch_stepper_destroy(st);
    }
}

/* Every registered method that promises H* (CH_METHOD_ENERGY) keeps it on the default top over
 * 2e4 steps of 0.05, within the projection's acceptance as above: the flag is what the bench
 * and the docs read. */
static void every_energy_method_keeps_it(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    int tested = 0;
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (!(m->flags & CH_METHOD_ENERGY))
            continue;
        double x[4], y[3], H0;
        const double accept = acceptance(&rb, x0, y0, &H0);
        ch_stepper *st = make_stepper(m, &rb.system);
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        double t = 0.0;
        assert_int_equal(ch_integrate(st, &t, 1000.0, 0.05, x, y, NULL), CH_OK);
        CH_ASSERT_LE(fabs(energy(&rb.system, x, y) - H0), accept);
        ch_stepper_destroy(st);
        tested++;
    }
    assert_true(tested >= N_PROJECTIONS);
}

/* The symmetric projection is symmetric: h then -h returns to the start within the solver's
 * round-off (1e-14 of a unit state). The standard projection is not, and says so in its
 * flags: its forward-back defect is O(nu), far above round-off (a guard that the two
 * variants are what their names say). */
static void symmetric_projection_is_symmetric(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    for (int i = 0; i < N_PROJECTIONS; i++) {
        const ch_method *m = ch_method_find(projections[i]);
        ch_stepper *st = make_stepper(m, &rb.system);
        double x[4], y[3], t = 0.0;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        assert_int_equal(ch_step(st, &t, 0.2, x, y), CH_OK);
        assert_int_equal(ch_step(st, &t, -0.2, x, y), CH_OK);
        const double d = state_error(&rb.system, x, y, x0, y0);
        print_message("  %-28s forward-back %.2e\n", m->name, d);
        if (m->flags & CH_METHOD_SYMMETRIC)
            CH_ASSERT_LE(d, 1e-14);
        else
            assert_true(d > 1e-10);
        ch_stepper_destroy(st);
    }
}

/* The rigid body's declarations pass ch_system_check (heavy top and free body), and a wrong
 * one is caught: the body axis e3 in place of the vertical gamma (y3 is not conserved on the
 * asymmetric top), and H* declared for a body in a rotating frame whose H* has t in it. */
static int wrong_momenta(void *ctx, double t, const double *x, double *a)
{
    (void)ctx, (void)t, (void)x;
    a[0] = 0.0, a[1] = 0.0, a[2] = 1.0;
    return 0;
}

static int no_force(void *ctx, double t, const double *x, const double *y, double *Q)
{
    (void)ctx, (void)t, (void)x, (void)y;
    Q[0] = Q[1] = Q[2] = 0.0;
    return 0;
}

static void declarations_are_checked(void **state)
{
    (void)state;
    ch_rigid_body rb, fb;
    double x0[4], y0[3], xf[4], yf[3];
    ch_check_report r;
    ch_error err;
    ch_test_heavy_top(&rb, x0, y0);
    ch_test_free_body(&fb, xf, yf);
    assert_int_equal(ch_system_check(&rb.system, 0.0, x0, y0, &r, &err), CH_OK);
    assert_true(r.first_integrals >= 0.0 && r.first_integrals <= r.tolerance);
    assert_int_equal(rb.first_integrals.n_momenta, 1);
    assert_int_equal(ch_system_check(&fb.system, 0.0, xf, yf, &r, &err), CH_OK);
    assert_true(r.first_integrals >= 0.0 && r.first_integrals <= r.tolerance);
    assert_int_equal(fb.first_integrals.n_momenta, 3);

    ch_first_integrals wrong = rb.first_integrals;
    wrong.momenta = wrong_momenta;
    ch_system sys = rb.system;
    sys.first_integrals = &wrong;
    assert_int_equal(ch_system_check(&sys, 0.0, x0, y0, &r, &err), CH_ECHECK);
    assert_non_null(strstr(err.message, "first integrals"));
    assert_true(r.first_integrals > 1e3 * r.tolerance);
    print_message("  e3 declared a momentum: %s\n", err.message);

    /* a top in a frame turning about the vertical keeps the area (the absolute vertical
     * momentum, with t in its gradient): declared, verified by the check, and kept by a
     * projection as the splitting keeps it (a projection along eta alone moves it by
     * nu |eta . gamma| a step, 1e-6 and more) */
    ch_rigid_body spun;
    ch_rigid_body_params p = rb.params;
    ch_rb_frames fr = {0};
    fr.rotating.enabled = 1;
    fr.rotating.omega[2] = 0.7;
    assert_int_equal(ch_rigid_body_init_in_frame(&spun, &p, &fr, &err), CH_OK);
    assert_non_null(spun.system.first_integrals);
    assert_int_equal(spun.first_integrals.n_momenta, 1);
    double xs[4], ys[3];
    assert_int_equal(ch_rigid_body_state(&spun, x0, (double[3]){1.0, 0.5, 0.3}, xs, ys, &err),
                     CH_OK);
    assert_int_equal(ch_system_check(&spun.system, 0.0, xs, ys, &r, &err), CH_OK);
    assert_true(r.first_integrals >= 0.0 && r.first_integrals <= r.tolerance);
    double v0[8], v1[8], t = 0.0;
    assert_int_equal(ch_system_invariants(&spun.system, 0.0, xs, ys, v0), CH_OK);
    ch_stepper *st = make_stepper(ch_method_find("split-axes-project"), &spun.system);
    assert_int_equal(ch_integrate(st, &t, 100.0, 0.05, xs, ys, NULL), CH_OK);
    assert_int_equal(ch_system_invariants(&spun.system, t, xs, ys, v1), CH_OK);
    print_message("  rotating frame, 2000 steps: |dH| %.2e  |dA| %.2e\n",
                  fabs(v1[CH_RB_ENERGY] - v0[CH_RB_ENERGY]), fabs(v1[CH_RB_AREA] - v0[CH_RB_AREA]));
    /* the base alone holds 9.7e-13 of area round-off here (its frame piece has no increment
     * form: split-axes without projection, same run): 100 times that; a direction along eta
     * moves the area by 1e-6 a step. H*: the projection's round-off, 100 eps sqrt(2000). */
    CH_ASSERT_LE(fabs(v1[CH_RB_AREA] - v0[CH_RB_AREA]), 1e-10);
    CH_ASSERT_LE(fabs(v1[CH_RB_ENERGY] - v0[CH_RB_ENERGY]), 100.0 * DBL_EPSILON * sqrt(2000.0));
    ch_stepper_destroy(st);
}

/* Refusals name their reason: the free body's three momenta leave no direction; a copy of
 * the top with a force added describes another system; a system declaring nothing. */
static void refusals_say_why(void **state)
{
    (void)state;
    ch_rigid_body rb, fb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    ch_test_free_body(&fb, x0, y0);
    const ch_method *m = ch_method_find("split-axes-sproject");
    ch_error err;
    ch_stepper *st = (ch_stepper *)&rb;
    assert_int_equal(ch_stepper_create(m, &fb.system, &st, &err), CH_EUNSUPPORTED);
    assert_null(st);
    assert_non_null(strstr(err.message, "fix y"));
    ch_system bare = rb.system;
    bare.first_integrals = NULL;
    assert_int_equal(ch_method_supports(m, &bare, &err), CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "declares no first integrals"));
    ch_system forced = rb.system;
    forced.forces = no_force;
    assert_int_equal(ch_method_supports(m, &forced, &err), CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "forces"));
    ch_first_integrals too_many = {1, CH_MAX_K + 1, wrong_momenta, NULL};
    ch_system bad = rb.system;
    bad.first_integrals = &too_many;
    assert_int_equal(ch_system_validate(&bad, &err), CH_EDIM);
    assert_non_null(strstr(err.message, "n_momenta"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(orders_are_the_bases),
        cmocka_unit_test(long_run_keeps_energy_area_norm),
        cmocka_unit_test(every_energy_method_keeps_it),
        cmocka_unit_test(symmetric_projection_is_symmetric),
        cmocka_unit_test(declarations_are_checked),
        cmocka_unit_test(refusals_say_why),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
