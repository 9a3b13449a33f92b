/* Splitting and composition methods on the heavy top (docs/methods-splitting.md): the orders
 * measured, a composition over an opaque base, fusion and evaluation counts, the
 * Runge-Kutta-Nystrom condition {V, {V, {V, T}}} = 0, the effect of the axis order. Elsewhere:
 * pieces and rejected inputs in test_splitting_pieces.c, tables in test_composition_tables.c,
 * reversibility, invariants and scenes in test_splitting_runs.c, the 1e6-step runs in
 * test_splitting_long_*.c (splitting_long.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "splitting_util.h"

/* ---- orders on the heavy top ----------------------------------------------------------- */

static void splitting_orders_on_the_heavy_top(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    int tested = 0;
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (!is_splitting(m))
            continue;
        double p = observed_order(m, &rb.system, x0, y0, first_steps(m->order));
        print_message("  %-24s order %d, observed %.2f\n", m->name, m->order, p);
        CH_ASSERT_ORDER(p, m->order); /* docs/design.md sec. 6.2 */
        tested++;
    }
    /* coverage matches the registry: every method needing pieces is a splitting measured here
     * (the projections of splittings, which need first integrals too: test_projection.c) */
    int with_pieces = 0;
    for (int i = 0; i < ch_method_count(); i++)
        with_pieces += (ch_method_at(i)->needs & CH_NEED_PIECES) &&
                       !(ch_method_at(i)->needs & CH_NEED_FIRST_INTEGRALS);
    assert_int_equal(tested, with_pieces);
}

/* A base that is not a splitting is composed through its step function: a wrapper of
 * split-axes that the composition cannot see into gives the same order. */
typedef struct wrapped {
    ch_stepper *inner;
} wrapped;

static ch_status wrapped_create(ch_stepper *st)
{
    wrapped *w = ch_calloc(1, sizeof *w);
    if (!w)
        return CH_ENOMEM;
    st->impl = w;
    return ch_stepper_create(&ch_method_split_axes, st->sys, &w->inner, NULL);
}

static ch_status wrapped_step(ch_stepper *st, double t, double h, const double *x,
                              const double *y, double *xn, double *yn)
{
    wrapped *w = st->impl;
    return ch_method_split_axes.step(w->inner, t, h, x, y, xn, yn);
}

static void wrapped_destroy(ch_stepper *st)
{
    wrapped *w = st->impl;
    if (w)
        ch_stepper_destroy(w->inner);
    ch_free(w);
    st->impl = NULL;
}

static const ch_method wrapped_strang = {
    "wrapped-strang", "split-axes behind an opaque step", "test", 2, 7,
    CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS, NULL, wrapped_create, wrapped_step, NULL,
    wrapped_destroy};

static ch_method composition_of(const ch_composition_spec *cs)
{
    return (ch_method){"test-composition", "test", "test", cs->table->order, cs->table->stages,
                       cs->base->flags | CH_METHOD_COMPOSITION, cs->base->needs, cs,
                       ch_composition_create, ch_composition_step, ch_composition_reset,
                       ch_composition_destroy};
}

static void composition_calls_an_opaque_base(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    const ch_composition *tabs[] = {&ch_comp_yoshida4, &ch_comp_kahanli6};
    for (int i = 0; i < 2; i++) {
        ch_composition_spec cs = {&wrapped_strang, tabs[i], 1};
        ch_method m = composition_of(&cs);
        double p = observed_order(&m, &rb.system, x0, y0, first_steps(m.order));
        print_message("  %s of an opaque Strang step: observed order %.2f\n", tabs[i]->name, p);
        CH_ASSERT_ORDER(p, m.order); /* docs/design.md sec. 6.2 */
    }
    /* a split table has no meaning for an opaque base */
    ch_composition_spec cs = {&wrapped_strang, &ch_comp_bm6, 1};
    ch_method m = composition_of(&cs);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create(&m, &rb.system, &s, NULL), CH_EUNSUPPORTED);
    /* nor a base that is not symmetric of order 2 */
    ch_composition_spec rk = {&ch_method_rk4, &ch_comp_yoshida4, 1};
    m = composition_of(&rk);
    ch_error err = {0, ""};
    assert_int_equal(ch_stepper_create(&m, &rb.system, &s, &err), CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "symmetric second-order"));
    assert_null(s);
}

/* ---- fusion: adjacent flows of one piece are one flow ---------------------------------- */

