/* Systems a user writes against the public headers, and what the library must do with them:
 * a spherical pendulum (so(3) acting on the sphere, generic splitting pieces) that behaves as
 * itself when copied with other parameters; ch_system_check's verdict on wrong formulas; and a
 * hand-reduced Chaplygin sleigh whose commutators are not its c_rs^m, which the Lie-group
 * methods must refuse. */
#include <math.h>
#include <string.h>

#include "testutil.h"

/* ---- spherical pendulum: x a unit vector (pivot to bob), X_s x = x (x) e_s -------------- */

typedef struct pendulum {
    double m, l, g;
    double inertia[9], inverse_inertia[9];
    ch_mechanical mechanical;
    ch_piece_set pieces;
    int flip_XH, reverse_exp, nan_exp; /* deliberate errors for the self-check's verdict */
} pendulum;

/* c_rs^m = epsilon_rsm: [x (x) e_r, x (x) e_s] = x (x) (e_r (x) e_s) for these vector fields */
static const double so3_c[27] = {0, 0, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0, 0,
                                 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0, 0};

static int pend_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx, (void)t, (void)F0;
    /* (x (x) e_s)_i = eps_ijs x_j */
    F[0] = 0.0, F[1] = -x[2], F[2] = x[1];
    F[3] = x[2], F[4] = 0.0, F[5] = -x[0];
    F[6] = -x[1], F[7] = x[0], F[8] = 0.0;
    return 0;
}

static int pend_potential(void *ctx, double t, const double *x, double *V, double *XV)
{
    (void)t;
    const pendulum *p = ctx;
    const double w = p->m * p->g * p->l, sign = p->flip_XH ? -1.0 : 1.0;
    *V = w * x[2];
    XV[0] = sign * -w * x[1], XV[1] = sign * w * x[0], XV[2] = 0.0;
    return 0;
}

static int pend_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                            double *eta, double *XH)
{
    const pendulum *p = ctx;
    const double J = p->m * p->l * p->l;
    double V;
    pend_potential(ctx, t, x, &V, XH);
    *H = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) / (2.0 * J) + V;
    for (int s = 0; s < 3; s++)
        eta[s] = y[s] / J;
    return 0;
}

