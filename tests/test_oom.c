/* Out of memory: every function that allocates is run with an allocator that fails the k-th
 * allocation, for k = 0, 1, ... until the call succeeds. Each failing run must return CH_ENOMEM
 * and leave nothing allocated (the allocator counts live blocks; cmocka's test_malloc also
 * reports leaks). Stepper creation is covered for every registered method on every shipped
 * scene's body, so a method family that lands later is covered without an edit here. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static ch_test_counting current;
static ch_allocator allocator = {ch_test_counting_alloc, ch_test_counting_release,
                                 &current};

/* Starts a run in which the k-th allocation fails (k < 0: none fails). */
static void fail_at(long k)
{
    current = (ch_test_counting){k, 0, 0};
    ch_set_allocator(&allocator);
}

/* Ends the run: the library's allocator is restored, and nothing may be left allocated. */
static void end_run(void)
{
    ch_set_allocator(NULL);
    assert_int_equal(current.live, 0);
}

/* Upper bound on the allocation points of one call: a loop that has not succeeded by then
 * does not terminate on its own. */
enum { MAX_POINTS = 10000 };

/* ---- the shipped scenes ----------------------------------------------------------------- */

typedef struct scene_list {
    int n;
    char path[64][512];
} scene_list;

static void add_dir(scene_list *l, const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)) && l->n < 64) {
        size_t len = strlen(e->d_name);
        if (len > 4 && !strcmp(e->d_name + len - 4, ".ini"))
            snprintf(l->path[l->n++], sizeof l->path[0], "%s/%s", dir, e->d_name);
    }
    closedir(d);
}

static void shipped_scenes(scene_list *l)
{
    const char *src = getenv("CH_SOURCE_DIR");
    char dir[512];
    l->n = 0;
    snprintf(dir, sizeof dir, "%s/scenes", src ? src : ".");
    add_dir(l, dir);
    snprintf(dir, sizeof dir, "%s/scenes/hard", src ? src : ".");
    add_dir(l, dir);
    assert_true(l->n >= 3);
}

static void scene_load_and_parse(void **state)
{
    (void)state;
    scene_list *l = test_malloc(sizeof *l);
    shipped_scenes(l);
    for (int i = 0; i < l->n; i++) {
        ch_model_instance inst; /* every model's scene, through the descriptor */
        ch_error err;
        long k;
        for (k = 0; k < MAX_POINTS; k++) {
            fail_at(k);
            ch_status st = ch_model_load(l->path[i], NULL, 0, &inst, &err);
            ch_model_instance_free(&inst);
            end_run();
            if (st == CH_OK)
                break;
            assert_int_equal(st, CH_ENOMEM);
            assert_non_null(strstr(err.message, "memory"));
        }
        assert_true(k >= 1 && k < MAX_POINTS); /* loading allocates, and at last succeeds */
        /* the same text through ch_model_parse */
        FILE *f = fopen(l->path[i], "rb");
        assert_non_null(f);
        char text[8192];
        size_t len = fread(text, 1, sizeof text - 1, f);
        fclose(f);
        text[len] = '\0';
        for (k = 0; k < MAX_POINTS; k++) {
            fail_at(k);
            ch_status st = ch_model_parse(text, l->path[i], NULL, 0, &inst, &err);
            ch_model_instance_free(&inst);
            end_run();
            if (st == CH_OK)
                break;
            assert_int_equal(st, CH_ENOMEM);
        }
        assert_true(k >= 1 && k < MAX_POINTS);
    }
    test_free(l);
}

/* A scene file larger than the loader's first buffer, so that its growth path fails too. */
static void scene_load_large_file(void **state)
{
    (void)state;
    const char *path = "test_oom_large.ini";
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    for (int i = 0; i < 400; i++)
        fprintf(f, "; padding line %03d of a scene larger than 4096 bytes\n", i);
    fprintf(f, "[body]\ninertia = 1 2 3\n");
    assert_int_equal(fclose(f), 0);
    ch_scene sc;
    ch_error err;
    long k, growths = 0;
    for (k = 0; k < MAX_POINTS; k++) {
        fail_at(k);
        ch_status st = ch_scene_load(path, &sc, &err);
        end_run();
        if (st == CH_OK)
            break;
        assert_int_equal(st, CH_ENOMEM);
        growths++;
    }
    remove(path);
    assert_true(k < MAX_POINTS);
    /* the first buffer, at least two growths (20 kB from 4 kB), the parser's blocks */
    assert_true(growths >= 4);
}

/* ---- stepper creation for every method on every body --------------------------------------- */

static void create_every_method(const ch_system *sys, const char *what, int *covered)
{
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (ch_method_supports(m, sys, NULL) != CH_OK)
            continue;
        long k;
        int supported = 0;
        for (k = 0; k < MAX_POINTS; k++) {
            ch_stepper *s = NULL;
            ch_error err = {0, ""};
            fail_at(k);
            ch_status st = ch_stepper_create(m, sys, &s, &err);
            if (st != CH_OK && st != CH_ENOMEM && st != CH_EUNSUPPORTED)
                print_error("%s on %s: %s\n", m->name, what, err.message);
            if (st != CH_OK) {
                assert_true(st == CH_ENOMEM || st == CH_EUNSUPPORTED);
                assert_null(s); /* no half-built stepper is handed out */
            }
            ch_stepper_destroy(s);
            end_run();
            if (st != CH_ENOMEM) {
                /* a method may decline this system at creation, after allocating */
                supported = st == CH_OK;
                break;
            }
        }
        assert_true(k < MAX_POINTS);
        if (supported) {
            assert_true(k >= 1); /* creation allocates */
            covered[i] = 1;
        }
    }
}

