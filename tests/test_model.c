/* The model descriptor: the registry, scene text and overrides, errors that name their key,
 * the rigid body through the descriptor equal to ch_scene_*, and the read-only rule: stepping
 * leaves a model's memory bit-identical, and two threads stepping on one system each get the
 * bits of a single thread. */
#include <dirent.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static void scene_path(char *path, size_t len, const char *name)
{
    const char *dir = getenv("CH_SOURCE_DIR");
    snprintf(path, len, "%s/scenes/%s", dir ? dir : ".", name);
}

static void registry_lists_the_models(void **state)
{
    (void)state;
    assert_true(ch_model_count() >= 2);
    assert_ptr_equal(ch_model_find("rigid_body"), ch_model_at(0));
    assert_non_null(ch_model_find("spherical_pendulum"));
    assert_null(ch_model_find("no_such_model"));
    assert_null(ch_model_at(ch_model_count()));
    for (int i = 0; i < ch_model_count(); i++) {
        const ch_model *m = ch_model_at(i);
        assert_ptr_equal(ch_model_find(m->name), m);
        assert_non_null(m->keys);
        assert_true(m->build && m->row && m->data_size > 0);
        ch_model_instance inst;
        ch_error err = {0, "", ""};
        if (m->build_default) {
            assert_int_equal(ch_model_default(m->name, &inst, &err), CH_OK);
            assert_true(inst.n_columns > 0 && inst.n_columns <= CH_MODEL_MAX_COLUMNS);
            ch_model_instance_free(&inst);
        }
    }
}

/* A scene without [model] is a rigid body; with type = rigid_body it is the same one. */
static void model_section_defaults_to_the_rigid_body(void **state)
{
    (void)state;
    const char *body = "[body]\ninertia = 1 2 3\n[gravity]\ng = 2\n[initial]\n"
                       "quaternion = 1 0.1 0 0\nangular_velocity = 1 2 3\n";
    char with[512];
    snprintf(with, sizeof with, "[model]\ntype = rigid_body\n%s", body);
    ch_model_instance a, b;
    ch_error err = {0, "", ""};
    assert_int_equal(ch_model_parse(body, "a.ini", NULL, 0, &a, &err), CH_OK);
    assert_int_equal(ch_model_parse(with, "b.ini", NULL, 0, &b, &err), CH_OK);
    assert_ptr_equal(a.model, ch_model_find("rigid_body"));
    assert_memory_equal(a.x0, b.x0, sizeof a.x0);
    assert_memory_equal(a.y0, b.y0, sizeof a.y0);
    /* and the public rigid-body scene path gives the same start */
    ch_scene sc;
    ch_rigid_body rb;
    double x[4], y[3];
    assert_int_equal(ch_scene_parse(body, "c.ini", &sc, &err), CH_OK);
    assert_int_equal(ch_scene_model(&sc, &rb, x, y, &err), CH_OK);
    assert_memory_equal(a.x0, x, sizeof x);
    assert_memory_equal(a.y0, y, sizeof y);
    assert_true(strstr(a.notice, "normalised") != NULL); /* |q| = 1.005 */
    ch_model_instance_free(&a);
    ch_model_instance_free(&b);
    /* a pendulum scene is not a ch_scene */
    assert_int_equal(ch_scene_parse("[model]\ntype = spherical_pendulum\n[pendulum]\n", "p.ini",
                                    &sc, &err),
                     CH_EINVAL);
    assert_true(strstr(err.message, "p.ini:2: [model] type") != NULL);
    assert_int_equal(ch_model_parse("[model]\ntype = gyrostat\n", "g.ini", NULL, 0, &a, &err),
                     CH_EINVAL);
    assert_true(strstr(err.message, "g.ini:2: [model] type: unknown model 'gyrostat'") != NULL);
    assert_true(strstr(err.message, "spherical_pendulum") != NULL); /* lists the known ones */
}

/* Overrides replace or add keys before the build; unknown sections and keys are errors that
 * name them; a copy is independent of its original. */
