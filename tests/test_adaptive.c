/* ch_integrate_adaptive with dop853: the error it delivers scales with the tolerance, the
 * work grows like tol^(-1/8), rejections are counted and leave no trace, it lands on t1 in
 * either direction, and it refuses bad options and methods without an embedded pair. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

/* The default heavy top at T = 10 by gauss16 at h = 10/1024 (error ~1e-16). */
static void reference(const ch_rigid_body *rb, const double *x0, const double *y0, double T,
                      double *xr, double *yr)
{
    memcpy(xr, x0, 4 * sizeof(double));
    memcpy(yr, y0, 3 * sizeof(double));
    ch_stepper *ref = ch_test_stepper("gauss16", &rb->system);
    ch_test_run_steps(ref, T, 1024, xr, yr);
    ch_stepper_destroy(ref);
}

static double state_diff(const double *x, const double *y, const double *xr, const double *yr)
{
    return fmax(ch_test_max_diff(4, x, xr), ch_test_max_diff(3, y, yr));
}

/* tol = atol = rtol = 1e-6 .. 1e-13: the global error at T = 10 stays within 30 tol (the
 * controller keeps each local error ~tol per unit step and the heavy top's flow amplifies
 * them mildly over T = 10: measured ratios error / tol 4.0 .. 10.5) and above tol / 100 (a
 * controller far more accurate than asked wastes work). The accepted steps grow
 * like tol^(-1/p) for an order-p pair: the fit of log(steps) against log(1/tol) is 1/8 = 0.125
 * for the eighth-order method, bounds [0.09, 0.16] (an order-5 estimate driving the step would
 * give 0.2, an order-3 one 0.33; measured 0.118). */
static void test_tolerance_proportionality(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3], xr[4], yr[3];
    ch_test_heavy_top(rb, x0, y0);
    const double T = 10.0;
    reference(rb, x0, y0, T, xr, yr);
    ch_stepper *st = ch_test_stepper("dop853", &rb->system);
    enum { NT = 8 };
    double lt[NT], ls[NT];
    for (int j = 0; j < NT; j++) {
        const double tol = pow(10.0, -6 - j);
        double x[4], y[3], t = 0.0;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        ch_stepper_reset(st);
        ch_adaptive_options o = {tol, tol, 0.0, 0.0, 0};
        ch_adaptive_stats s;
        assert_int_equal(ch_integrate_adaptive(st, &t, T, x, y, &o, &s), CH_OK);
        assert_true(t == T);
        const double err = state_diff(x, y, xr, yr);
        print_message("tol %.0e: error %.2e (%.2f tol), %ld accepted, %ld rejected\n", tol, err,
                      err / tol, s.accepted, s.rejected);
        CH_ASSERT_LE(err, 30.0 * tol);
        CH_ASSERT_LE(tol / 100.0, err);
        assert_int_equal((long)ch_stepper_counters(st)->steps, s.accepted);
        assert_int_equal((long)ch_stepper_counters(st)->failed_steps, s.rejected);
        lt[j] = -log10(tol);
        ls[j] = log10((double)s.accepted);
    }
    double slope;
    ch_test_linear_fit(NT, lt, ls, &slope, NULL);
    print_message("steps ~ tol^(-%.3f)\n", slope);
    CH_ASSERT_LE(0.09, slope);
    CH_ASSERT_LE(slope, 0.16);
    ch_stepper_destroy(st);
    free(rb);
}

/* A first step of 5 (half the orbit's time scale x 10) is rejected until it fits; the result
 * is as accurate as with the automatic start (within the same 30 tol), the rejections are
 * counted. Then back from T to 0: the start is recovered to the tolerance's size. */
