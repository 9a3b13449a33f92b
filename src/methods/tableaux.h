/* Coefficient tables held as data (Butcher tableaux), checked against their order conditions
 * by tests/test_tableaux.c. Shared by every Runge-Kutta-type family (explicit RK, RKMK,
 * collocation). */
#ifndef CH_TABLEAUX_H
#define CH_TABLEAUX_H

/* A Butcher tableau with s stages: a is s x s row-major, b and c have s entries. */
typedef struct ch_butcher {
    const char *name;
    int stages;
    int order;
    int explicit_;  /* non-zero when a is strictly lower triangular */
    const double *a;
    const double *b;
    const double *c;
} ch_butcher;

extern const ch_butcher ch_tableau_euler;    /* explicit Euler, order 1 */
extern const ch_butcher ch_tableau_midpoint; /* explicit midpoint (Runge), order 2 */
extern const ch_butcher ch_tableau_heun3;    /* Heun's third-order method */
extern const ch_butcher ch_tableau_rk4;      /* the classical fourth-order method */
extern const ch_butcher ch_tableau_cooper_verner8; /* Cooper-Verner, 11 stages, order 8 */
extern const ch_butcher ch_tableau_dop853;   /* Dormand-Prince 8(5,3), 12 stages, order 8 */
/* DOP853's embedded estimators over its 12 stages: err5 (the order-5 error weights) and bhh
 * (an order-3 solution; b - bhh is the order-3 error weights), Hairer-Norsett-Wanner I II.10. */
extern const double *const ch_dop853_err5;
extern const double *const ch_dop853_bhh;
extern const ch_butcher ch_tableau_gauss2;   /* Gauss-Legendre, 1 stage (implicit midpoint) */
extern const ch_butcher ch_tableau_gauss4;   /* Gauss-Legendre, 2 stages, order 4 */
extern const ch_butcher ch_tableau_gauss6;   /* Gauss-Legendre, 3 stages, order 6 */

/* Every tableau above, NULL-terminated, for the order-condition tests. */
extern const ch_butcher *const ch_tableaux_all[];

#endif