/* The flow of x' = x (x) xi for unit time: x turned by -|xi| about xi (Rodrigues). */
static int pend_exp(void *ctx, const double *xi, const double *x, double *out)
{
    const pendulum *p = ctx;
    const double th = sqrt(xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
    double v[3] = {x[0], x[1], x[2]};
    if (th == 0.0) {
        memcpy(out, v, sizeof v);
        return 0;
    }
    const double n[3] = {xi[0] / th, xi[1] / th, xi[2] / th};
    const double c = cos(th), s = (p->reverse_exp ? 1.0 : -1.0) * sin(th);
    const double nx[3] = {n[1] * v[2] - n[2] * v[1], n[2] * v[0] - n[0] * v[2],
                          n[0] * v[1] - n[1] * v[0]};
    const double nv = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
    for (int i = 0; i < 3; i++)
        out[i] = p->nan_exp ? NAN : v[i] * c + nx[i] * s + n[i] * nv * (1.0 - c);
    return 0;
}

static int pend_constraints(void *ctx, const double *x, double *r)
{
    (void)ctx;
    r[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - 1.0;
    return 0;
}

static int pend_project(void *ctx, double *x)
{
    (void)ctx;
    const double n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (int i = 0; i < 3; i++)
        x[i] /= n;
    return 0;
}

/* Builds the pendulum's system with generic splitting pieces; p must outlive sys. */
static void pendulum_init(pendulum *p, ch_system *sys, double g)
{
    memset(p, 0, sizeof *p);
    p->m = 1.5, p->l = 0.8, p->g = g;
    const double J = p->m * p->l * p->l;
    for (int i = 0; i < 3; i++) {
        p->inertia[4 * i] = J;
        p->inverse_inertia[4 * i] = 1.0 / J;
    }
    p->mechanical = (ch_mechanical){p->inertia, p->inverse_inertia, pend_potential};
    *sys = (ch_system){0};
    sys->name = "spherical pendulum";
    sys->n = 3, sys->k = 3;
    sys->ctx = p;
    sys->operators = pend_operators;
    sys->structure_constants = so3_c;
    sys->hamiltonian = pend_hamiltonian;
    sys->exp_action = pend_exp;
    sys->mechanical = &p->mechanical;
    sys->n_constraints = 1;
    sys->constraints = pend_constraints;
    sys->project = pend_project;
    assert_int_equal(ch_piece_set_attach(&p->pieces, sys, NULL), CH_OK);
}

static const double pend_x0[3] = {0.6, 0.0, -0.8}, pend_y0[3] = {0.1, 0.7, 0.2};

static void pendulum_passes_check(void **state)
{
    (void)state;
    pendulum p;
    ch_system sys;
    pendulum_init(&p, &sys, 2.5);
    ch_check_report r;
    ch_error err;
    assert_int_equal(ch_system_check(&sys, 0.0, pend_x0, pend_y0, &r, &err), CH_OK);
    /* linear operators, quadratic H*: differences exact but for round-off ~1e-10 */
    CH_ASSERT_LE(r.commutator, 1e-9);
    CH_ASSERT_LE(r.XH, 1e-9);
    CH_ASSERT_LE(r.exp_action, 1e-12);
    CH_ASSERT_NEAR(r.tolerance, CH_CHECK_TOLERANCE * r.scale, 0.0);
}

/* A copy of the system with its own context (g = 5 instead of 2.5) runs as the pendulum built
 * fresh with g = 5, with every method that supports it: the same operations on the same numbers,
 * so the same bits. The generic pieces used to find their system through the piece set, so the
 * splittings ran the copy on the original's g. */
static void copied_system_behaves_as_itself(void **state)
{
    (void)state;
    pendulum pa, pc, pb;
    ch_system a, fresh;
    pendulum_init(&pa, &a, 2.5);
    pendulum_init(&pc, &fresh, 5.0);
    pb = pa;
    pb.g = 5.0;
    ch_system copy = a;
    copy.ctx = &pb;
    int compared = 0;
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        double xs[2][3], ys[2][3];
        const ch_system *sys[2] = {&fresh, &copy};
        ch_stepper *st = NULL;
        /* split-exact and its compositions need an exact kinetic piece, split-sym and its
         * compositions the symmetric-top pieces, the projections declared first integrals:
         * refused for both */
        if (ch_stepper_create(m, &fresh, &st, NULL) == CH_EUNSUPPORTED) {
            assert_int_equal(ch_stepper_create(m, &copy, &st, NULL), CH_EUNSUPPORTED);
            assert_true(strncmp(m->name, "split-exact", 11) == 0 ||
                        strncmp(m->name, "split-sym", 9) == 0 || ch_test_nonholonomic_only(m) ||
                        (m->needs & CH_NEED_FIRST_INTEGRALS));
            continue;
        }
        ch_stepper_destroy(st);
        for (int j = 0; j < 2; j++) {
            ch_error err;
            if (ch_stepper_create(m, sys[j], &st, &err) != CH_OK)
                fail_msg("%s refused the pendulum: %s", m->name, err.message);
            memcpy(xs[j], pend_x0, sizeof pend_x0);
            memcpy(ys[j], pend_y0, sizeof pend_y0);
            double t = 0.0;
            assert_int_equal(ch_integrate(st, &t, 2.0, 0.05, xs[j], ys[j], NULL), CH_OK);
            ch_stepper_destroy(st);
        }
        double d = fmax(ch_test_max_diff(3, xs[0], xs[1]), ch_test_max_diff(3, ys[0], ys[1]));
        /* d is NaN-safe: max_diff of equal finite vectors is exactly 0 */
        if (!(d == 0.0))
            fail_msg("%s: the copy with g = 5 differs from the fresh g = 5 pendulum by %.3g",
                     m->name, d);
        compared++;
    }
    /* the loop did compare: every family but split-exact runs on the pendulum */
    assert_true(compared >= 20);
}

/* The same for the heavy top: its system copied with ctx pointing to a body with g = 5 runs as
 * that body, with every method (its pieces and mechanical split read the body through ctx),
 * except the projections: the first integrals were declared for the original system, so the
 * copy is refused by them, saying so (a copy pointing to a body that keeps less would
 * otherwise be projected onto integrals it does not have). */
static void copied_heavy_top_behaves_as_itself(void **state)
{
    (void)state;
    ch_rigid_body a, b;
    ch_rigid_body_params pa = {{1.3, 1.7, 2.2}, 2.0, {0.3, -0.2, 0.5}, 1, 2.5}, pb = pa;
    pb.g = 5.0;
    assert_int_equal(ch_rigid_body_init(&a, &pa, NULL), CH_OK);
    assert_int_equal(ch_rigid_body_init(&b, &pb, NULL), CH_OK);
    ch_system copy = a.system;
    copy.ctx = &b;
    const double q[4] = {cos(0.3), sin(0.3), 0.0, 0.0}, w[3] = {0.4, -0.7, 1.1};
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        if (ch_test_nonholonomic_only(m))
            continue;
        double xs[2][4], ys[2][3];
        const ch_system *sys[2] = {&b.system, &copy};
        if (m->needs & CH_NEED_FIRST_INTEGRALS) {
            ch_stepper *st = NULL;
            ch_error err;
            assert_int_equal(ch_stepper_create(m, &b.system, &st, &err), CH_OK);
            ch_stepper_destroy(st);
            assert_int_equal(ch_stepper_create(m, &copy, &st, &err), CH_EUNSUPPORTED);
            assert_non_null(strstr(err.message, "declared for another system"));
            continue;
        }
        for (int j = 0; j < 2; j++) {
            ch_stepper *st = NULL;
            ch_error err;
            if (ch_stepper_create(m, sys[j], &st, &err) != CH_OK)
                fail_msg("%s refused the heavy top: %s", m->name, err.message);
            assert_int_equal(ch_rigid_body_state(&b, q, w, xs[j], ys[j], NULL), CH_OK);
            double t = 0.0;
            assert_int_equal(ch_integrate(st, &t, 0.5, 0.01, xs[j], ys[j], NULL), CH_OK);
            ch_stepper_destroy(st);
        }
        double d = fmax(ch_test_max_diff(4, xs[0], xs[1]), ch_test_max_diff(3, ys[0], ys[1]));
        if (!(d == 0.0))
            fail_msg("%s: the copy with g = 5 differs from the g = 5 top by %.3g", m->name, d);
    }
}

