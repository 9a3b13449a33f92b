/* Event location on the Hermite dense output against a closed form: the free symmetric top
 * A = B, whose body rates turn at nu = (C - A) r / A, so q = w sin(nu t) crosses w / 2 upwards
 * exactly at t = (pi / 6 + 2 pi j) / nu. The level w / 2, not 0: at q = 0 the interpolant's
 * leading error (proportional to q'''' = -nu^4 q) vanishes and the order seen would be 5.
 * Every method, the interpolant's order, and the rejected input. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define A_MOMENT 1.0
#define C_MOMENT 1.5
#define SPIN 2.0
#define W_PERP 0.7
/* nu = (C - A) r / A */
#define PI 3.14159265358979323846
#define NU ((C_MOMENT - A_MOMENT) * SPIN / A_MOMENT)

static double g_q(void *ctx, double t, const double *x, const double *y)
{
    (void)ctx, (void)t, (void)x;
    return y[1] - 0.5 * A_MOMENT * W_PERP;
}

typedef struct section_log {
    int n;
    double t[256];
    double p[256];
} section_log;

static int log_crossing(void *ctx, long member, const ch_member *m, void *acc,
                        const ch_crossing *c)
{
    (void)ctx, (void)member, (void)m;
    section_log *l = acc;
    if (l->n < 256) {
        l->t[l->n] = c->t;
        l->p[l->n++] = c->y[0] / A_MOMENT;
    }
    return 0;
}

typedef struct nodal {
    double worst; /* largest |y - y_exact| (first two components) at the steps' ends */
} nodal;

static int track_nodes(void *ctx, long member, const ch_member *m, void *acc, double t,
                       const double *x, const double *y)
{
    (void)ctx, (void)member, (void)m, (void)x;
    section_log *l = acc;
    nodal *nd = (nodal *)(l + 1);
    double e = fmax(fabs(y[1] - A_MOMENT * W_PERP * sin(NU * t)),
                    fabs(y[0] - A_MOMENT * W_PERP * cos(NU * t)));
    if (e > nd->worst)
        nd->worst = e;
    return 0;
}

static ch_rigid_body body;

static ch_status build_top(void *ctx, long member, ch_member *m, ch_error *err)
{
    (void)ctx, (void)member;
    ch_rigid_body_params p = {{A_MOMENT, A_MOMENT, C_MOMENT}, 0.0, {0, 0, 0}, 0, 0.0, 0};
    ch_status st = ch_rigid_body_init(&body, &p, err);
    if (st)
        return st;
    const double q[4] = {1, 0, 0, 0}, w[3] = {W_PERP, 0.0, SPIN};
    m->sys = &body.system;
    m->t0 = 0.0;
    return ch_rigid_body_state(&body, q, w, m->x, m->y, err);
}

/* Runs the section with one method and step; returns the largest crossing-time error and
 * writes the largest nodal error of q (divided by |dq/dt| = A w nu: a time). */
static double section_error(const ch_method *method, double h, double T, double *nodal_time,
                            int *count)
{
    struct {
        section_log l;
        nodal nd;
    } acc;
    memset(&acc, 0, sizeof acc);
    ch_event ev = {g_q, NULL, +1};
    ch_ensemble e = {.count = 1, .method = method, .step = h, .duration = T,
                     .build = build_top, .observe = track_nodes, .event = &ev,
                     .on_crossing = log_crossing};
    ch_member_result r;
    ch_status st = ch_ensemble_run_member(&e, 0, &acc, &r);
    if (st)
        print_error("%s: %s\n", method->name, r.message);
    assert_int_equal(st, CH_OK);
    double worst = 0.0;
    for (int j = 0; j < acc.l.n; j++) {
        double exact = (PI / 6.0 + 2.0 * PI * j) / NU;
        worst = fmax(worst, fabs(acc.l.t[j] - exact));
        /* upward crossing of q = w / 2: p = w cos(pi / 6) there, within the interpolant's
         * bound on p (|p''''| <= w nu^4) plus the slope error times |dp/dt| <= w nu, plus twice
         * the nodal error */
        double nodal_p = 2.0 * acc.nd.worst / A_MOMENT;
        double time_err = fabs(acc.l.t[j] - exact);
        CH_ASSERT_NEAR(acc.l.p[j], W_PERP * cos(PI / 6.0),
                       pow(h, 4) * W_PERP * pow(NU, 4) / 384.0 + W_PERP * NU * time_err +
                           nodal_p + 1e-14);
    }
    *nodal_time = acc.nd.worst / (A_MOMENT * W_PERP * NU * cos(PI / 6.0));
    *count = acc.l.n;
    assert_int_equal(r.crossings, acc.l.n);
    return worst;
}

/* Every method: each crossing within the Hermite bound h^4 nu^3 / 384 (|q''''| = A w nu^4 / 2
 * and |dq/dt| = A w nu cos(pi / 6) at the root, ratio below nu^3) plus twice the method's nodal
 * error as a time (the basis has |h00| + |h01| = 1 and the slope terms add (4/27) h L e <= e for
 * h nu < 1.7). */
