/* Failed callbacks: the heavy top is wrapped in a system whose callbacks (operators, H*,
 * exp action, potential, piece flows, projection, constraints, forces) all go through one
 * counter that makes the j-th call fail. For every registered method and every call j of one
 * step, the step must return CH_ECALLBACK with a message, leave (t, x, y) bit for bit as they
 * were, and the stepper must then take the same step as a fresh one. */
#include <math.h>
#include <string.h>

#include "testutil.h"

typedef struct failing {
    ch_rigid_body rb; /* the model being wrapped */
    ch_system sys;    /* the wrapper: same capabilities, counted callbacks */
    ch_mechanical mech;
    ch_piece pieces[CH_RB_MAX_PIECES];
    long calls, fail_at; /* fail_at < 0: no call fails */
} failing;

static int tick(failing *f) { return f->calls++ == f->fail_at; }

static const ch_system *inner(const failing *f) { return &f->rb.system; }

static int w_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    failing *f = ctx;
    return tick(f) ? 1 : inner(f)->operators(inner(f)->ctx, t, x, F, F0);
}

static int w_structure(void *ctx, double t, const double *x, const double *eta, double *c,
                       double *c0)
{
    failing *f = ctx;
    return tick(f) ? 1 : inner(f)->structure(inner(f)->ctx, t, x, eta, c, c0);
}

static int w_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                         double *eta, double *XH)
{
    failing *f = ctx;
    return tick(f) ? 1 : inner(f)->hamiltonian(inner(f)->ctx, t, x, y, H, eta, XH);
}

static int w_forces(void *ctx, double t, const double *x, const double *y, double *Q)
{
    failing *f = ctx;
    return tick(f) ? 1 : inner(f)->forces(inner(f)->ctx, t, x, y, Q);
}

static int w_exp_action(void *ctx, const double *xi, const double *x, double *x_out)
{
    failing *f = ctx;
    return tick(f) ? 1 : inner(f)->exp_action(inner(f)->ctx, xi, x, x_out);
}

static int w_potential(void *ctx, double t, const double *x, double *V, double *XV)
{
    failing *f = ctx;
    return tick(f) ? 1 : inner(f)->mechanical->potential(inner(f)->ctx, t, x, V, XV);
}

static int w_flow(void *ctx, const ch_piece *piece, double t, double h, double *x, double *y)
{
    failing *f = ctx;
    const int n = inner(f)->n_pieces;
    long idx = piece - f->pieces;
    /* a method may hand over a copy of the piece: find it by what it is */
    for (int p = 0; (idx < 0 || idx >= n) && p < n; p++)
        if (!strcmp(piece->name, f->pieces[p].name) && piece->kind == f->pieces[p].kind &&
            piece->axis == f->pieces[p].axis)
            idx = p;
    if (idx < 0 || idx >= n)
        return 1;
    const ch_piece *ip = &inner(f)->pieces[idx];
    return tick(f) ? 1 : ip->flow(inner(f)->ctx, ip, t, h, x, y);
}

static int w_constraints(void *ctx, const double *x, double *res)
{
    failing *f = ctx;
    return tick(f) ? 1 : inner(f)->constraints(inner(f)->ctx, x, res);
}

static int w_project(void *ctx, double *x)
{
    failing *f = ctx;
    return tick(f) ? 1 : inner(f)->project(inner(f)->ctx, x);
}

static int w_invariants(void *ctx, double t, const double *x, const double *y, double *v)
{
    failing *f = ctx; /* diagnostics only: not counted */
    return inner(f)->invariants(inner(f)->ctx, t, x, y, v);
}

static void failing_init(failing *f, double x[4], double y[3])
{
    memset(f, 0, sizeof *f);
    ch_test_heavy_top(&f->rb, x, y);
    const ch_system *in = inner(f);
    ch_system *s = &f->sys;
    *s = *in;
    s->name = "heavy top with failing callbacks";
    s->ctx = f;
    s->operators = w_operators;
    s->structure = in->structure ? w_structure : NULL;
    s->hamiltonian = w_hamiltonian;
    s->forces = in->forces ? w_forces : NULL;
    s->exp_action = in->exp_action ? w_exp_action : NULL;
    if (in->mechanical) {
        f->mech = *in->mechanical;
        f->mech.potential = w_potential;
        s->mechanical = &f->mech;
    }
    assert_true(in->n_pieces <= CH_RB_MAX_PIECES);
    for (int p = 0; p < in->n_pieces; p++) {
        f->pieces[p] = in->pieces[p];
        f->pieces[p].flow = w_flow;
    }
    s->pieces = in->n_pieces ? f->pieces : NULL;
    s->constraints = in->constraints ? w_constraints : NULL;
    s->project = in->project ? w_project : NULL;
    s->invariants = in->invariants ? w_invariants : NULL;
    f->fail_at = -1;
}

/* Whether method m takes the wrapped system (its flags allow it and its creation agrees). */
static int takes(const ch_method *m, failing *f)
{
    ch_stepper *s = NULL;
    f->fail_at = -1;
    if (ch_method_supports(m, &f->sys, NULL) != CH_OK ||
        ch_stepper_create(m, &f->sys, &s, NULL) != CH_OK)
        return 0;
    ch_stepper_destroy(s);
    return 1;
}

