/* Gauss-Legendre by fixed-point iteration (gauss2 .. gauss16, src/methods/gauss_fixed_point.c):
 * the coefficients computed at creation against the simplifying conditions and the closed
 * forms, the exact symplectic pairs mu_ij + mu_ji = 1, observed orders by step halving, the
 * agreement with the Newton solver of the same equations, the kept quadratic invariants, reset
 * and failure semantics. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gauss_coefficients.h"
#include "tableaux.h"
#include "testutil.h"

static double state_diff(const double *x, const double *y, const double *xr, const double *yr)
{
    return fmax(ch_test_max_diff(4, x, xr), ch_test_max_diff(3, y, yr));
}

/* B(2s): sum b_i c_i^(q-1) = 1/q, q <= 2s (the quadrature order); C(s): sum_j a_ij c_j^(q-1)
 * = c_i^q / q, q <= s (collocation), with a_ij = mu_ij b_j, in long double from the stored
 * doubles. Together they give order 2s (Butcher 1964). Bound: each sum has <= 8 terms of
 * size <= 1 rounded to double once (eps / 2 each) plus the rounding of mu: 16 eps. A wrong
 * node or weight (e.g. a root missed by Newton, or a_ij integrated over the wrong interval)
 * makes a defect of order 1e-3 or more. */
static void test_simplifying_conditions(void **state)
{
    (void)state;
    for (int s = 1; s <= CH_GAUSS_MAX_STAGES; s++) {
        ch_gauss_coefficients g;
        assert_int_equal(ch_gauss_coefficients_compute(s, &g), 0);
        double worst = 0.0;
        for (int q = 1; q <= 2 * s; q++) {
            long double v = 0.0L;
            for (int i = 0; i < s; i++)
                v += (long double)g.b[i] * powl(g.c[i], q - 1);
            worst = fmax(worst, (double)fabsl(v - 1.0L / q));
        }
        for (int i = 0; i < s; i++)
            for (int q = 1; q <= s; q++) {
                long double v = 0.0L;
                for (int j = 0; j < s; j++)
                    v += (long double)g.mu[i * s + j] * g.b[j] * powl(g.c[j], q - 1);
                worst = fmax(worst, (double)fabsl(v - powl(g.c[i], q) / q));
            }
        /* B(2s + 1) fails by the Gauss rule's error term (s!)^4 / ((2s + 1) ((2s)!)^2) for
         * t^(2s) on [0, 1] (Abramowitz & Stegun 25.4.30): the order is exactly 2s, and the
         * nodes are the Gauss ones (another s-point rule has another defect) */
        long double v = 0.0L, fs = 1.0L, f2s = 1.0L;
        for (int i = 0; i < s; i++)
            v += (long double)g.b[i] * powl(g.c[i], 2 * s);
        for (int m = 2; m <= s; m++)
            fs *= m;
        for (int m = 2; m <= 2 * s; m++)
            f2s *= m;
        const double next = (double)(1.0L / (2 * s + 1) - v);
        const double expected = (double)(fs * fs * fs * fs / ((2 * s + 1) * f2s * f2s));
        print_message("s = %d: largest defect of B(2s), C(s) %.2e; B(2s+1) %.3e (expected "
                      "%.3e)\n", s, worst, next, expected);
        CH_ASSERT_LE(worst, 16 * DBL_EPSILON);
        /* relative 1e-6: the defect (>= 4e-12 for s = 8) minus a sum rounded at 1e-16 */
        CH_ASSERT_NEAR(next / expected, 1.0, 1e-6);
        /* the exact pairs that make the rounded method symplectic, and c_i in (0, 1) rising */
        for (int i = 0; i < s; i++) {
            assert_true(g.mu[i * s + i] == 0.5);
            assert_true(g.c[i] > 0.0 && g.c[i] < 1.0 && (i == 0 || g.c[i] > g.c[i - 1]));
            for (int j = 0; j < s; j++)
                assert_true(g.mu[i * s + j] + g.mu[j * s + i] == 1.0);
        }
    }
    ch_gauss_coefficients g;
    assert_int_equal(ch_gauss_coefficients_compute(0, &g), -1);
    assert_int_equal(ch_gauss_coefficients_compute(CH_GAUSS_MAX_STAGES + 1, &g), -1);
}

