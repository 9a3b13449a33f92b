/* Scene files: every key, defaults, normalisation, and each kind of error with file:line:key. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static const char *full_scene =
    "; every key of this version\n"
    "[body]\n"
    "inertia = 1.5 2.5 3.5\n"
    "mass = 2\n"
    "center_of_mass = 0.1, -0.2, 0.3\n"
    "[gravity]\n"
    "g = 9.81\n"
    "[initial]\n"
    "quaternion = 2 0 0 0\n"
    "angular_velocity = 1 2 3\n"
    "[integrator]\n"
    "method = rk4-normalize\n"
    "step = 0.005\n"
    "duration = 2.5\n"
    "output_every = 7\n";

static void every_key(void **state)
{
    (void)state;
    ch_scene sc;
    ch_error err;
    assert_int_equal(ch_scene_parse(full_scene, "full.ini", &sc, &err), CH_OK);
    assert_true(sc.body.inertia[0] == 1.5 && sc.body.inertia[1] == 2.5 &&
                sc.body.inertia[2] == 3.5);
    assert_true(sc.body.mass == 2.0);
    assert_true(sc.body.center_of_mass[0] == 0.1 && sc.body.center_of_mass[1] == -0.2 &&
                sc.body.center_of_mass[2] == 0.3);
    assert_true(sc.body.gravity);
    assert_true(sc.body.g == 9.81);
    assert_true(sc.quaternion[0] == 1.0 && sc.quaternion[1] == 0.0);
    assert_true(sc.normalised);
    assert_true(sc.normalisation == 2.0);
    assert_true(sc.angular_velocity[2] == 3.0);
    assert_string_equal(sc.method, "rk4-normalize");
    assert_true(sc.step == 0.005 && sc.duration == 2.5);
    assert_int_equal(sc.output_every, 7);
}

/* Components far from unit size are normalised without |q|^2 overflowing or underflowing
 * (a fuzzer found 1e300 giving the zero quaternion). */
static void extreme_quaternions_normalise(void **state)
{
    (void)state;
    static const char *const texts[] = {
        "[body]\ninertia = 1 2 2\n[initial]\nquaternion = 0 1e300 0 0\n",
        "[body]\ninertia = 1 2 2\n[initial]\nquaternion = 0 -1e-200 0 0\n",
        "[body]\ninertia = 1 2 2\n[initial]\nquaternion = 0 1.7e308 1.7e308 0\n"};
    static const double expect[3][4] = {{0, 1, 0, 0}, {0, -1, 0, 0}, {0, 0.70710678118654752440, 0.70710678118654752440, 0}};
    for (int c = 0; c < 3; c++) {
        ch_scene sc;
        ch_error err;
        assert_int_equal(ch_scene_parse(texts[c], "q.ini", &sc, &err), CH_OK);
        assert_true(sc.normalised);
        for (int i = 0; i < 4; i++) /* one division by the largest entry, one by the norm */
            CH_ASSERT_NEAR(sc.quaternion[i], expect[c][i], 4 * DBL_EPSILON);
        CH_ASSERT_NEAR(ch_quat_norm2(sc.quaternion), 1.0, 4 * DBL_EPSILON);
    }
}

static void defaults_and_absent_effects(void **state)
{
    (void)state;
    ch_scene sc;
    assert_int_equal(ch_scene_parse("[body]\ninertia = 1 1 1\n", "min.ini", &sc, NULL), CH_OK);
    assert_false(sc.body.gravity); /* no [gravity] section: no gravity effect */
    assert_true(sc.quaternion[0] == 1.0);
    assert_false(sc.normalised);
    assert_string_equal(sc.method, "rk4");
    /* an empty [gravity] section enables gravity with the default g */
    assert_int_equal(ch_scene_parse("[body]\ninertia = 1 1 1\n[gravity]\n", "g.ini", &sc, NULL),
                     CH_OK);
    assert_true(sc.body.gravity);
    assert_true(sc.body.g == 9.81);
    ch_rigid_body rb;
    assert_int_equal(ch_rigid_body_init(&rb, &sc.body, NULL), CH_OK);
    assert_int_equal(rb.n_effects, 1);
    assert_string_equal(ch_rigid_body_effect_name(&rb, 0), "gravity");
}