static void stepper_create_every_method(void **state)
{
    (void)state;
    scene_list *l = test_malloc(sizeof *l);
    shipped_scenes(l);
    int covered[256] = {0};
    assert_true(ch_method_count() <= 256);
    for (int i = 0; i < l->n; i++) {
        ch_model_instance inst; /* any model, frames included */
        assert_int_equal(ch_model_load(l->path[i], NULL, 0, &inst, NULL), CH_OK);
        create_every_method(inst.system, l->path[i], covered);
        ch_model_instance_free(&inst);
    }
    ch_rigid_body *rb = test_malloc(sizeof *rb);
    double x[4], y[3];
    ch_test_heavy_top(rb, x, y);
    create_every_method(&rb->system, "the default heavy top", covered);
    test_free(rb);
    /* every registered method ran on at least one of the bodies */
    int n_covered = 0;
    for (int i = 0; i < ch_method_count(); i++) {
        if (!covered[i])
            print_message("note: %s takes none of the shipped bodies\n", ch_method_at(i)->name);
        n_covered += covered[i];
    }
    /* coverage matches the registry (docs/design.md sec. 6.1): every method takes the default
     * heavy top */
    assert_int_equal(n_covered, ch_method_count());
    test_free(l);
}

/* ---- the evaluation functions ---------------------------------------------------------------- */

/* The heavy top with its structure given by a callback instead of a table: the evaluation
 * functions allocate scratch for the coefficients only then. */
typedef struct closed_top {
    ch_rigid_body rb;
    ch_system sys;
} closed_top;

static int so3_structure(void *ctx, double t, const double *x, const double *eta, double *c,
                         double *c0)
{
    closed_top *ct = ctx;
    (void)t;
    (void)x;
    (void)eta;
    (void)c0;
    memcpy(c, ct->rb.system.structure_constants, 27 * sizeof(double));
    return 0;
}

static int fwd_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    closed_top *ct = ctx;
    return ct->rb.system.operators(ct->rb.system.ctx, t, x, F, F0);
}

static int fwd_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                           double *eta, double *XH)
{
    closed_top *ct = ctx;
    return ct->rb.system.hamiltonian(ct->rb.system.ctx, t, x, y, H, eta, XH);
}

static void closed_top_init(closed_top *ct, double x[4], double y[3])
{
    ch_test_heavy_top(&ct->rb, x, y);
    memset(&ct->sys, 0, sizeof ct->sys);
    ct->sys.name = "heavy top with a structure callback";
    ct->sys.n = 4;
    ct->sys.k = 3;
    ct->sys.ctx = ct;
    ct->sys.operators = fwd_operators;
    ct->sys.structure = so3_structure;
    ct->sys.hamiltonian = fwd_hamiltonian;
}

static void evaluations(void **state)
{
    (void)state;
    closed_top *ct = test_malloc(sizeof *ct);
    double x[4], y[3];
    closed_top_init(ct, x, y);
    const ch_system *systems[2] = {&ct->rb.system, &ct->sys};
    const double fx[4] = {0.1, 0.2, 0.3, 0.4}, fy[3] = {1, 0, 0}, gx[4] = {0, 0, 0, 0},
                 gy[3] = {0, 1, 0};
    for (int j = 0; j < 2; j++) {
        const ch_system *sys = systems[j];
        long k;
        for (k = 0; k < MAX_POINTS; k++) {
            double dx[4], dy[3];
            fail_at(k);
            ch_status st = ch_system_rhs(sys, 0.0, x, y, dx, dy);
            end_run();
            if (st == CH_OK)
                break;
            assert_int_equal(st, CH_ENOMEM);
        }
        assert_true(k < MAX_POINTS);
        for (k = 0; k < MAX_POINTS; k++) {
            double b;
            fail_at(k);
            ch_status st = ch_poisson_bracket(sys, 0.0, x, y, fx, fy, gx, gy, &b);
            end_run();
            if (st == CH_OK)
                break;
            assert_int_equal(st, CH_ENOMEM);
        }
        assert_true(k < MAX_POINTS);
        for (k = 0; k < MAX_POINTS; k++) {
            ch_check_report rep;
            ch_error err;
            fail_at(k);
            ch_status st = ch_system_check(sys, 0.0, x, y, &rep, &err);
            end_run();
            if (st == CH_OK)
                break;
            assert_int_equal(st, CH_ENOMEM);
            assert_non_null(strstr(err.message, "memory"));
        }
        assert_true(k < MAX_POINTS);
    }
    test_free(ct);
}

/* A stepper never allocates once created: a whole integration with every allocation failing
 * succeeds (docs/design.md sec. 3: ch_step never allocates). */
static void steps_do_not_allocate(void **state)
{
    (void)state;
    ch_rigid_body *rb = test_malloc(sizeof *rb);
    double x0[4], y0[3];
    ch_test_heavy_top(rb, x0, y0);
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        ch_stepper *s = NULL;
        if (ch_method_supports(m, &rb->system, NULL) != CH_OK ||
            ch_stepper_create(m, &rb->system, &s, NULL) != CH_OK)
            continue; /* declined (the creation test covers it) */
        double x[4], y[3], t = 0.0;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        fail_at(0);
        ch_status st = ch_integrate(s, &t, 1.0, 0.01, x, y, NULL);
        long calls = current.calls;
        ch_set_allocator(NULL);
        ch_stepper_destroy(s);
        if (calls)
            print_error("%s allocated %ld times while stepping\n", m->name, calls);
        assert_int_equal(st, CH_OK);
        assert_int_equal(calls, 0);
    }
    test_free(rb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(scene_load_and_parse),
        cmocka_unit_test(scene_load_large_file),
        cmocka_unit_test(stepper_create_every_method),
        cmocka_unit_test(evaluations),
        cmocka_unit_test(steps_do_not_allocate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