/* The closed forms of s = 1, 2, 3 (tableaux.c, in sqrt(3) and sqrt(15)): the computed table
 * agrees to 2 ulps of 1 (each side is a correctly rounded or few-operation value), and the
 * extrapolation table beta reproduces the collocation polynomial: for s = 1, the polynomial is
 * linear, so beta = 1 + c = 3/2 over mu's 1/2 is ... Y = z_{n+1} + (c_1 / b_1) L = z + 3/2 L. */
static void test_closed_forms(void **state)
{
    (void)state;
    const ch_butcher *tab[3] = {&ch_tableau_gauss2, &ch_tableau_gauss4, &ch_tableau_gauss6};
    for (int s = 1; s <= 3; s++) {
        ch_gauss_coefficients g;
        assert_int_equal(ch_gauss_coefficients_compute(s, &g), 0);
        double worst = 0.0;
        for (int i = 0; i < s; i++) {
            worst = fmax(worst, fabs(g.c[i] - tab[s - 1]->c[i]));
            worst = fmax(worst, fabs(g.b[i] - tab[s - 1]->b[i]));
            for (int j = 0; j < s; j++)
                worst = fmax(worst, fabs(g.mu[i * s + j] * g.b[j] - tab[s - 1]->a[i * s + j]));
        }
        print_message("s = %d: largest difference from the closed forms %.2e\n", s, worst);
        CH_ASSERT_LE(worst, 2 * DBL_EPSILON);
    }
    ch_gauss_coefficients g;
    assert_int_equal(ch_gauss_coefficients_compute(1, &g), 0);
    /* s = 1: u(t_n + theta h) = z + theta h f, so the stage at t_{n+1} + h/2 is z_{n+1} +
     * (1/2) h f = z_{n+1} + (1/2) L: beta = 1/2 */
    CH_ASSERT_NEAR(g.beta[0], 0.5, DBL_EPSILON);
}

/* Observed orders 2s on the default heavy top at T = 20 against gauss16 at h = 20/2048 (its
 * error there ~ (0.01/1.25)^16 x 1e-8: the reference is round-off, ~1e-15, so points down to
 * 1e-13 are kept). Orders up to 16 leave too few halvings between the largest step the fixed
 * point takes (h = 1.25; h = 2 diverges) and that floor, so the steps refine by 2^(1/4):
 * h = 20 / round(n0 x 2^(j/4)), j = 0 .. 7, least-squares fit over the points above 1e-13
 * (DESIGN.md sec. 6). n0 = 24 (h = 0.83) where the errors at h = 1.25 are not yet asymptotic.
 * Bounds: below, p - 0.3 (DESIGN.md) for p <= 10 and p - 0.7 for p >= 12, whose errors reach
 * round-off while the local slope is still pre-asymptotic (gauss14: 13.5, 13.6, 13.8, 13.9
 * over successive quarter-halvings; gauss16: 13.4 … 16.8 from h = 1.43 down, fits 15.3 … 15.5
 * by where the range starts); a symmetric method that misses an order condition has order
 * p - 2, which both bounds reject. Above, p + 0.6: more would mean a wrong reference. */
