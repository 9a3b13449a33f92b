/* The generic non-holonomic system (include/chetayev/hamel.h; seed 3.17, 3.19-3.21) on a
 * sleigh whose contact point is made to slip sideways at a prescribed speed b(t): an affine
 * constraint eta_3 = -x' sin th + y' cos th - b(t) = 0, so X_0 = d/dt + b(-sin th, cos th, 0).d/dx
 * with c_02^1 = b, and L* has terms linear in eta (constrained momenta from a callback). The
 * reduced equations are compared with an independent transcription: the Lagrange-d'Alembert
 * equations in (x, y, th) with a multiplier, M q'' = f + lambda a, a.q'' = b' - a'.q'. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "chetayev/hamel.h"
#include "testutil.h"

static const double M_ = 1.3, J_ = 0.4, A_ = 0.6;

static double slip(double t) { return 0.3 * sin(t); }
static double slip_rate(double t) { return 0.3 * cos(t); }

static void full_ops(const double *x, double *F)
{
    const double c = cos(x[2]), s = sin(x[2]);
    const double Fv[9] = {c, 0, -s, s, 0, c, 0, 1, 0};
    memcpy(F, Fv, sizeof Fv);
}

static int h_ops(void *ctx, double t, const double *x, const double *eta, double *F, double *F0)
{
    (void)ctx, (void)eta;
    full_ops(x, F);
    if (F0) {
        F0[0] = -slip(t) * sin(x[2]);
        F0[1] = slip(t) * cos(x[2]);
        F0[2] = 0.0;
    }
    return 0;
}

static int ops(void *ctx, double t, const double *x, double *F, double *F0)
{
    double Ff[9];
    h_ops(ctx, t, x, NULL, Ff, F0);
    for (int i = 0; i < 3; i++)
        F[2 * i] = Ff[3 * i], F[2 * i + 1] = Ff[3 * i + 1];
    return 0;
}

static const double c_sleigh[27] = {[(0 * 3 + 1) * 3 + 2] = -1.0, [(1 * 3 + 0) * 3 + 2] = 1.0,
                                    [(1 * 3 + 2) * 3 + 0] = -1.0, [(2 * 3 + 1) * 3 + 0] = 1.0};

/* c_02^1 = b(t): [X_0, X_2] = -X_2(F_0) = b X_1 */
static int structure(void *ctx, double t, const double *x, const double *eta, double *c,
                     double *c0)
{
    (void)ctx, (void)x, (void)eta;
    memcpy(c, c_sleigh, sizeof c_sleigh);
    if (c0) {
        memset(c0, 0, sizeof(double) * 9);
        c0[1 * 3 + 0] = slip(t);
    }
    return 0;
}

/* L_c = m eta1^2/2 + J' eta2^2/2 + m a b eta2 + m b^2/2: y2 = J' eta2 + m a b */
static int ham(void *ctx, double t, const double *x, const double *y, double *H, double *eta,
               double *XH)
{
    (void)ctx, (void)x;
    const double Jc = J_ + M_ * A_ * A_, b = slip(t);
    eta[0] = y[0] / M_;
    eta[1] = (y[1] - M_ * A_ * b) / Jc;
    *H = 0.5 * M_ * eta[0] * eta[0] + 0.5 * Jc * eta[1] * eta[1] - 0.5 * M_ * b * b;
    XH[0] = XH[1] = 0.0;
    return 0;
}

static int momenta(void *ctx, double t, const double *x, const double *y, double *yc)
{
    double H, eta[2], XH[2];
    ham(ctx, t, x, y, &H, eta, XH);
    yc[0] = M_ * (slip(t) + A_ * eta[1]);
    return 0;
}

static int lagrangian(void *ctx, double t, const double *x, const double *eta, double *L)
{
    (void)ctx, (void)x;
    const double side = eta[2] + slip(t) + A_ * eta[1];
    *L = 0.5 * M_ * (eta[0] * eta[0] + side * side) + 0.5 * J_ * eta[1] * eta[1];
    return 0;
}

static int quasi(void *ctx, double t, const double *x, const double *xd, double *eta)
{
    (void)ctx;
    const double c = cos(x[2]), s = sin(x[2]);
    eta[0] = c * xd[0] + s * xd[1];
    eta[1] = xd[2];
    eta[2] = -s * xd[0] + c * xd[1] - slip(t);
    return 0;
}

