/* The model API's arguments as a user may get them wrong: an override list that is NULL with a
 * positive count, or a negative count, is a status and a message, not a crash or a silent
 * success, and the instance holds nothing to free; a start out of range is refused at build. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static const char scene[] = "[body]\ninertia = 1 2 3\n";

static void override_list_arguments(void **state)
{
    (void)state;
    ch_model_instance inst;
    ch_error err;
    const int counts[2] = {1, -1};
    const ch_status want[2] = {CH_ENULL, CH_EINVAL};
    const char *const said[2] = {"overrides is NULL", "negative"};
    const char *const one[1] = {"body.mass=2"};
    for (int c = 0; c < 2; c++) {
        memset(&inst, 0xab, sizeof inst);
        memset(&err, 0, sizeof err);
        assert_int_equal(ch_model_parse(scene, "a.ini", c ? one : NULL, counts[c], &inst, &err),
                         want[c]);
        assert_int_equal(err.status, want[c]);
        assert_non_null(strstr(err.message, said[c]));
        assert_null(inst.data);
        assert_null(inst.model);
        ch_model_instance_free(&inst);
    }
    /* and the same through ch_model_load, on a shipped scene */
    char path[512];
    const char *dir = getenv("CH_SOURCE_DIR");
    snprintf(path, sizeof path, "%s/scenes/heavy_top.ini", dir ? dir : ".");
    assert_int_equal(ch_model_load(path, NULL, 3, &inst, &err), CH_ENULL);
    assert_null(inst.data);
    assert_int_equal(ch_model_load(path, one, -2, &inst, &err), CH_EINVAL);
    assert_null(inst.data);
    /* NULL with zero overrides is the ordinary call */
    assert_int_equal(ch_model_load(path, NULL, 0, &inst, &err), CH_OK);
    ch_model_instance_free(&inst);
}

/* Every value finite and in its own range, but the start's energy overflows (|omega| = 1e200:
 * I omega^2 / 2 = 1e400): refused when built, naming the column, not at the first step. */
static void start_out_of_range(void **state)
{
    (void)state;
    ch_model_instance inst;
    ch_error err;
    const char *text = "[body]\ninertia = 1 2 3\n[initial]\nangular_velocity = 1e200 0 0\n";
    assert_int_equal(ch_model_parse(text, "huge.ini", NULL, 0, &inst, &err), CH_ENONFINITE);
    assert_non_null(strstr(err.message, "huge.ini: at the start energy = inf"));
    assert_null(inst.data);
    /* 1e150 squares to 1e300, still a number: built */
    const char *big = "[body]\ninertia = 1 2 3\n[initial]\nangular_velocity = 1e150 0 0\n";
    assert_int_equal(ch_model_parse(big, "big.ini", NULL, 0, &inst, &err), CH_OK);
    ch_model_instance_free(&inst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(override_list_arguments),
        cmocka_unit_test(start_out_of_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
