/* The non-holonomic models against their closed forms (docs/models/): the Chaplygin sleigh,
 * the vertical rolling disk and the Appell-Hamel particle, each self-checked, integrated by rk8
 * at h = 1e-3 over T = 10 (the acceptance figure: <= 1e-9) and at the edges of their
 * closed forms (the sleigh at rest and straight, the disk with phi' = 0, Appell-Hamel as the
 * horizontal speed reaches 0). */
#include <float.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

/* Finite differences at 1e-5 of unit-size smooth functions: ~1e-10 + eps/1e-5 ~ 2e-11. */
#define FD_TOL 1e-8
/* rk8 at h = 1e-3: local error ~ h^9 f^(9) ~ 1e-27 per step, so over 1e4 steps the error is
 * the round-off of 1e4 steps, ~ 1e4 * 1e-16 * |state| ~ 1e-12 relative: 1e-9 is the issue's
 * acceptance bound, a wrong term would be O(1). */
#define RUN_TOL 1e-9

static void run(const ch_system *s, const char *method, double h, double T, double *x,
                double *y)
{
    ch_stepper *st = NULL;
    double t = 0.0;
    assert_int_equal(ch_stepper_create_by_name(method, s, &st, NULL), CH_OK);
    assert_int_equal(ch_integrate(st, &t, T, h, x, y, NULL), CH_OK);
    ch_stepper_destroy(st);
}

static void check_clean(const ch_system *s, const double *x, const double *y)
{
    ch_check_report rep;
    ch_error err = {0, ""};
    assert_int_equal(ch_system_check(s, 0.0, x, y, &rep, &err), CH_OK);
    const double fields[] = {rep.commutator,          rep.eta,      rep.XH,
                             rep.constrained_momenta, rep.chetayev, rep.quasi_inverse};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
        assert_true(fields[i] >= -1.0 && fields[i] <= FD_TOL);
    assert_true(rep.constrained_momenta >= 0.0 && rep.chetayev >= 0.0);
}

static void sleigh_closed_form(void **state)
{
    (void)state;
    ch_sleigh sl;
    assert_int_equal(ch_sleigh_init(&sl, 2.0, 0.5, 0.4, NULL), CH_OK);
    const double pos[3] = {0.1, -0.2, 0.3}, v0 = 0.3, w0 = 1.5;
    double x[3], y[2];
    ch_sleigh_state(&sl, pos, v0, w0, x, y);
    check_clean(&sl.system, x, y);
    double inv0[2], inv[2];
    ch_system_invariants(&sl.system, 0, x, y, inv0);
    run(&sl.system, "rk8", 1e-3, 10.0, x, y);
    double v, w, ve, we, the;
    ch_sleigh_velocity(&sl, y, &v, &w);
    ch_sleigh_exact(&sl, v0, w0, pos[2], 10.0, &ve, &we, &the);
    CH_ASSERT_NEAR(v, ve, RUN_TOL);
    CH_ASSERT_NEAR(w, we, RUN_TOL);
    CH_ASSERT_NEAR(x[2], the, RUN_TOL);
    ch_system_invariants(&sl.system, 10, x, y, inv);
    CH_ASSERT_NEAR(inv[CH_SLEIGH_ENERGY], inv0[CH_SLEIGH_ENERGY], RUN_TOL);
    CH_ASSERT_SMALL(inv[CH_SLEIGH_SIDE_SPEED], 1e-15); /* the reduced velocity has none */
    /* the sleigh settles to a straight run: by T = 10, kappa T ~ 3, omega has decayed */
    assert_true(fabs(we) < 0.1 * fabs(w0) && ve > v0);
}

/* The contact point by an independent quadrature of x' = v cos th, y' = v sin th over the
 * closed form (composite 3-point Gauss-Legendre on 2000 panels: error ~ (5e-3)^6 ~ 1e-14). */