/* Each deliberate error is caught with its own figure and named in the message. */
static void check_verdict_names_each_error(void **state)
{
    (void)state;
    pendulum p;
    ch_system sys;
    ch_check_report r;
    ch_error err;

    pendulum_init(&p, &sys, 2.5);
    p.flip_XH = 1;
    assert_int_equal(ch_system_check(&sys, 0.0, pend_x0, pend_y0, &r, &err), CH_ECHECK);
    /* the mismatch is 2 |X_s V| = 2 m g l |x_0| = 2 * 1.5 * 2.5 * 0.8 * 0.6 = 3.6 */
    assert_true(r.XH > 1.0);
    assert_non_null(strstr(err.message, "X_s H*"));
    assert_non_null(strstr(err.message, "spherical pendulum"));
    print_message("  flipped X_s H*: %s\n", err.message);

    pendulum_init(&p, &sys, 2.5);
    p.reverse_exp = 1;
    assert_int_equal(ch_system_check(&sys, 0.0, pend_x0, pend_y0, &r, &err), CH_ECHECK);
    /* turned by +|xi| instead of -|xi|: off by about 2 sin|xi| |n (x) x| */
    assert_true(r.exp_action > 0.1);
    assert_non_null(strstr(err.message, "exp action"));
    print_message("  reversed exp: %s\n", err.message);

    double flipped[27];
    for (int i = 0; i < 27; i++)
        flipped[i] = -so3_c[i];
    pendulum_init(&p, &sys, 2.5);
    sys.structure_constants = flipped;
    assert_int_equal(ch_system_check(&sys, 0.0, pend_x0, pend_y0, &r, &err), CH_ECHECK);
    /* off by 2 |X_m x| ~ 1 */
    assert_true(r.commutator > 0.5);
    assert_non_null(strstr(err.message, "[X_r, X_s]"));
    print_message("  flipped c_rs^m: %s\n", err.message);

    /* and the Lie-group methods refuse the flipped system and the reversed exp */
    ch_stepper *st = NULL;
    assert_int_equal(ch_stepper_create_by_name("rkmk4", &sys, &st, &err), CH_EUNSUPPORTED);
    assert_null(st);
    assert_non_null(strstr(err.message, "commutators"));
    pendulum_init(&p, &sys, 2.5);
    p.reverse_exp = 1;
    assert_int_equal(ch_stepper_create_by_name("lgvi", &sys, &st, &err), CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "exp_action"));
    assert_int_equal(ch_stepper_create_by_name("split-axes", &sys, &st, &err),
                     CH_EUNSUPPORTED);
    /* a NaN figure is a mismatch, not a pass */
    pendulum_init(&p, &sys, 2.5);
    p.nan_exp = 1;
    assert_int_equal(ch_system_check(&sys, 0.0, pend_x0, pend_y0, &r, &err), CH_ECHECK);
    assert_int_equal(ch_stepper_create_by_name("rkmk2", &sys, &st, &err), CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "exp_action"));
    /* rk4 uses neither: it integrates the equations as written */
    assert_int_equal(ch_stepper_create_by_name("rk4", &sys, &st, &err), CH_OK);
    ch_stepper_destroy(st);
}

/* ---- the Chaplygin sleigh reduced by hand with constant coefficients -------------------- */

