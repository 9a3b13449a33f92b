/* Splitting and composition methods (docs/methods-splitting.md): each exact piece against RK4 on
 * the piece's own Hamiltonian, the generic pieces of a user-defined system (matrix-exponential
 * path, time-dependent potential), the composition tables (weights, symmetry, order
 * conditions), the orders measured on the heavy top, fusion and evaluation counts, the
 * Runge-Kutta-Nystrom condition {V, {V, {V, T}}} = 0, the effect of the axis order,
 * reversibility, invariants, every shipped scene, and rejected inputs. The 1e6-step runs are in
 * test_splitting_long_axes.c and test_splitting_long_exact.c (splitting_long.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "composition.h"
#include "internal.h"
#include "registry.h"
#include "splitting.h"
#include "testutil.h"

#define EPS 2.220446049250313e-16

/* ---- helpers -------------------------------------------------------------------------- */

static ch_stepper *make_stepper(const ch_method *m, const ch_system *sys)
{
    ch_stepper *s = NULL;
    ch_error err = {0, ""};
    ch_status st = ch_stepper_create(m, sys, &s, &err);
    if (st)
        print_error("%s on %s: %s\n", m->name, sys->name, err.message);
    assert_int_equal(st, CH_OK);
    return s;
}

/* n steps of T / n from (x0, y0) into (x, y). */
static void integrate(const ch_method *m, const ch_system *sys, double T, long n,
                      const double *x0, const double *y0, double *x, double *y)
{
    ch_stepper *s = make_stepper(m, sys);
    memcpy(x, x0, sizeof(double) * (size_t)sys->n);
    memcpy(y, y0, sizeof(double) * (size_t)sys->k);
    double t = 0.0, h = T / (double)n;
    for (long i = 0; i < n; i++)
        assert_int_equal(ch_step(s, &t, h, x, y), CH_OK);
    ch_stepper_destroy(s);
}

static double state_error(const ch_system *sys, const double *x, const double *y,
                          const double *xr, const double *yr)
{
    double ex = ch_test_max_diff(sys->n, x, xr), ey = ch_test_max_diff(sys->k, y, yr);
    return ex > ey ? ex : ey;
}

/* Observed order over T = 2 with n0 * 1.25^j steps (j = 0..7), against rk4 at h = 1e-4. */
static double observed_order(const ch_method *m, const ch_system *sys, const double *x0,
                             const double *y0, int n0)
{
    double xr[CH_MAX_N], yr[CH_MAX_K], x[CH_MAX_N], y[CH_MAX_K], h[8], err[8];
    integrate(&ch_method_rk4, sys, 2.0, 20000, x0, y0, xr, yr);
    for (int j = 0; j < 8; j++) {
        long n = lround(n0 * pow(1.25, j));
        h[j] = 2.0 / (double)n;
        integrate(m, sys, 2.0, n, x0, y0, x, y);
        err[j] = state_error(sys, x, y, xr, yr);
    }
    /* rk4 at h = 1e-4 is accurate to ~1e-14 over T = 2 (C h^4, C ~ 1e2), the splittings'
     * round-off is ~1e-14: points below 1e-11 are at that floor and dropped */
    return ch_test_order_slope(8, h, err, 1e-11);
}

/* Coarsest step count whose errors are in the asymptotic range, by order. */
static int first_steps(int order)
{
    return order <= 4 ? 16 : order <= 6 ? 6 : 4;
}

static int is_splitting(const ch_method *m)
{
    return ch_splitting_spec_of(m) != NULL ||
           (m->create == ch_composition_create &&
            ch_splitting_spec_of(((const ch_composition_spec *)m->data)->base) != NULL);
}

static int needs_exact_kinetic(const ch_method *m)
{
    const ch_splitting_spec *sp = ch_splitting_spec_of(m);
    if (!sp && m->create == ch_composition_create)
        sp = ch_splitting_spec_of(((const ch_composition_spec *)m->data)->base);
    return sp && sp->partition == CH_SPLIT_EXACT;
}

static const ch_piece *find_piece(const ch_system *sys, ch_piece_kind kind, int axis)
{
    for (int p = 0; p < sys->n_pieces; p++)
        if (sys->pieces[p].kind == kind && (kind != CH_PIECE_KINETIC_AXIS ||
                                            sys->pieces[p].axis == axis))
            return &sys->pieces[p];
    return NULL;
}

/* ---- the pieces are exact flows ------------------------------------------------------- */

/* A system whose Hamiltonian is one piece of a heavy top's: y_s^2 / 2 I_s (axis >= 0) or V. */
typedef struct piece_ctx {
    ch_rigid_body *rb;
    int axis;
} piece_ctx;

static int piece_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                             double *eta, double *XH)
{
    piece_ctx *p = ctx;
    const double *I = p->rb->params.inertia;
    for (int s = 0; s < 3; s++)
        eta[s] = XH[s] = 0.0;
    if (p->axis >= 0) {
        eta[p->axis] = y[p->axis] / I[p->axis];
        *H = 0.5 * y[p->axis] * eta[p->axis];
        return 0;
    }
    return p->rb->mechanical.potential(p->rb, t, x, H, XH);
}