static void sleigh_position(void **state)
{
    (void)state;
    ch_sleigh sl;
    assert_int_equal(ch_sleigh_init(&sl, 1.0, 0.3, -0.5, NULL), CH_OK);
    const double pos[3] = {0.0, 0.0, -1.0}, v0 = -0.2, w0 = 0.9, T = 10.0;
    double x[3], y[2];
    ch_sleigh_state(&sl, pos, v0, w0, x, y);
    run(&sl.system, "rk8", 1e-3, T, x, y);
    const double gn[3] = {-sqrt(0.6), 0.0, sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
    double X = pos[0], Y = pos[1];
    const int panels = 2000;
    const double hp = T / panels;
    for (int p = 0; p < panels; p++)
        for (int j = 0; j < 3; j++) {
            double t = (p + 0.5) * hp + 0.5 * hp * gn[j], v, w, th;
            ch_sleigh_exact(&sl, v0, w0, pos[2], t, &v, &w, &th);
            X += 0.5 * hp * gw[j] * v * cos(th);
            Y += 0.5 * hp * gw[j] * v * sin(th);
        }
    CH_ASSERT_NEAR(x[0], X, RUN_TOL);
    CH_ASSERT_NEAR(x[1], Y, RUN_TOL);
}

/* Edges of the closed form: at rest nothing moves; without turning the run is straight. */
static void sleigh_edges(void **state)
{
    (void)state;
    ch_sleigh sl;
    assert_int_equal(ch_sleigh_init(&sl, 1.0, 1.0, 0.5, NULL), CH_OK);
    const double pos[3] = {1.0, 2.0, 0.5};
    double x[3], y[2], v, w, th;
    ch_sleigh_state(&sl, pos, 0.0, 0.0, x, y);
    run(&sl.system, "rk8", 1e-2, 10.0, x, y);
    assert_true(x[0] == 1.0 && x[1] == 2.0 && x[2] == 0.5 && y[0] == 0.0 && y[1] == 0.0);
    ch_sleigh_state(&sl, pos, -0.7, 0.0, x, y);
    run(&sl.system, "rk8", 1e-2, 10.0, x, y);
    ch_sleigh_exact(&sl, -0.7, 0.0, 0.5, 10.0, &v, &w, &th);
    CH_ASSERT_NEAR(y[0] / sl.mass, v, 1e-15);
    /* 1000 additions of h v ~ 7e-3 to a coordinate of size ~ 5: ~ 1000 * 5 * eps / 2 */
    CH_ASSERT_NEAR(x[0], 1.0 - 7.0 * cos(0.5), 1e3 * 5.0 * DBL_EPSILON);
    CH_ASSERT_NEAR(x[1], 2.0 - 7.0 * sin(0.5), 1e3 * 5.0 * DBL_EPSILON);
    ch_error err = {0, ""};
    assert_int_equal(ch_sleigh_init(&sl, 0.0, 1.0, 0.5, &err), CH_EINVAL);
    assert_non_null(strstr(err.message, "mass"));
    assert_int_equal(ch_sleigh_init(&sl, 1.0, -1.0, 0.5, &err), CH_EINVAL);
    assert_non_null(strstr(err.message, "inertia"));
}

/* Hard cases of the closed form: a sleigh moving backwards whose forward speed passes through 0
 * (the centre of mass behind the motion is unstable: it turns round), a start at v = 0, and
 * a fast spin (kappa ~ 31: omega decays by e^-310 by T = 10). rk8 at h = 1e-3 resolves
 * kappa h = 0.03: local error ~ (kappa h)^9 relative, ~ 1e-9 of v_inf after 1e4 steps at
 * worst; the bound is relative to v_inf and omega0. */
static void sleigh_hard_cases(void **state)
{
    (void)state;
    static const double cases[][2] = {{-2.0, 0.5}, {0.0, 1.0}, {0.1, 50.0}};
    ch_sleigh sl;
    assert_int_equal(ch_sleigh_init(&sl, 2.0, 0.5, 0.4, NULL), CH_OK);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const double v0 = cases[c][0], w0 = cases[c][1], pos[3] = {0, 0, 0.2};
        double x[3], y[2], v, w, ve, we, the;
        ch_sleigh_state(&sl, pos, v0, w0, x, y);
        run(&sl.system, "rk8", 1e-3, 10.0, x, y);
        ch_sleigh_velocity(&sl, y, &v, &w);
        ch_sleigh_exact(&sl, v0, w0, pos[2], 10.0, &ve, &we, &the);
        const double v_inf = hypot(v0, sqrt(sl.inertia_contact / sl.mass) * w0);
        CH_ASSERT_NEAR(v, ve, RUN_TOL * v_inf);
        CH_ASSERT_NEAR(w, we, RUN_TOL * fabs(w0));
        CH_ASSERT_NEAR(x[2], the, RUN_TOL * (1.0 + fabs(the)));
        assert_true(ve > 0.0); /* every case ends running forward */
    }
}

static void disk_closed_form(void **state)
{
    (void)state;
    ch_disk d;
    assert_int_equal(ch_disk_init(&d, 1.5, 0.7, 0.2, 0.1, NULL), CH_OK);
    const double pos[4] = {0.5, -0.5, 0.3, 0.0};
    const double rates[2][2] = {{2.0, 0.8}, {-1.3, 0.0}};
    for (int c = 0; c < 2; c++) {
        double x[4], y[2], ex[4], td, pd, inv[3];
        ch_disk_state(&d, pos, rates[c][0], rates[c][1], x, y);
        check_clean(&d.system, x, y);
        run(&d.system, "rk8", 1e-3, 10.0, x, y);
        ch_disk_exact(&d, pos, rates[c][0], rates[c][1], 10.0, ex);
        ch_disk_rates(&d, y, &td, &pd);
        /* dy = 0 in exact arithmetic (the terms R sin phi y3 - R cos phi y4 cancel); in floating
         * point each of the 1e4 steps adds ~ eps of h |eta_1|^2 m R^2 to y (eta_2 likewise) */
        const double drift = 1e4 * DBL_EPSILON * 1e-3 * 4.0 * d.mass * d.radius * d.radius;
        CH_ASSERT_NEAR(td, rates[c][0], drift / (d.inertia_roll + d.mass * d.radius * d.radius));
        CH_ASSERT_NEAR(pd, rates[c][1], drift / d.inertia_turn);
        for (int i = 0; i < 4; i++)
            CH_ASSERT_NEAR(x[i], ex[i], RUN_TOL);
        ch_system_invariants(&d.system, 10, x, y, inv);
        CH_ASSERT_SMALL(inv[CH_DISK_SLIP_X], 1e-15);
        CH_ASSERT_SMALL(inv[CH_DISK_SLIP_Y], 1e-15);
    }
}

