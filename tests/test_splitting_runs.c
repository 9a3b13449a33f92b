/* Splitting and composition methods over runs (docs/methods-splitting.md): reversibility of
 * the symmetric ones, invariants at round-off, every shipped scene. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "splitting_util.h"

/* ---- symmetry, invariants, scenes ----------------------------------------------------- */

static void symmetric_splittings_are_reversible(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (!is_splitting(m))
            continue;
        ch_stepper *s = make_stepper(m, &rb.system);
        double x[4], y[3], t = 0.0;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        assert_int_equal(ch_step(s, &t, 0.1, x, y), CH_OK);
        assert_int_equal(ch_step(s, &t, -0.1, x, y), CH_OK);
        double d = state_error(&rb.system, x, y, x0, y0);
        if (m->flags & CH_METHOD_SYMMETRIC) /* round-off of up to ~200 flows: 1e-14 */
            CH_ASSERT_LE(d, 1e-14);
        else /* Lie-Trotter: the error of the adjoint, O(h^2) */
            assert_true(d > 1e-6);
        ch_stepper_destroy(s);
    }
}

/* A short run of every splitting: the Casimir |gamma|^2, the area integral and |lambda|^2 stay
 * at round-off, a random walk of eps |y| ~ 1e-15 per flow over 1e4 steps of up to ~120 flows
 * (~1e-12); the 1e6-step runs are in test_splitting_long_*.c. */
static void invariants_at_round_off(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3], v0[8], v[8];
    ch_test_heavy_top(&rb, x0, y0);
    assert_int_equal(ch_system_invariants(&rb.system, 0.0, x0, y0, v0), CH_OK);
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (!is_splitting(m))
            continue;
        ch_stepper *s = make_stepper(m, &rb.system);
        double x[4], y[3], t = 0.0, worst[3] = {0, 0, 0};
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        for (int j = 0; j < 10000; j++) {
            assert_int_equal(ch_step(s, &t, 0.05, x, y), CH_OK);
            assert_int_equal(ch_system_invariants(&rb.system, t, x, y, v), CH_OK);
            worst[0] = fmax(worst[0], fabs(v[CH_RB_GAMMA_NORM]));
            worst[1] = fmax(worst[1], fabs(v[CH_RB_AREA] - v0[CH_RB_AREA]));
            worst[2] = fmax(worst[2], fabs(v[CH_RB_NORM]));
        }
        CH_ASSERT_LE(worst[0], 1e-12);
        CH_ASSERT_LE(worst[1], 1e-12);
        CH_ASSERT_LE(worst[2], 1e-12);
        ch_stepper_destroy(s);
    }
}

/* Every splitting runs every shipped scene (as `chetayev run --method NAME SCENE` does). */
static void every_scene_runs(void **state)
{
    (void)state;
    const char *dir = getenv("CH_SOURCE_DIR");
    if (!dir)
        skip();
    const char *scenes[] = {"heavy_top.ini", "free_body.ini", "lagrange_top.ini"};
    for (int f = 0; f < 3; f++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/scenes/%s", dir, scenes[f]);
        ch_scene sc;
        ch_error err = {0, ""};
        ch_status st = ch_scene_load(path, &sc, &err);
        if (st)
            print_error("%s\n", err.message);
        assert_int_equal(st, CH_OK);
        ch_rigid_body rb;
        double x[4], y[3];
        assert_int_equal(ch_rigid_body_init(&rb, &sc.body, NULL), CH_OK);
        for (int i = 0; i < ch_method_count(); i++) {
            const ch_method *m = ch_method_at(i);
            if (!is_splitting(m))
                continue;
            assert_int_equal(
                ch_rigid_body_state(&rb, sc.quaternion, sc.angular_velocity, x, y, NULL), CH_OK);
            ch_stepper *s = make_stepper(m, &rb.system);
            double t = 0.0;
            assert_int_equal(ch_integrate(s, &t, 1.0, sc.step, x, y, NULL), CH_OK);
            ch_stepper_destroy(s);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(symmetric_splittings_are_reversible),
        cmocka_unit_test(invariants_at_round_off),
        cmocka_unit_test(every_scene_runs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
