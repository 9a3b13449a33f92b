/* Scene text as a user's editor writes it: a UTF-8 byte-order mark before the first section, and
 * lines longer than inih reads at once (INI_MAX_LINE), which inih would split into a second
 * line read as a key, a continuation or a malformed line at a wrong line number. */
#include <stdio.h>
#include <string.h>

#include "testutil.h"

/* A byte-order mark is not part of the first line: the section it precedes is there. */
static void byte_order_mark(void **state)
{
    (void)state;
    ch_scene_text *t = NULL;
    ch_error err;
    const char *text = "\xef\xbb\xbf[body]\ninertia = 1 2 3\n";
    assert_int_equal(ch_scene_text_parse(text, "bom.ini", &t, &err), CH_OK);
    assert_true(ch_scene_text_has(t, "body", NULL));
    assert_int_equal(ch_scene_text_line(t, "body", NULL), 1);
    assert_int_equal(ch_scene_text_line(t, "body", "inertia"), 2);
    ch_scene_text_free(t);
    ch_model_instance inst;
    memset(&inst, 0, sizeof inst);
    assert_int_equal(ch_model_parse(text, "bom.ini", NULL, 0, &inst, &err), CH_OK);
    ch_model_instance_free(&inst);
}

/* A line longer than inih's buffer, comment or key, is refused at its own line, by length. */
static void long_lines(void **state)
{
    (void)state;
    char text[1024], pad[400];
    memset(pad, 'w', sizeof pad - 1);
    pad[sizeof pad - 1] = '\0';
    const char *forms[2] = {"[body]\n; %s mass = 3\ninertia = 1 2 3\n",
                            "[body]\ninertia = 1 2 3\nmass = 1 ; %s\n"};
    const int lines[2] = {2, 3};
    for (int f = 0; f < 2; f++) {
        snprintf(text, sizeof text, forms[f], pad);
        ch_scene_text *t = NULL;
        ch_error err;
        assert_int_equal(ch_scene_text_parse(text, "long.ini", &t, &err), CH_EPARSE);
        assert_null(t);
        char want[64];
        snprintf(want, sizeof want, "long.ini:%d: line longer than", lines[f]);
        assert_non_null(strstr(err.message, want));
    }
    /* the longest line inih reads whole is accepted as it is */
    char key[256];
    memset(key, '1', sizeof key);
    const int room = CH_SCENE_MAX_LINE - (int)strlen("mass = ");
    key[room] = '\0';
    snprintf(text, sizeof text, "[body]\nmass = %s\n", key);
    assert_int_equal((int)strlen(strchr(text, 'm')) - 1, CH_SCENE_MAX_LINE);
    ch_scene_text *t = NULL;
    ch_error err;
    assert_int_equal(ch_scene_text_parse(text, "edge.ini", &t, &err), CH_OK);
    assert_string_equal(ch_scene_text_value(t, "body", "mass"), key);
    ch_scene_text_free(t);
}

/* A key or section name longer than the reader holds is refused at its line; it used to be cut
 * and then reported as "(override body.kkk...)" with no line. The longest that fits is read. */
static void long_names(void **state)
{
    (void)state;
    char name[64], text[256];
    memset(name, 'k', sizeof name - 1);
    name[sizeof name - 1] = '\0';
    const char *forms[2] = {"[body]\ninertia = 1 2 3\n%s = 1\n", "[body]\n[%s]\nx = 1\n"};
    const char *said[2] = {"long.ini:3: key name", "long.ini:2: section name"};
    for (int f = 0; f < 2; f++) {
        snprintf(text, sizeof text, forms[f], name);
        ch_scene_text *t = NULL;
        ch_error err;
        assert_int_equal(ch_scene_text_parse(text, "long.ini", &t, &err), CH_EPARSE);
        assert_null(t);
        assert_non_null(strstr(err.message, said[f]));
        assert_non_null(strstr(err.message, "longer than 47"));
    }
    name[47] = '\0';
    snprintf(text, sizeof text, forms[0], name);
    ch_scene_text *t = NULL;
    ch_error err;
    assert_int_equal(ch_scene_text_parse(text, "fits.ini", &t, &err), CH_OK);
    assert_int_equal(ch_scene_text_line(t, "body", name), 3);
    ch_scene_text_free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(byte_order_mark),
        cmocka_unit_test(long_lines),
        cmocka_unit_test(long_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
