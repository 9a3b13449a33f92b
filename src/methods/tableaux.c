/* Butcher tableaux. Sources: Hairer, Norsett, Wanner, Solving Ordinary Differential
 * Equations I (2nd ed., 1993), sec. II.1 (Euler, Runge's midpoint, Heun 3, Kutta's classical
 * RK4, table 1.2). */
#include <stddef.h>

#include "tableaux.h"

static const double euler_a[] = {0.0};
static const double euler_b[] = {1.0};
static const double euler_c[] = {0.0};
const ch_butcher ch_tableau_euler = {"euler", 1, 1, 1, euler_a, euler_b, euler_c};

static const double mid_a[] = {0.0, 0.0, 0.5, 0.0};
static const double mid_b[] = {0.0, 1.0};
static const double mid_c[] = {0.0, 0.5};
const ch_butcher ch_tableau_midpoint = {"midpoint", 2, 2, 1, mid_a, mid_b, mid_c};

static const double heun3_a[] = {0.0, 0.0, 0.0, 1.0 / 3.0, 0.0, 0.0, 0.0, 2.0 / 3.0, 0.0};
static const double heun3_b[] = {0.25, 0.0, 0.75};
static const double heun3_c[] = {0.0, 1.0 / 3.0, 2.0 / 3.0};
const ch_butcher ch_tableau_heun3 = {"heun3", 3, 3, 1, heun3_a, heun3_b, heun3_c};

static const double rk4_a[] = {0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0,
                               0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0};
static const double rk4_b[] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
static const double rk4_c[] = {0.0, 0.5, 0.5, 1.0};
const ch_butcher ch_tableau_rk4 = {"rk4", 4, 4, 1, rk4_a, rk4_b, rk4_c};

/* Gauss-Legendre collocation, s = 1, 2, 3 stages, order 2s: nodes at the zeros of the shifted
 * Legendre polynomial P_s(2c - 1). Coefficients: Butcher, Math. Comp. 18 (1964) 50-64;
 * Hairer, Wanner, Solving ODEs II (2nd ed., 1996), sec. IV.5 (Gauss methods). The square
 * roots are written to 32 digits so that every entry is a constant expression rounded once. */
#define CH_SQRT3 1.7320508075688772935274463415059
#define CH_SQRT15 3.8729833462074168851792653997824

static const double gauss2_a[] = {0.5};
static const double gauss2_b[] = {1.0};
static const double gauss2_c[] = {0.5};
const ch_butcher ch_tableau_gauss2 = {"gauss2", 1, 2, 0, gauss2_a, gauss2_b, gauss2_c};

static const double gauss4_a[] = {0.25, 0.25 - CH_SQRT3 / 6.0, 0.25 + CH_SQRT3 / 6.0, 0.25};
static const double gauss4_b[] = {0.5, 0.5};
static const double gauss4_c[] = {0.5 - CH_SQRT3 / 6.0, 0.5 + CH_SQRT3 / 6.0};
const ch_butcher ch_tableau_gauss4 = {"gauss4", 2, 4, 0, gauss4_a, gauss4_b, gauss4_c};

static const double gauss6_a[] = {
    5.0 / 36.0,                   2.0 / 9.0 - CH_SQRT15 / 15.0, 5.0 / 36.0 - CH_SQRT15 / 30.0,
    5.0 / 36.0 + CH_SQRT15 / 24.0, 2.0 / 9.0,                   5.0 / 36.0 - CH_SQRT15 / 24.0,
    5.0 / 36.0 + CH_SQRT15 / 30.0, 2.0 / 9.0 + CH_SQRT15 / 15.0, 5.0 / 36.0};
static const double gauss6_b[] = {5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0};
static const double gauss6_c[] = {0.5 - CH_SQRT15 / 10.0, 0.5, 0.5 + CH_SQRT15 / 10.0};
const ch_butcher ch_tableau_gauss6 = {"gauss6", 3, 6, 0, gauss6_a, gauss6_b, gauss6_c};

