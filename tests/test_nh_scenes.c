/* The non-holonomic scenes through the model descriptor: scenes/chaplygin_sleigh.ini,
 * rolling_disk.ini and appell_hamel.ini built by ch_model_load and run as `chetayev run` runs
 * them (their [integrator]: rk8, h = 1e-3, T = 10) match the models' closed forms within the
 * issue's 1e-9; the hand-written right-hand sides (an independent transcription in ordinary
 * coordinates) agree with the reduced Hamel equations; bad values are reported at their key. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static const char *const scenes[] = {"chaplygin_sleigh", "rolling_disk", "appell_hamel"};
/* with a hand-written right-hand side: those and the holonomic non-linear one */
static const char *const hand_scenes[] = {"chaplygin_sleigh", "rolling_disk", "appell_hamel",
                                          "quasi_particle", "suslov"};

static void load(const char *name, ch_model_instance *inst)
{
    char path[1024];
    const char *dir = getenv("CH_SOURCE_DIR");
    snprintf(path, sizeof path, "%s/scenes/%s.ini", dir ? dir : ".", name);
    ch_error err = {0, "", ""};
    ch_status st = ch_model_load(path, NULL, 0, inst, &err);
    if (st)
        print_error("%s\n", err.message);
    assert_int_equal(st, CH_OK);
    assert_string_equal(inst->model->name, name);
}

static void scenes_match_closed_forms(void **state)
{
    (void)state;
    for (size_t c = 0; c < sizeof scenes / sizeof scenes[0]; c++) {
        ch_model_instance inst;
        load(scenes[c], &inst);
        const ch_system *s = inst.system;
        assert_string_equal(inst.run.method, "rk8");
        double x[CH_MAX_N], y[CH_MAX_K], xr[CH_MAX_N], yr[CH_MAX_K], t = inst.t0;
        memcpy(x, inst.x0, sizeof x);
        memcpy(y, inst.y0, sizeof y);
        ch_stepper *st;
        assert_int_equal(ch_stepper_create_by_name(inst.run.method, s, &st, NULL), CH_OK);
        assert_int_equal(ch_integrate(st, &t, inst.run.duration, inst.run.step, x, y, NULL),
                         CH_OK);
        assert_int_equal(ch_model_reference(&inst, t, xr, yr), CH_OK);
        /* rk8 at h = 1e-3: truncation ~ 1e-24 per step, round-off of 1e4 steps ~ 1e-12; the
         * issue's acceptance bound */
        CH_ASSERT_SMALL(ch_test_max_diff(s->n, x, xr), 1e-9);
        CH_ASSERT_SMALL(ch_test_max_diff(s->k, y, yr), 1e-9);
        double v[CH_MODEL_MAX_COLUMNS];
        assert_int_equal(ch_model_row(&inst, t, x, y, v), CH_OK);
        for (int i = 0; i < inst.n_columns; i++)
            assert_true(isfinite(v[i]));
        ch_stepper_destroy(st);
        ch_model_instance_free(&inst);
    }
}

/* The Hamel right-hand side (3.17 with the constrained momenta) against the equations written
 * out by hand, at the start and 20 random states: both round a handful of products, so they
 * agree to a few ulps of the state's scale. */
static void hand_rhs_agrees(void **state)
{
    (void)state;
    ch_test_seed(12);
    for (size_t c = 0; c < sizeof hand_scenes / sizeof hand_scenes[0]; c++) {
        ch_model_instance inst;
        load(hand_scenes[c], &inst);
        const ch_system *s = inst.system;
        const int n = s->n, k = s->k;
        for (int trial = 0; trial <= 20; trial++) {
            double z[CH_MAX_N + CH_MAX_K], dz[CH_MAX_N + CH_MAX_K], dx[CH_MAX_N], dy[CH_MAX_K];
            memcpy(z, inst.x0, sizeof(double) * n);
            memcpy(z + n, inst.y0, sizeof(double) * k);
            for (int i = 0; i < n + k && trial; i++)
                z[i] += ch_test_uniform(-0.5, 0.5);
            assert_int_equal(ch_model_hand_rhs(&inst, 0.0, z, dz), CH_OK);
            assert_int_equal(ch_system_rhs(s, 0.0, z, z + n, dx, dy), CH_OK);
            double scale = 1.0;
            for (int i = 0; i < n + k; i++)
                scale = fmax(scale, fabs(dz[i]));
            CH_ASSERT_SMALL(ch_test_max_diff(n, dx, dz), 8 * DBL_EPSILON * scale);
            CH_ASSERT_SMALL(ch_test_max_diff(k, dy, dz + n), 8 * DBL_EPSILON * scale);
        }
        ch_model_instance_free(&inst);
    }
}

static void expect_error(const char *text, const char *where)
{
    ch_model_instance inst;
    ch_error err = {0, "", ""};
    assert_int_not_equal(ch_model_parse(text, "bad.ini", NULL, 0, &inst, &err), CH_OK);
    if (!strstr(err.message, where))
        print_error("'%s' does not name '%s'\n", err.message, where);
    assert_non_null(strstr(err.message, where));
}

static void bad_values_named(void **state)
{
    (void)state;
    expect_error("[model]\ntype = chaplygin_sleigh\n[sleigh]\nmass = 0\n",
                 "bad.ini:4: [sleigh] mass");
    expect_error("[model]\ntype = chaplygin_sleigh\n[sleigh]\nmass = 1\ninertia = -2\n",
                 "bad.ini:5: [sleigh] inertia");
    expect_error("[model]\ntype = rolling_disk\n[disk]\nradius = 1\ninertia = 1\n",
                 "bad.ini:5: [disk] inertia");
    expect_error("[model]\ntype = rolling_disk\n[disk]\nradius = 0\n",
                 "bad.ini:4: [disk] radius");
    expect_error("[model]\ntype = appell_hamel\n[particle]\ng = -1\n",
                 "bad.ini:4: [particle] g");
    expect_error("[model]\ntype = appell_hamel\n[particle]\n[initial]\nvelocity = 0 0\n",
                 "bad.ini:5: [initial] velocity");
    expect_error("[model]\ntype = appell_hamel\n[particle]\nwrong = 1\n", "wrong");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(scenes_match_closed_forms),
        cmocka_unit_test(hand_rhs_agrees),
        cmocka_unit_test(bad_values_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