static void overrides_and_copies(void **state)
{
    (void)state;
    const char *text = "[body]\ninertia = 1 2 3\nmass = 1\n[gravity]\n";
    ch_scene_text *t, *c;
    ch_error err = {0, "", ""};
    assert_int_equal(ch_scene_text_parse(text, "o.ini", &t, &err), CH_OK);
    assert_int_equal(ch_scene_text_copy(t, &c, &err), CH_OK);
    assert_int_equal(ch_model_override(c, "body.mass=3", &err), CH_OK);
    assert_int_equal(ch_model_override(c, "initial.angular_velocity=0 0 1", &err), CH_OK);
    assert_int_equal(ch_model_override(c, "integrator.step=0.02", &err), CH_OK);
    assert_string_equal(ch_scene_text_value(t, "body", "mass"), "1");
    assert_string_equal(ch_scene_text_value(c, "body", "mass"), "3");
    assert_null(ch_scene_text_value(t, "initial", "angular_velocity"));
    ch_model_instance inst;
    assert_int_equal(ch_model_build(c, &inst, &err), CH_OK);
    assert_true(inst.run.step == 0.02);
    assert_true(inst.y0[2] == 3.0); /* I3 omega3 */
    ch_model_instance_free(&inst);

    assert_int_equal(ch_model_override(c, "body.colour=red", &err), CH_EINVAL);
    assert_true(strstr(err.message, "colour") != NULL);
    assert_string_equal(err.field, "body.colour");
    assert_int_equal(ch_model_override(c, "magnet.B=1", &err), CH_EINVAL);
    assert_true(strstr(err.message, "[magnet]") != NULL);
    assert_int_equal(ch_model_override(c, "pendulum.mass=1", &err), CH_EINVAL); /* not a body's */
    assert_int_equal(ch_model_override(c, "mass=1", &err), CH_EINVAL);
    assert_int_equal(ch_model_override(c, "model.type=gyrostat", &err), CH_EINVAL);
    /* a bad value is found at the build, named as an override */
    assert_int_equal(ch_model_override(c, "body.mass=heavy", &err), CH_OK);
    assert_int_equal(ch_model_build(c, &inst, &err), CH_EPARSE);
    assert_true(strstr(err.message, "override body.mass") != NULL);
    assert_string_equal(err.field, "body.mass");
    /* switching the model: a pendulum scene from the same text */
    const char *const sw[] = {"model.type=spherical_pendulum", "pendulum.length=2"};
    assert_int_equal(ch_model_parse("[pendulum]\n", "s.ini", sw, 2, &inst, &err), CH_OK);
    assert_string_equal(inst.model->name, "spherical_pendulum");
    ch_model_instance_free(&inst);
    ch_scene_text_free(c);
    ch_scene_text_free(t);
}

/* The library's value checks name their key in ch_error.field, and the scene reader puts
 * that key's line in front: no re-checking in the parser. */
static void library_errors_name_their_key(void **state)
{
    (void)state;
    ch_rigid_body rb;
    ch_error err = {0, "", ""};
    ch_rigid_body_params p = {{1, 1, 3}, 1, {0, 0, 0}, 0, 0, 0};
    assert_int_equal(ch_rigid_body_init(&rb, &p, &err), CH_EINERTIA);
    assert_string_equal(err.field, "body.inertia");
    p.inertia[2] = 1.5;
    p.mass = -1;
    assert_int_equal(ch_rigid_body_init(&rb, &p, &err), CH_EINVAL);
    assert_string_equal(err.field, "body.mass");
    ch_rb_frames f = {{1, {0, 0, 1}, {1, 0, 0}}, {0}};
    p.mass = 1;
    assert_int_equal(ch_rigid_body_init_in_frame(&rb, &p, &f, &err), CH_EINVAL);
    assert_string_equal(err.field, "rotating_frame.angular_acceleration");
    /* an unrelated failure names no field */
    assert_int_equal(ch_stepper_create_by_name("leapfrog9", &rb.system, NULL, &err),
                     ch_stepper_create_by_name("leapfrog9", &rb.system, NULL, NULL));
    ch_model_instance inst;
    assert_int_equal(ch_model_parse("[body]\ninertia = 1 2 3\nmass = -2\n", "m.ini", NULL, 0,
                                    &inst, &err),
                     CH_EINVAL);
    assert_true(strstr(err.message, "m.ini:3: [body] mass: mass = -2 is negative") != NULL);
}

