/* Jacobi elliptic functions, Carlson's integrals, Legendre's F and Pi, and the exact Euler top,
 * each against an oracle computed here independently of src/core/elliptic.c:
 *  - the ODE sn' = cn dn, cn' = -sn dn, dn' = -m sn cn by compensated RK4; the m = 0 and m = 1
 *    limits; the first-order expansion near m = 1 (DLMF 22.10.4-22.10.6); sn, cn, dn at K/2
 *    and K (DLMF 22.5.T1, 22.5.T2);
 *  - K(m) = pi / (2 agm(1, sqrt(1 - m))) (DLMF 19.8.5);
 *  - the test values of B. C. Carlson, Numer. Algorithms 10 (1995) 13-26, sec. 3;
 *  - F and Pi by composite Gauss-Legendre quadrature (nodes by Newton on P_n);
 *  - the free rigid body by compensated RK4 of y' = y x omega, lambda' = 1/2 lambda (x) (0, omega)
 *    and its period from Landau-Lifshitz' formulas (Mechanics, sec. 37) with K by the AGM.
 * Set CH_TEST_VERBOSE=1 to print each measured error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static const double eps = 2.220446049250313e-16;
static const double pi = 3.14159265358979323846;

static void note(const char *what, double err)
{
    const char *v = getenv("CH_TEST_VERBOSE");
    if (v && v[0] == '1')
        print_message("  %-44s %.3e\n", what, err);
}

/* ---- independent oracles ------------------------------------------------------------------ */

typedef void (*rhs_fn)(const void *par, const double *x, double *f);

/* Classical RK4 with n steps and compensated (Kahan) accumulation of the state, so that the
 * round-off of 10^5..10^6 steps stays near eps instead of growing with the step count. */
static void rk4(rhs_fn f, const void *par, int dim, double *x, double t, long n)
{
    double h = t / (double)n;
    double k1[8], k2[8], k3[8], k4[8], tmp[8], comp[8] = {0};
    for (long s = 0; s < n; s++) {
        f(par, x, k1);
        for (int i = 0; i < dim; i++)
            tmp[i] = x[i] + 0.5 * h * k1[i];
        f(par, tmp, k2);
        for (int i = 0; i < dim; i++)
            tmp[i] = x[i] + 0.5 * h * k2[i];
        f(par, tmp, k3);
        for (int i = 0; i < dim; i++)
            tmp[i] = x[i] + h * k3[i];
        f(par, tmp, k4);
        for (int i = 0; i < dim; i++) {
            double inc = h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) - comp[i];
            double nx = x[i] + inc;
            comp[i] = (nx - x[i]) - inc;
            x[i] = nx;
        }
    }
}

static void jacobi_rhs(const void *par, const double *x, double *f)
{
    double m = *(const double *)par;
    f[0] = x[1] * x[2];
    f[1] = -x[0] * x[2];
    f[2] = -m * x[0] * x[1];
}

static void qmul(const double a[4], const double b[4], double o[4])
{
    double r0 = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    double r1 = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    double r2 = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    double r3 = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
    o[0] = r0;
    o[1] = r1;
    o[2] = r2;
    o[3] = r3;
}

/* Euler's equations y' = y x omega, omega = y / I. */
static void momenta_rhs(const void *par, const double *y, double *f)
{
    const double *in = par;
    double w[3] = {y[0] / in[0], y[1] / in[1], y[2] / in[2]};
    f[0] = y[1] * w[2] - y[2] * w[1];
    f[1] = y[2] * w[0] - y[0] * w[2];
    f[2] = y[0] * w[1] - y[1] * w[0];
}

/* The full body: x = (lambda, y), lambda' = 1/2 lambda (x) (0, omega). */
static void body_rhs(const void *par, const double *x, double *f)
{
    const double *in = par;
    double w[4] = {0.0, x[4] / in[0], x[5] / in[1], x[6] / in[2]}, lw[4];
    qmul(x, w, lw);
    for (int i = 0; i < 4; i++)
        f[i] = 0.5 * lw[i];
    momenta_rhs(par, x + 4, f + 4);
}

static double agm(double a, double b)
{
    for (int it = 0; it < 100 && fabs(a - b) > 2.0 * eps * a; it++) {
        double an = 0.5 * (a + b);
        b = sqrt(a * b);
        a = an;
    }
    return 0.5 * (a + b);
}

/* K(m) by the arithmetic-geometric mean, independent of Carlson's R_F. */
static double k_agm(double m) { return pi / (2.0 * agm(1.0, sqrt(1.0 - m))); }

#define GL_N 20
static double gl_x[GL_N], gl_w[GL_N];

/* Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on P_n (three-term
 * recurrence), weights 2 / ((1 - x^2) P_n'(x)^2). */
