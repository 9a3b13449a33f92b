/* Explicit Runge-Kutta methods: observed orders, invariant drift bounded by the local error,
 * the projection variant, and the driver's step bookkeeping. */
#include <math.h>
#include <string.h>

#include "testutil.h"

/* Integrates the default heavy top to time T with method `name` and step h. */
static void run(const char *name, double T, double h, double x[4], double y[3])
{
    ch_rigid_body rb;
    ch_test_heavy_top(&rb, x, y);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create_by_name(name, &rb.system, &s, NULL), CH_OK);
    double t = 0.0;
    assert_int_equal(ch_integrate(s, &t, T, h, x, y, NULL), CH_OK);
    assert_true(t == T);
    ch_stepper_destroy(s);
}

static double state_error(const double x[4], const double y[3], const double xr[4],
                          const double yr[3])
{
    double e = ch_test_max_diff(4, x, xr), ey = ch_test_max_diff(3, y, yr);
    return e > ey ? e : ey;
}

static double observed_order_floor(const char *name, double h0, int levels, double floor)
{
    double xr[4], yr[3], h[8], err[8];
    /* rk4 at h = 1/4096 is accurate to ~(2.4e-4)^4 ~ 4e-15 over T = 2 */
    run("rk4", 2.0, 1.0 / 4096.0, xr, yr);
    for (int i = 0; i < levels; i++) {
        double x[4], y[3];
        h[i] = h0 / (1 << i);
        run(name, 2.0, h[i], x, y);
        err[i] = state_error(x, y, xr, yr);
    }
    return ch_test_order_slope(levels, h, err, floor);
}

/* Points below 1e-12 are at the reference's accuracy and dropped. */
static double observed_order(const char *name, double h0, int levels)
{
    return observed_order_floor(name, h0, levels, 1e-12);
}

static void rk4_order_four(void **state)
{
    (void)state;
    double p = observed_order("rk4", 0.2, 5);
    CH_ASSERT_ORDER(p, 4.0); /* docs/design.md sec. 6.2 */
}

static void rk4_normalize_order_four(void **state)
{
    (void)state;
    double p = observed_order("rk4-normalize", 0.2, 5);
    CH_ASSERT_ORDER(p, 4.0);
}

static void rk8_order_eight(void **state)
{
    (void)state;
    /* From h = 0.25 (at 0.5 the error still falls by only 2^7.3 per halving): 7e-8, 3e-10,
     * 1e-12, then 2e-14, dropped by a floor of 10x the reference's accuracy (rk4 at h = 1/4096
     * and rk8 at h = 1/256 agree to 5e-15 at T = 2). */
    double p = observed_order_floor("rk8", 0.25, 4, 5e-14);
    print_message("rk8 fitted slope %.2f\n", p);
    CH_ASSERT_ORDER(p, 8.0); /* docs/design.md sec. 6.2 */
}

static void euler_order_one(void **state)
{
    (void)state;
    double p = observed_order("euler", 0.01, 5);
    CH_ASSERT_ORDER(p, 1.0);
}

/* Drift of energy, area and |lambda|^2 over 1e5 steps at h = 0.01, reported against N times
 * the largest local defect sampled along the orbit (that bound is the triangle inequality and
 * cannot fail, so it is not asserted; the h^4 scaling of the drift is, below). Asserted: the
 * drift off |lambda| = 1 is visible, as RK4 promises no conservation (the comparison with
 * rk4-normalize is the point). */