/* ---- the read-only rule ------------------------------------------------------------------ */

/* Every shipped scene, every method that takes it: 20 steps leave the model's data (the
 * system, its parameters, its pieces) bit-identical. The rigid body's effect counters broke
 * this while they counted by default. */
static void stepping_leaves_the_model_unchanged(void **state)
{
    (void)state;
    const char *dirs[] = {"", "hard/"};
    int checked = 0;
    for (int d = 0; d < 2; d++) {
        char dir[1024];
        scene_path(dir, sizeof dir, dirs[d]);
        DIR *dp = opendir(dir);
        assert_non_null(dp);
        struct dirent *de;
        while ((de = readdir(dp))) {
            const size_t len = strlen(de->d_name);
            if (len < 5 || strcmp(de->d_name + len - 4, ".ini"))
                continue;
            char path[2048];
            snprintf(path, sizeof path, "%s%s", dir, de->d_name);
            ch_model_instance inst;
            ch_error err = {0, "", ""};
            assert_int_equal(ch_model_load(path, NULL, 0, &inst, &err), CH_OK);
            const size_t size = inst.model->data_size;
            unsigned char *before = malloc(size);
            assert_non_null(before);
            memcpy(before, inst.data, size);
            for (int i = 0; i < ch_method_count(); i++) {
                ch_stepper *s = NULL;
                if (ch_stepper_create(ch_method_at(i), inst.system, &s, NULL) != CH_OK)
                    continue;
                double t = inst.t0, x[CH_MAX_N], y[CH_MAX_K], inv[CH_MAX_N];
                memcpy(x, inst.x0, sizeof x);
                memcpy(y, inst.y0, sizeof y);
                assert_int_equal(ch_integrate(s, &t, t + 20 * 1e-3, 1e-3, x, y, NULL), CH_OK);
                assert_int_equal(ch_system_invariants(inst.system, t, x, y, inv), CH_OK);
                double row[CH_MODEL_MAX_COLUMNS];
                assert_int_equal(ch_model_row(&inst, t, x, y, row), CH_OK);
                ch_stepper_destroy(s);
                if (memcmp(before, inst.data, size)) {
                    print_error("%s: %s wrote to the model\n", path, ch_method_at(i)->name);
                    fail();
                }
                checked++;
            }
            free(before);
            ch_model_instance_free(&inst);
        }
        closedir(dp);
    }
    assert_true(checked > 100);
}

typedef struct job {
    const ch_system *sys;
    const char *method;
    double x[CH_MAX_N], y[CH_MAX_K];
    int status;
} job;

static void *run_job(void *arg)
{
    job *j = arg;
    ch_stepper *s = NULL;
    j->status = ch_stepper_create_by_name(j->method, j->sys, &s, NULL);
    double t = 0.0;
    if (!j->status)
        j->status = ch_integrate(s, &t, 20.0, 1e-3, j->x, j->y, NULL);
    ch_stepper_destroy(s);
    return NULL;
}

/* Two threads step one shared system (one with each of two methods, then both with one):
 * each gets exactly the bits of the same run alone. */
static void two_threads_share_one_system(void **state)
{
    (void)state;
    const char *scenes[] = {"heavy_top.ini", "gyroscope_rotating_platform.ini",
                            "accelerating_support.ini", "spherical_pendulum.ini"};
    const char *pairs[][2] = {{"rk4", "split-axes-kahanli8"}, {"gauss4", "gauss4"},
                              {"lgvi", "split-lie"}};
    for (size_t sc = 0; sc < sizeof scenes / sizeof scenes[0]; sc++) {
        char path[1024];
        scene_path(path, sizeof path, scenes[sc]);
        ch_model_instance inst;
        ch_error err = {0, "", ""};
        assert_int_equal(ch_model_load(path, NULL, 0, &inst, &err), CH_OK);
        for (size_t p = 0; p < sizeof pairs / sizeof pairs[0]; p++) {
            job alone[2], both[2];
            for (int k = 0; k < 2; k++) {
                job j = {inst.system, pairs[p][k], {0}, {0}, 0};
                memcpy(j.x, inst.x0, sizeof j.x);
                memcpy(j.y, inst.y0, sizeof j.y);
                alone[k] = both[k] = j;
                run_job(&alone[k]);
            }
            if (alone[0].status || alone[1].status)
                continue; /* a method this scene does not take */
            pthread_t th[2];
            for (int k = 0; k < 2; k++)
                assert_int_equal(pthread_create(&th[k], NULL, run_job, &both[k]), 0);
            for (int k = 0; k < 2; k++)
                assert_int_equal(pthread_join(th[k], NULL), 0);
            for (int k = 0; k < 2; k++) {
                assert_int_equal(both[k].status, CH_OK);
                assert_memory_equal(both[k].x, alone[k].x, sizeof both[k].x);
                assert_memory_equal(both[k].y, alone[k].y, sizeof both[k].y);
            }
        }
        ch_model_instance_free(&inst);
    }
}

