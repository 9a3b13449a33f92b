/* The Suslov problem (include/chetayev/suslov.h): the self-check over the full so(3) basis and
 * the metric's constrained momentum; rk8 at h = 1e-3 over T = 10 against the closed form of
 * (omega_1, omega_2) for I_11 = I_22, I_12 = 0 within 1e-9; energy kept; omega_3 = 0 and
 * |lambda| = 1 along the run; a general tensor against the Euler-Poincare-Suslov equations
 * I omega' = (I omega) x omega + mu e3 written out with the multiplier eliminated. */
#include <math.h>
#include <string.h>

#include "testutil.h"

static const double Q0[4] = {0.8, 0.2, -0.4, 0.4};

static void closed_form(void **state)
{
    (void)state;
    const double I[9] = {2.0, 0.0, 0.3, 0.0, 2.0, -0.5, 0.3, -0.5, 1.2};
    ch_suslov s;
    assert_int_equal(ch_suslov_init(&s, I, NULL), CH_OK);
    const double starts[][2] = {{0.3, -0.9}, {-0.9, 0.3}}; /* either branch of cos psi */
    for (int c = 0; c < 2; c++) {
        double x[4], y[2], t = 0.0, w1, w2, e1, e2, inv0[3], inv[3];
        ch_suslov_state(&s, Q0, starts[c][0], starts[c][1], x, y);
        ch_check_report rep;
        ch_error err = {0, "", ""};
        assert_int_equal(ch_system_check(&s.system, 0.0, x, y, &rep, &err), CH_OK);
        CH_ASSERT_SMALL(rep.commutator, 1e-8);          /* central differences, 1e-5 */
        CH_ASSERT_SMALL(rep.constrained_momenta, 1e-8); /* y3 = I_31 w1 + I_32 w2 */
        ch_system_invariants(&s.system, 0, x, y, inv0);
        ch_stepper *st;
        assert_int_equal(ch_stepper_create_by_name("rk8", &s.system, &st, NULL), CH_OK);
        assert_int_equal(ch_integrate(st, &t, 10.0, 1e-3, x, y, NULL), CH_OK);
        ch_stepper_destroy(st);
        ch_suslov_omega(&s, y, &w1, &w2);
        assert_int_equal(ch_suslov_exact(&s, starts[c][0], starts[c][1], 10.0, &e1, &e2), CH_OK);
        /* rk8 at h = 1e-3: round-off of 1e4 steps ~ 1e-12; the bound */
        CH_ASSERT_NEAR(w1, e1, 1e-9);
        CH_ASSERT_NEAR(w2, e2, 1e-9);
        ch_system_invariants(&s.system, 10, x, y, inv);
        CH_ASSERT_NEAR(inv[CH_SUSLOV_ENERGY], inv0[CH_SUSLOV_ENERGY], 1e-12);
        CH_ASSERT_SMALL(inv[CH_SUSLOV_OMEGA3], 1e-14); /* a few ulps of |omega| */
        CH_ASSERT_SMALL(inv[CH_SUSLOV_NORM], 1e-12);   /* rk8's drift off |lambda| = 1 */
        /* the motion went somewhere: the rates turned towards the stable direction */
        assert_true(hypot(w1 - starts[c][0], w2 - starts[c][1]) > 0.1);
    }
}

/* Euler-Poincare-Suslov in omega: A w1' + I12 w2' = -(I omega)_3 w2, I12 w1' + B w2' =
 * (I omega)_3 w1 (the e3 row carries the multiplier). */
static void general_tensor(void **state)
{
    (void)state;
    const double I[9] = {2.0, 0.2, 0.3, 0.2, 1.5, -0.5, 0.3, -0.5, 1.2};
    ch_suslov s;
    assert_int_equal(ch_suslov_init(&s, I, NULL), CH_OK);
    ch_test_seed(5);
    for (int trial = 0; trial < 20; trial++) {
        double x[4] = {Q0[0], Q0[1], Q0[2], Q0[3]}, y[2], dx[4], dy[2];
        const double w1 = ch_test_uniform(-1, 1), w2 = ch_test_uniform(-1, 1);
        ch_suslov_state(&s, Q0, w1, w2, x, y);
        assert_int_equal(ch_system_rhs(&s.system, 0.0, x, y, dx, dy), CH_OK);
        const double y3 = I[6] * w1 + I[7] * w2;
        CH_ASSERT_NEAR(dy[0], -y3 * w2, 1e-15);
        CH_ASSERT_NEAR(dy[1], y3 * w1, 1e-15);
    }
    ch_stepper *st = NULL;
    ch_error err = {0, "", ""};
    assert_int_equal(ch_stepper_create_by_name("rkmk4", &s.system, &st, &err), CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "non-holonomic"));
    const double bad[9] = {1, 0, 0, 0, -1, 0, 0, 0, 1};
    assert_int_equal(ch_suslov_init(&s, bad, &err), CH_EINVAL);
    assert_non_null(strstr(err.message, "positive definite"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(closed_form),
        cmocka_unit_test(general_tensor),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