/* Parses text expecting status st and a message containing each of the fragments. */
static void expect_error(const char *text, ch_status st, const char *frag1, const char *frag2)
{
    ch_scene sc;
    memset(&sc, 0x5a, sizeof sc);
    ch_scene before = sc;
    ch_error err = {0, ""};
    assert_int_equal(ch_scene_parse(text, "bad.ini", &sc, &err), st);
    if (!strstr(err.message, frag1) || (frag2 && !strstr(err.message, frag2))) {
        print_error("message '%s' lacks '%s' / '%s'\n", err.message, frag1, frag2 ? frag2 : "");
        fail();
    }
    assert_memory_equal(&sc, &before, sizeof sc); /* a rejected scene leaves the output alone */
}

static void missing_section(void **state)
{
    (void)state;
    expect_error("[initial]\nquaternion = 1 0 0 0\n", CH_EPARSE, "bad.ini: missing section [body]",
                 NULL);
    expect_error("[body]\nmass = 1\n", CH_EPARSE, "bad.ini:1:", "inertia");
}

static void bad_numbers(void **state)
{
    (void)state;
    expect_error("[body]\ninertia = 1 2\n", CH_EPARSE, "bad.ini:2: [body] inertia", "3 finite");
    expect_error("[body]\ninertia = 1 2 3 4\n", CH_EPARSE, "bad.ini:2: [body] inertia", NULL);
    expect_error("[body]\ninertia = 1 2 x\n", CH_EPARSE, "bad.ini:2:", NULL);
    expect_error("[body]\ninertia = 1 2 3\nmass = nan\n", CH_EPARSE, "bad.ini:3: [body] mass",
                 NULL);
    expect_error("[body]\ninertia = 1 2 3\n[gravity]\ng = 1e999\n", CH_EPARSE, "bad.ini:4:",
                 "[gravity] g");
    expect_error("[body]\ninertia = 1 2 3\n[integrator]\noutput_every = 2.5\n", CH_EPARSE,
                 "bad.ini:4: [integrator] output_every", "whole number");
    expect_error("[body]\ninertia = 1 2 3\n[integrator]\nstep = -1\n", CH_ESTEP,
                 "bad.ini:4: [integrator] step", NULL);
}

static void unknown_section_and_key(void **state)
{
    (void)state;
    expect_error("[body]\ninertia = 1 2 3\n\n[magnetism]\nB = 1\n", CH_EPARSE,
                 "bad.ini:4: [magnetism]", "unknown section");
    expect_error("[body]\ninertia = 1 2 3\ncolour = red\n", CH_EPARSE,
                 "bad.ini:3: [body] colour", "unknown key");
    expect_error("[body]\ninertia = 1 2 3\ninertia = 1 2 3\n", CH_EPARSE, "bad.ini:2:", "twice");
    expect_error("inertia = 1 2 3\n[body]\ninertia = 1 2 3\n", CH_EPARSE, "bad.ini:1:",
                 "outside any section");
    expect_error("[body]\ninertia = 1 2 3\nthis line has no separator\n", CH_EPARSE, "bad.ini:3:",
                 "malformed");
}

static void semantic_errors_name_their_key(void **state)
{
    (void)state;
    expect_error("[body]\nmass = 1\ninertia = 1 1 3\n", CH_EINERTIA, "bad.ini:3: [body] inertia",
                 "triangle");
    expect_error("[body]\ninertia = 1 2 3\n[initial]\nquaternion = 0 0 0 0\n", CH_EZEROQUAT,
                 "bad.ini:4: [initial] quaternion", NULL);
    expect_error("[body]\ninertia = 1 2 3\n[integrator]\nmethod = leapfrog9\n", CH_ENOMETHOD,
                 "bad.ini:4: [integrator] method", "leapfrog9");
    expect_error("[body]\ninertia = 2 1 0.5\nallow_nonphysical_inertia = maybe\n", CH_EPARSE,
                 "bad.ini:3:", "true or false");
    ch_scene sc;
    assert_int_equal(ch_scene_parse("[body]\ninertia = 2 1 0.5\nallow_nonphysical_inertia = true\n",
                                    "ok.ini", &sc, NULL),
                     CH_OK);
}