static void gl_init(void)
{
    for (int i = 0; i < GL_N; i++) {
        double x = cos(pi * (i + 0.75) / (GL_N + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= GL_N; k++) {
                double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = GL_N * (x * p1 - p0) / (x * x - 1.0);
            double dx = p1 / dp;
            x -= dx;
            if (fabs(dx) < 1e-17)
                break;
        }
        gl_x[i] = x;
        gl_w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
}

/* int_0^phi dtheta / ((1 - n sin^2) sqrt(1 - m sin^2)) by composite Gauss-Legendre; the
 * panel sums are accumulated with compensation (hundreds of equal-sized terms would otherwise
 * leave a correlated rounding bias of ~1e-13). */
static double pi_quad(double n, double phi, double m)
{
    int panels = (int)ceil(fabs(phi) / 0.02) + 1;
    double h = phi / panels, sum = 0.0, comp = 0.0;
    for (int p = 0; p < panels; p++) {
        double a = p * h, part = 0.0;
        for (int i = 0; i < GL_N; i++) {
            double th = a + 0.5 * h * (gl_x[i] + 1.0);
            double s2 = sin(th) * sin(th);
            part += gl_w[i] / ((1.0 - n * s2) * sqrt(1.0 - m * s2));
        }
        double inc = 0.5 * h * part - comp;
        double ns = sum + inc;
        comp = (ns - sum) - inc;
        sum = ns;
    }
    return sum;
}

/* ---- Jacobi elliptic functions ------------------------------------------------------------- */

static const double jac_m[] = {0.0, 1e-30, 1e-10, 0.1, 0.5, 0.9, 0.999, 1.0 - 1e-6, 1.0 - 1e-12,
                               1.0 - 1.1102230246251565e-16, 1.0};

static void jacobi_identities(void **state)
{
    (void)state;
    double worst1 = 0, worst2 = 0;
    for (size_t k = 0; k < sizeof jac_m / sizeof jac_m[0]; k++) {
        double m = jac_m[k];
        for (double u = -25.0; u <= 25.0; u += 0.0731) {
            double s, c, d;
            ch_jacobi_sncndn(u, m, &s, &c, &d);
            double e1 = fabs(s * s + c * c - 1.0), e2 = fabs(d * d + m * s * s - 1.0);
            worst1 = fmax(worst1, e1);
            worst2 = fmax(worst2, e2);
            /* each function a ratio of sums carried to a few ulps: identity to 4 ulps */
            CH_ASSERT_SMALL(e1, 4 * eps);
            CH_ASSERT_SMALL(e2, 4 * eps);
        }
    }
    note("max |sn^2 + cn^2 - 1|", worst1);
    note("max |dn^2 + m sn^2 - 1|", worst2);
    /* In the complementary form the identity dn^2 = cn^2 + mc sn^2 holds relative to dn^2, even
     * where dn is as small as sqrt(mc). */
    const double mcs[] = {1e-4, 1e-10, 1e-16, 1e-30, 1e-300};
    double worst3 = 0;
    for (size_t k = 0; k < sizeof mcs / sizeof mcs[0]; k++) {
        for (double u = -40.0; u <= 40.0; u += 0.0917) {
            double s, c, d;
            ch_jacobi_sncndn_mc(u, mcs[k], &s, &c, &d);
            double r = fabs(d * d - (c * c + mcs[k] * s * s)) / (d * d);
            worst3 = fmax(worst3, r);
            /* dn and cn each relatively accurate to a few ulps: 8 ulps in the squares */
            CH_ASSERT_SMALL(r, 8 * eps);
        }
    }
    note("max |dn^2 - cn^2 - mc sn^2| / dn^2", worst3);
}

static void jacobi_against_ode(void **state)
{
    (void)state;
    const double ms[] = {0.3, 0.9, 0.999};
    double worst = 0;
    for (size_t k = 0; k < sizeof ms / sizeof ms[0]; k++) {
        double x[3] = {0.0, 1.0, 1.0};
        for (int step = 1; step <= 10; step++) {
            /* RK4 at h = 2.5e-5: truncation ~ h^4 = 4e-19 per unit of u */
            rk4(jacobi_rhs, &ms[k], 3, x, 1.0, 40000);
            double s, c, d;
            ch_jacobi_sncndn((double)step, ms[k], &s, &c, &d);
            double e = fmax(fabs(s - x[0]), fmax(fabs(c - x[1]), fabs(d - x[2])));
            worst = fmax(worst, e);
            /* at m = 0.999 the orbit passes near the saddle (1, 0, 0) of this ODE at u = K,
             * which amplifies the reference's eps-per-step rounding ~30-fold (measured 6e-14,
             * also in long double); for m <= 0.9 the difference is ~2e-15 */
            CH_ASSERT_SMALL(e, ms[k] > 0.99 ? 2e-13 : 2e-14);
        }
    }
    note("sn, cn, dn vs RK4 (u <= 10)", worst);
}

static void jacobi_limits_and_special_values(void **state)
{
    (void)state;
    double w0 = 0, w1 = 0, wexp = 0;
    for (double u = -30.0; u <= 30.0; u += 0.137) {
        double s, c, d;
        ch_jacobi_sncndn(u, 0.0, &s, &c, &d);
        /* m = 0 is sin, cos, 1 up to the rounding of u's reduction (|u| eps) */
        w0 = fmax(w0, fmax(fabs(s - sin(u)), fmax(fabs(c - cos(u)), fabs(d - 1.0))));
        CH_ASSERT_SMALL(fmax(fabs(s - sin(u)), fabs(c - cos(u))), 4 * eps * (1 + fabs(u)));
        CH_ASSERT_NEAR(d, 1.0, 0.0);
        ch_jacobi_sncndn(u, 1.0, &s, &c, &d);
        /* m = 1 is tanh and sech exactly (the same library calls) */
        CH_ASSERT_NEAR(s, tanh(u), eps);
        CH_ASSERT_NEAR(c, 1.0 / cosh(u), eps * c);
        CH_ASSERT_NEAR(d, 1.0 / cosh(u), eps * d);
        w1 = fmax(w1, fabs(s - tanh(u)));
    }
    /* Near m = 1 (DLMF 22.10.4-6): sn = tanh + mc/4 (sinh cosh - u) sech^2 + O(mc^2) etc.;
     * the first-order term is ~1e-10 at |u| = 3, so the comparison is not vacuous */
    const double mc = 1e-12;
    for (double u = -3.0; u <= 3.0; u += 0.1) {
        double s, c, d, t = tanh(u), se = 1.0 / cosh(u), g = sinh(u) * cosh(u);
        ch_jacobi_sncndn_mc(u, mc, &s, &c, &d);
        double es = tanh(u) + 0.25 * mc * (g - u) * se * se;
        double ec = se - 0.25 * mc * (g - u) * t * se;
        double ed = se + 0.25 * mc * (g + u) * t * se;
        double e = fmax(fabs(s - es), fmax(fabs(c - ec), fabs(d - ed)));
        wexp = fmax(wexp, e);
        /* the neglected O(mc^2 e^(4|u|)) term is below 1e-18 for |u| <= 3: round-off only */
        CH_ASSERT_SMALL(e, 4e-15);
    }
    note("m = 0 vs sin/cos", w0);
    note("m = 1 vs tanh", w1);
    note("m = 1 - 1e-12 vs DLMF 22.10 expansion", wexp);
    /* K/2 and K (DLMF 22.5.T1): sn(K/2) = 1/sqrt(1+k'), cn(K/2) = sqrt(k'/(1+k')),
     * dn(K/2) = sqrt(k'); sn(K) = 1, cn(K) = 0, dn(K) = k'. */
    const double mcs[] = {0.5, 1e-4, 1e-8, 1e-12, 1e-16, 1e-24};
    double wk = 0;
    for (size_t i = 0; i < sizeof mcs / sizeof mcs[0]; i++) {
        /* K from mc itself: 1 - (1 - mc) would not give mc back */
        double kp = sqrt(mcs[i]), kk = pi / (2.0 * agm(1.0, kp));
        double s, c, d;
        ch_jacobi_sncndn_mc(0.5 * kk, mcs[i], &s, &c, &d);
        double e = fmax(fabs(s * sqrt(1 + kp) - 1.0),
                        fmax(fabs(c / sqrt(kp / (1 + kp)) - 1.0), fabs(d / sqrt(kp) - 1.0)));
        ch_jacobi_sncndn_mc(kk, mcs[i], &s, &c, &d);
        /* at K, dn has a minimum, so an error in K does not reach it at first order */
        e = fmax(e, fmax(fabs(s - 1.0), fabs(d / kp - 1.0)));
        /* cn(K + dK) = -k' dK: K by the AGM and the argument scaling over ~10 Gauss levels
         * each carry several ulps of relative error */
        CH_ASSERT_SMALL(c, 32 * eps * kk * kp);
        wk = fmax(wk, e);
        /* relative, however small mc is: a backward error of ~10 ulps in u (K by the AGM, the
         * argument scaling of the Gauss levels) times log-derivatives of O(1) at K/2 */
        CH_ASSERT_SMALL(e, 16 * eps * (1.0 + kk));
    }
    note("K/2, K special values (relative)", wk);
}

/* ---- K, Carlson, F, Pi --------------------------------------------------------------------- */

static void complete_k_against_agm(void **state)
{
    (void)state;
    const double ms[] = {0.0, 1e-20, 1e-8, 0.01, 0.3, 0.5, 0.7, 0.99, 1 - 1e-8, 1 - 1e-15};
    double w = 0;
    for (size_t i = 0; i < sizeof ms / sizeof ms[0]; i++) {
        double k = ch_elliptic_k(ms[i]), r = k_agm(ms[i]);
        w = fmax(w, fabs(k - r) / r);
        /* two independent round-off-limited algorithms: a few ulps */
        CH_ASSERT_NEAR(k, r, 6 * eps * r);
    }
    note("K vs pi/(2 agm) (relative)", w);
    CH_ASSERT_NEAR(ch_elliptic_k(0.0), 0.5 * pi, eps);
    assert_true(isinf(ch_elliptic_k(1.0)));
    assert_true(isnan(ch_elliptic_k(1.5)));
}

static void carlson_published_values(void **state)
{
    (void)state;
    /* Carlson (1995), sec. 3, real arguments: printed to 13-14 significant digits, so a
     * half-unit of the last printed digit (5e-14 relative) plus round-off */
    const double tol = 1e-13;
    double w = 0, v;
    v = ch_carlson_rf(1.0, 2.0, 0.0);
    w = fmax(w, fabs(v - 1.3110287771461) / v);
    CH_ASSERT_NEAR(v, 1.3110287771461, tol * v);
    v = ch_carlson_rf(2.0, 3.0, 4.0);
    w = fmax(w, fabs(v - 0.58408284167715) / v);
    CH_ASSERT_NEAR(v, 0.58408284167715, tol * v);
    v = ch_carlson_rd(0.0, 2.0, 1.0);
    w = fmax(w, fabs(v - 1.7972103521034) / v);
    CH_ASSERT_NEAR(v, 1.7972103521034, tol * v);
    v = ch_carlson_rd(2.0, 3.0, 4.0);
    w = fmax(w, fabs(v - 0.16510527294261) / v);
    CH_ASSERT_NEAR(v, 0.16510527294261, tol * v);
    v = ch_carlson_rj(0.0, 1.0, 2.0, 3.0);
    w = fmax(w, fabs(v - 0.77688623778582) / v);
    CH_ASSERT_NEAR(v, 0.77688623778582, tol * v);
    v = ch_carlson_rj(2.0, 3.0, 4.0, 5.0);
    w = fmax(w, fabs(v - 0.14297579667157) / v);
    CH_ASSERT_NEAR(v, 0.14297579667157, tol * v);
    /* Cauchy principal values, p < 0 */
    v = ch_carlson_rj(2.0, 3.0, 4.0, -0.5);
    w = fmax(w, fabs(v - 0.24723819703052) / v);
    CH_ASSERT_NEAR(v, 0.24723819703052, tol * v);
    v = ch_carlson_rj(2.0, 3.0, 4.0, -5.0);
    w = fmax(w, fabs(v + 0.12711230042964) / fabs(v));
    CH_ASSERT_NEAR(v, -0.12711230042964, tol * fabs(v));
    note("Carlson 1995 published values (relative)", w);
    /* Carlson's elementary cases: R_C(0, 1/4) = pi, R_C(9/4, 2) = ln 2, R_C(1/4, -2) = ln 2 / 3
     * (principal value): exact values, so only round-off */
    CH_ASSERT_NEAR(ch_carlson_rc(0.0, 0.25), pi, 4 * eps * pi);
    CH_ASSERT_NEAR(ch_carlson_rc(2.25, 2.0), log(2.0), 4 * eps);
    CH_ASSERT_NEAR(ch_carlson_rc(0.25, -2.0), log(2.0) / 3.0, 4 * eps);
    /* R_F(x,x,x) = x^-1/2, R_J(x,x,x,x) = R_D(x,x,x) = x^-3/2 (DLMF 19.20): round-off */
    CH_ASSERT_NEAR(ch_carlson_rf(4.0, 4.0, 4.0), 0.5, 2 * eps);
    CH_ASSERT_NEAR(ch_carlson_rj(4.0, 4.0, 4.0, 4.0), 0.125, 2 * eps);
    CH_ASSERT_NEAR(ch_carlson_rd(4.0, 4.0, 4.0), 0.125, 2 * eps);
    /* R_D(x, y, z) = R_J(x, y, z, z) and symmetry in x, y, z; homogeneity of degree -3/2 */
    ch_test_seed(7);
    for (int i = 0; i < 200; i++) {
        double x = ch_test_uniform(0, 3), y = ch_test_uniform(0, 3), z = ch_test_uniform(0.1, 3);
        double p = ch_test_uniform(0.01, 3), rd = ch_carlson_rd(x, y, z);
        /* two duplication runs of the same integral: a few ulps of round-off */
        CH_ASSERT_NEAR(ch_carlson_rj(x, y, z, z), rd, 16 * eps * rd);
        double rj = ch_carlson_rj(x, y, z, p);
        CH_ASSERT_NEAR(ch_carlson_rj(z, x, y, p), rj, 16 * eps * rj);
        CH_ASSERT_NEAR(ch_carlson_rj(4 * x, 4 * y, 4 * z, 4 * p), rj / 8.0, 16 * eps * rj);
    }
    /* invalid domains give NaN, never a trap */
    assert_true(isnan(ch_carlson_rf(-1.0, 1.0, 1.0)));
    assert_true(isinf(ch_carlson_rf(0.0, 0.0, 1.0)));
    assert_true(isnan(ch_carlson_rj(1.0, NAN, 1.0, 1.0)));
}

static void incomplete_integrals_against_quadrature(void **state)
{
    (void)state;
    gl_init();
    const double phis[] = {0.3, 1.2, 1.5707963, 2.0, -4.0, 7.5, -10.3};
    const double ms[] = {0.0, 0.5, 0.9};
    const double ns[] = {-5.0, -0.5, 0.0, 0.3, 0.9};
    double wf = 0, wp = 0;
    for (size_t a = 0; a < sizeof phis / sizeof phis[0]; a++) {
        for (size_t b = 0; b < sizeof ms / sizeof ms[0]; b++) {
            double f = ch_elliptic_f(phis[a], ms[b]), q = pi_quad(0.0, phis[a], ms[b]);
            wf = fmax(wf, fabs(f - q) / fabs(q));
            /* 20-point Gauss-Legendre on panels of 0.02 is converged to round-off here */
            CH_ASSERT_NEAR(f, q, 1e-14 * fabs(q));
            for (size_t c = 0; c < sizeof ns / sizeof ns[0]; c++) {
                double v = ch_elliptic_pi(ns[c], phis[a], ms[b]);
                double r = pi_quad(ns[c], phis[a], ms[b]);
                wp = fmax(wp, fabs(v - r) / fabs(r));
                /* as above; n = 0.9 makes the integrand 10x larger near pi/2 but still smooth */
                CH_ASSERT_NEAR(v, r, 1e-14 * fabs(r));
            }
        }
    }
    note("F vs Gauss-Legendre (relative)", wf);
    note("Pi vs Gauss-Legendre (relative)", wp);
    /* Closed forms: F(phi | 1) = atanh(sin phi) for |phi| < pi/2; Pi(n; phi | 0) =
     * atan(sqrt(1-n) tan phi) / sqrt(1-n) for n < 1, |phi| < pi/2 (DLMF 19.6.11, 19.6.12). */
    for (double phi = -1.5; phi <= 1.5; phi += 0.1) {
        double f = ch_elliptic_f(phi, 1.0), r = atanh(sin(phi));
        /* round-off of a few ulps, relative */
        CH_ASSERT_NEAR(f, r, 8 * eps * fabs(r) + 1e-300);
        double n = -3.0, s = sqrt(1 - n);
        double p = ch_elliptic_pi(n, phi, 0.0), pr = atan(s * tan(phi)) / s;
        CH_ASSERT_NEAR(p, pr, 8 * eps * fabs(pr) + 1e-300);
    }
    /* F inverts the amplitude am u = atan2(sn u, cn u) on [-K, K], even for m near 1 (mc
     * powers of two, so that m = 1 - mc is exact) */
    const double mcs[] = {0.5, 0x1p-20, 0x1p-40};
    double winv = 0;
    for (size_t i = 0; i < sizeof mcs / sizeof mcs[0]; i++) {
        double kk = k_agm(1.0 - mcs[i]);
        for (double t = -0.99; t <= 0.99; t += 0.09) {
            double u = t * kk, s, c, d;
            ch_jacobi_sncndn_mc(u, mcs[i], &s, &c, &d);
            double back = ch_elliptic_f(atan2(s, c), 1.0 - mcs[i]);
            winv = fmax(winv, fabs(back - u));
            /* dF/dphi = 1/dn <= 1/sqrt(mc): an ulp of the amplitude becomes eps/sqrt(mc) */
            CH_ASSERT_NEAR(back, u, 8 * eps * (1.0 + fabs(u)) / sqrt(mcs[i]));
        }
    }
    note("F(am u) - u", winv);
    /* Principal value n > 1, complete: Pi(n | m) = K(m) - Pi(m/n | m) (DLMF 19.6.5) */
    const double nn[] = {1.5, 3.0, 10.0};
    for (size_t i = 0; i < sizeof nn / sizeof nn[0]; i++) {
        double m = 0.4;
        double lhs = ch_elliptic_pi(nn[i], 0.5 * pi, m);
        double rhs = k_agm(m) - pi_quad(m / nn[i], 0.5 * pi, m);
        /* a difference of O(1) terms: round-off, relative to K */
        CH_ASSERT_NEAR(lhs, rhs, 1e-14 * k_agm(m));
        /* below the pole sin^2 = 1/n the integral is proper and quadrature applies */
        double phi = 0.9 * asin(1.0 / sqrt(nn[i]));
        double v = ch_elliptic_pi(nn[i], phi, m), r = pi_quad(nn[i], phi, m);
        CH_ASSERT_NEAR(v, r, 1e-14 * fabs(r));
    }
}

/* ---- the Euler top ------------------------------------------------------------------------- */

static const double I_ref[3] = {2.0, 1.0, 2.0 / 3.0};

static double energy2(const double in[3], const double y[3])
{
    return y[0] * y[0] / in[0] + y[1] * y[1] / in[1] + y[2] * y[2] / in[2];
}

/* The momenta at t by RK4 at h = 1e-4 (truncation ~1e-16 per unit time at these rates). */
static void momenta_rk(const double in[3], const double y0[3], double t, double y[3])
{
    for (int i = 0; i < 3; i++)
        y[i] = y0[i];
    rk4(momenta_rhs, in, 3, y, t, (long)(fabs(t) * 1e4 + 0.5));
}

static double momenta_error(const double in[3], const double y0[3], double t)
{
    double ye[3], yr[3];
    assert_int_equal(ch_euler_top_momenta(in, y0, t, ye), CH_OK);
    momenta_rk(in, y0, t, yr);
    return ch_test_max_diff(3, ye, yr);
}

static void momenta_against_rk4(void **state)
{
    (void)state;
    char buf[96];
    const double c11 = cos(1.1), s11 = sin(1.1);
    const double base[3] = {c11, 0.0, s11};
    /* about the axis of least inertia (I = 2/3) */
    double e10 = momenta_error(I_ref, base, 10.0), e100 = momenta_error(I_ref, base, 100.0);
    note("momenta, I=(2,1,2/3), minor axis, t=10", e10);
    note("momenta, I=(2,1,2/3), minor axis, t=100", e100);
    /* measured ~1e-15 and ~1e-14: the RK4 reference's round-off and truncation, with margin */
    CH_ASSERT_SMALL(e10, 2e-14);
    CH_ASSERT_SMALL(e100, 2e-13);
    /* about the axis of greatest inertia (I = 2) */
    const double other[3] = {cos(0.4), 0.1, sin(0.4)};
    e10 = momenta_error(I_ref, other, 10.0);
    e100 = momenta_error(I_ref, other, 100.0);
    note("momenta, major axis, t=10", e10);
    note("momenta, major axis, t=100", e100);
    CH_ASSERT_SMALL(e10, 2e-14);
    CH_ASSERT_SMALL(e100, 2e-13);
    /* within 1e-8 (in angle) of the separatrix, which for these moments is tan chi = 1, on both
     * sides: 1 - m ~ 4e-8 */
    for (int side = -1; side <= 1; side += 2) {
        double chi = 0.25 * pi + side * 1e-8;
        const double ns[3] = {cos(chi), 0.0, sin(chi)};
        e10 = momenta_error(I_ref, ns, 10.0);
        e100 = momenta_error(I_ref, ns, 100.0);
        snprintf(buf, sizeof buf, "momenta, separatrix %+d e-8, t=10", side);
        note(buf, e10);
        snprintf(buf, sizeof buf, "momenta, separatrix %+d e-8, t=100", side);
        note(buf, e100);
        CH_ASSERT_SMALL(e10, 2e-14);
        /* the period's sensitivity to the energy grows as 1/(1 - m): an eps-level difference in
         * the conserved quantities of either solution shifts the phase by ~eps/(1-m) per period
         * (measured ~1e-12) */
        CH_ASSERT_SMALL(e100, 3e-11);
    }
    /* exactly on the separatrix: I = (1, 3, 6), y = (1, 1/2, 2) has q y_1^2 = p y_3^2 exactly */
    const double i136[3] = {1.0, 3.0, 6.0}, sep[3] = {1.0, 0.5, 2.0};
    e10 = momenta_error(i136, sep, 10.0);
    note("momenta, exactly on the separatrix, t=10", e10);
    /* tends to the unstable equilibrium, where the reference's round-off grows like e^(rate t) */
    CH_ASSERT_SMALL(e10, 1e-13);
    /* symmetric bodies A = B, B = C, A = C and a sphere */
    const double syms[4][3] = {{1.0, 1.0, 2.0}, {1.0, 2.0, 2.0}, {2.0, 1.0, 2.0}, {2, 2, 2}};
    const double ys[3] = {0.3, 0.5, -0.7};
    for (int k = 0; k < 4; k++) {
        e10 = momenta_error(syms[k], ys, 10.0);
        snprintf(buf, sizeof buf, "momenta, symmetric body %d, t=10", k);
        note(buf, e10);
        /* a rotation by an angle c t: round-off only */
        CH_ASSERT_SMALL(e10, 1e-14);
    }
    /* every order of the moments, with the momenta permuted alike */
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    double wp = 0;
    for (int k = 0; k < 6; k++) {
        double in[3], y0[3];
        for (int i = 0; i < 3; i++) {
            in[i] = I_ref[perms[k][i]];
            y0[i] = (i == 1 ? -1.0 : 1.0) * (base[perms[k][i]] + 0.2);
        }
        double e = momenta_error(in, y0, 10.0);
        wp = fmax(wp, e);
        CH_ASSERT_SMALL(e, 2e-14);
    }
    note("momenta, the six orders of the moments, t=10", wp);
}

static void momenta_conserve_invariants(void **state)
{
    (void)state;
    const double y0[3] = {cos(1.1), 0.2, sin(1.1)};
    double g2 = y0[0] * y0[0] + y0[1] * y0[1] + y0[2] * y0[2], h2 = energy2(I_ref, y0);
    double wg = 0, wh = 0;
    for (double t = -500.0; t <= 1000.0; t += 7.31) {
        double y[3];
        assert_int_equal(ch_euler_top_momenta(I_ref, y0, t, y), CH_OK);
        double dg = fabs(y[0] * y[0] + y[1] * y[1] + y[2] * y[2] - g2) / g2;
        double dh = fabs(energy2(I_ref, y) - h2) / h2;
        wg = fmax(wg, dg);
        wh = fmax(wh, dh);
        /* each component is an amplitude times a function accurate to a few ulps: the invariants
         * hold to round-off at every t, with no drift */
        CH_ASSERT_SMALL(dg, 8 * eps);
        CH_ASSERT_SMALL(dh, 8 * eps);
    }
    note("relative |y|^2 error over t in [-500, 1000]", wg);
    note("relative energy error over t in [-500, 1000]", wh);
}

/* Flow vs RK4 of the full (lambda, y) system; max difference of lambda and of y. */
static void flow_error(const double in[3], const double l0[4], const double y0[3], double t,
                       double *el, double *ey)
{
    double l[4], y[3], x[7];
    for (int i = 0; i < 4; i++)
        l[i] = x[i] = l0[i];
    for (int i = 0; i < 3; i++)
        y[i] = x[4 + i] = y0[i];
    assert_int_equal(ch_euler_top_flow(in, t, l, y), CH_OK);
    rk4(body_rhs, in, 7, x, t, (long)(fabs(t) * 1e4 + 0.5));
    *el = ch_test_max_diff(4, l, x);
    *ey = ch_test_max_diff(3, y, x + 4);
}

static void flow_against_rk4(void **state)
{
    (void)state;
    char buf[96];
    double l0[4];
    ch_test_seed(21);
    ch_test_random_quaternion(l0);
    const double id[4] = {1, 0, 0, 0};
    struct {
        const char *name;
        double in[3], y[3];
    } cases[] = {
        {"minor axis", {2.0, 1.0, 2.0 / 3.0}, {0.4535961214255773, 0.0, 0.8912073600614354}},
        {"major axis", {2.0, 1.0, 2.0 / 3.0}, {0.9210609940028851, 0.1, 0.3894183423086505}},
        {"A = B", {1.0, 1.0, 2.0}, {0.3, 0.5, 0.7}},
        {"B = C", {1.0, 2.0, 2.0}, {0.3, 0.5, 0.7}},
        {"nearly A = B", {1.0, 1.0 + 1e-6, 2.0}, {0.7, 0.5, 1e-4}},
        {"unordered, all signs", {1.3, 0.7, 1.9}, {-0.3, -0.8, 0.45}},
        {"separatrix", {1.0, 3.0, 6.0}, {1.0, -0.5, -2.0}},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        double el, ey;
        flow_error(cases[k].in, k % 2 ? id : l0, cases[k].y, 10.0, &el, &ey);
        snprintf(buf, sizeof buf, "flow %s, t=10: lambda", cases[k].name);
        note(buf, el);
        snprintf(buf, sizeof buf, "flow %s, t=10: y", cases[k].name);
        note(buf, ey);
        /* measured <= 2e-15: round-off of the closed form and of the compensated reference */
        CH_ASSERT_SMALL(el, 3e-14);
        CH_ASSERT_SMALL(ey, 3e-14);
    }
    double el, ey;
    flow_error(I_ref, l0, cases[0].y, -10.0, &el, &ey);
    note("flow minor axis, t=-10: lambda", el);
    /* backwards in time alike */
    CH_ASSERT_SMALL(el, 3e-14);
    CH_ASSERT_SMALL(ey, 3e-14);
    flow_error(I_ref, l0, cases[0].y, 100.0, &el, &ey);
    note("flow minor axis, t=100: lambda", el);
    note("flow minor axis, t=100: y", ey);
    /* measured ~2e-14: the phase error of both solutions grows linearly in t */
    CH_ASSERT_SMALL(el, 3e-13);
    CH_ASSERT_SMALL(ey, 3e-13);
}

/* Landau-Lifshitz (sec. 37) period 4K/rate of the momenta, with K by the AGM; L&L's formulas
 * for I1 < I2 < I3 and M^2 > 2 E I2, the other case by exchanging I1 and I3. */
static double ll_period(const double in[3], const double y[3])
{
    double s[3] = {in[0], in[1], in[2]}, t;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2 - a; b++)
            if (s[b] > s[b + 1]) {
                t = s[b];
                s[b] = s[b + 1];
                s[b + 1] = t;
            }
    double m2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2], e2 = energy2(in, y);
    double i1 = s[0], i2 = s[1], i3 = s[2];
    if (m2 < e2 * i2) {
        t = i1;
        i1 = i3;
        i3 = t;
    }
    double rate = sqrt((i3 - i2) * (m2 - e2 * i1) / (i1 * i2 * i3));
    double k2 = (i2 - i1) * (e2 * i3 - m2) / ((i3 - i2) * (m2 - e2 * i1));
    return 4.0 * k_agm(k2) / rate;
}

