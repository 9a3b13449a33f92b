/* Ensembles: a member's result is the driver's result bit for bit, depends on its index only
 * (forward, backward and multi-threaded runs agree bit for bit), per-member reductions, and a
 * failed member is recorded without stopping the others. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "testutil.h"

#define MEMBERS 24

/* Member i: the heavy top with initial rates (1, 1, 1) + i (0.1, -0.05, 0.02); member 7 has a
 * negative moment of inertia (a build failure). */
static ch_status build(void *ctx, long i, ch_member *m, ch_error *err)
{
    (void)ctx;
    ch_rigid_body *rb = malloc(sizeof *rb);
    if (!rb)
        return CH_ENOMEM;
    ch_rigid_body_params p = {{1, 2, 3}, 1, {0, 0, 1}, 1, 1, 0};
    if (i == 7)
        p.inertia[0] = -1.0;
    ch_status st = ch_rigid_body_init(rb, &p, err);
    const double q[4] = {cos(0.25), sin(0.25), 0, 0};
    const double w[3] = {1 + 0.1 * i, 1 - 0.05 * i, 1 + 0.02 * i};
    if (!st)
        st = ch_rigid_body_state(rb, q, w, m->x, m->y, err);
    if (st) {
        free(rb);
        return st;
    }
    m->sys = &rb->system;
    m->model = rb;
    return CH_OK;
}

static void release(void *ctx, long i, ch_member *m)
{
    (void)ctx, (void)i;
    free(m->model);
}

/* Per member: the largest energy drift (a reduction into the member's own storage). */
typedef struct drift {
    int started;
    double e0, worst;
} drift;

static int observe(void *ctx, long i, const ch_member *m, void *acc, double t, const double *x,
                   const double *y)
{
    (void)ctx, (void)i;
    drift *d = acc;
    double inv[CH_RB_MAX_INVARIANTS];
    ch_system_invariants(m->sys, t, x, y, inv);
    if (!d->started)
        d->e0 = inv[CH_RB_ENERGY], d->started = 1;
    d->worst = fmax(d->worst, fabs(inv[CH_RB_ENERGY] - d->e0));
    return 0;
}

static const ch_ensemble ensemble = {.count = MEMBERS, .step = 0.01, .duration = 5.0,
                                     .build = build, .release = release, .observe = observe,
                                     .megno = 1};

static void run_all(ch_member_result *r, drift *d, int order, int threads)
{
    ch_ensemble e = ensemble;
    e.method = ch_method_find("rk4");
    memset(d, 0, sizeof(drift) * MEMBERS);
    (void)threads;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1)
#endif
    for (long j = 0; j < MEMBERS; j++) {
        long i = order > 0 ? j : MEMBERS - 1 - j;
        ch_ensemble_run_member(&e, i, &d[i], &r[i]);
    }
}

static void members_are_independent_of_order_and_threads(void **state)
{
    (void)state;
    static ch_member_result a[MEMBERS], b[MEMBERS], c[MEMBERS];
    static drift da[MEMBERS], db[MEMBERS], dc[MEMBERS];
    run_all(a, da, +1, 1);
    run_all(b, db, -1, 1);
    run_all(c, dc, +1, 2);
    for (int i = 0; i < MEMBERS; i++) {
        assert_int_equal(a[i].status, i == 7 ? CH_EINERTIA : CH_OK);
        /* bit for bit: the whole result, MEGNO and the reduction included */
        assert_memory_equal(&a[i], &b[i], sizeof a[i]);
        assert_memory_equal(&a[i], &c[i], sizeof a[i]);
        assert_memory_equal(&da[i], &db[i], sizeof da[i]);
        assert_memory_equal(&da[i], &dc[i], sizeof da[i]);
        if (i != 7) {
            assert_int_equal(a[i].steps, 500);
            assert_true(a[i].has_megno);
            /* rk4 energy drift over 500 steps of h = 0.01: O(h^4) per unit time, far below
             * 1e-6, and not exactly zero (the observer ran) */
            CH_ASSERT_LE(da[i].worst, 1e-6);
            assert_true(da[i].worst > 0.0);
        }
    }
    assert_non_null(strstr(a[7].message, "inertia"));
}

/* A member takes the driver's steps: its final state is ch_integrate's, bit for bit. */
static void member_equals_the_driver(void **state)
{
    (void)state;
    ch_ensemble e = ensemble;
    e.method = ch_method_find("gauss4");
    e.megno = 0;
    e.observe = NULL;
    ch_member_result r;
    assert_int_equal(ch_ensemble_run_member(&e, 3, NULL, &r), CH_OK);
    ch_member m;
    memset(&m, 0, sizeof m);
    ch_error err;
    assert_int_equal(build(NULL, 3, &m, &err), CH_OK);
    ch_stepper *s;
    assert_int_equal(ch_stepper_create(e.method, m.sys, &s, &err), CH_OK);
    double t = 0.0;
    assert_int_equal(ch_integrate(s, &t, e.duration, e.step, m.x, m.y, NULL), CH_OK);
    assert_memory_equal(m.x, r.x, sizeof(double) * 4);
    assert_memory_equal(m.y, r.y, sizeof(double) * 3);
    assert_true(t == r.t);
    ch_stepper_destroy(s);
    release(NULL, 3, &m);
}

/* ch_ensemble_run: a range of members; bad ranges refused. */
static void run_ranges(void **state)
{
    (void)state;
    ch_ensemble e = ensemble;
    e.method = ch_method_find("rk4");
    e.observe = NULL;
    e.duration = 0.1;
    ch_member_result r[4];
    ch_error err;
    assert_int_equal(ch_ensemble_run(&e, 5, 4, r, NULL, &err), CH_OK);
    assert_int_equal(r[0].status, CH_OK);
    assert_int_equal(r[2].status, CH_EINERTIA); /* member 7 */
    assert_int_equal(ch_ensemble_run(&e, 22, 4, r, NULL, &err), CH_EINVAL);
    assert_int_equal(ch_ensemble_run(&e, 0, 1, NULL, NULL, &err), CH_ENULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(members_are_independent_of_order_and_threads),
        cmocka_unit_test(member_equals_the_driver),
        cmocka_unit_test(run_ranges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
