/* The fixed-step driver and its edges: one step count for any t0 (ch_step_count), times
 * t0 + i h, the stepper's message after a call that takes no step, the constraint message of a
 * user system, and ch_system_rhs allocating nothing. */
#include <math.h>
#include <string.h>

#include "testutil.h"

static void step_count_cases(void **state)
{
    (void)state;
    static const struct {
        double t0, t1, h;
        long n;
    } cases[] = {
        {0.0, 10.0, 1.0, 10},
        {1e16, 1e16 + 10.0, 1.0, 10}, /* h below nothing, the span exact */
        {1e16, 1e16 + 10.0, 0.5, 20}, /* h below the spacing of doubles at t0 (2) */
        {0.0, 0.1 + 0.2, 0.1, 3},     /* 0.30000000000000004 / 0.1 = 3.0000000000000004 */
        {0.0, 0.35, 0.1, 4},          /* a real fraction of a step is a step */
        {0.0, 1e13 + 5.0, 1.0, 10000000000005L}, /* the former ratio (1 - 1e-12): 1e13 - 5 */
        {5.0, -5.0, 1.0, 10},         /* backwards: the same count */
        {3.0, 3.0, 0.1, 0},
        {0.0, 1e-30, 1.0, 1}, /* any span is at least one step */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        long n = -1;
        assert_int_equal(ch_step_count(cases[i].t0, cases[i].t1, cases[i].h, &n), CH_OK);
        if (n != cases[i].n)
            fail_msg("case %zu: %ld steps from %.17g to %.17g by %g, expected %ld", i, n,
                     cases[i].t0, cases[i].t1, cases[i].h, cases[i].n);
    }
    long n;
    assert_int_equal(ch_step_count(0.0, 1.0, 0.0, &n), CH_ESTEP);
    assert_int_equal(ch_step_count(0.0, 1.0, -1.0, &n), CH_ESTEP);
    assert_int_equal(ch_step_count(0.0, 1.0, NAN, &n), CH_ESTEP);
    assert_int_equal(ch_step_count(0.0, 1e300, 1e-300, &n), CH_ESTEP);
    assert_int_equal(ch_step_count(0.0, INFINITY, 1.0, &n), CH_ENONFINITE);
    assert_int_equal(ch_step_count(0.0, 1.0, 1.0, NULL), CH_ENULL);
}

typedef struct times {
    int count;
    double t[32];
} times;

static int record(void *ctx, double t, const double *x, const double *y)
{
    (void)x, (void)y;
    times *r = ctx;
    if (r->count < 32)
        r->t[r->count] = t;
    r->count++;
    return 0;
}

/* From t0 = 1e16 by h = 0.5 to t0 + 10: 20 steps, the observer at t0 + i h (as rounded) and
 * at t1; the last step from the count. Before, ti = t0 + 19 h rounded to t1 and the last step
 * t1 - ti was 0: CH_ESTEP after 19 steps. */
static void large_t0(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    const double hs[2] = {1.0, 0.5};
    const long expect[2] = {10, 20};
    for (int k = 0; k < 2; k++) {
        ch_stepper *st = NULL;
        assert_int_equal(ch_stepper_create_by_name("rk4", &rb.system, &st, NULL), CH_OK);
        double xs[4], ys[3], t = 1e16;
        memcpy(xs, x, sizeof xs);
        memcpy(ys, y, sizeof ys);
        times r = {0};
        ch_observer obs = {record, &r, 1};
        ch_status s = ch_integrate(st, &t, 1e16 + 10.0, hs[k], xs, ys, &obs);
        if (s != CH_OK)
            fail_msg("h = %g: %s", hs[k], ch_stepper_message(st));
        assert_true(ch_stepper_counters(st)->steps == (unsigned long)expect[k]);
        assert_int_equal(r.count, expect[k] + 1);
        for (int i = 0; i < r.count - 1; i++)
            assert_true(r.t[i] == 1e16 + (double)i * hs[k]);
        assert_true(r.t[r.count - 1] == 1e16 + 10.0);
        assert_true(t == 1e16 + 10.0);
        ch_stepper_destroy(st);
    }
}

/* A successful call that takes no step clears an earlier failure's message. */
static void message_cleared_without_steps(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3], t = 0.0;
    ch_test_heavy_top(&rb, x, y);
    ch_stepper *st = NULL;
    assert_int_equal(ch_stepper_create_by_name("rk4", &rb.system, &st, NULL), CH_OK);
    assert_int_equal(ch_integrate(st, &t, 1.0, -0.1, x, y, NULL), CH_ESTEP);
    assert_true(ch_stepper_message(st)[0] != '\0');
    assert_int_equal(ch_integrate(st, &t, t, 0.1, x, y, NULL), CH_OK);
    assert_string_equal(ch_stepper_message(st), "");
    ch_stepper_destroy(st);
}

/* The constraint message names the constraint and the system, and guesses no quaternion. */
static void constraint_message_is_generic(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    ch_system user = rb.system;
    user.name = "my system";
    user.constraint_names = NULL;
    x[0] *= 1.1;
    ch_error err;
    assert_int_equal(ch_state_validate(&user, x, y, 1e-12, &err), CH_ENOTUNIT);
    assert_non_null(strstr(err.message, "constraint 0 of my system"));
    assert_null(strstr(err.message, "quaternion"));
    static const char *const names[1] = {"|x|^2 - 1"};
    user.constraint_names = names;
    assert_int_equal(ch_state_validate(&user, x, y, 1e-12, &err), CH_ENOTUNIT);
    assert_non_null(strstr(err.message, "|x|^2 - 1 of my system"));
    /* the rigid body names its own */
    assert_int_equal(ch_state_validate(&rb.system, x, y, 1e-12, &err), CH_ENOTUNIT);
    assert_non_null(strstr(err.message, "unit quaternion"));
}

static int structure_cb(void *ctx, double t, const double *x, const double *eta, double *c,
                        double *c0)
{
    (void)t, (void)x, (void)eta, (void)c0;
    memcpy(c, ((ch_rigid_body *)ctx)->system.structure_constants, 27 * sizeof(double));
    return 0;
}

/* system.h: ch_system_rhs allocates nothing, also with a structure callback (whose k^3 table
 * it used to allocate on every call): with every allocation failing it still succeeds, and it
 * gives the constant table's bits. */
static void rhs_allocates_nothing(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3], dx[4], dy[3], dx1[4], dy1[3];
    ch_test_heavy_top(&rb, x, y);
    ch_system closed = rb.system;
    closed.structure_constants = NULL;
    closed.structure = structure_cb;
    assert_int_equal(ch_system_rhs(&rb.system, 0.0, x, y, dx1, dy1), CH_OK);
    ch_test_counting c = {0, 0, 0};
    ch_allocator failing = {ch_test_counting_alloc, ch_test_counting_release, &c};
    ch_set_allocator(&failing);
    ch_status s1 = ch_system_rhs(&closed, 0.0, x, y, dx, dy);
    ch_set_allocator(NULL);
    assert_int_equal(s1, CH_OK);
    assert_int_equal(c.calls, 0);
    for (int i = 0; i < 4; i++)
        assert_true(dx[i] == dx1[i]);
    for (int s = 0; s < 3; s++)
        CH_ASSERT_NEAR(dy[s], dy1[s], 1e-15); /* the same sum, dense instead of cross product */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(step_count_cases),
        cmocka_unit_test(large_t0),
        cmocka_unit_test(message_cleared_without_steps),
        cmocka_unit_test(constraint_message_is_generic),
        cmocka_unit_test(rhs_allocates_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
