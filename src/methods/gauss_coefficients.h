/* Private: Gauss-Legendre coefficients for s = 1 .. CH_GAUSS_MAX_STAGES stages, computed at
 * stepper creation in long double (gauss_fixed_point.c) in the form the fixed-point
 * iteration uses (Antonana, Makazaga & Murua, Numer. Algorithms 76 (2017) 861):
 *     L_i = h b_i f(Y_i),  Y_i = z + sum_j mu_ij L_j,  z_{n+1} = z + sum_i L_i,
 * with mu_ij = a_ij / b_j. Symplecticity b_i a_ij + b_j a_ji = b_i b_j is mu_ij + mu_ji = 1;
 * the rounded table keeps it exactly (mu_ii = 1/2, and of each pair the entry >= 1/2 is
 * rounded, the other is 1 minus it, an exact subtraction), so the rounding of the
 * coefficients makes no drift (Hairer, McLachlan & Razakarivony, BIT 48 (2008) 231, sec. 3). */
#ifndef CH_GAUSS_COEFFICIENTS_H
#define CH_GAUSS_COEFFICIENTS_H

#define CH_GAUSS_MAX_STAGES 8

typedef struct ch_gauss_coefficients {
    int s;
    double c[CH_GAUSS_MAX_STAGES];  /* nodes in (0, 1), ascending */
    double b[CH_GAUSS_MAX_STAGES];  /* weights */
    double mu[CH_GAUSS_MAX_STAGES * CH_GAUSS_MAX_STAGES];   /* a_ij / b_j, row-major */
    /* beta_ij: the collocation polynomial of the last step at t_{n+1} + c_i h, as
     * z_{n+1} + sum_j beta_ij L_j: the starting guess of a continued integration. */
    double beta[CH_GAUSS_MAX_STAGES * CH_GAUSS_MAX_STAGES];
} ch_gauss_coefficients;

/* Fills g for s stages (1 <= s <= CH_GAUSS_MAX_STAGES); returns -1 for another s or when the
 * Legendre root iteration or the exactness of mu_ij + mu_ji = 1 fails. */
int ch_gauss_coefficients_compute(int s, ch_gauss_coefficients *g);

#endif
