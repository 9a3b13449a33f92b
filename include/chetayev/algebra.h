/* Lie-algebra operations from structure constants c[(r*k + s)*k + m] = c_rs^m, and small dense
 * linear algebra. All functions are allocation-free. */
#ifndef CHETAYEV_ALGEBRA_H
#define CHETAYEV_ALGEBRA_H

#ifdef __cplusplus
extern "C" {
#endif
#include "chetayev/api_begin.h"

/* out^m = [a, b]^m = c_rs^m a_r b_s (out must not alias a or b). */
void ch_bracket(int k, const double *c, const double *a, const double *b, double *out);

/* The k x k matrix of ad_a (ad_a b = [a, b]): M[m*k + s] = c_rs^m a_r. */
void ch_ad_matrix(int k, const double *c, const double *a, double *M);

/* (ad*_a mu)_s = c_rs^m a_r mu_m, so that <ad*_a mu, b> = <mu, [a, b]> (out must not alias). */
void ch_ad_star(int k, const double *c, const double *a, const double *mu, double *out);

/* Inverse of the derivative of exp: out = dexp^{-1}_sigma(v) = sum_j B_j/j! ad_sigma^j v,
 * truncated after ad^terms (Bernoulli numbers B_1 = -1/2, B_2 = 1/6, B_4 = -1/30, ...);
 * terms <= 8. Order-p Runge-Kutta-Munthe-Kaas needs terms >= p - 2 (Munthe-Kaas 1999). */
void ch_dexpinv(int k, const double *c, const double *sigma, const double *v, int terms,
                double *out);

/* Solves A z = b for z (A is d x d row-major, overwritten by its LU factors; b overwritten by
 * z) with partial pivoting. Returns 0, or -1 when A is singular to working precision. */
int ch_lu_solve(int d, double *A, double *b);

/* Matrix exponential E = exp(A) of the d x d row-major matrix A (d <= CH_MAX_K), by scaling
 * and squaring with a degree-18 Taylor polynomial: relative accuracy near round-off. Returns 0,
 * or -1 (and E all NaN) when A has a NaN or Inf entry. */
int ch_matrix_exp(int d, const double *A, double *E);

#include "chetayev/api_end.h"
#ifdef __cplusplus
}
#endif
#endif