/* The shipped scenes load and describe what their comments say. */
static void shipped_scenes_load(void **state)
{
    (void)state;
    const char *dir = getenv("CH_SOURCE_DIR");
    assert_non_null(dir);
    const char *names[] = {"heavy_top.ini", "free_body.ini", "lagrange_top.ini"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/scenes/%s", dir, names[i]);
        ch_scene sc;
        ch_error err = {0, ""};
        ch_status st = ch_scene_load(path, &sc, &err);
        if (st)
            print_error("%s\n", err.message);
        assert_int_equal(st, CH_OK);
        assert_false(sc.normalised); /* written with 17 digits: unit to round-off */
        ch_rigid_body rb;
        assert_int_equal(ch_rigid_body_init(&rb, &sc.body, NULL), CH_OK);
        if (i == 1)
            assert_int_equal(rb.n_effects, 0);
        if (i == 2)
            assert_true(rb.cases & CH_RB_LAGRANGE);
    }
    /* the shipped heavy top is the built-in default */
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/heavy_top.ini", dir);
    ch_scene a, b;
    ch_scene_load(path, &a, NULL);
    ch_scene_default(&b);
    for (int i = 0; i < 4; i++)
        CH_ASSERT_NEAR(a.quaternion[i], b.quaternion[i], 2e-16); /* 17 digits: within an ulp */
    for (int i = 0; i < 3; i++)
        CH_ASSERT_NEAR(a.angular_velocity[i], b.angular_velocity[i], 1e-16);
    ch_error err;
    assert_int_equal(ch_scene_load("/nonexistent/dir/none.ini", &a, &err), CH_EIO);
    assert_non_null(strstr(err.message, "none.ini"));
}

/* Line ends and marks that editors write: CRLF, a UTF-8 byte-order mark, inline comments. Each
 * reads the same scene as the plain text. */
static void crlf_bom_and_inline_comments(void **state)
{
    (void)state;
    static const char *const texts[] = {
        "[body]\r\ninertia = 1.5 2.5 3.5\r\nmass = 2\r\n[integrator]\r\noutput_every = 7\r\n",
        "\xEF\xBB\xBF[body]\ninertia = 1.5 2.5 3.5\nmass = 2\n[integrator]\noutput_every = 7\n",
        "[body] ; the body\ninertia = 1.5 2.5 3.5 ; A B C\nmass = 2 ; kg\n[integrator]\n"
        "output_every = 7 ; rows\n"};
    for (int c = 0; c < 3; c++) {
        ch_scene sc;
        ch_error err = {0, ""};
        ch_status st = ch_scene_parse(texts[c], "edit.ini", &sc, &err);
        if (st)
            print_error("case %d: %s\n", c, err.message);
        assert_int_equal(st, CH_OK);
        assert_true(sc.body.inertia[0] == 1.5 && sc.body.inertia[1] == 2.5 &&
                    sc.body.inertia[2] == 3.5);
        assert_true(sc.body.mass == 2.0);
        assert_int_equal(sc.output_every, 7);
    }
    /* and the line numbers of errors count CRLF lines and the BOM's line as lines */
    expect_error("[body]\r\ninertia = 1 2 3\r\ncolour = red\r\n", CH_EPARSE,
                 "bad.ini:3: [body] colour", "unknown key");
    expect_error("\xEF\xBB\xBF[body]\ninertia = 1 2 3\ncolour = red\n", CH_EPARSE,
                 "bad.ini:3: [body] colour", "unknown key");
}

/* What inih would misread is refused, naming the line: an indented line (inih's multi-line
 * mode would append it to the previous value: "mass: given twice" or a wrong value), a line
 * beyond inih's 200-byte buffer (the rest would be read as a line of its own: a comment's tail
 * could become a key), and more entries than the duplicate check holds. */