static void test_orders(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3], xr[4], yr[3];
    ch_test_heavy_top(rb, x0, y0);
    const double T = 20.0;
    memcpy(xr, x0, sizeof xr);
    memcpy(yr, y0, sizeof yr);
    ch_stepper *ref = ch_test_stepper("gauss16", &rb->system);
    ch_test_run_steps(ref, T, 2048, xr, yr);
    ch_stepper_destroy(ref);
    static const struct {
        const char *name;
        int order;
        double n0; /* steps of the coarsest run */
    } cases[] = {{"gauss8", 8, 24}, {"gauss10", 10, 24}, {"gauss12", 12, 24},
                 {"gauss14", 14, 24}, {"gauss16", 16, 16}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        enum { NH = 8 };
        double hs[NH], errs[NH];
        ch_stepper *st = ch_test_stepper(cases[c].name, &rb->system);
        for (int j = 0; j < NH; j++) {
            double x[4], y[3];
            memcpy(x, x0, sizeof x);
            memcpy(y, y0, sizeof y);
            long n = lround(cases[c].n0 * pow(2.0, j / 4.0));
            hs[j] = T / (double)n;
            ch_stepper_reset(st);
            ch_test_run_steps(st, T, n, x, y);
            errs[j] = state_diff(x, y, xr, yr);
            print_message("%-8s h = %.4f  error %.3e\n", cases[c].name, hs[j], errs[j]);
        }
        ch_stepper_destroy(st);
        double slope = ch_test_order_slope(NH, hs, errs, 1e-13);
        print_message("%-8s observed order %.2f (nominal %d)\n", cases[c].name, slope,
                      cases[c].order);
        CH_ASSERT_LE(cases[c].order - (cases[c].order >= 12 ? 0.7 : 0.3), slope);
        CH_ASSERT_LE(slope, cases[c].order + 0.6);
    }
    free(rb);
}

/* The fixed point and simplified Newton solve the same stage equations: over 100 steps of
 * h = 0.01 they agree to the solvers' tolerance and round-off (Newton stops at 1e-15 of the
 * state per step: 100 steps ~ 1e-13; a wrong table or stage time would differ by the local
 * error, ~ h^(2s+1) ~ 1e-7 for s = 3). */
static void test_agrees_with_newton(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3];
    ch_test_heavy_top(rb, x0, y0);
    for (int s = 1; s <= 3; s++) {
        char fp[16], nw[24];
        snprintf(fp, sizeof fp, "gauss%d", 2 * s);
        snprintf(nw, sizeof nw, "gauss%d-newton", 2 * s);
        double xa[4], ya[3], xb[4], yb[3];
        memcpy(xa, x0, sizeof xa);
        memcpy(ya, y0, sizeof ya);
        memcpy(xb, x0, sizeof xb);
        memcpy(yb, y0, sizeof yb);
        ch_stepper *a = ch_test_stepper(fp, &rb->system), *b = ch_test_stepper(nw, &rb->system);
        ch_test_run_steps(a, 1.0, 100, xa, ya);
        ch_test_run_steps(b, 1.0, 100, xb, yb);
        const double d = state_diff(xa, ya, xb, yb);
        print_message("%s vs %s after 100 steps: %.2e; %.2f sweeps per step\n", fp, nw, d,
                      (double)ch_stepper_counters(a)->solver_iterations / 100.0);
        CH_ASSERT_LE(d, 1e-13);
        ch_stepper_destroy(a);
        ch_stepper_destroy(b);
    }
    free(rb);
}

/* H* and |lambda|^2 are quadratic invariants, kept exactly by the method; in floating point
 * their error follows Brouwer's law, ~ eps sqrt(N) (a few units of 2.2e-16 x 100 over 1e4
 * steps). Bound 2e-14: 100 eps sqrt(N) / 10, far below the drift an unconverged iteration or
 * an uncompensated biased update makes (gauss6-newton, stopped at 1e-15 per step, reaches
 * 1e-14 in 1e4 steps). */