static void pieces_match_rk4_on_their_hamiltonians(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    const double t = 0.7;
    for (int axis = -1; axis < 3; axis++) {
        piece_ctx pc = {&rb, axis};
        ch_system sys = rb.system;
        sys.ctx = &pc;
        sys.hamiltonian = piece_hamiltonian;
        sys.mechanical = NULL;
        sys.pieces = NULL;
        sys.n_pieces = 0;
        sys.invariants = NULL;
        sys.n_invariants = 0;
        double xr[4], yr[3], x[4], y[3];
        integrate(&ch_method_rk4, &sys, t, 2000, x0, y0, xr, yr);
        const ch_piece *p = axis < 0 ? find_piece(&rb.system, CH_PIECE_POTENTIAL, -1)
                                     : find_piece(&rb.system, CH_PIECE_KINETIC_AXIS, axis);
        assert_non_null(p);
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        assert_int_equal(p->flow(rb.system.ctx, p, 0.0, t, x, y), 0);
        /* rk4 at h = 3.5e-4 over t = 0.7: C t h^4 ~ 1e-14; round-off of 2000 steps ~1e-13 */
        CH_ASSERT_LE(state_error(&rb.system, x, y, xr, yr), 1e-12);
        if (axis >= 0) /* y_s is constant along its own piece, exactly */
            assert_true(y[axis] == y0[axis]);
        else /* the kick leaves x fixed, exactly */
            assert_true(memcmp(x, x0, sizeof x) == 0);
    }
}

/* The heavy top declares V, T1, T2, T3 and (with the exact free body) T; the free body no V. */
static void rigid_body_declares_its_pieces(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    assert_non_null(find_piece(&rb.system, CH_PIECE_POTENTIAL, -1));
    for (int s = 0; s < 3; s++)
        assert_non_null(find_piece(&rb.system, CH_PIECE_KINETIC_AXIS, s));
    assert_non_null(find_piece(&rb.system, CH_PIECE_KINETIC, -1));
    ch_test_free_body(&rb, x, y);
    assert_non_null(find_piece(&rb.system, CH_PIECE_KINETIC, -1));
    assert_null(find_piece(&rb.system, CH_PIECE_POTENTIAL, -1));
    for (int s = 0; s < 3; s++)
        assert_non_null(find_piece(&rb.system, CH_PIECE_KINETIC_AXIS, s));
}

/* The rigid body's written-out axis turns and kick against the generic flows from the
 * system's structure constants, exp action and mechanical split: the same maps, computed with
 * the half angle's double-angle forms instead of cos and sin of the angle. */
static void rigid_body_pieces_are_the_generic_flows(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    ch_test_seed(12);
    for (int trial = 0; trial < 50; trial++) {
        double x[4], y[3], xg[4], yg[3];
        ch_test_random_quaternion(x);
        for (int a = 0; a < 3; a++)
            y[a] = ch_test_uniform(-3.0, 3.0);
        const double h = ch_test_uniform(-2.0, 2.0);
        for (int a = 0; a < 3; a++) {
            const ch_piece *T = find_piece(&rb.system, CH_PIECE_KINETIC_AXIS, a);
            memcpy(xg, x, sizeof x);
            memcpy(yg, y, sizeof y);
            assert_int_equal(T->flow(rb.system.ctx, T, 0.0, h, x, y), 0);
            assert_int_equal(ch_piece_axis_flow(&rb.system, a, h, xg, yg), CH_OK);
            /* sines and cosines of angles up to |h y_a / I_a| <= 6, each a few ulps, on
             * |y| <= 5.2 and |lambda| = 1 */
            CH_ASSERT_LE(ch_test_max_diff(4, xg, x), 8 * EPS);
            CH_ASSERT_LE(ch_test_max_diff(3, yg, y), 8 * EPS * 5.2);
        }
        const ch_piece *V = find_piece(&rb.system, CH_PIECE_POTENTIAL, -1);
        memcpy(xg, x, sizeof x);
        memcpy(yg, y, sizeof y);
        assert_int_equal(V->flow(rb.system.ctx, V, 0.0, h, x, y), 0);
        assert_int_equal(ch_piece_kick_flow(&rb.system, 0.0, h, xg, yg), CH_OK);
        assert_true(memcmp(x, xg, sizeof x) == 0 && memcmp(y, yg, sizeof y) == 0); /* bits */
    }
}

