#include "testutil.h"

#include <math.h>
#include <stdio.h>

void ch_assert_near(double a, double b, double tol, const char *ea, const char *eb,
                    const char *file, int line)
{
    double d = fabs(a - b);
    if (!(d <= tol)) {
        char buf[512];
        snprintf(buf, sizeof buf, "%s = %.17g, %s = %.17g, |diff| = %.3e > tol %.3e", ea, a, eb,
                 b, d, tol);
        print_error("%s\n", buf);
        _fail(file, line);
    }
}

void ch_assert_le(double a, double b, const char *ea, const char *eb, const char *file, int line)
{
    if (!(a <= b)) {
        print_error("%s = %.17g is not <= %s = %.17g\n", ea, a, eb, b);
        _fail(file, line);
    }
}

void ch_assert_order(double p, double order, const char *ep, const char *file, int line)
{
    print_message("order fit %s = %.3f, claimed %g (%s:%d)\n", ep, p, order, file, line);
    if (!(order - 0.3 <= p && p <= order + 0.5)) {
        print_error("observed order %s = %.4g is outside [%g - 0.3, %g + 0.5]\n", ep, p, order,
                    order);
        _fail(file, line);
    }
}

static uint64_t rng_state = 88172645463325252ull;

void ch_test_seed(uint64_t seed) { rng_state = seed ? seed : 88172645463325252ull; }

double ch_test_uniform(double lo, double hi)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return lo + (hi - lo) * (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

void ch_test_random_quaternion(double q[4])
{
    double n2;
    do {
        for (int i = 0; i < 4; i++)
            q[i] = ch_test_uniform(-1.0, 1.0);
        n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    } while (n2 < 0.01 || n2 > 1.0);
    double n = sqrt(n2);
    for (int i = 0; i < 4; i++)
        q[i] /= n;
}

void ch_test_linear_fit(int n, const double *x, const double *y, double *slope,
                        double *slope_stderr)
{
    double sx = 0, sy = 0;
    for (int i = 0; i < n; i++) {
        sx += x[i];
        sy += y[i];
    }
    double mx = sx / n, my = sy / n, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
    }
    double b = sxy / sxx;
    double ss = 0;
    for (int i = 0; i < n; i++) {
        double r = y[i] - my - b * (x[i] - mx);
        ss += r * r;
    }
    *slope = b;
    if (slope_stderr)
        *slope_stderr = n > 2 ? sqrt(ss / (n - 2) / sxx) : NAN;
}

double ch_test_order_slope(int n, const double *h, const double *err, double floor)
{
    double lx[64], ly[64];
    int m = 0;
    for (int i = 0; i < n && m < 64; i++) {
        if (err[i] > floor && isfinite(err[i])) {
            lx[m] = log(h[i]);
            ly[m] = log(err[i]);
            m++;
        }
    }
    if (m < 3)
        return NAN;
    double s;
    ch_test_linear_fit(m, lx, ly, &s, NULL);
    return s;
}

double ch_test_max_diff(int n, const double *a, const double *b)
{
    double m = 0;
    for (int i = 0; i < n; i++) {
        double d = fabs(a[i] - b[i]);
        if (!(d <= m))
            m = d;
    }
    return m;
}

void ch_test_heavy_top(ch_rigid_body *rb, double x[4], double y[3])
{
    ch_scene sc;
    ch_scene_default(&sc);
    assert_int_equal(ch_rigid_body_init(rb, &sc.body, NULL), CH_OK);
    assert_int_equal(ch_rigid_body_state(rb, sc.quaternion, sc.angular_velocity, x, y, NULL),
                     CH_OK);
}

void ch_test_free_body(ch_rigid_body *rb, double x[4], double y[3])
{
    /* not a physical body (1 + 2/3 < 2): a classical test problem for the Euler equations */
    ch_rigid_body_params p = {{2.0, 1.0, 2.0 / 3.0}, 1.0, {0, 0, 0}, 0, 0.0, 1};
    assert_int_equal(ch_rigid_body_init(rb, &p, NULL), CH_OK);
    x[0] = 1;
    x[1] = x[2] = x[3] = 0;
    y[0] = cos(1.1);
    y[1] = 0;
    y[2] = sin(1.1);
}

void *ch_test_counting_alloc(void *ctx, size_t size)
{
    ch_test_counting *c = ctx;
    if (c->calls++ == c->fail_at)
        return NULL;
    c->live++;
    return test_malloc(size);
}

void ch_test_counting_release(void *ctx, void *p)
{
    ch_test_counting *c = ctx;
    c->live--;
    test_free(p);
}

ch_stepper *ch_test_stepper(const char *name, const ch_system *sys)
{
    ch_stepper *st = NULL;
    ch_error err = {0, ""};
    ch_status s = ch_stepper_create_by_name(name, sys, &st, &err);
    if (s)
        print_error("%s: %s\n", name, err.message);
    assert_int_equal(s, CH_OK);
    return st;
}

void ch_test_run_steps(ch_stepper *st, double T, long n, double *x, double *y)
{
    double t = 0.0, h = T / (double)n;
    for (long i = 0; i < n; i++) {
        ch_status s = ch_step(st, &t, h, x, y);
        if (s)
            print_error("%s\n", ch_stepper_message(st));
        assert_int_equal(s, CH_OK);
    }
}