static void flow_after_one_period(void **state)
{
    (void)state;
    char buf[96];
    double l0[4];
    ch_test_seed(5);
    ch_test_random_quaternion(l0);
    const double ys[2][3] = {{cos(1.1), 0.0, sin(1.1)}, {cos(0.4), 0.1, sin(0.4)}};
    for (int k = 0; k < 2; k++) {
        double tp = ll_period(I_ref, ys[k]);
        double l[4] = {l0[0], l0[1], l0[2], l0[3]}, y[3] = {ys[k][0], ys[k][1], ys[k][2]};
        assert_int_equal(ch_euler_top_flow(I_ref, tp, l, y), CH_OK);
        double ey = ch_test_max_diff(3, y, ys[k]);
        /* the rotation lambda(T) (x) conj(lambda(0)), in fixed axes */
        double c0[4] = {l0[0], -l0[1], -l0[2], -l0[3]}, dq[4], ym[4] = {0, ys[k][0], ys[k][1],
                                                                         ys[k][2]};
        double tmp[4], ms[4];
        qmul(l, c0, dq);
        /* the fixed angular momentum m = lambda0 (x) y0 (x) conj(lambda0) */
        qmul(l0, ym, tmp);
        qmul(tmp, c0, ms);
        double mn = sqrt(ms[1] * ms[1] + ms[2] * ms[2] + ms[3] * ms[3]);
        double ax[3] = {dq[1], dq[2], dq[3]}, mh[3] = {ms[1] / mn, ms[2] / mn, ms[3] / mn};
        double along = ax[0] * mh[0] + ax[1] * mh[1] + ax[2] * mh[2];
        double perp = 0;
        for (int i = 0; i < 3; i++)
            perp = fmax(perp, fabs(ax[i] - along * mh[i]));
        snprintf(buf, sizeof buf, "after one period (case %d): |y(T) - y0|", k);
        note(buf, ey);
        snprintf(buf, sizeof buf, "after one period (case %d): axis off m", k);
        note(buf, perp);
        /* the period from two independent algorithms and y(T) to round-off */
        CH_ASSERT_SMALL(ey, 1e-12);
        CH_ASSERT_SMALL(perp, 1e-12);
        /* not vacuous: the body has turned by a finite angle about m */
        CH_ASSERT_LE(0.05, fabs(along));
    }
}

