/* Lie-algebra operations from structure constants, and small dense linear algebra.
 * dexp^{-1} series: Hairer, Lubich, Wanner, Geometric Numerical Integration (2006), III.4,
 * Lemma 4.2; Munthe-Kaas, BIT 38 (1998) 92-111. Matrix exponential: Higham, SIAM J. Matrix
 * Anal. Appl. 26 (2005) 1179-1193 (scaling and squaring; Taylor form used here). */
#include <math.h>
#include <string.h>

#include "chetayev/algebra.h"
#include "internal.h"
#include "chetayev/system.h"

void ch_bracket(int k, const double *c, const double *a, const double *b, double *out)
{
    for (int m = 0; m < k; m++)
        out[m] = 0.0;
    for (int r = 0; r < k; r++) {
        if (a[r] == 0.0)
            continue;
        for (int s = 0; s < k; s++) {
            double ab = a[r] * b[s];
            if (ab == 0.0)
                continue;
            const double *crs = c + (r * k + s) * k;
            for (int m = 0; m < k; m++)
                out[m] += crs[m] * ab;
        }
    }
}

void ch_ad_matrix(int k, const double *c, const double *a, double *M)
{
    for (int i = 0; i < k * k; i++)
        M[i] = 0.0;
    for (int r = 0; r < k; r++) {
        if (a[r] == 0.0)
            continue;
        for (int s = 0; s < k; s++) {
            const double *crs = c + (r * k + s) * k;
            for (int m = 0; m < k; m++)
                M[m * k + s] += crs[m] * a[r];
        }
    }
}

void ch_ad_star(int k, const double *c, const double *a, const double *mu, double *out)
{
    for (int s = 0; s < k; s++) {
        double v = 0.0;
        for (int r = 0; r < k; r++) {
            if (a[r] == 0.0)
                continue;
            const double *crs = c + (r * k + s) * k;
            for (int m = 0; m < k; m++)
                v += crs[m] * a[r] * mu[m];
        }
        out[s] = v;
    }
}

void ch_dexpinv(int k, const double *c, const double *sigma, const double *v, int terms,
                double *out)
{
    /* B_j / j! for j = 0..8 (B_1 = -1/2; odd B_j beyond 1 vanish). */
    static const double coef[9] = {1.0,           -0.5, 1.0 / 12.0, 0.0, -1.0 / 720.0, 0.0,
                                   1.0 / 30240.0, 0.0,  -1.0 / 1209600.0};
    double term[CH_MAX_K], next[CH_MAX_K];
    if (terms > 8)
        terms = 8;
    memcpy(term, v, sizeof(double) * k);
    memcpy(out, v, sizeof(double) * k);
    for (int j = 1; j <= terms; j++) {
        ch_bracket(k, c, sigma, term, next);
        memcpy(term, next, sizeof(double) * k);
        if (coef[j] != 0.0)
            for (int m = 0; m < k; m++)
                out[m] += coef[j] * term[m];
    }
}

int ch_structure_is_so3(int k, const double *c)
{
    if (k != 3 || !c)
        return 0;
    for (int r = 0; r < 3; r++)
        for (int s = 0; s < 3; s++)
            for (int m = 0; m < 3; m++) {
                /* epsilon_rsm: +1 on cyclic (0 1 2), -1 on anti-cyclic, 0 on repeats */
                double e = (r == s || s == m || m == r) ? 0.0
                           : ((s - r + 3) % 3 == 1)     ? 1.0
                                                        : -1.0;
                if (c[(r * 3 + s) * 3 + m] != e)
                    return 0;
            }
    return 1;
}