/* The T piece is the exact free body with |y|^2 and y.Iinv.y put back to their values. */
static void free_body_piece_is_the_exact_flow_without_drift(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    const ch_piece *T = find_piece(&rb.system, CH_PIECE_KINETIC, -1);
    assert_non_null(T);
    const double *I = rb.params.inertia;
    double xa[4], ya[3], xb[4], yb[3];
    memcpy(xa, x0, sizeof xa);
    memcpy(ya, y0, sizeof ya);
    memcpy(xb, x0, sizeof xb);
    memcpy(yb, y0, sizeof yb);
    assert_int_equal(T->flow(rb.system.ctx, T, 0.0, 0.37, xa, ya), 0);
    assert_int_equal(ch_euler_top_flow(I, 0.37, xb, yb), CH_OK);
    /* the correction is a few ulps of |y| ~ 1.7 */
    CH_ASSERT_LE(ch_test_max_diff(3, ya, yb), 8 * EPS * 1.7);
    assert_true(memcmp(xa, xb, sizeof xa) == 0); /* the attitude is the closed form's */
    /* 1e5 calls: the invariants of the flow walk randomly instead of drifting */
    const double g0 = y0[0] * y0[0] + y0[1] * y0[1] + y0[2] * y0[2];
    const double e0 = y0[0] * y0[0] / I[0] + y0[1] * y0[1] / I[1] + y0[2] * y0[2] / I[2];
    double wg = 0.0, we = 0.0, rg = 0.0;
    memcpy(xb, x0, sizeof xb);
    memcpy(yb, y0, sizeof yb);
    for (int i = 0; i < 100000; i++) {
        assert_int_equal(T->flow(rb.system.ctx, T, 0.0, 0.05, xa, ya), 0);
        assert_int_equal(ch_euler_top_flow(I, 0.05, xb, yb), CH_OK);
        double g = ya[0] * ya[0] + ya[1] * ya[1] + ya[2] * ya[2];
        double e = ya[0] * ya[0] / I[0] + ya[1] * ya[1] / I[1] + ya[2] * ya[2] / I[2];
        wg = fmax(wg, fabs(g - g0));
        we = fmax(we, fabs(e - e0));
        rg = fmax(rg, fabs(yb[0] * yb[0] + yb[1] * yb[1] + yb[2] * yb[2] - g0));
    }
    print_message("  over 1e5 flows: |y|^2 error %.1e (closed form alone %.1e), 2T %.1e\n", wg,
                  rg, we);
    /* a random walk of ~eps |y|^2 per flow: sqrt(1e5) * 2.2e-16 * 3 = 2e-13, margin 5 */
    CH_ASSERT_LE(wg, 1e-12);
    CH_ASSERT_LE(we, 1e-12);
}

/* On the free body every split-exact method is the exact solution: all its flows fuse. */
static void split_exact_is_exact_on_the_free_body(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3], xr[4], yr[3];
    ch_test_free_body(&rb, x0, y0);
    memcpy(xr, x0, sizeof xr);
    memcpy(yr, y0, sizeof yr);
    assert_int_equal(ch_euler_top_flow(rb.params.inertia, 10.0, xr, yr), CH_OK);
    const char *names[] = {"split-exact", "split-exact-kahanli8", "split-exact-srkn11b"};
    for (int i = 0; i < 3; i++) {
        double x[4], y[3];
        integrate(ch_method_find(names[i]), &rb.system, 10.0, 100, x0, y0, x, y);
        /* 100 exact flows against one: the closed form's round-off, ~sqrt(100) 1e-15 */
        CH_ASSERT_LE(state_error(&rb.system, x, y, xr, yr), 1e-13);
    }
}

/* ---- a user-defined system gets splitting for free ------------------------------------ */

/* The heavy top written by a user with body axes 1 and 2 swapped: user axis u is body axis
 * swap_axis[u]. Its structure constants c'_rs^m = eps_{s(r) s(s) s(m)} = -eps_rsm are not
 * so(3)'s table, so the generic pieces take the matrix-exponential path. Gravity may be
 * modulated in time: V = (1 + amp sin(freq t)) M g r_c . gamma. */
static const int swap_axis[3] = {1, 0, 2};

typedef struct user_top {
    double inertia[9], inverse_inertia[9];
    double weight[3]; /* M g r_c in body axes */
    double amp, freq;
    double c[27];
    ch_mechanical mech;
    ch_piece_set set;
    ch_system sys;
} user_top;

static int user_operators(void *ctx, double t, const double *l, double *F, double *F0)
{
    (void)ctx;
    (void)t;
    (void)F0;
    /* columns X_b x = 1/2 lambda (x) e_b of the body axes b */
    const double G[4][3] = {{-l[1], -l[2], -l[3]},
                            {l[0], -l[3], l[2]},
                            {l[3], l[0], -l[1]},
                            {-l[2], l[1], l[0]}};
    for (int i = 0; i < 4; i++)
        for (int u = 0; u < 3; u++)
            F[i * 3 + u] = 0.5 * G[i][swap_axis[u]];
    return 0;
}