static ch_hamel hamel_desc(void)
{
    return (ch_hamel){.n_quasi = 3, .operators = h_ops, .structure = structure,
                      .constrained_momenta = momenta, .lagrangian = lagrangian,
                      .quasi_velocities = quasi};
}

static ch_system slipping_sleigh(const ch_hamel *h)
{
    return (ch_system){.name = "slipping sleigh", .n = 3, .k = 2, .operators = ops,
                       .time_operator = 1, .hamiltonian = ham, .hamel = h};
}

/* Finite differences at step 1e-5 of smooth unit-size functions: truncation ~ 1e-10 plus
 * round-off ~ eps/1e-5 ~ 2e-11; a wrong sign or a missing term is O(0.1). */
#define FD_TOL 1e-8

static void check_passes(void **state)
{
    (void)state;
    ch_hamel h = hamel_desc();
    ch_system s = slipping_sleigh(&h);
    double x[3] = {0.2, -0.4, 0.9}, y[2] = {0.7, -0.3};
    ch_check_report rep;
    assert_int_equal(ch_system_check(&s, 0.8, x, y, &rep, NULL), CH_OK);
    CH_ASSERT_SMALL(rep.commutator, FD_TOL);
    CH_ASSERT_SMALL(rep.commutator_0, FD_TOL);
    CH_ASSERT_SMALL(rep.eta, FD_TOL);
    CH_ASSERT_SMALL(rep.XH, FD_TOL);
    CH_ASSERT_SMALL(rep.free_operators, 0.0);
    CH_ASSERT_SMALL(rep.constrained_momenta, FD_TOL);
    CH_ASSERT_SMALL(rep.chetayev, FD_TOL);
    CH_ASSERT_SMALL(rep.quasi_inverse, FD_TOL);
    assert_true(rep.exp_action == -1.0 && rep.operator_action == -1.0);
}

static int structure_wrong_sign(void *ctx, double t, const double *x, const double *eta,
                                double *c, double *c0)
{
    structure(ctx, t, x, eta, c, c0);
    c[(0 * 3 + 1) * 3 + 2] = 1.0, c[(1 * 3 + 0) * 3 + 2] = -1.0;
    return 0;
}

static int momenta_wrong(void *ctx, double t, const double *x, const double *y, double *yc)
{
    momenta(ctx, t, x, y, yc);
    yc[0] *= 1.1;
    return 0;
}

static int quasi_not_chetayev(void *ctx, double t, const double *x, const double *xd,
                              double *eta)
{
    quasi(ctx, t, x, xd, eta);
    eta[2] += 0.2 * xd[2] * xd[2] - 0.2 * x[2] * 0.0; /* f_3 now depends on th' */
    return 0;
}

/* Each kind of error in a description shows in its own field, by far more than FD_TOL, and
 * fails the verdict naming it. */
static void expect_caught(ch_system *s, const char *what, size_t offset, double min)
{
    double x[3] = {0.2, -0.4, 0.9}, y[2] = {0.7, -0.3}, v;
    ch_check_report rep;
    ch_error err = {0, "", ""};
    assert_int_equal(ch_system_check(s, 0.8, x, y, &rep, &err), CH_ECHECK);
    assert_non_null(strstr(err.message, what));
    memcpy(&v, (const char *)&rep + offset, sizeof v); /* the field the error shows in */
    assert_true(v > min);
}

static void check_catches_errors(void **state)
{
    (void)state;
    ch_hamel h = hamel_desc();
    ch_system s = slipping_sleigh(&h);
    h.structure = structure_wrong_sign;
    expect_caught(&s, "commutators over all N", offsetof(ch_check_report, commutator), 0.5);
    h = hamel_desc();
    h.constrained_momenta = momenta_wrong;
    expect_caught(&s, "momenta against", offsetof(ch_check_report, constrained_momenta), 1e-3);
    h = hamel_desc();
    h.quasi_velocities = quasi_not_chetayev;
    expect_caught(&s, "Chetayev's condition", offsetof(ch_check_report, chetayev), 1e-3);
}