static void flow_group_property(void **state)
{
    (void)state;
    double l0[4];
    ch_test_seed(9);
    ch_test_random_quaternion(l0);
    struct {
        double in[3], y[3];
    } cases[] = {
        {{2.0, 1.0, 2.0 / 3.0}, {0.4535961214255773, 0.0, 0.8912073600614354}},
        {{2.0, 1.0, 2.0 / 3.0}, {0.9210609940028851, 0.1, 0.3894183423086505}},
        {{2.0, 1.0, 2.0 / 3.0}, {0.70710679, 0.0, 0.70710677}},
        {{1.0, 1.0, 2.0}, {0.3, 0.5, 0.7}},
        {{1.3, 0.7, 1.9}, {-0.3, -0.8, 0.45}},
    };
    const double ts[][2] = {{3.7, 5.9}, {-2.2, 8.1}, {1e-3, 2e-6}, {40.0, -13.0}};
    double w = 0;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        for (size_t j = 0; j < sizeof ts / sizeof ts[0]; j++) {
            double la[4], lb[4], ya[3], yb[3];
            for (int i = 0; i < 4; i++)
                la[i] = lb[i] = l0[i];
            for (int i = 0; i < 3; i++)
                ya[i] = yb[i] = cases[k].y[i];
            assert_int_equal(ch_euler_top_flow(cases[k].in, ts[j][0], la, ya), CH_OK);
            assert_int_equal(ch_euler_top_flow(cases[k].in, ts[j][1], la, ya), CH_OK);
            assert_int_equal(ch_euler_top_flow(cases[k].in, ts[j][0] + ts[j][1], lb, yb), CH_OK);
            double e = fmax(ch_test_max_diff(4, la, lb), ch_test_max_diff(3, ya, yb));
            w = fmax(w, e);
            /* two evaluations of a closed form, each to round-off */
            CH_ASSERT_SMALL(e, 1e-13);
        }
    }
    note("group property flow(t1+t2) vs flow(t2) o flow(t1)", w);
    /* many short steps (as in a splitting method) compose to one long one */
    double la[4], lb[4], ya[3] = {0.3, -0.8, 0.45}, yb[3] = {0.3, -0.8, 0.45};
    const double in[3] = {1.3, 0.7, 1.9};
    for (int i = 0; i < 4; i++)
        la[i] = lb[i] = l0[i];
    for (int s = 0; s < 10000; s++)
        assert_int_equal(ch_euler_top_flow(in, 1e-3, la, ya), CH_OK);
    assert_int_equal(ch_euler_top_flow(in, 10.0, lb, yb), CH_OK);
    double e = fmax(ch_test_max_diff(4, la, lb), ch_test_max_diff(3, ya, yb));
    note("10^4 steps of 1e-3 vs one step of 10", e);
    /* 10^4 compositions, each off by a fraction of an ulp, partly systematically: bounded by
     * N eps = 2.2e-12 (measured 7e-13) */
    CH_ASSERT_SMALL(e, 1e4 * eps);
}