static void misread_lines_are_refused(void **state)
{
    (void)state;
    expect_error("[body]\ninertia = 1 2 3\n  mass = 2\n", CH_EPARSE, "bad.ini:3:", "indented");
    expect_error("[body]\ninertia = 1 2\n  3\n", CH_EPARSE, "bad.ini:3:", "indented");
    /* an indented comment stays a comment */
    ch_scene sc;
    assert_int_equal(ch_scene_parse("[body]\ninertia = 1 2 3\n   ; note\nmass = 2\n", "ok.ini",
                                    &sc, NULL),
                     CH_OK);
    assert_true(sc.body.mass == 2.0);
    /* a comment of 200 characters whose tail reads "mass = 5" */
    char text[512];
    int n = snprintf(text, sizeof text, "[body]\ninertia = 1 2 3\n; ");
    memset(text + n, 'x', 200);
    snprintf(text + n + 200, sizeof text - (size_t)n - 200, " mass = 5\n");
    expect_error(text, CH_EPARSE, "bad.ini:3:", "longer than 198");
    /* 198 characters still fit */
    n = snprintf(text, sizeof text, "[body]\ninertia = 1 2 3\n;");
    memset(text + n, 'x', 197);
    snprintf(text + n + 197, sizeof text - (size_t)n - 197, "\nmass = 5\n");
    assert_int_equal(ch_scene_parse(text, "ok.ini", &sc, NULL), CH_OK);
    assert_true(sc.body.mass == 5.0);
    /* 130 empty [gravity] headers, then a duplicate key: the scene text has no fixed table
     * (before, entries past 128 were not recorded: the duplicate passed, [body] read as
     * missing), so the duplicate is named at its own line */
    static char many[4096];
    many[0] = '\0';
    for (int i = 0; i < 130; i++)
        strcat(many, "[gravity]\n");
    strcat(many, "[body]\ninertia = 1 2 3\nmass = 2\nmass = 3\n");
    expect_error(many, CH_EPARSE, "bad.ini:133:", "given twice");
    /* and among fewer entries */
    many[0] = '\0';
    for (int i = 0; i < 120; i++)
        strcat(many, "[gravity]\n");
    strcat(many, "[body]\ninertia = 1 2 3\nmass = 2\nmass = 3\n");
    expect_error(many, CH_EPARSE, "bad.ini:123:", "given twice");
}

/* Edge values of the file and the run: an empty file, output_every = 0, a negative duration,
 * a zero duration (valid: only the initial row). */
static void empty_file_and_run_edges(void **state)
{
    (void)state;
    expect_error("", CH_EPARSE, "bad.ini", "missing section [body]");
    expect_error("\n\n; only comments\n", CH_EPARSE, "bad.ini", "missing section [body]");
    expect_error("[body]\ninertia = 1 2 3\n[integrator]\noutput_every = 0\n", CH_EPARSE,
                 "bad.ini:4: [integrator] output_every", ">= 1");
    expect_error("[body]\ninertia = 1 2 3\n[integrator]\nduration = -1\n", CH_EPARSE,
                 "bad.ini:4: [integrator] duration", "negative");
    expect_error("[body]\ninertia = 1 2 3\n[integrator]\nduration = -0.0001\n", CH_EPARSE,
                 "bad.ini:4: [integrator] duration", "negative");
    ch_scene sc;
    assert_int_equal(ch_scene_parse("[body]\ninertia = 1 2 3\n[integrator]\nduration = 0\n",
                                    "ok.ini", &sc, NULL),
                     CH_OK);
    assert_true(sc.duration == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_key),
        cmocka_unit_test(extreme_quaternions_normalise),
        cmocka_unit_test(defaults_and_absent_effects),
        cmocka_unit_test(missing_section),
        cmocka_unit_test(bad_numbers),
        cmocka_unit_test(unknown_section_and_key),
        cmocka_unit_test(semantic_errors_name_their_key),
        cmocka_unit_test(shipped_scenes_load),
        cmocka_unit_test(crlf_bom_and_inline_comments),
        cmocka_unit_test(misread_lines_are_refused),
        cmocka_unit_test(empty_file_and_run_edges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