/* Cooper and Verner's eleven-stage method of order 8: G. J. Cooper, J. H. Verner, Some explicit
 * Runge-Kutta methods of high order, SIAM J. Numer. Anal. 9 (1972) 389-405 (also in Butcher,
 * Numerical Methods for ODEs, 3rd ed., sec. 33). Nodes 1/2 and (7 -+ sqrt 21) / 14; rows are
 * listed by their non-zero entries, the rest of the strictly lower triangle is zero. */
#define CH_SQRT21 4.5825756949558400065880471937280
#define S21 CH_SQRT21
static const double cv8_a[121] = {
    /* 1 */ 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    /* 2 */ 0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    /* 3 */ 0.25, 0.25, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    /* 4 */ 1.0 / 7.0, (-7.0 - 3.0 * S21) / 98.0, (21.0 + 5.0 * S21) / 49.0, 0, 0, 0, 0, 0, 0, 0,
    0,
    /* 5 */ (11.0 + S21) / 84.0, 0, (18.0 + 4.0 * S21) / 63.0, (21.0 - S21) / 252.0, 0, 0, 0, 0,
    0, 0, 0,
    /* 6 */ (5.0 + S21) / 48.0, 0, (9.0 + S21) / 36.0, (-231.0 + 14.0 * S21) / 360.0,
    (63.0 - 7.0 * S21) / 80.0, 0, 0, 0, 0, 0, 0,
    /* 7 */ (10.0 - S21) / 42.0, 0, (-432.0 + 92.0 * S21) / 315.0, (633.0 - 145.0 * S21) / 90.0,
    (-504.0 + 115.0 * S21) / 70.0, (63.0 - 13.0 * S21) / 35.0, 0, 0, 0, 0, 0,
    /* 8 */ 1.0 / 14.0, 0, 0, 0, (14.0 - 3.0 * S21) / 126.0, (13.0 - 3.0 * S21) / 63.0,
    1.0 / 9.0, 0, 0, 0, 0,
    /* 9 */ 1.0 / 32.0, 0, 0, 0, (91.0 - 21.0 * S21) / 576.0, 11.0 / 72.0,
    (-385.0 - 75.0 * S21) / 1152.0, (63.0 + 13.0 * S21) / 128.0, 0, 0, 0,
    /* 10 */ 1.0 / 14.0, 0, 0, 0, 1.0 / 9.0, (-733.0 - 147.0 * S21) / 2205.0,
    (515.0 + 111.0 * S21) / 504.0, (-51.0 - 11.0 * S21) / 56.0, (132.0 + 28.0 * S21) / 245.0, 0,
    0,
    /* 11 */ 0, 0, 0, 0, (-42.0 + 7.0 * S21) / 18.0, (-18.0 + 28.0 * S21) / 45.0,
    (-273.0 - 53.0 * S21) / 72.0, (301.0 + 53.0 * S21) / 72.0, (28.0 - 28.0 * S21) / 45.0,
    (49.0 - 7.0 * S21) / 18.0, 0};
static const double cv8_b[11] = {1.0 / 20.0, 0, 0, 0, 0, 0, 0, 49.0 / 180.0, 16.0 / 45.0,
                                 49.0 / 180.0, 1.0 / 20.0};
static const double cv8_c[11] = {0,
                                 0.5,
                                 0.5,
                                 (7.0 + S21) / 14.0,
                                 (7.0 + S21) / 14.0,
                                 0.5,
                                 (7.0 - S21) / 14.0,
                                 (7.0 - S21) / 14.0,
                                 0.5,
                                 (7.0 + S21) / 14.0,
                                 1.0};
#undef S21
const ch_butcher ch_tableau_cooper_verner8 = {"cooper-verner8", 11, 8, 1, cv8_a, cv8_b, cv8_c};

const ch_butcher *const ch_tableaux_all[] = {&ch_tableau_euler, &ch_tableau_midpoint,
                                             &ch_tableau_heun3, &ch_tableau_rk4,
                                             &ch_tableau_cooper_verner8,
                                             &ch_tableau_gauss2, &ch_tableau_gauss4,
                                             &ch_tableau_gauss6, NULL};
