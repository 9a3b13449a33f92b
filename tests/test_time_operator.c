/* The time operator X_0 and c_0s^m (seed 2.1, 2.6): a particle in a plane frame turning at the
 * rate W, in frame coordinates x with the absolute velocity in frame axes as quasi-velocities.
 * Then x' = -W J x + eta, so X_0 = d/dt + F_i0 d/dx_i with F_0 = -W J x, X_s = d/dx_s, and
 * [X_0, X_s] = c_0s^m X_m with c_0s^m = W J_ms (J the rotation by +90 degrees). With the
 * isotropic potential U = k |x|^2 / 2 the absolute motion is harmonic, in closed form. */
#include <math.h>
#include <string.h>

#include "testutil.h"

static const double W = 0.7, K = 2.0;

static int ops(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx;
    (void)t;
    F[0] = 1, F[1] = 0, F[2] = 0, F[3] = 1;
    if (F0) {
        F0[0] = W * x[1]; /* -W J x with J x = (-x2, x1) */
        F0[1] = -W * x[0];
    }
    return 0;
}

static int ham(void *ctx, double t, const double *x, const double *y, double *H, double *eta,
               double *XH)
{
    (void)ctx;
    (void)t;
    *H = 0.5 * (y[0] * y[0] + y[1] * y[1]) + 0.5 * K * (x[0] * x[0] + x[1] * x[1]);
    eta[0] = y[0], eta[1] = y[1];
    XH[0] = K * x[0], XH[1] = K * x[1];
    return 0;
}

static const double zero_c[8] = {0};
/* c0[s*2 + m] = c_0s^m = W J_ms: J_10 = 1 gives c_00^1 = W, J_01 = -1 gives c_01^0 = -W */
static const double c0_table[4] = {0, W, -W, 0};

static ch_system rotating_particle(const double *c0)
{
    ch_system s = {0};
    s.name = "particle in a rotating plane frame";
    s.n = 2, s.k = 2;
    s.operators = ops;
    s.time_operator = 1;
    s.structure_constants = zero_c;
    s.structure_constants_0 = c0;
    s.hamiltonian = ham;
    return s;
}

static void check_confirms_c0(void **state)
{
    (void)state;
    ch_system s = rotating_particle(c0_table);
    double x[2] = {0.3, -0.8}, y[2] = {0.5, 0.1};
    ch_check_report rep;
    assert_int_equal(ch_system_check(&s, 0.4, x, y, &rep, NULL), CH_OK);
    /* F_0 linear in x: central differences exact up to round-off eps / e ~ 2e-11 */
    CH_ASSERT_LE(rep.commutator_0, 1e-9);
    /* the wrong sign is caught: the mismatch is 2 W |F| = 1.4 */
    const double wrong[4] = {0, -W, W, 0};
    s = rotating_particle(wrong);
    ch_error err;
    assert_int_equal(ch_system_check(&s, 0.4, x, y, &rep, &err), CH_ECHECK);
    assert_true(rep.commutator_0 > 1.0);
    assert_non_null(strstr(err.message, "[X_0, X_s]"));
}

static void motion_matches_closed_form(void **state)
{
    (void)state;
    ch_system s = rotating_particle(c0_table);
    const double r0[2] = {1.0, 0.2}, v0[2] = {-0.3, 0.9}, T = 10.0;
    double x[2] = {r0[0], r0[1]}, y[2] = {v0[0], v0[1]};
    ch_stepper *st = NULL;
    assert_int_equal(ch_stepper_create_by_name("rk4", &s, &st, NULL), CH_OK);
    double t = 0.0;
    assert_int_equal(ch_integrate(st, &t, T, 1e-3, x, y, NULL), CH_OK);
    const double w = sqrt(K);
    double r[2], v[2];
    for (int i = 0; i < 2; i++) {
        r[i] = r0[i] * cos(w * T) + v0[i] / w * sin(w * T);
        v[i] = -r0[i] * w * sin(w * T) + v0[i] * cos(w * T);
    }
    /* frame coordinates: rotate the absolute vectors back by -W T */
    double c = cos(W * T), sn = sin(W * T);
    double xe[2] = {c * r[0] + sn * r[1], -sn * r[0] + c * r[1]};
    double ye[2] = {c * v[0] + sn * v[1], -sn * v[0] + c * v[1]};
    /* RK4 at h = 1e-3 over T = 10 with frequencies ~2: error ~ T h^4 w^5 ~ 1e-10 at most */
    CH_ASSERT_NEAR(x[0], xe[0], 1e-9);
    CH_ASSERT_NEAR(x[1], xe[1], 1e-9);
    CH_ASSERT_NEAR(y[0], ye[0], 1e-9);
    CH_ASSERT_NEAR(y[1], ye[1], 1e-9);
    ch_stepper_destroy(st);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(check_confirms_c0),
        cmocka_unit_test(motion_matches_closed_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