static void test_quadratic_invariants(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3];
    ch_test_heavy_top(rb, x0, y0);
    double v0[8], v[8];
    assert_int_equal(ch_system_invariants(&rb->system, 0.0, x0, y0, v0), CH_OK);
    for (int s = 1; s <= CH_GAUSS_MAX_STAGES; s++) {
        char name[16];
        snprintf(name, sizeof name, "gauss%d", 2 * s);
        double x[4], y[3];
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        ch_stepper *st = ch_test_stepper(name, &rb->system);
        ch_test_run_steps(st, 100.0, 10000, x, y);
        assert_int_equal(ch_system_invariants(&rb->system, 100.0, x, y, v), CH_OK);
        const double de = fabs(v[CH_RB_ENERGY] - v0[CH_RB_ENERGY]), dn = fabs(v[CH_RB_NORM]);
        print_message("%-8s 1e4 steps: energy %.2e, |lambda|^2 - 1 %.2e\n", name, de, dn);
        CH_ASSERT_LE(de, 2e-14);
        CH_ASSERT_LE(dn, 2e-14);
        ch_stepper_destroy(st);
    }
    free(rb);
}

/* After a reset the stepper forgets the warm start and the compensation term: its next step
 * is bit for bit a fresh stepper's. Without a reset, a continued integration uses them, and a
 * state not its own (here: a copy changed and changed back is still its own; another state is
 * not) starts cold. */
static void test_reset(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3];
    ch_test_heavy_top(rb, x0, y0);
    ch_stepper *st = ch_test_stepper("gauss6", &rb->system);
    double x[4], y[3], t = 0.0;
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    ch_test_run_steps(st, 0.1, 10, x, y);
    double xc[4], yc[3], tc = t;
    memcpy(xc, x, sizeof xc);
    memcpy(yc, y, sizeof yc);
    ch_stepper_reset(st);
    assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
    ch_stepper *fresh = ch_test_stepper("gauss6", &rb->system);
    assert_int_equal(ch_step(fresh, &tc, 0.01, xc, yc), CH_OK);
    assert_memory_equal(x, xc, sizeof x);
    assert_memory_equal(y, yc, sizeof y);
    assert_int_equal(ch_stepper_counters(st)->solver_iterations,
                     ch_stepper_counters(fresh)->solver_iterations);
    /* the warm start saves sweeps on the next step of the same h */
    const unsigned long cold = ch_stepper_counters(st)->solver_iterations;
    assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
    const unsigned long warm = ch_stepper_counters(st)->solver_iterations - cold;
    print_message("gauss6: %lu sweeps from rest, %lu warm-started\n", cold, warm);
    assert_true(warm < cold);
    ch_stepper_destroy(fresh);
    ch_stepper_destroy(st);
    free(rb);
}

/* A step too large for the fixed point (h = 10 on the heavy top: h |f'| rho(A) >> 1) fails
 * with CH_ENOCONV, names the Newton methods, and leaves (t, x, y) as they were. */
static void test_too_stiff(void **state)
{
    (void)state;
    ch_rigid_body *rb = malloc(sizeof *rb);
    assert_non_null(rb);
    double x0[4], y0[3];
    ch_test_heavy_top(rb, x0, y0);
    for (int s = 1; s <= CH_GAUSS_MAX_STAGES; s++) {
        char name[16];
        snprintf(name, sizeof name, "gauss%d", 2 * s);
        ch_stepper *st = ch_test_stepper(name, &rb->system);
        double x[4], y[3], t = 1.5;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        assert_int_equal(ch_step(st, &t, 10.0, x, y), CH_ENOCONV);
        assert_non_null(strstr(ch_stepper_message(st), "newton"));
        assert_true(t == 1.5);
        assert_memory_equal(x, x0, sizeof x);
        assert_memory_equal(y, y0, sizeof y);
        /* and the stepper goes on at a step it can take */
        assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
        ch_stepper_destroy(st);
    }
    free(rb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_simplifying_conditions), cmocka_unit_test(test_closed_forms),
        cmocka_unit_test(test_orders),                 cmocka_unit_test(test_agrees_with_newton),
        cmocka_unit_test(test_quadratic_invariants),   cmocka_unit_test(test_reset),
        cmocka_unit_test(test_too_stiff),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
