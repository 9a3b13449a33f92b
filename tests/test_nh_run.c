/* `chetayev run` end to end on the non-holonomic scenes (issue 12's acceptance): the program's
 * last CSV row at the scenes' own settings (rk8, h = 1e-3, T = 10) against the row of the
 * closed form at T, column by column, within 1e-9; the header names the columns. The
 * program's path comes from CH_CLI (tests/labels.cmake). */
#define _POSIX_C_SOURCE 200809L /* popen */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static void run_scene(const char *name, const char *const *required)
{
    const char *cli = getenv("CH_CLI"), *src = getenv("CH_SOURCE_DIR");
    assert_non_null(cli);
    char path[1024], cmd[2200], line[4096], last[4096] = "", header[4096] = "";
    snprintf(path, sizeof path, "%s/scenes/%s.ini", src ? src : ".", name);
    snprintf(cmd, sizeof cmd, "'%s' run '%s' --every 100000", cli, path);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    while (fgets(line, sizeof line, p)) {
        if (!header[0])
            snprintf(header, sizeof header, "%s", line);
        else
            snprintf(last, sizeof last, "%s", line);
    }
    assert_int_equal(pclose(p), 0);
    for (int i = 0; required[i]; i++) {
        char col[64];
        snprintf(col, sizeof col, ",%s,", required[i]);
        char padded[4200];
        snprintf(padded, sizeof padded, ",%s", header);
        padded[strcspn(padded, "\n")] = ',';
        assert_non_null(strstr(padded, col));
    }
    assert_int_equal(strncmp(header, "t,", 2), 0);

    ch_model_instance inst;
    assert_int_equal(ch_model_load(path, NULL, 0, &inst, NULL), CH_OK);
    double v[CH_MODEL_MAX_COLUMNS + 1], ref[CH_MODEL_MAX_COLUMNS], x[CH_MAX_N], y[CH_MAX_K];
    char *s = last;
    for (int i = 0; i <= inst.n_columns; i++) {
        char *end;
        v[i] = strtod(s, &end);
        assert_true(end != s);
        s = *end == ',' ? end + 1 : end;
    }
    const double T = inst.t0 + inst.run.duration;
    CH_ASSERT_NEAR(v[0], T, 0.0); /* the driver lands on T */
    assert_int_equal(ch_model_reference(&inst, T, x, y), CH_OK);
    assert_int_equal(ch_model_row(&inst, T, x, y, ref), CH_OK);
    /* rk8 at h = 1e-3 over 1e4 steps: round-off ~ 1e-12; the bound. The CSV's %.17g
     * round-trips exactly. */
    for (int i = 0; i < inst.n_columns; i++)
        CH_ASSERT_NEAR(v[i + 1], ref[i], 1e-9);
    ch_model_instance_free(&inst);
}

static void sleigh(void **state)
{
    (void)state;
    static const char *const cols[] = {"x", "y", "theta", "v", "omega", "energy", NULL};
    run_scene("chaplygin_sleigh", cols);
}

static void disk(void **state)
{
    (void)state;
    static const char *const cols[] = {"x",         "y",       "phi",    "theta",
                                       "theta_dot", "phi_dot", "energy", NULL};
    run_scene("rolling_disk", cols);
}

static void appell_hamel(void **state)
{
    (void)state;
    static const char *const cols[] = {"x", "y", "z", "vx", "vy", "energy", NULL};
    run_scene("appell_hamel", cols);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sleigh),
        cmocka_unit_test(disk),
        cmocka_unit_test(appell_hamel),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