/* q = (x, y, theta), X1 = cos th d/dx + sin th d/dy, X2 = d/dtheta; the reduced equations
 * m eta1' = m a eta2^2, (J + m a^2) eta2' = -m a eta1 eta2 (notes: the Chaplygin sleigh) come
 * out of c_21^2 = -c_12^2 = kappa = m a / (J + m a^2) with H* = y1^2/2m + y2^2/2(J + m a^2).
 * But [X1, X2] = -X3 = sin th d/dx - cos th d/dy, not c_12^m X_m = -kappa X2: no Lie algebra
 * acts, and RKMK's dexp^-1 (written with these c) is wrong. */
typedef struct sleigh {
    double m, a, J, c[8];
} sleigh;

static int sl_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx, (void)t, (void)F0;
    F[0] = cos(x[2]), F[1] = 0.0;
    F[2] = sin(x[2]), F[3] = 0.0;
    F[4] = 0.0, F[5] = 1.0;
    return 0;
}

static int sl_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                          double *eta, double *XH)
{
    (void)t, (void)x;
    const sleigh *s = ctx;
    const double I2 = s->J + s->m * s->a * s->a;
    *H = y[0] * y[0] / (2 * s->m) + y[1] * y[1] / (2 * I2);
    eta[0] = y[0] / s->m, eta[1] = y[1] / I2;
    XH[0] = XH[1] = 0.0;
    return 0;
}

/* The operators' exact flow for unit time: an arc of turn xi2 and length xi1. */
static int sl_exp(void *ctx, const double *xi, const double *x, double *out)
{
    (void)ctx;
    const double u = 0.5 * xi[1], sinc = u == 0.0 ? 1.0 : sin(u) / u, mid = x[2] + u;
    out[0] = x[0] + xi[0] * cos(mid) * sinc;
    out[1] = x[1] + xi[0] * sin(mid) * sinc;
    out[2] = x[2] + xi[1];
    return 0;
}

static void sleigh_init(sleigh *s, ch_system *sys)
{
    memset(s, 0, sizeof *s);
    s->m = 1.0, s->a = 0.4, s->J = 0.3;
    const double kappa = s->m * s->a / (s->J + s->m * s->a * s->a);
    s->c[(0 * 2 + 1) * 2 + 1] = -kappa; /* c_12^2 */
    s->c[(1 * 2 + 0) * 2 + 1] = kappa;  /* c_21^2 */
    *sys = (ch_system){0};
    sys->name = "hand-reduced Chaplygin sleigh";
    sys->n = 3, sys->k = 2;
    sys->ctx = s;
    sys->operators = sl_operators;
    sys->structure_constants = s->c;
    sys->hamiltonian = sl_hamiltonian;
    sys->exp_action = sl_exp;
}

static void sleigh_refused_by_lie_algebra_methods(void **state)
{
    (void)state;
    sleigh s;
    ch_system sys;
    sleigh_init(&s, &sys);
    const double x[3] = {0.1, -0.2, 0.7}, y[2] = {0.9, 0.3};
    ch_check_report r;
    ch_error err;
    assert_int_equal(ch_system_check(&sys, 0.0, x, y, &r, &err), CH_ECHECK);
    /* |X3| = 1 against kappa X2: the mismatch is of order one */
    assert_true(r.commutator > 0.5);
    /* the exp action is the operators' flow: only the commutators are wrong */
    CH_ASSERT_LE(r.exp_action, r.tolerance);
    int refused = 0, accepted = 0;
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        ch_stepper *st = NULL;
        ch_status cs = ch_stepper_create(m, &sys, &st, &err);
        if (m->needs & CH_NEED_LIE_ALGEBRA) {
            if (cs != CH_EUNSUPPORTED && ch_method_supports(m, &sys, NULL) == CH_OK)
                fail_msg("%s accepted the sleigh (status %d)", m->name, cs);
            if (cs == CH_EUNSUPPORTED && strstr(err.message, "commutators")) {
                assert_non_null(strstr(err.message, m->name));
                refused++;
            }
        } else if (ch_method_supports(m, &sys, NULL) == CH_OK) {
            /* the explicit and implicit Runge-Kutta methods integrate the equations as given */
            assert_int_equal(cs, CH_OK);
            accepted++;
        }
        ch_stepper_destroy(st);
    }
    assert_int_equal(ch_stepper_create_by_name("rkmk3", &sys, &(ch_stepper *){NULL}, &err),
                     CH_EUNSUPPORTED);
    print_message("  rkmk3: %s\n", err.message);
    /* rkmk1-4, cf3, cf4 (lgvi lacks a mechanical split here) */
    assert_int_equal(refused, 6);
    assert_true(accepted >= 7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pendulum_passes_check),
        cmocka_unit_test(copied_system_behaves_as_itself),
        cmocka_unit_test(copied_heavy_top_behaves_as_itself),
        cmocka_unit_test(check_verdict_names_each_error),
        cmocka_unit_test(sleigh_refused_by_lie_algebra_methods),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