static void rk4_invariant_drift_is_visible(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3], inv0[8], inv[8], maxd[3] = {0, 0, 0};
    ch_test_heavy_top(&rb, x, y);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create_by_name("rk4", &rb.system, &s, NULL), CH_OK);
    const long N = 100000;
    const double h = 0.01;
    const int idx[3] = {CH_RB_ENERGY, CH_RB_AREA, CH_RB_NORM};
    ch_system_invariants(&rb.system, 0, x, y, inv0);
    double t = 0.0;
    for (long i = 0; i < N; i++) {
        double before[8], after[8];
        if (i % 100 == 0)
            ch_system_invariants(&rb.system, t, x, y, before);
        assert_int_equal(ch_step(s, &t, h, x, y), CH_OK);
        if (i % 100 == 0) {
            ch_system_invariants(&rb.system, t, x, y, after);
            for (int j = 0; j < 3; j++) {
                double d = fabs(after[idx[j]] - before[idx[j]]);
                if (d > maxd[j])
                    maxd[j] = d;
            }
        }
    }
    ch_system_invariants(&rb.system, t, x, y, inv);
    for (int j = 0; j < 3; j++) {
        double drift = fabs(inv[idx[j]] - inv0[idx[j]]);
        /* reported only: drift <= N max defect is the triangle inequality, it cannot fail */
        print_message("rk4 %s drift over %ld steps: %.3e (N x largest defect %.3e)\n",
                      rb.system.invariant_names[idx[j]], N, drift, N * maxd[j]);
    }
    /* RK4 does not keep |lambda| = 1: its drift is far above round-off (sqrt(N) eps ~ 7e-14) */
    CH_ASSERT_LE(1e-11, fabs(inv[CH_RB_NORM]));
    ch_stepper_destroy(s);
}

/* The energy drift of RK4 comes from its O(h^5) local error, so over a fixed T = 1000 it is
 * O(h^4) at most: the fitted slope of log drift against log h is >= 4 - 0.3. */
static void rk4_energy_drift_scales_as_h4(void **state)
{
    (void)state;
    double drift[3], h[3];
    for (int j = 0; j < 3; j++) {
        ch_rigid_body rb;
        double x[4], y[3], a[8], b[8];
        ch_test_heavy_top(&rb, x, y);
        ch_system_invariants(&rb.system, 0, x, y, a);
        h[j] = 0.04 / (1 << j);
        run("rk4", 1000.0, h[j], x, y);
        ch_system_invariants(&rb.system, 1000.0, x, y, b);
        drift[j] = fabs(b[CH_RB_ENERGY] - a[CH_RB_ENERGY]);
        print_message("rk4 energy drift at T = 1000, h = %g: %.3e\n", h[j], drift[j]);
    }
    /* drifts below 1e-13 would be round-off (sqrt(N) eps |H|); none are here */
    double p = ch_test_order_slope(3, h, drift, 1e-13);
    print_message("fitted slope %.2f\n", p);
    /* a bound (drift <= C h^4), not an order claim: the slope may exceed 4 (measured 5.04, the
     * h^4 term of this drift nearly cancels here), so only its lower end is asserted */
    CH_ASSERT_LE(4.0 - 0.3, p);
}

static void rk4_normalize_keeps_norm_at_round_off(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3], worst = 0.0;
    ch_test_heavy_top(&rb, x, y);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create_by_name("rk4-normalize", &rb.system, &s, NULL), CH_OK);
    double t = 0.0;
    for (long i = 0; i < 100000; i++) {
        assert_int_equal(ch_step(s, &t, 0.01, x, y), CH_OK);
        double e = fabs(ch_quat_norm2(x) - 1.0);
        if (e > worst)
            worst = e;
    }
    /* one division by a correctly rounded norm: |lambda|^2 - 1 within ~4 ulps of 1 */
    CH_ASSERT_LE(worst, 4.0 * 2.220446049250313e-16);
    ch_stepper_destroy(s);
}

/* RK4 on the free asymmetric body I = (2, 1, 2/3), y0 = (cos 1.1, 0, sin 1.1) against the
 * closed-form Euler-top momenta (Jacobi functions, src/models/rigid_body/euler_top.c): at h = 1e-3 the global
 * error is C T h^4 with C T ~ 1e-2 here, far inside 1e-10. */
