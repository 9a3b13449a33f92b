/* Non-linear quasi-velocities (seed 3.1-3.18, holonomic): the planar particle with
 * eta = (x' + eps y'^2, y') (include/chetayev/quasi_particle.h). Its self-check passes; the
 * canonical equations in the forms (3.17) (Voronets-Hamel W) and (3.18) (Chaplygin T) give the
 * same right-hand side; integrated by rk8 it moves as Newton's equations in Cartesian
 * coordinates (an ordinary holonomic ch_system) to 1e-10 at T = 10. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

static const double M = 1.3, EPS = 0.2, KS = 1.0, KQ = 0.5;
static const double POS[2] = {1.0, 0.0}, VEL[2] = {0.3, 0.9};

static void particle(ch_quasi_particle *p, ch_qp_form form, double *x, double *y)
{
    assert_int_equal(ch_quasi_particle_init(p, M, EPS, KS, KQ, form, NULL), CH_OK);
    assert_int_equal(ch_quasi_particle_state(p, POS, VEL[0], VEL[1], x, y), CH_OK);
}

static void check_passes(void **state)
{
    (void)state;
    ch_quasi_particle p;
    double x[2], y[2];
    particle(&p, CH_QP_FORM_317, x, y);
    ch_check_report rep;
    ch_error err = {0, "", ""};
    assert_int_equal(ch_system_check(&p.system, 0.0, x, y, &rep, &err), CH_OK);
    /* central differences at 1e-5: ~1e-10 + eps/1e-5 */
    CH_ASSERT_SMALL(rep.eta, 1e-8);
    CH_ASSERT_SMALL(rep.XH, 1e-8);
    CH_ASSERT_SMALL(rep.constrained_momenta, 1e-8); /* y = dL* /d eta */
    CH_ASSERT_SMALL(rep.quasi_inverse, 1e-8);       /* f(F(eta)) = eta, (df/dq') F = I */
    assert_true(rep.commutator == -1.0); /* eta-dependent operators: W, not c, is given */
}

/* (3.17) and (3.18) at the start and 50 random states: the same terms summed in another order,
 * a few ulps of the derivatives' scale. */
static void forms_agree(void **state)
{
    (void)state;
    ch_quasi_particle a, b;
    double x[2], y[2];
    particle(&a, CH_QP_FORM_317, x, y);
    particle(&b, CH_QP_FORM_318, x, y);
    ch_test_seed(31);
    for (int trial = 0; trial <= 50; trial++) {
        double xs[2] = {x[0], x[1]}, ys[2] = {y[0], y[1]};
        if (trial) {
            xs[0] = ch_test_uniform(-2, 2), xs[1] = ch_test_uniform(-2, 2);
            ys[0] = ch_test_uniform(-1.5, 1.5), ys[1] = ch_test_uniform(-2, 2);
        }
        double dxa[2], dya[2], dxb[2], dyb[2];
        assert_int_equal(ch_system_rhs(&a.system, 0.0, xs, ys, dxa, dya), CH_OK);
        assert_int_equal(ch_system_rhs(&b.system, 0.0, xs, ys, dxb, dyb), CH_OK);
        const double scale = 1.0 + fabs(dya[0]) + fabs(dya[1]);
        assert_true(dxa[0] == dxb[0] && dxa[1] == dxb[1]);
        CH_ASSERT_SMALL(ch_test_max_diff(2, dya, dyb), 8 * DBL_EPSILON * scale);
    }
}

/* Newton in Cartesian coordinates as an ordinary holonomic system: x' = p/m, p' = -grad V. */
static int cart_ops(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx, (void)t, (void)x, (void)F0;
    F[0] = 1, F[1] = 0, F[2] = 0, F[3] = 1;
    return 0;
}

static int cart_ham(void *ctx, double t, const double *x, const double *y, double *H,
                    double *eta, double *XH)
{
    (void)ctx, (void)t;
    const double r2 = x[0] * x[0] + x[1] * x[1], f = KS + KQ * r2;
    eta[0] = y[0] / M, eta[1] = y[1] / M;
    *H = 0.5 * (y[0] * eta[0] + y[1] * eta[1]) + 0.5 * KS * r2 + 0.25 * KQ * r2 * r2;
    XH[0] = f * x[0], XH[1] = f * x[1];
    return 0;
}

static const double zero_c[8] = {0};

static void matches_newton(void **state)
{
    (void)state;
    ch_quasi_particle p;
    double x[2], y[2], t = 0.0;
    particle(&p, CH_QP_FORM_317, x, y);
    ch_system cart = {.name = "Newton in Cartesian coordinates", .n = 2, .k = 2,
                      .operators = cart_ops, .structure_constants = zero_c,
                      .hamiltonian = cart_ham};
    double xc[2] = {POS[0], POS[1]}, yc[2] = {M * VEL[0], M * VEL[1]}, tc = 0.0;
    ch_stepper *s1, *s2;
    assert_int_equal(ch_stepper_create_by_name("rk8", &p.system, &s1, NULL), CH_OK);
    assert_int_equal(ch_stepper_create_by_name("rk8", &cart, &s2, NULL), CH_OK);
    double e0[1], e1[1];
    ch_system_invariants(&p.system, 0, x, y, e0);
    assert_int_equal(ch_integrate(s1, &t, 10.0, 1e-3, x, y, NULL), CH_OK);
    assert_int_equal(ch_integrate(s2, &tc, 10.0, 1e-3, xc, yc, NULL), CH_OK);
    double vx, vy;
    ch_quasi_particle_velocity(&p, y, &vx, &vy);
    /* rk8 at h = 1e-3 on both: truncation ~ 1e-24 per step, round-off of 1e4 steps ~ 1e-12 */
    CH_ASSERT_NEAR(x[0], xc[0], 1e-10);
    CH_ASSERT_NEAR(x[1], xc[1], 1e-10);
    CH_ASSERT_NEAR(vx, yc[0] / M, 1e-10);
    CH_ASSERT_NEAR(vy, yc[1] / M, 1e-10);
    ch_system_invariants(&p.system, 10, x, y, e1);
    CH_ASSERT_NEAR(e1[0], e0[0], 1e-10); /* the energy, from the Cartesian velocity */
    ch_stepper_destroy(s1);
    ch_stepper_destroy(s2);
}

/* The Legendre map is singular at 1 - 2 eps x' = 0: refused, never a NaN. */
static void singular_legendre(void **state)
{
    (void)state;
    ch_quasi_particle p;
    double x[2], y[2], dx[2], dy[2];
    particle(&p, CH_QP_FORM_317, x, y);
    assert_int_equal(ch_quasi_particle_state(&p, POS, 1.0 / (2 * EPS), 0.0, x, y), CH_EINVAL);
    y[0] = M / (2 * EPS), y[1] = 0.3;
    assert_int_equal(ch_system_rhs(&p.system, 0.0, x, y, dx, dy), CH_ECALLBACK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(check_passes),
        cmocka_unit_test(forms_agree),
        cmocka_unit_test(matches_newton),
        cmocka_unit_test(singular_legendre),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