/* The independent transcription: q = (x, y, th), centre of mass (x - a... ) at
 * (x + a cos th, y + a sin th); L = m |v_c|^2 / 2 + J th'^2 / 2; constraint a.q' = b with
 * a = (-sin th, cos th, 0). State (q, q'), 6 values. */
static void lda_rhs(double t, const double *z, double *dz)
{
    const double th = z[2], c = cos(th), s = sin(th), w = z[5];
    /* M q'' = f + lambda a with M the metric of L in (x, y, th), f = -dM/dt q' + dL/dq */
    const double Mm[9] = {M_, 0, -M_ * A_ * s, 0, M_, M_ * A_ * c, -M_ * A_ * s, M_ * A_ * c,
                          J_ + M_ * A_ * A_};
    /* L's velocity-dependent force: only the centripetal term of the centre of mass,
     * d/dt (m a (-s, c) w) contributes -m a (c, s) w^2 to the x, y rows; th row: zero */
    double f[3] = {M_ * A_ * c * w * w, M_ * A_ * s * w * w, 0.0};
    const double av[3] = {-s, c, 0.0};
    /* a' . q' = (-c w) x' + (-s w) y' */
    const double rhs_c = slip_rate(t) - (-c * w * z[3] - s * w * z[4]);
    double K[16], r[4];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            K[i * 4 + j] = Mm[i * 3 + j];
        K[i * 4 + 3] = -av[i];
        K[12 + i] = av[i];
        r[i] = f[i];
    }
    K[15] = 0.0;
    r[3] = rhs_c;
    /* Gaussian elimination with partial pivoting on the 4 x 4 saddle system */
    for (int cc = 0; cc < 4; cc++) {
        int p = cc;
        for (int i = cc + 1; i < 4; i++)
            if (fabs(K[i * 4 + cc]) > fabs(K[p * 4 + cc]))
                p = i;
        for (int j = 0; j < 4; j++) {
            double tmp = K[cc * 4 + j];
            K[cc * 4 + j] = K[p * 4 + j], K[p * 4 + j] = tmp;
        }
        double tmp = r[cc];
        r[cc] = r[p], r[p] = tmp;
        for (int i = cc + 1; i < 4; i++) {
            double fct = K[i * 4 + cc] / K[cc * 4 + cc];
            for (int j = cc; j < 4; j++)
                K[i * 4 + j] -= fct * K[cc * 4 + j];
            r[i] -= fct * r[cc];
        }
    }
    for (int i = 3; i >= 0; i--) {
        double v = r[i];
        for (int j = i + 1; j < 4; j++)
            v -= K[i * 4 + j] * r[j];
        r[i] = v / K[i * 4 + i];
    }
    for (int i = 0; i < 3; i++)
        dz[i] = z[3 + i], dz[3 + i] = r[i];
}