static void every_method_within_the_interpolant_bound(void **state)
{
    (void)state;
    const double h = 0.05, T = 40.0;
    const int expect = (int)floor((T * NU - PI / 6.0) / (2.0 * PI)) + 1;
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        ch_rigid_body_params p = {{A_MOMENT, A_MOMENT, C_MOMENT}, 0.0, {0, 0, 0}, 0, 0.0, 0};
        ch_error err;
        ch_rigid_body_init(&body, &p, &err);
        if (ch_method_supports(m, &body.system, &err))
            continue;
        double nodal_time;
        int count;
        double worst = section_error(m, h, T, &nodal_time, &count);
        assert_int_equal(count, expect);
        double bound = pow(h, 4) * pow(NU, 3) / 384.0 + 2.0 * nodal_time + 1e-13 * T;
        if (!(worst <= bound))
            print_error("%s: crossing error %.3e > bound %.3e (nodal %.3e)\n", m->name, worst,
                        bound, nodal_time);
        CH_ASSERT_LE(worst, bound);
    }
}

/* With rk8 (nodal error far below the interpolant's) the crossing error falls like h^4:
 * observed order by step halving in [3.5, 4.5] (the interpolant is cubic, O(h^4)). */
static void interpolant_is_fourth_order(void **state)
{
    (void)state;
    const ch_method *m = ch_method_find("rk8");
    assert_non_null(m);
    double hs[4] = {0.2, 0.1, 0.05, 0.025}, err[4];
    for (int i = 0; i < 4; i++) {
        double nodal_time;
        int count;
        err[i] = section_error(m, hs[i], 60.0, &nodal_time, &count);
        /* the method's own error must not be what is measured */
        CH_ASSERT_LE(10.0 * nodal_time, err[i]);
    }
    double slope = ch_test_order_slope(4, hs, err, 1e-14);
    if (!(slope >= 3.5 && slope <= 4.5))
        print_error("observed order %.3f (errors %.3e %.3e %.3e %.3e)\n", slope, err[0],
                    err[1], err[2], err[3]);
    assert_true(slope >= 3.5 && slope <= 4.5);
}

/* The direction filter and the bracketing check. */
static void direction_and_bracketing(void **state)
{
    (void)state;
    ch_event up = {g_q, NULL, +1}, down = {g_q, NULL, -1}, both = {g_q, NULL, 0};
    assert_true(ch_event_crossed(&up, -1.0, 0.5));
    assert_false(ch_event_crossed(&up, 1.0, -0.5));
    assert_true(ch_event_crossed(&down, 1.0, -0.5));
    assert_true(ch_event_crossed(&both, 1.0, -0.5));
    assert_true(ch_event_crossed(&up, -1.0, 0.0));
    /* a step starting on the surface was counted by the previous step */
    assert_false(ch_event_crossed(&both, 0.0, 1.0));
    assert_false(ch_event_crossed(&both, NAN, 1.0));
    ch_rigid_body_params p = {{A_MOMENT, A_MOMENT, C_MOMENT}, 0.0, {0, 0, 0}, 0, 0.0, 0};
    ch_error err = {0, ""};
    assert_int_equal(ch_rigid_body_init(&body, &p, &err), CH_OK);
    double x[4] = {1, 0, 0, 0}, y[3] = {0.7, 0.1, 3.0};
    ch_crossing c;
    assert_int_equal(ch_event_locate(&body.system, &up, 0.0, 0.1, x, y, 1.0, x, y, 2.0, &c,
                                     &err),
                     CH_EINVAL);
    assert_non_null(strstr(err.message, "do not bracket"));
    assert_int_equal(ch_event_locate(NULL, &up, 0.0, 0.1, x, y, -1.0, x, y, 2.0, &c, &err),
                     CH_ENULL);
}

/* ch_hermite reproduces a cubic exactly (it is the cubic interpolant). */
static void hermite_reproduces_cubics(void **state)
{
    (void)state;
    const double h = 0.7;
    double z0 = 1.0 - 2.0 * 0.0, z1, f0, f1;
    /* z(t) = 1 - 2 t + 3 t^2 - 0.5 t^3 on [0, h] */
    z1 = 1.0 - 2.0 * h + 3.0 * h * h - 0.5 * h * h * h;
    f0 = -2.0;
    f1 = -2.0 + 6.0 * h - 1.5 * h * h;
    for (int i = 0; i <= 10; i++) {
        double th = i / 10.0, t = th * h, out;
        ch_hermite(1, h, th, &z0, &f0, &z1, &f1, &out);
        /* a few rounding errors of O(1) terms */
        CH_ASSERT_NEAR(out, 1.0 - 2.0 * t + 3.0 * t * t - 0.5 * t * t * t, 1e-14);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hermite_reproduces_cubics),
        cmocka_unit_test(direction_and_bracketing),
        cmocka_unit_test(every_method_within_the_interpolant_bound),
        cmocka_unit_test(interpolant_is_fourth_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