/* One step of a fresh stepper with no failure: its result and the number of calls it made. */
static long clean_step(const ch_method *m, failing *f, const double *x0, const double *y0,
                       double h, double *x1, double *y1)
{
    ch_stepper *s = NULL;
    f->fail_at = -1;
    assert_int_equal(ch_stepper_create(m, &f->sys, &s, NULL), CH_OK);
    double t = 0.0;
    memcpy(x1, x0, 4 * sizeof(double));
    memcpy(y1, y0, 3 * sizeof(double));
    f->calls = 0;
    assert_int_equal(ch_step(s, &t, h, x1, y1), CH_OK);
    long calls = f->calls;
    ch_stepper_destroy(s);
    return calls;
}

static void every_call_of_a_step_fails(void **state)
{
    (void)state;
    failing *f = test_malloc(sizeof *f);
    double x0[4], y0[3];
    failing_init(f, x0, y0);
    const double h = 0.01;
    int tried = 0, unsupported = 0;
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        ch_error why = {0, ""};
        if (ch_method_supports(m, &f->sys, &why) != CH_OK) {
            /* named, and counted below: only a capability the system lacks excuses a method */
            print_message("%-24s not run: %s\n", m->name, why.message);
            unsupported++;
            continue;
        }
        assert_true(takes(m, f)); /* supported, so it must be created */
        double xr[4], yr[3];
        long calls = clean_step(m, f, x0, y0, h, xr, yr);
        assert_true(calls >= 1); /* a step uses the system */
        for (long j = 0; j < calls; j++) {
            ch_stepper *s = NULL;
            f->fail_at = -1;
            assert_int_equal(ch_stepper_create(m, &f->sys, &s, NULL), CH_OK);
            double x[4], y[3], t = 0.0;
            memcpy(x, x0, sizeof x);
            memcpy(y, y0, sizeof y);
            f->calls = 0;
            f->fail_at = j;
            ch_status st = ch_step(s, &t, h, x, y);
            if (st != CH_ECALLBACK)
                print_error("%s, call %ld of %ld failing: %s (%s)\n", m->name, j, calls,
                            ch_status_string(st), ch_stepper_message(s));
            assert_int_equal(st, CH_ECALLBACK);
            assert_true(ch_stepper_message(s)[0] != '\0');
            assert_true(t == 0.0);
            assert_memory_equal(x, x0, sizeof x);
            assert_memory_equal(y, y0, sizeof y);
            assert_int_equal(ch_stepper_counters(s)->failed_steps, 1);
            /* the stepper recovers: the same step again, nothing failing, gives what a fresh
             * stepper gives, up to the solver tolerance of an implicit method that restarts
             * from another guess (1e-15 relative, with a factor 1e3 for its conditioning) */
            f->fail_at = -1;
            assert_int_equal(ch_step(s, &t, h, x, y), CH_OK);
            CH_ASSERT_LE(ch_test_max_diff(4, x, xr), 1e-12);
            CH_ASSERT_LE(ch_test_max_diff(3, y, yr), 1e-12);
            ch_stepper_destroy(s);
        }
        print_message("%-24s every one of its %ld callback calls per step fails cleanly\n",
                      m->name, calls);
        tried++;
    }
    /* coverage matches the registry (docs/design.md sec. 6.1) */
    assert_int_equal(tried + unsupported, ch_method_count());
    assert_true(tried > unsupported);
    test_free(f);
}

/* The driver passes the failure on and keeps the last good state: a failure in the middle of
 * ch_integrate stops it there. */
static void integrate_stops_at_the_failure(void **state)
{
    (void)state;
    failing *f = test_malloc(sizeof *f);
    double x0[4], y0[3];
    failing_init(f, x0, y0);
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (!takes(m, f))
            continue;
        /* the state after 5 good steps */
        ch_stepper *s = NULL;
        f->fail_at = -1;
        assert_int_equal(ch_stepper_create(m, &f->sys, &s, NULL), CH_OK);
        double x5[4], y5[3], t5 = 0.0;
        memcpy(x5, x0, sizeof x5);
        memcpy(y5, y0, sizeof y5);
        /* h = 1/64 and 5 h binary fractions: no step is trimmed, so each of the five has the h of
         * the run below (a warm-started method's work depends on whether h repeats) */
        assert_int_equal(ch_integrate(s, &t5, 0.078125, 0.015625, x5, y5, NULL), CH_OK);
        ch_stepper_destroy(s);
        /* the same run failing at the first call of the sixth step */
        assert_int_equal(ch_stepper_create(m, &f->sys, &s, NULL), CH_OK);
        double x[4], y[3], t = 0.0;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        f->calls = 0;
        f->fail_at = -1;
        assert_int_equal(ch_integrate(s, &t, 0.078125, 0.015625, x, y, NULL), CH_OK);
        long first_five = f->calls;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        t = 0.0;
        ch_stepper_reset(s);
        f->calls = 0;
        f->fail_at = first_five;
        ch_status st = ch_integrate(s, &t, 1.0, 0.015625, x, y, NULL);
        assert_int_equal(st, CH_ECALLBACK);
        assert_non_null(strstr(ch_stepper_message(s), "step 6"));
        CH_ASSERT_NEAR(t, t5, 1e-15); /* times are t0 + i h */
        CH_ASSERT_LE(ch_test_max_diff(4, x, x5), 1e-12);
        CH_ASSERT_LE(ch_test_max_diff(3, y, y5), 1e-12);
        ch_stepper_destroy(s);
    }
    test_free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_call_of_a_step_fails),
        cmocka_unit_test(integrate_stops_at_the_failure),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