static void flow_scales_with_momentum(void **state)
{
    (void)state;
    /* y(t; c y0) = c y(c t; y0) with the same attitude, also where |y|^2 under- or overflows */
    const double y0[3] = {0.3, -0.8, 0.45}, in[3] = {1.3, 0.7, 1.9};
    const double cs[] = {0x1p-700, 1e-200, 1e200, 0x1p+700};
    double l0[4];
    ch_test_seed(3);
    ch_test_random_quaternion(l0);
    double lr[4] = {l0[0], l0[1], l0[2], l0[3]}, yr[3] = {y0[0], y0[1], y0[2]};
    assert_int_equal(ch_euler_top_flow(in, 7.0, lr, yr), CH_OK);
    double w = 0;
    for (size_t k = 0; k < sizeof cs / sizeof cs[0]; k++) {
        double l[4] = {l0[0], l0[1], l0[2], l0[3]}, y[3], ys[3];
        for (int i = 0; i < 3; i++)
            y[i] = cs[k] * y0[i];
        assert_int_equal(ch_euler_top_flow(in, 7.0 / cs[k], l, y), CH_OK);
        for (int i = 0; i < 3; i++)
            ys[i] = y[i] / cs[k];
        double e = fmax(ch_test_max_diff(4, l, lr), ch_test_max_diff(3, ys, yr));
        w = fmax(w, e);
        /* the rounding of c y0 and t / c (none for powers of two) moves the phase by ulps */
        CH_ASSERT_SMALL(e, 1e-14);
    }
    note("flow with |y| scaled by 2^-700 .. 2^700", w);
}