static void appell_hamel_closed_form(void **state)
{
    (void)state;
    ch_appell_hamel p;
    assert_int_equal(ch_appell_hamel_init(&p, 1.2, 0.5, 0.3, NULL), CH_OK);
    const double pos[3] = {0.1, 0.2, -0.3}, vx0 = 1.2, vy0 = -0.9;
    assert_true(ch_appell_hamel_stop_time(&p, vx0, vy0) > 10.0);
    double x[3], y[2], ex[3], vx, vy, vxe, vye, inv0[2], inv[2];
    ch_appell_hamel_state(&p, pos, vx0, vy0, x, y);
    check_clean(&p.system, x, y);
    ch_system_invariants(&p.system, 0, x, y, inv0);
    run(&p.system, "rk8", 1e-3, 10.0, x, y);
    ch_appell_hamel_exact(&p, pos, vx0, vy0, 10.0, ex, &vxe, &vye);
    ch_appell_hamel_velocity(&p, y, &vx, &vy);
    CH_ASSERT_NEAR(vx, vxe, RUN_TOL);
    CH_ASSERT_NEAR(vy, vye, RUN_TOL);
    for (int i = 0; i < 3; i++)
        CH_ASSERT_NEAR(x[i], ex[i], RUN_TOL);
    ch_system_invariants(&p.system, 10, x, y, inv);
    CH_ASSERT_NEAR(inv[CH_AH_ENERGY], inv0[CH_AH_ENERGY], RUN_TOL);
    CH_ASSERT_SMALL(inv[CH_AH_CONSTRAINT], 1e-15);
}

/* As the horizontal speed reaches 0 the constraint is not smooth: a step that crosses the stop
 * time fails (CH_ECALLBACK) and leaves the last good state, finite, on the closed form; at
 * u = 0 exactly the callbacks refuse; never a NaN. */
static void appell_hamel_stop(void **state)
{
    (void)state;
    ch_appell_hamel p;
    assert_int_equal(ch_appell_hamel_init(&p, 1.0, 1.0, 9.81, NULL), CH_OK);
    const double pos[3] = {0, 0, 0};
    const double ts = ch_appell_hamel_stop_time(&p, 1.0, 0.0);
    CH_ASSERT_NEAR(ts, 2.0 / 9.81, 1e-16);
    double x[3], y[2], t = 0.0, ex[3], vx, vy;
    ch_appell_hamel_state(&p, pos, 1.0, 0.0, x, y);
    ch_stepper *st;
    assert_int_equal(ch_stepper_create_by_name("rk4", &p.system, &st, NULL), CH_OK);
    /* h = ts / 7.5: step 8 crosses the stop. u is linear and z quadratic in t, which rk4
     * integrates exactly, so the last good state is the closed form's at 7 h to round-off. */
    const double h = ts / 7.5;
    assert_int_equal(ch_integrate(st, &t, 1.0, h, x, y, NULL), CH_ECALLBACK);
    CH_ASSERT_NEAR(t, 7 * h, 1e-16);
    ch_appell_hamel_exact(&p, pos, 1.0, 0.0, t, ex, &vx, &vy);
    for (int i = 0; i < 3; i++)
        CH_ASSERT_NEAR(x[i], ex[i], 1e-15); /* 7 steps of round-off at unit scale */
    ch_appell_hamel_velocity(&p, y, &vx, &vy);
    CH_ASSERT_NEAR(vx, 1.0 - 9.81 / 2 * t, 1e-15);
    double dx[3], dy[2], zero[2] = {0.0, 0.0};
    assert_int_equal(ch_system_rhs(&p.system, 0.0, x, zero, dx, dy), CH_ECALLBACK);
    ch_stepper_destroy(st);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sleigh_closed_form),     cmocka_unit_test(sleigh_position),
        cmocka_unit_test(sleigh_edges),           cmocka_unit_test(sleigh_hard_cases),
        cmocka_unit_test(disk_closed_form),
        cmocka_unit_test(appell_hamel_closed_form), cmocka_unit_test(appell_hamel_stop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