int ch_lu_factor(int d, double *A, int *piv)
{
    for (int col = 0; col < d; col++) {
        int p = col;
        double best = fabs(A[col * d + col]);
        for (int r = col + 1; r < d; r++)
            if (fabs(A[r * d + col]) > best) {
                best = fabs(A[r * d + col]);
                p = r;
            }
        if (!(best > 0.0) || !isfinite(best))
            return -1;
        piv[col] = p;
        if (p != col)
            for (int j = 0; j < d; j++) {
                double tmp = A[col * d + j];
                A[col * d + j] = A[p * d + j];
                A[p * d + j] = tmp;
            }
        for (int r = col + 1; r < d; r++) {
            double f = A[r * d + col] / A[col * d + col];
            A[r * d + col] = f;
            for (int j = col + 1; j < d; j++)
                A[r * d + j] -= f * A[col * d + j];
        }
    }
    return 0;
}

/* The interchanges all come first: ch_lu_factor swaps whole rows, multipliers included, so
 * the multipliers of column c sit at their rows' final places (LAPACK's getrs order).
 * Interleaving each swap with its column's elimination would pair them with rows not yet
 * swapped: wrong as soon as a later column pivots. */
void ch_lu_apply(int d, const double *LU, const int *piv, double *b)
{
    for (int col = 0; col < d; col++)
        if (piv[col] != col) {
            double tmp = b[col];
            b[col] = b[piv[col]];
            b[piv[col]] = tmp;
        }
    for (int col = 0; col < d; col++)
        for (int r = col + 1; r < d; r++)
            b[r] -= LU[r * d + col] * b[col];
    for (int r = d - 1; r >= 0; r--) {
        double v = b[r];
        for (int j = r + 1; j < d; j++)
            v -= LU[r * d + j] * b[j];
        b[r] = v / LU[r * d + r];
    }
}

/* Factor then apply: each entry of b meets the same subtractions in the same order as when
 * eliminated alongside A, so the bits of the former one-pass solve. */
int ch_lu_solve(int d, double *A, double *b)
{
    int piv[CH_MAX_N * 4];
    if (d < 1 || d > (int)(sizeof piv / sizeof piv[0]) || ch_lu_factor(d, A, piv))
        return -1;
    ch_lu_apply(d, A, piv, b);
    return 0;
}

static void matmul(int d, const double *A, const double *B, double *C)
{
    for (int i = 0; i < d; i++)
        for (int j = 0; j < d; j++) {
            double v = 0.0;
            for (int l = 0; l < d; l++)
                v += A[i * d + l] * B[l * d + j];
            C[i * d + j] = v;
        }
}

int ch_matrix_exp(int d, const double *A, double *E)
{
    double S[CH_MAX_K * CH_MAX_K], T[CH_MAX_K * CH_MAX_K], U[CH_MAX_K * CH_MAX_K];
    double norm = 0.0;
    for (int i = 0; i < d; i++) {
        double row = 0.0;
        for (int j = 0; j < d; j++)
            row += fabs(A[i * d + j]);
        if (row > norm || isnan(row))
            norm = row;
    }
    if (!isfinite(norm)) {
        /* A NaN or Inf entry: there is no scaling to choose (and ceil(log2(inf)) has no int). */
        for (int i = 0; i < d * d; i++)
            E[i] = NAN;
        return -1;
    }
    /* Scale so that |A / 2^q| <= 1/2: the degree-18 Taylor remainder is then below 1e-22. */
    int q = 0;
    if (norm > 0.5)
        q = (int)ceil(log2(norm)) + 1; /* not log2(norm / 0.5): that overflows near DBL_MAX */
    double scale = ldexp(1.0, -q);
    for (int i = 0; i < d * d; i++) {
        S[i] = A[i] * scale;
        E[i] = (i % (d + 1) == 0) ? 1.0 : 0.0;
        T[i] = E[i];
    }
    for (int j = 1; j <= 18; j++) {
        matmul(d, T, S, U);
        for (int i = 0; i < d * d; i++) {
            T[i] = U[i] / j;
            E[i] += T[i];
        }
    }
    for (int sq = 0; sq < q; sq++) {
        matmul(d, E, E, U);
        memcpy(E, U, sizeof(double) * d * d);
    }
    return 0;
}