static void bad_input_and_trivial_motion(void **state)
{
    (void)state;
    const double y0[3] = {0.3, 0.5, 0.7};
    const double l0[4] = {0.5, 0.5, 0.5, 0.5};
    const double bad_in[][3] = {{0, 1, 2}, {-1, 1, 2}, {1, NAN, 2}, {1, 2, INFINITY}};
    for (size_t k = 0; k < sizeof bad_in / sizeof bad_in[0]; k++) {
        double l[4] = {l0[0], l0[1], l0[2], l0[3]}, y[3] = {y0[0], y0[1], y0[2]};
        double ym[3] = {9, 9, 9};
        assert_int_equal(ch_euler_top_flow(bad_in[k], 1.0, l, y), CH_EINERTIA);
        assert_int_equal(ch_euler_top_momenta(bad_in[k], y0, 1.0, ym), CH_EINERTIA);
        /* rejected: nothing written */
        assert_memory_equal(l, l0, sizeof l);
        assert_memory_equal(y, y0, sizeof y);
        CH_ASSERT_NEAR(ym[0], 9.0, 0.0);
    }
    {
        double l[4] = {l0[0], l0[1], l0[2], l0[3]}, y[3] = {y0[0], NAN, y0[2]};
        assert_int_equal(ch_euler_top_flow(I_ref, 1.0, l, y), CH_ENONFINITE);
        assert_memory_equal(l, l0, sizeof l);
        double y2[3] = {y0[0], y0[1], y0[2]};
        assert_int_equal(ch_euler_top_flow(I_ref, INFINITY, l, y2), CH_ENONFINITE);
        double l2[4] = {NAN, 0, 0, 0};
        assert_int_equal(ch_euler_top_flow(I_ref, 1.0, l2, y2), CH_ENONFINITE);
        assert_memory_equal(y2, y0, sizeof y2);
        double ym[3];
        assert_int_equal(ch_euler_top_momenta(I_ref, y, 1.0, ym), CH_ENONFINITE);
        assert_int_equal(ch_euler_top_momenta(I_ref, y0, NAN, ym), CH_ENONFINITE);
        assert_int_equal(ch_euler_top_flow(NULL, 1.0, l2, y2), CH_ENULL);
        assert_int_equal(ch_euler_top_momenta(I_ref, NULL, 1.0, ym), CH_ENULL);
    }
    /* zero momentum: no motion at all */
    double l[4] = {l0[0], l0[1], l0[2], l0[3]}, y[3] = {0, 0, 0};
    assert_int_equal(ch_euler_top_flow(I_ref, 123.0, l, y), CH_OK);
    assert_memory_equal(l, l0, sizeof l);
    CH_ASSERT_NEAR(y[0] * y[0] + y[1] * y[1] + y[2] * y[2], 0.0, 0.0);
    /* a steady rotation about a principal axis turns the body about it at I^-1 y */
    double ls[4] = {1, 0, 0, 0}, yst[3] = {0, 0.5, 0};
    assert_int_equal(ch_euler_top_flow(I_ref, 2.0, ls, yst), CH_OK);
    /* angle 0.5 / 1 * 2 = 1 about e_2: round-off */
    CH_ASSERT_NEAR(ls[0], cos(0.5), 2 * eps);
    CH_ASSERT_NEAR(ls[2], sin(0.5), 2 * eps);
    CH_ASSERT_NEAR(yst[1], 0.5, 0.0);
    /* the Jacobi functions outside 0 <= m <= 1 give NaN, never a trap */
    double s, c, d;
    ch_jacobi_sncndn(1.0, 1.5, &s, &c, &d);
    assert_true(isnan(s) && isnan(c) && isnan(d));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(jacobi_identities),
        cmocka_unit_test(jacobi_against_ode),
        cmocka_unit_test(jacobi_limits_and_special_values),
        cmocka_unit_test(complete_k_against_agm),
        cmocka_unit_test(carlson_published_values),
        cmocka_unit_test(incomplete_integrals_against_quadrature),
        cmocka_unit_test(momenta_against_rk4),
        cmocka_unit_test(momenta_conserve_invariants),
        cmocka_unit_test(flow_against_rk4),
        cmocka_unit_test(flow_after_one_period),
        cmocka_unit_test(flow_group_property),
        cmocka_unit_test(flow_scales_with_momentum),
        cmocka_unit_test(bad_input_and_trivial_motion),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