static int user_potential(void *ctx, double t, const double *x, double *V, double *XV)
{
    user_top *u = ctx;
    double g[3], f = 1.0 + u->amp * sin(u->freq * t), *w = u->weight;
    ch_quat_vertical(x, g);
    const double wxg[3] = {w[1] * g[2] - w[2] * g[1], w[2] * g[0] - w[0] * g[2],
                           w[0] * g[1] - w[1] * g[0]};
    *V = f * (w[0] * g[0] + w[1] * g[1] + w[2] * g[2]);
    for (int a = 0; a < 3; a++)
        XV[a] = f * wxg[swap_axis[a]];
    return 0;
}

static int user_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                            double *eta, double *XH)
{
    user_top *u = ctx;
    double V;
    user_potential(ctx, t, x, &V, XH);
    double T = 0.0;
    for (int a = 0; a < 3; a++) {
        eta[a] = u->inverse_inertia[4 * a] * y[a];
        T += 0.5 * eta[a] * y[a];
    }
    *H = T + V;
    return 0;
}

static int user_exp_action(void *ctx, const double *xi, const double *x, double *x_out)
{
    (void)ctx;
    double body[3];
    for (int a = 0; a < 3; a++)
        body[swap_axis[a]] = xi[a];
    ch_quat_exp_action(body, x, x_out);
    return 0;
}

/* Builds the user top from a heavy top's parameters; x0, y0 map the heavy top's state. */
static void user_top_init(user_top *u, const ch_rigid_body *rb, double amp, double freq)
{
    memset(u, 0, sizeof *u);
    for (int a = 0; a < 3; a++) {
        u->inertia[4 * a] = rb->params.inertia[swap_axis[a]];
        u->inverse_inertia[4 * a] = 1.0 / u->inertia[4 * a];
        u->weight[a] = rb->weight_moment[a];
    }
    u->amp = amp;
    u->freq = freq;
    for (int r = 0; r < 3; r++)
        for (int s = 0; s < 3; s++)
            for (int m = 0; m < 3; m++)
                u->c[(r * 3 + s) * 3 + m] =
                    rb->system.structure_constants[(swap_axis[r] * 3 + swap_axis[s]) * 3 +
                                                   swap_axis[m]];
    u->mech = (ch_mechanical){u->inertia, u->inverse_inertia, user_potential};
    u->sys.name = "user top";
    u->sys.n = 4;
    u->sys.k = 3;
    u->sys.ctx = u;
    u->sys.operators = user_operators;
    u->sys.structure_constants = u->c;
    u->sys.hamiltonian = user_hamiltonian;
    u->sys.exp_action = user_exp_action;
    u->sys.mechanical = &u->mech;
    ch_error err = {0, ""};
    ch_status st = ch_piece_set_attach(&u->set, &u->sys, &err);
    if (st)
        print_error("%s\n", err.message);
    assert_int_equal(st, CH_OK);
}

static void to_user(const double *y, double *yu)
{
    for (int a = 0; a < 3; a++)
        yu[a] = y[swap_axis[a]];
}

static void user_top_is_a_consistent_system(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3], yu[3];
    ch_test_heavy_top(&rb, x, y);
    user_top u;
    user_top_init(&u, &rb, 0.0, 0.0);
    to_user(y, yu);
    ch_check_report rep;
    assert_int_equal(ch_system_check(&u.sys, 0, x, yu, &rep, NULL), CH_OK);
    /* as for the heavy top (test_system.c): central differences of linear / quadratic
     * functions are exact but for round-off eps |f| / e ~ 1e-10; the exp-action check runs
     * RK4 with 2000 steps (~1e-15) */
    CH_ASSERT_LE(rep.commutator, 1e-9);
    CH_ASSERT_LE(rep.eta, 1e-9);
    CH_ASSERT_LE(rep.XH, 1e-9);
    CH_ASSERT_LE(rep.exp_action, 1e-12);
    assert_int_equal(u.sys.n_pieces, 4);
}

static void generic_axis_flow_matches_closed_form(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    user_top u;
    user_top_init(&u, &rb, 0.0, 0.0);
    ch_test_seed(11);
    for (int trial = 0; trial < 20; trial++) {
        double x[4], y[3], xu[4], yu[3], ym[3];
        ch_test_random_quaternion(x);
        for (int a = 0; a < 3; a++)
            y[a] = ch_test_uniform(-3.0, 3.0);
        memcpy(xu, x, sizeof x);
        to_user(y, yu);
        const double h = ch_test_uniform(-2.0, 2.0);
        for (int a = 0; a < 3; a++) {
            assert_int_equal(ch_piece_axis_flow(&u.sys, a, h, xu, yu), CH_OK);
            assert_int_equal(ch_piece_axis_flow(&rb.system, swap_axis[a], h, x, y), CH_OK);
        }
        to_user(y, ym);
        /* ch_matrix_exp is accurate to round-off (degree-18 Taylor after scaling), |y| <= 5 */
        CH_ASSERT_LE(ch_test_max_diff(4, xu, x), 1e-14);
        CH_ASSERT_LE(ch_test_max_diff(3, yu, ym), 5e-14);
    }
}

