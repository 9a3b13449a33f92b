/* The generic Chetayev canonical system: operators X_s, structure coefficients c_rs^m,
 * a Hamiltonian H*, optional forces and optional capabilities that methods may use.
 *
 * Equations (Rumyantsev 1998, eq. 2.6, with forces Q*_s as in 3.17):
 *     dy_s/dt = (c_rs^m dH* /dy_r + c_0s^m) y_m - X_s H* + Q*_s
 *     dx_i/dt = F_i0 + F_is dH* /dy_s
 * Indices: i = 0..n-1 defining coordinates, r, s, m = 0..k-1 Poincare parameters. */
#ifndef CHETAYEV_SYSTEM_H
#define CHETAYEV_SYSTEM_H

#include "chetayev/status.h"

#ifdef __cplusplus
extern "C" {
#endif
#include "chetayev/api_begin.h"

/* Largest k for which fixed-size scratch is used by the core (larger k is rejected). */
#define CH_MAX_K 16
/* Largest n handled by the core. */
#define CH_MAX_N 64

/* Error details: a status and a message naming the field, file and line where one applies. */
typedef struct ch_error {
    int status;
    char message[256];
    /* The input at fault as SECTION.KEY of the scene format (docs/scenes.md), e.g.
     * "body.inertia", so that a scene reader can point at the line; "" when no single input is
     * at fault or the failure is not about an input. Set by the function that rejected it. */
    char field[64];
} ch_error;

/* Operators: F[i*k + s] = X_s x_i (an n x k row-major matrix). When the system has a time
 * operator, F0[i] = F_i0 of X_0 = d/dt + F_i0 d/dx_i; otherwise F0 is NULL. */
typedef int (*ch_operators_fn)(void *ctx, double t, const double *x, double *F, double *F0);

/* Structure coefficients of a closed system: c[(r*k + s)*k + m] = c_rs^m and, with a time
 * operator, c0[s*k + m] = c_0s^m (c0 is NULL otherwise). May depend on t, x and eta. */
typedef int (*ch_structure_fn)(void *ctx, double t, const double *x, const double *eta,
                               double *c, double *c0);

/* Hamiltonian: H = H*(t, x, y), eta[s] = dH* /dy_s and XH[s] = X_s H*, in one call. */
typedef int (*ch_hamiltonian_fn)(void *ctx, double t, const double *x, const double *y,
                                 double *H, double *eta, double *XH);

/* Non-potential forces Q*_s (k values). */
typedef int (*ch_forces_fn)(void *ctx, double t, const double *x, const double *y, double *Q);

/* The flow of the operator sum_s xi_s X_s for unit time applied to x (x_out may alias x). */
typedef int (*ch_exp_action_fn)(void *ctx, const double *xi, const double *x, double *x_out);

/* The infinitesimal action dx[i] = sum_s F_is(t, x) eta[s], i.e. (sum_s eta_s X_s) x_i without
 * X_0's part: what the right-hand side needs from the operators, when the system can give it
 * without forming F (for the quaternion, 1/2 lambda (x) (0, eta)). */
typedef int (*ch_operator_action_fn)(void *ctx, double t, const double *x, const double *eta,
                                     double *dx);

/* A fused right-hand side: dx = F_0 + F eta and dy as in the equations above, at (t, x, y), in
 * one call (see ch_system.rhs). */
typedef int (*ch_rhs_fn)(void *ctx, double t, const double *x, const double *y, double *dx,
                         double *dy);

/* Mechanical split H* = 1/2 y^T Iinv y + V(t, x): Iinv and I are k x k row-major, and
 * potential gives V and XV[s] = X_s V. */
typedef struct ch_mechanical {
    const double *inertia;
    const double *inverse_inertia;
    int (*potential)(void *ctx, double t, const double *x, double *V, double *XV);
} ch_mechanical;

/* What a Hamiltonian piece is, so that splitting methods can fuse and order pieces. */
typedef enum ch_piece_kind {
    CH_PIECE_KINETIC_AXIS = 1, /* y_s^2 / 2 I_s: a rotation about one body axis */
    CH_PIECE_POTENTIAL = 2,    /* V(t, x): a kick of y with x fixed */
    CH_PIECE_KINETIC = 3,      /* the whole kinetic energy: e.g. the exact free rigid body */
    CH_PIECE_OTHER = 4,        /* any other piece with an exact flow */
    /* The symmetric-top splitting T = T_sym + T_R (only CH_SPLIT_SYMMETRIC uses them): */
    CH_PIECE_KINETIC_SYM = 5,      /* T_sym, a symmetric top's kinetic energy (axis: its axis) */
    CH_PIECE_KINETIC_REMAINDER = 6 /* T_R = T - T_sym, a rotation about body axis `axis` */
} ch_piece_kind;

/* First integrals a system declares, for the methods that keep them exactly by projection
 * (src/methods/projection.c, the *-project methods). energy non-zero: H* is a first integral
 * (H* must not depend on t; the projection methods refuse a system with forces or a time
 * operator).
 * n_momenta conserved momenta linear in y, J_j = sum_s a[j*k + s] y_s, with the rows a(t, x)
 * given by momenta (the cotangent lifts of the system's symmetries: for the heavy top, the
 * vertical gamma of the area integral y . gamma). ch_system_check verifies every declared
 * integral along the right-hand side (ch_check_report.first_integrals). */
typedef struct ch_first_integrals {
    int energy;
    int n_momenta; /* 0 .. k */
    int (*momenta)(void *ctx, double t, const double *x, double *a);
    /* The system they were declared for: they are used and checked only while a system's
     * ctx and callbacks are that system's (as ch_system.rhs_system), so a copy of a model's
     * system with a force added or H* wrapped declares nothing. NULL: always used. */
    const struct ch_system *system;
} ch_first_integrals;

struct ch_system;

/* A piece of H* whose flow is known exactly: flow advances (x, y) in place by time h from t.
 * A piece gives flow (called with the running system's ctx), system_flow (called with the
 * running system itself) or both; methods call system_flow when it is set, so a piece that
 * needs more of its system than ctx (e.g. the generic pieces of ch_piece_set_attach) sees the
 * system it runs on, and a copy of a system runs as itself. A wrapper that replaces flow
 * clears system_flow (the increment form below disables itself). */
typedef struct ch_piece {
    const char *name;
    ch_piece_kind kind;
    int axis; /* for CH_PIECE_KINETIC_AXIS: which s; -1 otherwise */
    int (*flow)(void *ctx, const struct ch_piece *piece, double t, double h, double *x,
                double *y);
    /* For CH_PIECE_KINETIC_AXIS: the moment I_s of y_s^2 / 2 I_s, by which splittings order
     * the axes when the system has no mechanical split (0: not given). */
    double moment;
    int (*system_flow)(const struct ch_system *sys, const struct ch_piece *piece, double t,
                       double h, double *x, double *y);
    /* Optional increment form of the same flow, for compensated summation (Sofroniou &
     * Spaletta 2005): advances (x, y) in place as flow does and adds to (dx, dy) the increment
     * it applied, computed so that its rounding is relative to the increment, not to the
     * state (a rotation as (R - I) x with 1 - cos written as 2 sin^2 of the half angle, a
     * kick as -h X V); entries it does not move it leaves alone. A method sums the increments
     * of a step and adds them to the step's start once, compensated, so the state's rounding
     * no longer accumulates. Methods use it only while flow is increment_of, the flow it was
     * written with, so a wrapper that replaces flow is never bypassed. */
    int (*increment_flow)(const struct ch_system *sys, const struct ch_piece *piece, double t,
                          double h, double *x, double *y, double *dx, double *dy);
    int (*increment_of)(void *ctx, const struct ch_piece *piece, double t, double h, double *x,
                        double *y);
} ch_piece;

/* The immutable description of a system. Zero-initialise, then fill what the system has. */
typedef struct ch_system {
    const char *name;
    int n; /* defining coordinates */
    int k; /* Poincare parameters (quasi-velocities) */
    void *ctx;

    ch_operators_fn operators;
    int time_operator; /* non-zero: X_0 has F_i0 terms and c_0s^m may be non-zero */

    /* Structure: either a constant table (k*k*k, and k*k for c_0s^m or NULL) ... */
    const double *structure_constants;
    const double *structure_constants_0;
    /* ... or a callback for a closed system whose coefficients depend on (t, x, eta). */
    ch_structure_fn structure;

    ch_hamiltonian_fn hamiltonian;
    ch_forces_fn forces; /* optional */

    /* Optional capabilities. */
    ch_exp_action_fn exp_action;
    /* Used by the right-hand side in place of operators + product when the system has no
     * time operator; must agree with operators (ch_system_check compares them). */
    ch_operator_action_fn operator_action;
    const ch_mechanical *mechanical;
    int n_pieces;
    const ch_piece *pieces;
    int n_constraints;
    int (*constraints)(void *ctx, const double *x, double *residual);
    /* Moves x onto the constraint manifold (e.g. normalises the quaternion). */
    int (*project)(void *ctx, double *x);
    int n_invariants;
    const char *const *invariant_names;
    int (*invariants)(void *ctx, double t, const double *x, const double *y, double *values);
    /* Optional: n_constraints names (e.g. "|lambda|^2 - 1") for messages; NULL: numbered. */
    const char *const *constraint_names;
    /* Non-holonomic (Hamel) systems: the full basis of N >= k quasi-velocities with the
     * constraints eta_j = 0 for j >= k (include/chetayev/hamel.h). NULL: a holonomic system.
     * With it, structure_constants and structure stay NULL (the structure is over all N),
     * and operators may be NULL (operators that depend on eta cannot be given without it). */
    const struct ch_hamel *hamel;
    /* Optional: the whole right-hand side written out by the model (no n x k matrix, no
     * structure sum, no zero terms, one call), in place of operators / operator_action +
     * hamiltonian + structure + forces wherever only the right-hand side is needed:
     * ch_system_rhs, the explicit Runge-Kutta methods (and ch_integrate_adaptive) and Gauss.
     * Methods that need more (eta = dH* /dy for RKMK and the commutator-free methods, H*,
     * pieces, the exp action) call the callbacks as before. It must be the same function as
     * the generic path: ch_system_check compares the two. NULL: the generic path. */
    ch_rhs_fn rhs;
    /* The system rhs was written for. When set, rhs is used only while this system's ctx,
     * n, k, operators, time_operator, structure (table or callback), hamiltonian, forces,
     * operator_action and hamel are those of *rhs_system, so a copy of a model's system with
     * a callback replaced (a force added, a wrapped H*) runs on its own callbacks instead of
     * a right-hand side that no longer describes it. NULL: rhs is always used. */
    const struct ch_system *rhs_system;
    /* Optional: the exp action in increment form, for methods that sum their updates
     * compensated (lgvi): adds exp_action(xi, x) - x to dx, computed so that its rounding is
     * relative to the increment (for the quaternion lambda (x) (exp(xi) - 1), with
     * cos - 1 = -sin^2 / (1 + cos)); must be the same map as exp_action. */
    int (*exp_action_increment)(void *ctx, const double *xi, const double *x, double *dx);
    /* Optional: the first integrals the system declares (see ch_first_integrals); NULL: none
     * declared (the *-project methods refuse the system). */
    const ch_first_integrals *first_integrals;
} ch_system;

/* Checks that a system description is complete and its dimensions are in range. */
ch_status ch_system_validate(const ch_system *sys, ch_error *err);

/* Evaluates the right-hand side (dx, dy) of the Chetayev equations at (t, x, y): the
 * system's fused rhs when it has one in use (see ch_system.rhs), else the generic path.
 * Allocates nothing: the core's scratch lives on the stack (k <= CH_MAX_K, n <= CH_MAX_N;
 * a structure callback's k^3 table too). */
ch_status ch_system_rhs(const ch_system *sys, double t, const double *x, const double *y,
                        double *dx, double *dy);

/* Generalized Poisson bracket (f, phi) at (t, x, y) of two functions given by their gradients
 * (fx, gx: n values d/dx_i; fy, gy: k values d/dy_s), written to *out. For a non-holonomic
 * system (hamel set) it is the almost-Poisson bracket of the reduced equations (skew, but
 * without the Jacobi identity; include/chetayev/hamel.h, ch_hamel_almost_poisson_form says
 * whether the system has that form, CH_EUNSUPPORTED otherwise). */
ch_status ch_poisson_bracket(const ch_system *sys, double t, const double *x, const double *y,
                             const double *fx, const double *fy, const double *gx,
                             const double *gy, double *out);

/* Largest mismatch of each kind found by ch_system_check (absolute values; -1 = not checked). */
typedef struct ch_check_report {
    double commutator; /* |[X_r, X_s] x_i - c_rs^m X_m x_i| by central differences */
    double commutator_0; /* |[X_0, X_s] x_i - c_0s^m X_m x_i| (-1: no time operator) */
    double eta;        /* |eta_s - dH* /dy_s| by central differences */
    double XH;         /* |X_s H* - d/de H*(x + e X_s x)| by central differences */
    double exp_action; /* |exp_action(xi) x - flow of xi.X for unit time| (RK4, 2000 steps) */
    double operator_action; /* |operator_action(eta) - F eta| (-1: no operator action) */
    double scale;      /* largest size of the compared quantities: |H*|, |eta_s|, |X_s H*|,
                          |F_is|, |x_i|, the differenced terms and the flows' end points */
    double tolerance;  /* CH_CHECK_TOLERANCE * scale: the bound every mismatch must meet */
    /* Non-holonomic systems only (-1 otherwise; commutator is then over all N operators): */
    double free_operators;      /* |operators - the first k columns of hamel->operators| */
    double constrained_momenta; /* |y_r - dL* /d eta_r| on the constraint, r < N */
    double chetayev;            /* |df_j/dxdot_i X_s x_i|, j >= k, s < k: condition (3.21) */
    double quasi_inverse;       /* |f(t, x, F(t, x, eta)) - eta| and |(df/dxdot) F - I| */
    /* |rhs - the generic right-hand side| of a system with a fused rhs in use (-1: none) */
    double rhs;
    /* the rates |dH* / dt| (with energy declared) and |dJ_j / dt| of the declared momenta
     * along the right-hand side, by central differences (-1: no first integrals declared) */
    double first_integrals;
} ch_check_report;

/* Relative tolerance of ch_system_check's verdict: each mismatch must be at most
 * CH_CHECK_TOLERANCE * scale. Central differences with step 1e-5 are accurate to about 1e-10
 * of the compared quantities (truncation e^2 times third derivatives, round-off eps / e) and the
 * RK4 reference flow to about 1e-13, while a wrong sign, term or factor shows at the size of
 * the term itself: 1e-6 leaves four orders of magnitude on either side. */
#define CH_CHECK_TOLERANCE 1e-6

/* Numerical self-check of a system at the state (t, x, y), and along the perturbed states
 * (x + small deterministic displacements): fills report with the largest mismatch of each kind
 * (a fused rhs in use is compared with the generic right-hand side at the same states).
 * Returns CH_OK when every mismatch is within report->tolerance, CH_ECHECK (report filled,
 * err naming each failed check with its figure and the tolerance) when one is not, and other
 * statuses when the check could not run (a callback failed, bad arguments). */
ch_status ch_system_check(const ch_system *sys, double t, const double *x, const double *y,
                          ch_check_report *report, ch_error *err);

/* Evaluates the named invariants (sys->n_invariants values) at (t, x, y). */
ch_status ch_system_invariants(const ch_system *sys, double t, const double *x, const double *y,
                               double *values);

#include "chetayev/api_end.h"
#ifdef __cplusplus
}
#endif
#endif