/* The free body's reference is the exact Euler top: rk8 at h = 1e-3 over T = 2 agrees to the
 * round-off of 2000 steps (1e-12); a body with gravity has none. */
static void rigid_body_reference(void **state)
{
    (void)state;
    char path[1024];
    scene_path(path, sizeof path, "free_body.ini");
    ch_model_instance inst;
    ch_error err = {0, "", ""};
    assert_int_equal(ch_model_load(path, NULL, 0, &inst, &err), CH_OK);
    double xr[4], yr[3], x[4], y[3], t = 0.0;
    assert_int_equal(ch_model_reference(&inst, 2.0, xr, yr), CH_OK);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create_by_name("rk8", inst.system, &s, &err), CH_OK);
    memcpy(x, inst.x0, sizeof x);
    memcpy(y, inst.y0, sizeof y);
    assert_int_equal(ch_integrate(s, &t, 2.0, 1e-3, x, y, NULL), CH_OK);
    CH_ASSERT_SMALL(ch_test_max_diff(4, x, xr), 1e-11);
    CH_ASSERT_SMALL(ch_test_max_diff(3, y, yr), 1e-11);
    ch_stepper_destroy(s);
    ch_model_instance_free(&inst);
    scene_path(path, sizeof path, "heavy_top.ini");
    assert_int_equal(ch_model_load(path, NULL, 0, &inst, &err), CH_OK);
    assert_int_equal(ch_model_reference(&inst, 2.0, xr, yr), CH_EUNSUPPORTED);
    /* its hand-written right-hand side is ch_system_rhs's formula */
    ch_test_seed(5);
    for (int trial = 0; trial < 100; trial++) {
        double st[7], ds[7], dx[4], dy[3];
        ch_test_random_quaternion(st);
        for (int i = 4; i < 7; i++)
            st[i] = ch_test_uniform(-2.0, 2.0);
        assert_int_equal(ch_model_hand_rhs(&inst, 0.0, st, ds), CH_OK);
        assert_int_equal(ch_system_rhs(inst.system, 0.0, st, st + 4, dx, dy), CH_OK);
        for (int i = 0; i < 4; i++)
            CH_ASSERT_NEAR(ds[i], dx[i], 1e-14);
        for (int i = 0; i < 3; i++)
            CH_ASSERT_NEAR(ds[4 + i], dy[i], 1e-13);
    }
    ch_model_instance_free(&inst);
    scene_path(path, sizeof path, "gyroscope_rotating_platform.ini");
    assert_int_equal(ch_model_load(path, NULL, 0, &inst, &err), CH_OK);
    double st[7] = {1, 0, 0, 0, 0, 0, 0}, ds[7];
    assert_int_equal(ch_model_hand_rhs(&inst, 0.0, st, ds), CH_EUNSUPPORTED); /* frames */
    ch_model_instance_free(&inst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(registry_lists_the_models),
        cmocka_unit_test(model_section_defaults_to_the_rigid_body),
        cmocka_unit_test(overrides_and_copies),
        cmocka_unit_test(library_errors_name_their_key),
        cmocka_unit_test(stepping_leaves_the_model_unchanged),
        cmocka_unit_test(two_threads_share_one_system),
        cmocka_unit_test(rigid_body_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