/* Classical RK4 on the transcription, h = 1e-3 over T = 5: error ~ T h^4 ~ 1e-12. */
static void lda_integrate(double *z, double T, int steps)
{
    const double h = T / steps;
    double k1[6], k2[6], k3[6], k4[6], zt[6];
    for (int n = 0; n < steps; n++) {
        const double t = n * h;
        lda_rhs(t, z, k1);
        for (int i = 0; i < 6; i++) zt[i] = z[i] + 0.5 * h * k1[i];
        lda_rhs(t + 0.5 * h, zt, k2);
        for (int i = 0; i < 6; i++) zt[i] = z[i] + 0.5 * h * k2[i];
        lda_rhs(t + 0.5 * h, zt, k3);
        for (int i = 0; i < 6; i++) zt[i] = z[i] + h * k3[i];
        lda_rhs(t + h, zt, k4);
        for (int i = 0; i < 6; i++)
            z[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
}

static void matches_lagrange_dalembert(void **state)
{
    (void)state;
    ch_hamel h = hamel_desc();
    ch_system s = slipping_sleigh(&h);
    double x[3] = {0.2, -0.4, 0.9}, y[2], t = 0.0;
    const double v0 = 0.8, w0 = -0.6, Jc = J_ + M_ * A_ * A_;
    y[0] = M_ * v0;
    y[1] = Jc * w0 + M_ * A_ * slip(0.0);
    /* the same start in (q, q'): forward v0, side slip b(0) = 0, turning w0 */
    double z[6] = {x[0], x[1], x[2], v0 * cos(x[2]) - slip(0.0) * sin(x[2]),
                   v0 * sin(x[2]) + slip(0.0) * cos(x[2]), w0};
    lda_integrate(z, 5.0, 5000);
    ch_stepper *st;
    assert_int_equal(ch_stepper_create_by_name("rk8", &s, &st, NULL), CH_OK);
    assert_int_equal(ch_integrate(st, &t, 5.0, 1e-3, x, y, NULL), CH_OK);
    double dx[3], dy[2];
    assert_int_equal(ch_system_rhs(&s, t, x, y, dx, dy), CH_OK);
    /* RK4 at h = 1e-3 and rk8 at h = 1e-3 over T = 5: both ~ 1e-12; the bound leaves a
     * factor ~ 100 for the growth of errors along the turning motion */
    for (int i = 0; i < 3; i++) {
        CH_ASSERT_NEAR(x[i], z[i], 1e-10);
        CH_ASSERT_NEAR(dx[i], z[3 + i], 1e-10);
    }
    ch_stepper_destroy(st);
}

/* Methods that rely on a Lie-algebra action or exact flows refuse, naming the reason; the
 * reduced equations' own methods take the system. */
static void methods_refuse_or_run(void **state)
{
    (void)state;
    ch_hamel h = hamel_desc();
    ch_system s = slipping_sleigh(&h);
    const char *refused[] = {"rkmk4", "cf4", "lgvi", "split-exact", "split-axes",
                             "lgvi-yoshida4"};
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        ch_stepper *st = NULL;
        ch_error err = {0, ""};
        assert_int_equal(ch_stepper_create_by_name(refused[i], &s, &st, &err),
                         CH_EUNSUPPORTED);
        assert_non_null(strstr(err.message, "non-holonomic"));
        assert_non_null(strstr(err.message, refused[i]));
        assert_null(st);
        assert_false(ch_method_takes_nonholonomic(ch_method_find(refused[i])));
    }
    const char *taken[] = {"euler", "rk4", "rk8", "gauss2", "gauss4", "gauss6",
                           "gauss2-yoshida4"};
    for (size_t i = 0; i < sizeof taken / sizeof taken[0]; i++) {
        ch_stepper *st = NULL;
        double x[3] = {0.2, -0.4, 0.9}, y[2] = {0.7, -0.3}, t = 0.0;
        assert_true(ch_method_takes_nonholonomic(ch_method_find(taken[i])));
        assert_int_equal(ch_stepper_create_by_name(taken[i], &s, &st, NULL), CH_OK);
        assert_int_equal(ch_integrate(st, &t, 0.1, 0.01, x, y, NULL), CH_OK);
        ch_stepper_destroy(st);
    }
}

static void validation(void **state)
{
    (void)state;
    ch_hamel h = hamel_desc();
    ch_system s = slipping_sleigh(&h);
    ch_error err = {0, ""};
    h.n_quasi = 1;
    assert_int_equal(ch_system_validate(&s, &err), CH_EDIM);
    h = hamel_desc();
    h.structure_constants = c_sleigh;
    assert_int_equal(ch_system_validate(&s, &err), CH_EINVAL);
    assert_non_null(strstr(err.message, "exactly one"));
    h = hamel_desc();
    h.constrained_momenta = NULL;
    assert_int_equal(ch_system_validate(&s, &err), CH_EINVAL);
    assert_non_null(strstr(err.message, "constrained"));
    h = hamel_desc();
    s.structure_constants = c_sleigh;
    assert_int_equal(ch_system_validate(&s, &err), CH_EINVAL);
    s = slipping_sleigh(&h);
    assert_int_equal(ch_system_validate(&s, &err), CH_OK);
    double x[3] = {0}, y[2] = {0}, fx[3] = {0}, fy[2] = {0}, out;
    assert_int_equal(ch_poisson_bracket(&s, 0, x, y, fx, fy, fx, fy, &out), CH_EUNSUPPORTED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(check_passes),
        cmocka_unit_test(check_catches_errors),
        cmocka_unit_test(matches_lagrange_dalembert),
        cmocka_unit_test(methods_refuse_or_run),
        cmocka_unit_test(validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
