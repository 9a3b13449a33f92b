/* Gauss-Legendre coefficients for any s <= 8, computed in long double at stepper creation:
 * nodes from the roots of the Legendre polynomial P_s by Newton's iteration on the three-term
 * recurrence, weights b_i = 1 / ((1 - x_i^2) P_s'(x_i)^2) on [0, 1] (Abramowitz & Stegun
 * 25.4.29, halved for [0, 1]), a_ij = int_0^{c_i} l_j (collocation; Butcher, Math. Comp. 18
 * (1964) 50) by the s-point Gauss rule on [0, c_i], exact for the degree s - 1 Lagrange
 * polynomial l_j. The table is stored as mu_ij = a_ij / b_j with mu_ij + mu_ji = 1 exactly in
 * double (Antonana, Makazaga & Murua, Numer. Algorithms 76 (2017) 861; Hairer, McLachlan &
 * Razakarivony, BIT 48 (2008) 231). tests/test_gauss_fixed_point.c checks the simplifying
 * conditions B(2s) and C(s), the pairs, and the closed forms of s = 1, 2, 3. */
#include <float.h>
#include <math.h>

#include "gauss_coefficients.h"

/* P_s(x) and P_s'(x) by the recurrence (m + 1) P_{m+1} = (2m + 1) x P_m - m P_{m-1}. */
static void legendre(int s, long double x, long double *p, long double *dp)
{
    long double p0 = 1.0L, p1 = x;
    for (int m = 1; m < s; m++) {
        long double p2 = ((2 * m + 1) * x * p1 - m * p0) / (m + 1);
        p0 = p1;
        p1 = p2;
    }
    *p = s == 0 ? 1.0L : p1;
    *dp = s * (x * p1 - p0) / (x * x - 1.0L);
}

/* The Lagrange polynomial of node j at tau. */
static long double lagrange(int s, const long double *c, int j, long double tau)
{
    long double v = 1.0L;
    for (int m = 0; m < s; m++)
        if (m != j)
            v *= (tau - c[m]) / (c[j] - c[m]);
    return v;
}

int ch_gauss_coefficients_compute(int s, ch_gauss_coefficients *g)
{
    if (s < 1 || s > CH_GAUSS_MAX_STAGES)
        return -1;
    long double c[CH_GAUSS_MAX_STAGES], b[CH_GAUSS_MAX_STAGES];
    const long double pi = 3.141592653589793238462643383279502884L;
    for (int i = 0; i < s; i++) {
        /* the i-th root from the top, x = cos(pi (i + 3/4) / (s + 1/2)) to start (A & S
         * 22.16.6), converges in a few Newton steps */
        long double x = cosl(pi * (i + 0.75L) / (s + 0.5L)), p, dp, last = INFINITY;
        int it = 0;
        for (; it < 50; it++) {
            legendre(s, x, &p, &dp);
            long double dx = p / dp;
            x -= dx;
            if (fabsl(dx) <= 4 * LDBL_EPSILON)
                break;
            /* a correction that no longer shrinks: x is at the working precision (long double
             * may be evaluated in double, as under valgrind, where 4 LDBL_EPSILON is out of
             * reach) */
            if (it >= 2 && fabsl(dx) >= last && fabsl(dx) <= 1e-12L)
                break;
            last = fabsl(dx);
        }
        if (it == 50)
            return -1;
        legendre(s, x, &p, &dp);
        c[i] = (1.0L - x) / 2.0L;
        b[i] = 1.0L / ((1.0L - x * x) * dp * dp);
    }
    g->s = s;
    for (int i = 0; i < s; i++) {
        g->c[i] = (double)c[i];
        g->b[i] = (double)b[i];
    }
    long double mu[CH_GAUSS_MAX_STAGES * CH_GAUSS_MAX_STAGES];
    for (int i = 0; i < s; i++)
        for (int j = 0; j < s; j++) {
            long double a = 0.0L, e = 0.0L;
            for (int m = 0; m < s; m++) {
                a += b[m] * lagrange(s, c, j, c[i] * c[m]);
                e += b[m] * lagrange(s, c, j, 1.0L + c[i] * c[m]);
            }
            mu[i * s + j] = c[i] * a / b[j];
            g->beta[i * s + j] = (double)(c[i] * e / b[j]);
        }
    for (int i = 0; i < s; i++) {
        g->mu[i * s + i] = 0.5;
        for (int j = i + 1; j < s; j++) {
            /* the entry >= 1/2 of the pair rounded, the other 1 minus it: 1 - d is exact
             * for d in [1/2, 2] (Sterbenz), so the pair sums to 1 in double */
            int big = mu[i * s + j] >= mu[j * s + i];
            int u = big ? i * s + j : j * s + i, v = big ? j * s + i : i * s + j;
            double d = (double)mu[u];
            double rest = 1.0 - d;
            if (rest + d != 1.0 || 1.0 - rest != d)
                return -1;
            g->mu[u] = d;
            g->mu[v] = rest;
        }
    }
    return 0;
}
