/* The project's methods on non-holonomic systems (issue 12, "which methods apply"): explicit
 * RK and Gauss collocation integrate the reduced Hamel equations at their classical orders
 * (step-halving fits, lower and upper bounds, DESIGN.md sec. 6), Gauss keeps the energy of the
 * sleigh and of Appell-Hamel (quadratic in the state (x, y)) to round-off over 1e5 steps, and
 * Gauss is symmetric on them: forward then back returns to the start. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

static const double V0 = 0.3, W0 = 1.5, POS[3] = {0.1, -0.2, 0.3};

static void sleigh(ch_sleigh *sl, double *x, double *y)
{
    assert_int_equal(ch_sleigh_init(sl, 2.0, 0.5, 0.4, NULL), CH_OK);
    ch_sleigh_state(sl, POS, V0, W0, x, y);
}

/* Max error of (theta, v, omega) at T = 2 against the closed form. */
static double sleigh_error(const char *method, double h)
{
    ch_sleigh sl;
    double x[3], y[2], t = 0.0, v, w, ve, we, the;
    sleigh(&sl, x, y);
    ch_stepper *st;
    assert_int_equal(ch_stepper_create_by_name(method, &sl.system, &st, NULL), CH_OK);
    assert_int_equal(ch_integrate(st, &t, 2.0, h, x, y, NULL), CH_OK);
    ch_stepper_destroy(st);
    ch_sleigh_velocity(&sl, y, &v, &w);
    ch_sleigh_exact(&sl, V0, W0, POS[2], 2.0, &ve, &we, &the);
    return fmax(fabs(x[2] - the), fmax(fabs(v - ve), fabs(w - we)));
}

static void orders_on_the_sleigh(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        int order;
    } cases[] = {{"euler", 1}, {"rk4", 4}, {"gauss2", 2}, {"gauss4", 4}, {"gauss6", 6},
                 {"gauss2-yoshida4", 4}};
    enum { NH = 5 };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double hs[NH], errs[NH];
        for (int j = 0; j < NH; j++) {
            /* order 6 from larger steps, so that five halvings stay above round-off */
            hs[j] = (cases[c].order >= 6 ? 0.5 : 0.2) / (1 << j);
            errs[j] = sleigh_error(cases[c].name, hs[j]);
        }
        /* below 1e-12 the fit would see round-off, not truncation */
        const double slope = ch_test_order_slope(NH, hs, errs, 1e-12);
        print_message("%-16s on the sleigh: observed order %.3f (nominal %d)\n", cases[c].name,
                      slope, cases[c].order);
        CH_ASSERT_LE(cases[c].order - 0.3, slope); /* DESIGN.md sec. 6 */
        CH_ASSERT_LE(slope, cases[c].order + 0.6); /* a higher slope: a lucky cancellation */
    }
}

/* Energy and the drift of the position-independent invariant over N steps of size h. */
static double energy_drift(const ch_system *s, const char *method, double h, long N, double *x,
                           double *y)
{
    double e0[4], e[4], t = 0.0, worst = 0.0;
    ch_system_invariants(s, 0.0, x, y, e0);
    ch_stepper *st;
    assert_int_equal(ch_stepper_create_by_name(method, s, &st, NULL), CH_OK);
    for (long i = 0; i < N; i++) {
        assert_int_equal(ch_step(st, &t, h, x, y), CH_OK);
        if (i % 100 == 99) {
            ch_system_invariants(s, t, x, y, e);
            worst = fmax(worst, fabs(e[0] - e0[0]));
        }
    }
    ch_stepper_destroy(st);
    return worst;
}

static void gauss_keeps_energy(void **state)
{
    (void)state;
    ch_sleigh sl;
    double x[3], y[2];
    const long N = 100000;
    sleigh(&sl, x, y);
    const double E = 1.0125;
    double d_gauss = energy_drift(&sl.system, "gauss4", 0.01, N, x, y);
    sleigh(&sl, x, y);
    double d_rk4 = energy_drift(&sl.system, "rk4", 0.01, N, x, y);
    print_message("sleigh, 1e5 steps of 0.01: energy drift gauss4 %.2e, rk4 %.2e\n", d_gauss,
                  d_rk4);
    /* Gauss keeps every quadratic invariant of z' = f(z) (Cooper 1987) and H* is quadratic in
     * y: what is left is the solver's tolerance and round-off, at most ~ eps E per step */
    CH_ASSERT_LE(d_gauss, N * DBL_EPSILON * E);

    ch_appell_hamel p;
    assert_int_equal(ch_appell_hamel_init(&p, 1.0, 0.1, 1.0, NULL), CH_OK);
    const double pos[3] = {0, 0, 0};
    double xa[3], ya[2];
    ch_appell_hamel_state(&p, pos, 6.0, 8.0, xa, ya); /* u0 = 10: stops at t = 101 */
    const long Na = 9000;                              /* T = 90 */
    const double Ea = 0.5 * 1.01 * 100.0;
    double da = energy_drift(&p.system, "gauss4", 0.01, Na, xa, ya);
    print_message("Appell-Hamel, 9e3 steps of 0.01: energy drift gauss4 %.2e\n", da);
    /* E = |y|^2 / 2 m (1 + a^2) + m g z is quadratic in (x, y): kept to round-off; the
     * energy changes form (kinetic into potential) by ~ E, so ~ eps E per step */
    CH_ASSERT_LE(da, Na * DBL_EPSILON * Ea);
    double inv[2];
    ch_system_invariants(&p.system, 90.0, xa, ya, inv);
    CH_ASSERT_SMALL(inv[CH_AH_CONSTRAINT], 1e-13); /* the constraint holds by construction */
}

static void gauss_is_symmetric(void **state)
{
    (void)state;
    ch_sleigh sl;
    double x[3], y[2], x0[3], y0[2], t = 0.0;
    sleigh(&sl, x, y);
    memcpy(x0, x, sizeof x);
    memcpy(y0, y, sizeof y);
    ch_stepper *st;
    assert_int_equal(ch_stepper_create_by_name("gauss4", &sl.system, &st, NULL), CH_OK);
    const int N = 1000;
    for (int i = 0; i < N; i++)
        assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
    for (int i = 0; i < N; i++)
        assert_int_equal(ch_step(st, &t, -0.01, x, y), CH_OK);
    ch_stepper_destroy(st);
    /* Phi_{-h} o Phi_h = id up to the solver's 1e-15 relative tolerance and round-off over
     * 2N steps, |state| ~ 5: rk4, not symmetric, is off by ~ N h^5 ~ 1e-7 */
    const double tol = 2 * N * 8 * DBL_EPSILON * 5.0;
    CH_ASSERT_SMALL(ch_test_max_diff(3, x, x0), tol);
    CH_ASSERT_SMALL(ch_test_max_diff(2, y, y0), tol);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(orders_on_the_sleigh),
        cmocka_unit_test(gauss_keeps_energy),
        cmocka_unit_test(gauss_is_symmetric),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