static void user_system_gets_the_same_splitting(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3], y0u[3];
    ch_test_heavy_top(&rb, x0, y0);
    user_top u;
    user_top_init(&u, &rb, 0.0, 0.0);
    to_user(y0, y0u);
    const char *names[] = {"split-lie", "split-axes", "split-axes-yoshida4"};
    for (int i = 0; i < 3; i++) {
        const ch_method *m = ch_method_find(names[i]);
        double x[4], y[3], xu[4], yu[3], ym[3];
        integrate(m, &rb.system, 2.0, 200, x0, y0, x, y);
        integrate(m, &u.sys, 2.0, 200, x0, y0u, xu, yu);
        to_user(y, ym);
        /* the default axis order goes by inertia, so both run the same physical flows; they
         * differ by the rounding of the matrix exponential: ~eps per flow over ~4000 flows */
        CH_ASSERT_LE(ch_test_max_diff(4, xu, x), 1e-12);
        CH_ASSERT_LE(ch_test_max_diff(3, yu, ym), 1e-12);
    }
}

/* A time-dependent potential: the kicks must be evaluated where the clock stands. */
static void time_dependent_potential_keeps_the_orders(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3], y0u[3];
    ch_test_heavy_top(&rb, x0, y0);
    user_top u;
    user_top_init(&u, &rb, 0.5, 3.0);
    to_user(y0, y0u);
    const char *names[] = {"split-lie", "split-axes", "split-axes-yoshida4",
                           "split-axes-kahanli6"};
    for (int i = 0; i < 4; i++) {
        const ch_method *m = ch_method_find(names[i]);
        double p = observed_order(m, &u.sys, x0, y0u, first_steps(m->order));
        print_message("  %-22s on the modulated user top: observed order %.2f\n", m->name, p);
        CH_ASSERT_ORDER(p, m->order); /* docs/design.md sec. 6.2 */
    }
}

/* ---- composition tables --------------------------------------------------------------- */

static double sum_abs_pow(int n, const double *w, int q)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += pow(fabs(w[i]), q);
    return s;
}

static double sum_pow(int n, const double *w, int q)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += pow(w[i], q);
    return s;
}

static void tables_weights_sum_to_one(void **state)
{
    (void)state;
    for (int t = 0; ch_compositions_all[t]; t++) {
        const ch_composition *c = ch_compositions_all[t];
        const int no = c->kind == CH_COMPOSE_SPLIT ? c->stages + 1 : c->stages;
        /* rounding of the stored weights and of the sum: stages eps max|w| */
        CH_ASSERT_NEAR(sum_pow(no, c->weights, 1), 1.0, no * EPS * sum_abs_pow(no, c->weights, 1));
        if (c->kind == CH_COMPOSE_SPLIT)
            CH_ASSERT_NEAR(sum_pow(c->stages, c->inner, 1), 1.0,
                           c->stages * EPS * sum_abs_pow(c->stages, c->inner, 1));
    }
}

static void tables_symmetric(void **state)
{
    (void)state;
    for (int t = 0; ch_compositions_all[t]; t++) {
        const ch_composition *c = ch_compositions_all[t];
        assert_true(c->symmetric); /* every shipped table claims it, and the flags rely on it */
        const int no = c->kind == CH_COMPOSE_SPLIT ? c->stages + 1 : c->stages;
        for (int i = 0; i < no; i++)
            assert_true(c->weights[i] == c->weights[no - 1 - i]);
        for (int i = 0; c->inner && i < c->stages; i++)
            assert_true(c->inner[i] == c->inner[c->stages - 1 - i]);
    }
}

/* A symmetric composition of a symmetric second-order method has order p only if the odd
 * power sums of its weights vanish below p: the h^q error term q = 3, 5, .. of the base is
 * multiplied by sum g^q (Yoshida 1990; Hairer-Lubich-Wanner V.3.2). */
static void base_tables_odd_power_sums_vanish(void **state)
{
    (void)state;
    for (int t = 0; ch_compositions_all[t]; t++) {
        const ch_composition *c = ch_compositions_all[t];
        if (c->kind != CH_COMPOSE_BASE)
            continue;
        for (int q = 3; q < c->order; q += 2) {
            double s = sum_pow(c->stages, c->weights, q);
            print_message("  %-10s sum g^%d = %9.2e\n", c->name, q, s);
            /* each w^q carries q eps |w|^q of rounding; 4 q eps sum |w|^q bounds the sum */
            CH_ASSERT_SMALL(s, 4.0 * q * EPS * sum_abs_pow(c->stages, c->weights, q));
        }
        /* and the next one does not vanish: the order is not higher than claimed */
        assert_true(fabs(sum_pow(c->stages, c->weights, c->order + 1)) > 1e-6);
    }
}

/* Quadrature conditions of a two-piece splitting B(o1) A(i1) .. A(im) B(o_{m+1}): to first
 * order in B the kicks sample the free flow like a quadrature with nodes c_j (the A-time
 * before kick j), so order p needs sum_j o_j c_j^q = 1/(q+1) for q < p; likewise the drifts
 * with nodes d_l (the B-time before drift l), but for a Runge-Kutta-Nystrom table only up to
 * q = 2, since ad_B^3 A = 0 removes the others (Blanes & Moan 2002, sec. 2). */
