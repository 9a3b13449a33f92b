/* Private to the Lie-group integrators (src/methods/rkmk.c, src/methods/commutator_free.c) and
 * their tests: the scheme tables, the stage evaluation both families share and the closed-form
 * so(3) dexp^{-1}.
 *
 * Convention. Phi_xi = exp_action(xi, .) is the time-1 flow of the vector field sum xi_s X_s,
 * and c_rs^m are the constants of the vector-field bracket [X_r, X_s] = c_rs^m X_m. With these,
 * x(t) = Phi_sigma(t)(x0) solves x' = sum eta_s(t) X_s(x) when
 *     sigma' = eta + 1/2 [sigma, eta] + 1/12 [sigma, [sigma, eta]] - ...
 *            = dexp^{-1}_{-sigma}(eta)     (ch_dexpinv's series, B_1 = -1/2, at -sigma),
 * for left actions (right-invariant fields) and right actions (left-invariant fields, as for
 * the quaternion lambda (x) exp(xi)) alike: the sign of the bracket absorbs the difference. */
#ifndef CH_LIE_GROUP_H
#define CH_LIE_GROUP_H

#include "internal.h"
#include "tableaux.h"

/* A Runge-Kutta-Munthe-Kaas scheme: a Butcher tableau and where the dexp^{-1} series is cut. */
typedef struct ch_rkmk_scheme {
    const ch_butcher *tableau;
    /* Terms ad^1..ad^terms are kept; order p needs terms >= p - 2 (Munthe-Kaas 1999). */
    int dexpinv_terms;
    /* Non-zero: on so(3) (k = 3, c = epsilon) use the exact closed form instead. */
    int so3_closed_form;
} ch_rkmk_scheme;

/* One point of a commutator-free scheme: start from a base point and apply n_exp flows, the
 * l-th of them with the algebra element h sum_j alpha[l * stages + j] F_j (F_j = eta at
 * stage j), first l = 0, then 1, ... */
typedef struct ch_cf_point {
    int base; /* -1: the step's start point; j >= 0: the point of stage j (reused) */
    int n_exp;
    const double *alpha; /* n_exp x stages, row-major */
} ch_cf_point;

/* A commutator-free Lie group method (Celledoni-Marthinsen-Owren 2003). */
typedef struct ch_cf_scheme {
    const char *name;
    int stages;
    int order;
    int exponentials;         /* total flows per step, reuse counted once */
    const double *c;          /* stage times, stages entries */
    const ch_cf_point *point; /* stages + 1 entries: the stage points, then the new point */
} ch_cf_scheme;

extern const ch_cf_scheme ch_cf_scheme_cf3; /* order 3, 3 stages, 3 exponentials */
extern const ch_cf_scheme ch_cf_scheme_cf4; /* order 4, 4 stages, 5 exponentials */

/* The Butcher tableau a CF scheme reduces to on an abelian algebra (translations): exponentials
 * compose by adding their arguments, so a[i][j] sums alpha along point i's chain of bases. a is
 * stages x stages and b has stages entries; this is also how the momenta y advance. */
void ch_cf_abelian_tableau(const ch_cf_scheme *cf, double *a, double *b);

/* Exact dexp^{-1}_sigma(v) on so(3) with [a, b] = a x b, in ch_dexpinv's convention:
 * v - 1/2 sigma x v + g(theta) sigma x (sigma x v), g = (1 - (theta/2) cot(theta/2)) / theta^2,
 * theta = |sigma| < 2 pi: ch_dexpinv's Bernoulli series summed with ad^3 = -theta^2 ad on so(3)
 * (cf. Iserles, Munthe-Kaas, Norsett, Zanna, Acta Numer. 9 (2000) 215-365, App. B).
 * out must not alias sigma or v. */
void ch_so3_dexpinv(const double sigma[3], const double v[3], double out[3]);

/* Rejects what the group action cannot represent (a time operator X_0 with F_i0 terms) with
 * CH_EUNSUPPORTED and a message naming it; CH_OK otherwise. For the methods' create. */
ch_status ch_lie_check_system(ch_stepper *st);

/* Evaluates a stage: eta = dH* /dy (k values) and dy, the Chetayev right-hand side of y, at
 * (t, x, y); dx_scratch (n values) receives dx, which the Lie-group methods do not use. */
ch_status ch_lie_stage(ch_stepper *st, double t, const double *x, const double *y,
                       double *dx_scratch, double *eta, double *dy);

/* out = y + h sum_{j < count} coef[j] L[j] (rows of length k): how the momenta advance. */
void ch_lie_advance_y(int count, int k, double h, const double *coef, const double *L,
                      const double *y, double *out);

#endif