static void fused_equals_unfused_with_fewer_kicks(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    for (int t = 0; ch_compositions_all[t]; t++) {
        const ch_composition *tab = ch_compositions_all[t];
        if (tab->kind != CH_COMPOSE_BASE)
            continue;
        ch_composition_spec fused = {&ch_method_split_axes, tab, 1};
        ch_composition_spec plain = {&ch_method_split_axes, tab, 0};
        ch_method mf = composition_of(&fused), mp = composition_of(&plain);
        ch_stepper *sf = make_stepper(&mf, &rb.system), *sp = make_stepper(&mp, &rb.system);
        double xf[4], yf[3], xp[4], yp[3], t0 = 0.0, t1 = 0.0;
        memcpy(xf, x0, sizeof xf);
        memcpy(xp, x0, sizeof xp);
        memcpy(yf, y0, sizeof yf);
        memcpy(yp, y0, sizeof yp);
        for (int i = 0; i < 50; i++) {
            assert_int_equal(ch_step(sf, &t0, 0.05, xf, yf), CH_OK);
            assert_int_equal(ch_step(sp, &t1, 0.05, xp, yp), CH_OK);
        }
        /* phi_a o phi_b = phi_(a+b) for one piece: only rounding differs, over 50 steps of
         * up to 17 x 7 flows, ~sqrt(6000) eps |y| */
        CH_ASSERT_LE(ch_test_max_diff(4, xf, xp), 1e-13);
        CH_ASSERT_LE(ch_test_max_diff(3, yf, yp), 1e-13);
        const ch_counters *cf = ch_stepper_counters(sf), *cp = ch_stepper_counters(sp);
        /* V/2 .. V/2 V/2 .. V/2: stages + 1 kicks fused, 2 stages unfused; 5 rotations each */
        assert_int_equal(cf->hamiltonian_evals, 50ul * (unsigned long)(tab->stages + 1));
        assert_int_equal(cp->hamiltonian_evals, 50ul * (unsigned long)(2 * tab->stages));
        assert_int_equal(cf->exp_evals, 50ul * (unsigned long)(5 * tab->stages));
        assert_int_equal(cp->exp_evals, cf->exp_evals);
        ch_stepper_destroy(sf);
        ch_stepper_destroy(sp);
    }
}

/* Flows per step of every registered splitting on the heavy top and on the free body (no
 * kick, so the outer axis rotations fuse across substeps), as docs/methods-splitting.md
 * lists them. */
static void evaluations_per_step(void **state)
{
    (void)state;
    ch_rigid_body top, free_body;
    double x0[4], y0[3], fx0[4], fy0[3];
    ch_test_heavy_top(&top, x0, y0);
    ch_test_free_body(&free_body, fx0, fy0);
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (!is_splitting(m))
            continue;
        const ch_composition *tab =
            m->create == ch_composition_create ? ((const ch_composition_spec *)m->data)->table
                                                : NULL;
        const int exact = needs_exact_kinetic(m), s = tab ? tab->stages : 1;
        unsigned long kicks, flows, free_flows;
        if (m->order == 1) {
            kicks = 1, flows = 3, free_flows = 3;
        } else if (tab && tab->kind == CH_COMPOSE_SPLIT) {
            /* a zero outer weight is no kick (the ABA tables start and end with the T flow) */
            kicks = 0;
            for (int j = 0; j <= s; j++)
                kicks += tab->weights[j] != 0.0;
            flows = (unsigned long)s, free_flows = 1;
        } else if (is_symmetric_top_split(m)) {
            /* T_R/2 T_sym T_R/2 per base step; without kicks the T_R halves of adjacent base
             * steps fuse */
            kicks = (unsigned long)s + 1;
            flows = 3ul * (unsigned long)s;
            free_flows = 2ul * (unsigned long)s + 1;
        } else {
            kicks = (unsigned long)s + 1;
            flows = exact ? (unsigned long)s : 5ul * (unsigned long)s;
            free_flows = exact ? 1 : 4ul * (unsigned long)s + 1;
        }
        ch_stepper *st = make_stepper(m, &top.system), *sf = make_stepper(m, &free_body.system);
        double x[4], y[3], t = 0.0;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        for (int j = 0; j < 10; j++)
            assert_int_equal(ch_step(st, &t, 0.01, x, y), CH_OK);
        memcpy(x, fx0, sizeof x);
        memcpy(y, fy0, sizeof y);
        t = 0.0;
        for (int j = 0; j < 10; j++)
            assert_int_equal(ch_step(sf, &t, 0.01, x, y), CH_OK);
        const ch_counters *c = ch_stepper_counters(st), *cf = ch_stepper_counters(sf);
        print_message("  %-24s heavy top: %lu kicks + %lu flows; free body: %lu flows\n",
                      m->name, c->hamiltonian_evals / 10, c->exp_evals / 10,
                      cf->exp_evals / 10);
        assert_int_equal(c->hamiltonian_evals, 10 * kicks);
        assert_int_equal(c->exp_evals, 10 * flows);
        assert_int_equal(cf->hamiltonian_evals, 0);
        assert_int_equal(cf->exp_evals, 10 * free_flows);
        ch_stepper_destroy(st);
        ch_stepper_destroy(sf);
    }
}