static void test_rejections_and_reversal(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3], xr[4], yr[3];
    ch_test_heavy_top(rb, x0, y0);
    const double T = 10.0, tol = 1e-10;
    reference(rb, x0, y0, T, xr, yr);
    ch_stepper *st = ch_test_stepper("dop853", &rb->system);
    double x[4], y[3], t = 0.0;
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    ch_adaptive_options o = {tol, tol, 5.0, 0.0, 0};
    ch_adaptive_stats s;
    assert_int_equal(ch_integrate_adaptive(st, &t, T, x, y, &o, &s), CH_OK);
    print_message("h0 = 5: %ld accepted, %ld rejected, error %.2e\n", s.accepted, s.rejected,
                  state_diff(x, y, xr, yr));
    assert_true(s.rejected >= 1);
    CH_ASSERT_LE(state_diff(x, y, xr, yr), 30.0 * tol);
    o.h0 = 0.0;
    assert_int_equal(ch_integrate_adaptive(st, &t, 0.0, x, y, &o, &s), CH_OK);
    assert_true(t == 0.0);
    /* the way back doubles the forward error at most: 2 x 30 tol */
    print_message("back to 0: %.2e\n", state_diff(x, y, x0, y0));
    CH_ASSERT_LE(state_diff(x, y, x0, y0), 60.0 * tol);
    ch_stepper_destroy(st);
    free(rb);
}

/* Bad options, a method without an embedded pair and a spent step budget: distinct statuses,
 * messages naming the field, and (t, x, y) as they were (or, for the budget, the last
 * accepted state at a time before t1). */
static void test_refusals(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3];
    ch_test_heavy_top(rb, x0, y0);
    ch_stepper *st = ch_test_stepper("dop853", &rb->system);
    double x[4], y[3], t = 0.0;
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    const ch_adaptive_options bad[] = {
        {0.0, 0.0, 0.0, 0.0, 0}, {-1e-9, 1e-9, 0.0, 0.0, 0}, {NAN, 1e-9, 0.0, 0.0, 0},
        {1e-9, 1e-9, -1.0, 0.0, 0}, {1e-9, 1e-9, 0.0, INFINITY, 0}, {1e-9, 1e-9, 0.0, 0.0, -1}};
    const ch_status expect[] = {CH_EINVAL, CH_EINVAL, CH_EINVAL, CH_ESTEP, CH_ESTEP, CH_EINVAL};
    const char *field[] = {"atol", "atol", "atol", "h0", "hmax", "max_steps"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(ch_integrate_adaptive(st, &t, 1.0, x, y, &bad[i], NULL), expect[i]);
        assert_non_null(strstr(ch_stepper_message(st), field[i]));
        assert_true(t == 0.0);
        assert_memory_equal(x, x0, sizeof x);
        assert_memory_equal(y, y0, sizeof y);
    }
    const ch_adaptive_options ok = {1e-9, 1e-9, 0.0, 0.0, 0};
    assert_int_equal(ch_integrate_adaptive(st, &t, 1.0, x, y, NULL, NULL), CH_ENULL);
    ch_stepper *rk4 = ch_test_stepper("rk4", &rb->system);
    assert_int_equal(ch_integrate_adaptive(rk4, &t, 1.0, x, y, &ok, NULL), CH_EUNSUPPORTED);
    assert_non_null(strstr(ch_stepper_message(rk4), "embedded"));
    ch_stepper_destroy(rk4);
    /* 5 steps cannot reach T = 10 at 1e-9: stops at the fifth accepted state */
    const ch_adaptive_options few = {1e-9, 1e-9, 0.0, 0.0, 5};
    ch_adaptive_stats s;
    assert_int_equal(ch_integrate_adaptive(st, &t, 10.0, x, y, &few, &s), CH_ESTEP);
    assert_non_null(strstr(ch_stepper_message(st), "budget"));
    assert_int_equal(s.accepted + s.rejected, 5);
    assert_true(t > 0.0 && t < 10.0);
    ch_stepper_destroy(st);
    free(rb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tolerance_proportionality),
        cmocka_unit_test(test_rejections_and_reversal),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