static double kick_quadrature(const ch_composition *c, int q)
{
    double s = 0.0, node = 0.0;
    for (int j = 0; j <= c->stages; j++) {
        s += c->weights[j] * pow(node, q);
        if (j < c->stages)
            node += c->inner[j];
    }
    return s - 1.0 / (q + 1);
}

static double drift_quadrature(const ch_composition *c, int q)
{
    double s = 0.0, node = 0.0;
    for (int l = 0; l < c->stages; l++) {
        node += c->weights[l];
        s += c->inner[l] * pow(node, q);
    }
    return s - 1.0 / (q + 1);
}

static void split_tables_quadrature_conditions(void **state)
{
    (void)state;
    for (int t = 0; ch_compositions_all[t]; t++) {
        const ch_composition *c = ch_compositions_all[t];
        if (c->kind != CH_COMPOSE_SPLIT)
            continue;
        const int drift_max = c->nystrom ? 2 : c->order - 1;
        for (int q = 0; q < c->order; q++) {
            /* the published 15-digit coefficients satisfy these to round-off: 1e-14 */
            CH_ASSERT_SMALL(kick_quadrature(c, q), 1e-14);
            if (q <= drift_max)
                CH_ASSERT_SMALL(drift_quadrature(c, q), 1e-14);
        }
        /* not of higher order than claimed: the next kick condition fails */
        assert_true(fabs(kick_quadrature(c, c->order)) > 1e-7);
        print_message("  %-8s kick q=%d: %.1e; drift q=%d: %.1e\n", c->name, c->order,
                      kick_quadrature(c, c->order), drift_max + 1,
                      drift_quadrature(c, drift_max + 1));
    }
    /* SRKN11b is no general splitting: its drift condition q = 4 fails, so its order 6 rests
     * on {V, {V, {V, T}}} = 0 (tested below) */
    assert_true(fabs(drift_quadrature(&ch_comp_srkn11b, 4)) > 1e-6);
}

/* Each registered composition carries its table's order and stages and its base's flags and
 * needs; its name is "<base>-<table>". */
static void composition_descriptors_are_consistent(void **state)
{
    (void)state;
    int count = 0;
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (m->create != ch_composition_create)
            continue;
        count++;
        const ch_composition_spec *cs = m->data;
        char name[96];
        snprintf(name, sizeof name, "%s-%s", cs->base->name, cs->table->name);
        assert_string_equal(m->name, name);
        assert_int_equal(m->order, cs->table->order);
        assert_int_equal(m->stages, cs->table->stages);
        assert_int_equal(m->flags, cs->base->flags | CH_METHOD_COMPOSITION);
        assert_int_equal(m->needs, cs->base->needs);
        assert_true(cs->base->flags & CH_METHOD_SYMMETRIC);
        assert_int_equal(cs->base->order, 2);
        assert_true(ch_method_find(m->name) == m);
    }
    assert_true(count >= 16);
}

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
        CH_ASSERT_LE(p, m->order + 0.5); /* not of a higher order than it claims */
        tested++;
    }
    assert_true(tested >= 19);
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
            kicks = (unsigned long)s + 1, flows = (unsigned long)s, free_flows = 1;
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

/* The consequence: SRKN11b with the kick outside has order 6; with the roles of T and V
 * swapped it needs {T, {T, {T, V}}} = 0, which fails, and it drops to order 4. S10, a general
 * splitting, keeps order 6 either way. (At order 4 the condition cannot show: a symmetric
 * method has no even-degree error terms, and [B, [B, [B, A]]] is of degree 4.) */