static void rk4_matches_closed_form_euler_top(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3], y0[3], ye[3];
    ch_test_free_body(&rb, x, y);
    memcpy(y0, y, sizeof y0);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create_by_name("rk4", &rb.system, &s, NULL), CH_OK);
    double t = 0.0;
    assert_int_equal(ch_integrate(s, &t, 10.0, 1e-3, x, y, NULL), CH_OK);
    assert_int_equal(ch_euler_top_momenta(rb.params.inertia, y0, 10.0, ye), CH_OK);
    double err = ch_test_max_diff(3, y, ye);
    print_message("rk4 h = 1e-3 vs closed-form momenta at t = 10: %.3e\n", err);
    CH_ASSERT_LE(err, 1e-10);
    /* and the error is really RK4's: at h = 1e-2 it is ~1e4 times larger, above 1e-10 */
    double x2[4], y2[3];
    ch_test_free_body(&rb, x2, y2);
    t = 0.0;
    ch_stepper_reset(s);
    assert_int_equal(ch_integrate(s, &t, 10.0, 1e-2, x2, y2, NULL), CH_OK);
    CH_ASSERT_LE(1e3 * err, ch_test_max_diff(3, y2, ye));
    ch_stepper_destroy(s);
}

typedef struct obs_log {
    int calls;
    double times[64];
} obs_log;

static int log_times(void *ctx, double t, const double *x, const double *y)
{
    (void)x;
    (void)y;
    obs_log *o = ctx;
    if (o->calls < 64)
        o->times[o->calls] = t;
    o->calls++;
    return 0;
}

static void driver_rows_and_trimmed_last_step(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create_by_name("rk4", &rb.system, &s, NULL), CH_OK);
    obs_log o = {0, {0}};
    ch_observer obs = {log_times, &o, 4};
    double t = 0.0;
    /* 1.05 / 0.1: ten full steps and a trimmed one of 0.05 */
    assert_int_equal(ch_integrate(s, &t, 1.05, 0.1, x, y, &obs), CH_OK);
    assert_int_equal(ch_stepper_counters(s)->steps, 11);
    assert_true(t == 1.05);
    /* rows at t0, after steps 4 and 8, and at the final time */
    assert_int_equal(o.calls, 4);
    assert_true(o.times[0] == 0.0);
    CH_ASSERT_NEAR(o.times[1], 0.4, 1e-15);
    CH_ASSERT_NEAR(o.times[2], 0.8, 1e-15);
    assert_true(o.times[3] == 1.05);
    /* T = N h lands in exactly N steps despite rounding of T / h */
    ch_stepper_reset(s);
    t = 0.0;
    assert_int_equal(ch_integrate(s, &t, 0.3, 0.1, x, y, NULL), CH_OK);
    assert_int_equal(ch_stepper_counters(s)->steps, 3);
    /* backward integration with the same positive h */
    ch_stepper_reset(s);
    assert_int_equal(ch_integrate(s, &t, 0.0, 0.1, x, y, NULL), CH_OK);
    assert_int_equal(ch_stepper_counters(s)->steps, 3);
    assert_true(t == 0.0);
    ch_stepper_destroy(s);
}

static void counters_count_evaluations(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create_by_name("rk4", &rb.system, &s, NULL), CH_OK);
    double t = 0;
    for (int i = 0; i < 10; i++)
        ch_step(s, &t, 0.01, x, y);
    assert_int_equal(ch_stepper_counters(s)->steps, 10);
    assert_int_equal(ch_stepper_counters(s)->hamiltonian_evals, 40); /* 4 stages per step */
    ch_stepper_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rk4_order_four),
        cmocka_unit_test(rk4_normalize_order_four),
        cmocka_unit_test(rk8_order_eight),
        cmocka_unit_test(euler_order_one),
        cmocka_unit_test(rk4_invariant_drift_is_visible),
        cmocka_unit_test(rk4_energy_drift_scales_as_h4),
        cmocka_unit_test(rk4_normalize_keeps_norm_at_round_off),
        cmocka_unit_test(rk4_matches_closed_form_euler_top),
        cmocka_unit_test(driver_rows_and_trimmed_last_step),
        cmocka_unit_test(counters_count_evaluations),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