/* ---- the Runge-Kutta-Nystrom condition ----------------------------------------------- */

/* f(x, y) for the nested brackets, with its gradient by central differences. */
typedef struct bracket_fn {
    const ch_system *sys;
    int inner_is_v; /* the innermost function: V (1) or T (0) */
    int outer_is_v; /* the function bracketed with it: V (1) or T (0) */
} bracket_fn;

static double base_value(const bracket_fn *b, int is_v, const double *x, const double *y)
{
    double H, eta[3], XH[3];
    b->sys->hamiltonian(b->sys->ctx, 0.0, x, y, &H, eta, XH);
    double T = 0.5 * (eta[0] * y[0] + eta[1] * y[1] + eta[2] * y[2]);
    return is_v ? H - T : T;
}

static double bracket_value(const bracket_fn *b, int depth, const double *x, const double *y);

static void gradient(const bracket_fn *b, int depth, int is_base, int is_v, const double *x,
                     const double *y, double *gx, double *gy)
{
    const double e = 1e-2;
    double xp[4], yp[3];
    for (int i = 0; i < 7; i++) {
        memcpy(xp, x, sizeof xp);
        memcpy(yp, y, sizeof yp);
        double *v = i < 4 ? &xp[i] : &yp[i - 4];
        const double v0 = *v;
        *v = v0 + e;
        double fp = is_base ? base_value(b, is_v, xp, yp) : bracket_value(b, depth, xp, yp);
        *v = v0 - e;
        double fm = is_base ? base_value(b, is_v, xp, yp) : bracket_value(b, depth, xp, yp);
        *(i < 4 ? &gx[i] : &gy[i - 4]) = (fp - fm) / (2.0 * e);
    }
}

/* (outer, f_{depth-1}) with f_0 the innermost function. */
static double bracket_value(const bracket_fn *b, int depth, const double *x, const double *y)
{
    if (depth == 0)
        return base_value(b, b->inner_is_v, x, y);
    double ox[4], oy[3], fx[4], fy[3], out;
    gradient(b, 0, 1, b->outer_is_v, x, y, ox, oy);
    gradient(b, depth - 1, depth - 1 == 0, b->inner_is_v, x, y, fx, fy);
    ch_poisson_bracket(b->sys, 0.0, x, y, ox, oy, fx, fy, &out);
    return out;
}

static void nystrom_condition_holds_for_the_heavy_top(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    bracket_fn vvvt = {&rb.system, 0, 1}, tttv = {&rb.system, 1, 0};
    ch_test_seed(21);
    for (int trial = 0; trial < 5; trial++) {
        ch_test_random_quaternion(x);
        for (int a = 0; a < 3; a++)
            y[a] = ch_test_uniform(-2.0, 2.0);
        double v2 = bracket_value(&vvvt, 2, x, y), v3 = bracket_value(&vvvt, 3, x, y);
        double t3 = bracket_value(&tttv, 3, x, y);
        print_message("  {V,{V,T}} = %9.2e  {V,{V,{V,T}}} = %9.2e  {T,{T,{T,V}}} = %9.2e\n",
                      v2, v3, t3);
        /* every function here is a polynomial of degree <= 2 in y, and with V outside only
         * y-derivatives of the inner function enter: the central differences are exact but
         * for rounding, eps |f| / e per level, 2e-16 * 10 / (1e-2)^3 = 2e-9 over three
         * levels; the twin {T, {T, {T, V}}} is O(1), so the bound separates zero from not */
        CH_ASSERT_SMALL(v3, 1e-8);
        assert_true(fabs(v2) > 1e-3);
        assert_true(fabs(t3) > 1e-3);
    }
}

/* The consequence: SRKN11b (order 6) and BCE17 (order 8) with the kick outside have their
 * order; with the roles of T and V swapped they need {T, {T, {T, V}}} = 0, which fails, and
 * they drop to order 4. S10, a general
 * splitting, keeps order 6 either way. (At order 4 the condition cannot show: a symmetric
 * method has no even-degree error terms, and [B, [B, [B, A]]] is of degree 4.) */
