/* The order check can fail (docs/design.md sec. 6.4): the same step-halving fit and the same
 * CH_ASSERT_ORDER window as test_rk's rk4_order_four, applied to a method one order lower than
 * it claims: the rk4 descriptor (order 4, the same driver and generic stages) carrying Heun's
 * third-order tableau. The control (the real rk4) must pass and the impostor must fail with the
 * order message; tests/labels.cmake requires exactly that output (PASS_REGULAR_EXPRESSION), so
 * a crash or a setup error does not count as the expected failure. */
#include <math.h>

#include "testutil.h"

#include "registry.h"
#include "tableaux.h"

static void run(const ch_method *m, double T, double h, double x[4], double y[3])
{
    ch_rigid_body rb;
    ch_test_heavy_top(&rb, x, y);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create(m, &rb.system, &s, NULL), CH_OK);
    double t = 0.0;
    assert_int_equal(ch_integrate(s, &t, T, h, x, y, NULL), CH_OK);
    ch_stepper_destroy(s);
}

/* test_rk's fit: T = 2, h = 0.2 / 2^i (i < 5), reference rk4 at h = 1/4096, floor 1e-12. */
static double observed_order(const ch_method *m)
{
    double xr[4], yr[3], h[5], err[5];
    run(&ch_method_rk4, 2.0, 1.0 / 4096.0, xr, yr);
    for (int i = 0; i < 5; i++) {
        double x[4], y[3];
        h[i] = 0.2 / (1 << i);
        run(m, 2.0, h[i], x, y);
        double ex = ch_test_max_diff(4, x, xr), ey = ch_test_max_diff(3, y, yr);
        err[i] = ex > ey ? ex : ey;
    }
    return ch_test_order_slope(5, h, err, 1e-12);
}

static void control_rk4_passes(void **state)
{
    (void)state;
    CH_ASSERT_ORDER(observed_order(&ch_method_rk4), ch_method_rk4.order);
}

static void third_order_tableau_claimed_fourth(void **state)
{
    (void)state;
    ch_method impostor = ch_method_rk4;
    impostor.name = "rk4-with-heun3";
    impostor.data = &ch_tableau_heun3;
    assert_int_equal(impostor.order, 4);
    CH_ASSERT_ORDER(observed_order(&impostor), impostor.order);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(control_rk4_passes),
                                       cmocka_unit_test(third_order_tableau_claimed_fourth)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