static void nystrom_tables_need_the_kick_outside(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    const ch_composition *tabs[] = {&ch_comp_srkn11b, &ch_comp_bm10};
    for (int i = 0; i < 2; i++) {
        const ch_composition *c = tabs[i];
        /* swapped: T(o1) V(i1) .. V(im) T(o_{m+1}) = V(0) T(o1) V(i1) .. T(o_{m+1}) V(0) */
        double outer[16] = {0}, inner[16];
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
        double ps = observed_order(&ms, &rb.system, x0, y0, first_steps(6));
        double pw = observed_order(&mw, &rb.system, x0, y0, first_steps(6));
        print_message("  %s: kick outside %.2f, T outside %.2f\n", c->name, ps, pw);
        CH_ASSERT_ORDER(ps, 6.0); /* docs/design.md sec. 6.2 */
        if (c->nystrom)
            CH_ASSERT_LE(pw, 4.0 + 0.5); /* symmetric, so of even order: 4, not 6 */
        else
            CH_ASSERT_ORDER(pw, 6.0);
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

/* ---- symmetry, invariants, scenes ----------------------------------------------------- */

static void symmetric_splittings_are_reversible(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (!is_splitting(m))
            continue;
        ch_stepper *s = make_stepper(m, &rb.system);
        double x[4], y[3], t = 0.0;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        assert_int_equal(ch_step(s, &t, 0.1, x, y), CH_OK);
        assert_int_equal(ch_step(s, &t, -0.1, x, y), CH_OK);
        double d = state_error(&rb.system, x, y, x0, y0);
        if (m->flags & CH_METHOD_SYMMETRIC) /* round-off of up to ~200 flows: 1e-14 */
            CH_ASSERT_LE(d, 1e-14);
        else /* Lie-Trotter: the error of the adjoint, O(h^2) */
            assert_true(d > 1e-6);
        ch_stepper_destroy(s);
    }
}

/* A short run of every splitting: the Casimir |gamma|^2, the area integral and |lambda|^2 stay
 * at round-off, a random walk of eps |y| ~ 1e-15 per flow over 1e4 steps of up to ~120 flows
 * (~1e-12); the 1e6-step runs are in test_splitting_long_*.c. */
static void invariants_at_round_off(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3], v0[8], v[8];
    ch_test_heavy_top(&rb, x0, y0);
    assert_int_equal(ch_system_invariants(&rb.system, 0.0, x0, y0, v0), CH_OK);
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (!is_splitting(m))
            continue;
        ch_stepper *s = make_stepper(m, &rb.system);
        double x[4], y[3], t = 0.0, worst[3] = {0, 0, 0};
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        for (int j = 0; j < 10000; j++) {
            assert_int_equal(ch_step(s, &t, 0.05, x, y), CH_OK);
            assert_int_equal(ch_system_invariants(&rb.system, t, x, y, v), CH_OK);
            worst[0] = fmax(worst[0], fabs(v[CH_RB_GAMMA_NORM]));
            worst[1] = fmax(worst[1], fabs(v[CH_RB_AREA] - v0[CH_RB_AREA]));
            worst[2] = fmax(worst[2], fabs(v[CH_RB_NORM]));
        }
        CH_ASSERT_LE(worst[0], 1e-12);
        CH_ASSERT_LE(worst[1], 1e-12);
        CH_ASSERT_LE(worst[2], 1e-12);
        ch_stepper_destroy(s);
    }
}

/* Every splitting runs every shipped scene (as `chetayev run --method NAME SCENE` does). */
static void every_scene_runs(void **state)
{
    (void)state;
    const char *dir = getenv("CH_SOURCE_DIR");
    if (!dir)
        skip();
    const char *scenes[] = {"heavy_top.ini", "free_body.ini", "lagrange_top.ini"};
    for (int f = 0; f < 3; f++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/scenes/%s", dir, scenes[f]);
        ch_scene sc;
        ch_error err = {0, ""};
        ch_status st = ch_scene_load(path, &sc, &err);
        if (st)
            print_error("%s\n", err.message);
        assert_int_equal(st, CH_OK);
        ch_rigid_body rb;
        double x[4], y[3];
        assert_int_equal(ch_rigid_body_init(&rb, &sc.body, NULL), CH_OK);
        for (int i = 0; i < ch_method_count(); i++) {
            const ch_method *m = ch_method_at(i);
            if (!is_splitting(m))
                continue;
            assert_int_equal(
                ch_rigid_body_state(&rb, sc.quaternion, sc.angular_velocity, x, y, NULL), CH_OK);
            ch_stepper *s = make_stepper(m, &rb.system);
            double t = 0.0;
            assert_int_equal(ch_integrate(s, &t, 1.0, sc.step, x, y, NULL), CH_OK);
            ch_stepper_destroy(s);
        }
    }
}

/* ---- rejected inputs ------------------------------------------------------------------ */

static int failing_potential(void *ctx, double t, const double *x, double *V, double *XV)
{
    (void)ctx;
    (void)t;
    (void)x;
    *V = XV[0] = XV[1] = XV[2] = 0.0;
    return 1;
}

