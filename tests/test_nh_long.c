/* Long runs on the non-holonomic models (label `long`, a few seconds): 1e6 steps of h = 0.01 on
 * the sleigh and the rolling disk. Gauss4 keeps the energy (quadratic in (x, y)) to round-off
 * and the constraints hold by construction of the reduced velocity; rk4's energy drift is
 * printed beside it for the record. */
#include <float.h>
#include <math.h>

#include "testutil.h"

static void drift(const ch_system *s, const char *method, double *x, double *y, int n_inv,
                  double *energy, double *constraint)
{
    double e0[4], e[4], t = 0.0;
    ch_system_invariants(s, 0.0, x, y, e0);
    ch_stepper *st;
    assert_int_equal(ch_stepper_create_by_name(method, s, &st, NULL), CH_OK);
    *energy = *constraint = 0.0;
    for (long i = 0; i < 1000000; i++) {
        assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
        if (i % 1000 == 999) {
            ch_system_invariants(s, t, x, y, e);
            *energy = fmax(*energy, fabs(e[0] - e0[0]));
            for (int j = 1; j < n_inv; j++)
                *constraint = fmax(*constraint, fabs(e[j]));
        }
    }
    ch_stepper_destroy(st);
}

static void sleigh_and_disk_1e6_steps(void **state)
{
    (void)state;
    ch_sleigh sl;
    ch_disk d;
    double x[4], y[2], eg, cg, er, cr;
    const double pos[4] = {0.1, -0.2, 0.3, 0.0};
    assert_int_equal(ch_sleigh_init(&sl, 2.0, 0.5, 0.4, NULL), CH_OK);
    ch_sleigh_state(&sl, pos, 0.3, 1.5, x, y);
    drift(&sl.system, "gauss4", x, y, 2, &eg, &cg);
    ch_sleigh_state(&sl, pos, 0.3, 1.5, x, y);
    drift(&sl.system, "rk4", x, y, 2, &er, &cr);
    print_message("sleigh, 1e6 steps of 0.01: energy drift gauss4 %.2e rk4 %.2e; side speed "
                  "%.1e %.1e\n", eg, er, cg, cr);
    /* E = 1.0125: round-off ~ eps E per step at worst, 1e6 steps */
    CH_ASSERT_LE(eg, 1e6 * DBL_EPSILON * 1.0125);
    CH_ASSERT_LE(cg, 4 * DBL_EPSILON * 1.1); /* v sin(th)cos(th) - ...: a few ulps of |v| */

    assert_int_equal(ch_disk_init(&d, 1.5, 0.7, 0.3675, 0.18375, NULL), CH_OK);
    ch_disk_state(&d, pos, 2.0, 0.8, x, y);
    drift(&d.system, "gauss4", x, y, 3, &eg, &cg);
    ch_disk_state(&d, pos, 2.0, 0.8, x, y);
    drift(&d.system, "rk4", x, y, 3, &er, &cr);
    print_message("disk, 1e6 steps of 0.01: energy drift gauss4 %.2e rk4 %.2e; slip %.1e %.1e\n",
                  eg, er, cg, cr);
    const double E = 0.5 * (0.3675 + 1.5 * 0.49) * 4.0 + 0.5 * 0.18375 * 0.64;
    CH_ASSERT_LE(eg, 1e6 * DBL_EPSILON * E);
    CH_ASSERT_LE(cg, 4 * DBL_EPSILON * 1.4); /* R theta' = 1.4: a few ulps */
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(sleigh_and_disk_1e6_steps)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