static void nystrom_tables_need_the_kick_outside(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    const ch_composition *tabs[] = {&ch_comp_srkn11b, &ch_comp_bm10, &ch_comp_bce17};
    for (int i = 0; i < 3; i++) {
        const ch_composition *c = tabs[i];
        /* swapped: T(o1) V(i1) .. V(im) T(o_{m+1}) = V(0) T(o1) V(i1) .. T(o_{m+1}) V(0) */
        double outer[24] = {0}, inner[24];
        for (int j = 0; j < c->stages; j++)
            outer[j + 1] = c->inner[j];
        for (int j = 0; j <= c->stages; j++)
            inner[j] = c->weights[j];
        ch_composition sw = *c;
        sw.stages = c->stages + 1;
        sw.weights = outer;
        sw.inner = inner;
        ch_composition_spec straight = {&ch_method_split_exact, c, 1};
        ch_composition_spec swapped = {&ch_method_split_exact, &sw, 1};
        ch_method ms = composition_of(&straight), mw = composition_of(&swapped);
        double ps = observed_order(&ms, &rb.system, x0, y0, first_steps(c->order));
        double pw = observed_order(&mw, &rb.system, x0, y0, first_steps(c->order));
        print_message("  %s: kick outside %.2f, T outside %.2f\n", c->name, ps, pw);
        CH_ASSERT_ORDER(ps, c->order); /* docs/design.md sec. 6.2 */
        if (c->nystrom) /* symmetric, so of even order; the degree-4 drift condition fails */
            CH_ASSERT_LE(pw, 4.0 + 0.5);
        else
            CH_ASSERT_ORDER(pw, c->order);
    }
}

/* ---- the axis order ------------------------------------------------------------------- */

/* Error constant |err| / h^2 of Strang with the axis order `order` (outermost first). */
static double axis_error_constant(const ch_method *m, const ch_rigid_body *rb, const double *x0,
                                  const double *y0, const double *xr, const double *yr)
{
    double x[4], y[3];
    integrate(m, &rb->system, 10.0, 2000, x0, y0, x, y);
    return state_error(&rb->system, x, y, xr, yr) / (0.005 * 0.005);
}

static void axis_order_effect_and_default(void **state)
{
    (void)state;
    static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                    {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    ch_rigid_body_params bodies[3];
    ch_scene sc;
    ch_scene_default(&sc);
    bodies[0] = sc.body; /* the default heavy top, I = (1, 2, 3) */
    bodies[1] = sc.body;
    bodies[1].inertia[0] = 2.0, bodies[1].inertia[1] = 1.0; /* I = (2, 1, 3) */
    bodies[2] = sc.body;
    bodies[2].gravity = 0; /* the free body I = (1, 2, 3) */
    for (int b = 0; b < 3; b++) {
        ch_rigid_body rb;
        double x0[4], y0[3];
        assert_int_equal(ch_rigid_body_init(&rb, &bodies[b], NULL), CH_OK);
        assert_int_equal(
            ch_rigid_body_state(&rb, sc.quaternion, sc.angular_velocity, x0, y0, NULL), CH_OK);
        double c[6], lo = INFINITY, hi = 0.0, xr[4], yr[3];
        /* rk4 at h = 1e-4 over T = 10: error ~1e-13, against Strang errors ~1e-5 */
        integrate(&ch_method_rk4, &rb.system, 10.0, 100000, x0, y0, xr, yr);
        print_message("  I = (%g, %g, %g)%s, C = err/h^2 by axis order (ranks S, M, L):\n",
                      bodies[b].inertia[0], bodies[b].inertia[1], bodies[b].inertia[2],
                      bodies[b].gravity ? " heavy" : " free");
        for (int p = 0; p < 6; p++) {
            ch_splitting_spec spec = {CH_SPLIT_AXES, CH_SPLIT_STRANG, CH_AXES_BY_INERTIA, 3,
                                      {perms[p][0], perms[p][1], perms[p][2]}};
            ch_method m;
            assert_int_equal(ch_splitting_method_init(&m, "axes", NULL, &spec, NULL), CH_OK);
            c[p] = axis_error_constant(&m, &rb, x0, y0, xr, yr);
            lo = fmin(lo, c[p]);
            hi = fmax(hi, c[p]);
            print_message("    %c%c%c  %.3e\n", "SML"[perms[p][0]], "SML"[perms[p][1]],
                          "SML"[perms[p][2]], c[p]);
        }
        print_message("    worst / best = %.1f\n", hi / lo);
        /* the default order (smallest moment outermost, largest in the middle) is the best
         * of the six on these bodies, as docs/methods-splitting.md reports */
        double def = axis_error_constant(&ch_method_split_axes, &rb, x0, y0, xr, yr);
        assert_true(def == c[0]); /* the default is ranks (S, M, L): the very same flows */
        CH_ASSERT_LE(c[0], lo);
        /* the order matters: the spread is several-fold (documented figures) */
        CH_ASSERT_LE(2.0 * lo, hi);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(splitting_orders_on_the_heavy_top),
        cmocka_unit_test(composition_calls_an_opaque_base),
        cmocka_unit_test(fused_equals_unfused_with_fewer_kicks),
        cmocka_unit_test(evaluations_per_step),
        cmocka_unit_test(nystrom_condition_holds_for_the_heavy_top),
        cmocka_unit_test(nystrom_tables_need_the_kick_outside),
        cmocka_unit_test(axis_order_effect_and_default),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