static void rejected_inputs(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x0[4], y0[3];
    ch_test_heavy_top(&rb, x0, y0);
    ch_error err = {0, ""};
    ch_stepper *s = NULL;

    /* a system without pieces */
    ch_system bare = rb.system;
    bare.pieces = NULL;
    bare.n_pieces = 0;
    assert_int_equal(ch_stepper_create(&ch_method_split_axes, &bare, &s, &err),
                     CH_EUNSUPPORTED);
    assert_null(s);

    /* pieces without the axis ones: the axis splitting names what is missing */
    ch_system kick_only = rb.system;
    kick_only.pieces = find_piece(&rb.system, CH_PIECE_POTENTIAL, -1);
    kick_only.n_pieces = 1;
    assert_int_equal(ch_stepper_create(&ch_method_split_axes, &kick_only, &s, &err),
                     CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "y_1^2/2I_1"));
    /* and without the exact kinetic piece, split-exact says so */
    assert_int_equal(ch_stepper_create(&ch_method_split_exact, &kick_only, &s, &err),
                     CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "exact kinetic piece"));

    /* a bad axis order */
    ch_splitting_spec spec = {CH_SPLIT_AXES, CH_SPLIT_STRANG, CH_AXES_LITERAL, 3, {0, 0, 2}};
    ch_method m;
    assert_int_equal(ch_splitting_method_init(&m, "bad", NULL, &spec, &err), CH_OK);
    assert_int_equal(ch_stepper_create(&m, &rb.system, &s, &err), CH_EINVAL);
    assert_non_null(strstr(err.message, "permutation"));
    spec.axis_order[1] = 1;
    spec.n_axes = 2;
    assert_int_equal(ch_splitting_method_init(&m, "bad", NULL, &spec, &err), CH_OK);
    assert_int_equal(ch_stepper_create(&m, &rb.system, &s, &err), CH_EINVAL);
    spec.n_axes = 3;
    spec.scheme = (ch_split_scheme)7;
    assert_int_equal(ch_splitting_method_init(&m, "bad", NULL, &spec, &err), CH_EINVAL);
    spec.scheme = CH_SPLIT_STRANG;
    spec.n_axes = CH_MAX_K + 1;
    assert_int_equal(ch_splitting_method_init(&m, "bad", NULL, &spec, &err), CH_EDIM);
    assert_int_equal(ch_splitting_method_init(NULL, "bad", NULL, &spec, &err), CH_ENULL);

    /* generic pieces need constant structure, an exp action, a diagonal mechanical split */
    ch_piece_set set;
    ch_system u = rb.system;
    u.exp_action = NULL;
    assert_int_equal(ch_piece_set_attach(&set, &u, &err), CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "exp action"));
    u = rb.system;
    u.structure_constants = NULL;
    assert_int_equal(ch_piece_set_attach(&set, &u, &err), CH_EUNSUPPORTED);
    u = rb.system;
    u.mechanical = NULL;
    assert_int_equal(ch_piece_set_attach(&set, &u, &err), CH_EUNSUPPORTED);
    double full[9] = {1, 0.1, 0, 0.1, 0.5, 0, 0, 0, 1.0 / 3.0};
    ch_mechanical mech = rb.mechanical;
    mech.inverse_inertia = full;
    u = rb.system;
    u.mechanical = &mech;
    assert_int_equal(ch_piece_set_attach(&set, &u, &err), CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "diagonal"));
    assert_int_equal(ch_piece_set_attach(NULL, &u, &err), CH_ENULL);
    assert_int_equal(ch_piece_axis_flow(&u, 3, 0.1, x0, y0), CH_EDIM);

    /* a failing potential fails the step with CH_ECALLBACK and leaves the state untouched */
    user_top ut;
    user_top_init(&ut, &rb, 0.0, 0.0);
    ut.mech.potential = failing_potential;
    s = make_stepper(&ch_method_split_axes_yoshida4, &ut.sys);
    double x[4], y[3], t = 0.0;
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    assert_int_equal(ch_step(s, &t, 0.1, x, y), CH_ECALLBACK);
    assert_true(t == 0.0);
    assert_true(memcmp(x, x0, sizeof x) == 0 && memcmp(y, y0, sizeof y) == 0);
    assert_non_null(strstr(ch_stepper_message(s), "piece V"));
    ch_stepper_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pieces_match_rk4_on_their_hamiltonians),
        cmocka_unit_test(rigid_body_declares_its_pieces),
        cmocka_unit_test(rigid_body_pieces_are_the_generic_flows),
        cmocka_unit_test(free_body_piece_is_the_exact_flow_without_drift),
        cmocka_unit_test(split_exact_is_exact_on_the_free_body),
        cmocka_unit_test(user_top_is_a_consistent_system),
        cmocka_unit_test(generic_axis_flow_matches_closed_form),
        cmocka_unit_test(user_system_gets_the_same_splitting),
        cmocka_unit_test(time_dependent_potential_keeps_the_orders),
        cmocka_unit_test(tables_weights_sum_to_one),
        cmocka_unit_test(tables_symmetric),
        cmocka_unit_test(base_tables_odd_power_sums_vanish),
        cmocka_unit_test(split_tables_quadrature_conditions),
        cmocka_unit_test(composition_descriptors_are_consistent),
        cmocka_unit_test(splitting_orders_on_the_heavy_top),
        cmocka_unit_test(composition_calls_an_opaque_base),
        cmocka_unit_test(fused_equals_unfused_with_fewer_kicks),
        cmocka_unit_test(evaluations_per_step),
        cmocka_unit_test(nystrom_condition_holds_for_the_heavy_top),
        cmocka_unit_test(nystrom_tables_need_the_kick_outside),
        cmocka_unit_test(axis_order_effect_and_default),
        cmocka_unit_test(symmetric_splittings_are_reversible),
        cmocka_unit_test(invariants_at_round_off),
        cmocka_unit_test(every_scene_runs),
        cmocka_unit_test(rejected_inputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
