/* Private interfaces shared by the core (src/core/) and the integrators (src/methods/). */
#ifndef CH_INTERNAL_H
#define CH_INTERNAL_H

#include <math.h>
#include <stddef.h>

#include "chetayev/method.h"
#include "chetayev/system.h"

/* Allocation through the replaceable allocator (ch_set_allocator). */
void *ch_alloc(size_t size);
void *ch_calloc(size_t count, size_t size);
void ch_free(void *ptr);

/* Writes a formatted message and status into err (err may be NULL); returns status. */
ch_status ch_error_set(ch_error *err, ch_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* As ch_error_set, naming the input at fault in err->field ("section.key"). */
ch_status ch_error_set_at(ch_error *err, ch_status status, const char *field, const char *fmt,
                          ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Non-zero structure coefficients of a constant table, for cheap evaluation. */
typedef struct ch_sparse_structure {
    int count;
    int *r, *s, *m;
    double *value;
    int so3; /* the table is so(3)'s, c_rs^m = epsilon_rsm: the sum is the cross product */
} ch_sparse_structure;

/* One evaluation of the right-hand side through a stepper, counting nothing and setting no
 * message: the path chosen once at the stepper's creation (ch_stepper_rhs). */
typedef ch_status (*ch_rhs_path)(ch_stepper *s, double t, const double *x, const double *y,
                                 double *dx, double *dy);

/* The mutable stepper: the method, the system, counters, messages and all workspace. */
struct ch_stepper {
    const ch_method *method;
    const ch_system *sys;
    ch_counters counters;
    char message[256];
    double *x_new, *y_new;    /* candidate state of the current step */
    int have_last;            /* x_new, y_new hold the last state this stepper returned */
    ch_sparse_structure sparse; /* constant c_rs^m, when the system has a table */
    double *F;                /* n x k operator scratch */
    double *F0;               /* n, X_0 part */
    double *eta, *XH, *Q;     /* k each */
    double *c, *c0;           /* k^3 and k^2 scratch for a structure callback */
    void *impl;               /* the method's private state */
    /* The right-hand side, chosen at creation from what the system has: fused the system's rhs
     * when it has one in use (called directly: one indirect call per evaluation), else NULL;
     * generic the callbacks, through a path specialised for the rigid body's shape where it
     * applies (it leaves eta and XH in the workspace). */
    ch_rhs_fn fused;
    ch_rhs_path generic;
};

/* Sets the stepper's message and returns status (for method step functions). */
ch_status ch_stepper_fail(ch_stepper *s, ch_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The message of a failed right-hand side at t; returns st. */
ch_status ch_stepper_rhs_failed(ch_stepper *s, ch_status st, double t);

/* Right-hand side through the stepper's workspace and counters: the system's fused rhs when it
 * has one in use, else the generic path (generic != 0: always the generic path, which also
 * leaves eta = dH* /dy and XH in s->eta and s->XH, for methods that need eta: RKMK, CF).
 * Inline: it is the innermost call of every explicit and Gauss step. */
static inline ch_status ch_stepper_rhs_by(ch_stepper *s, int generic, double t, const double *x,
                                          const double *y, double *dx, double *dy)
{
    s->counters.operator_evals++;
    s->counters.hamiltonian_evals++;
    ch_status st = s->fused && !generic
                       ? (s->fused(s->sys->ctx, t, x, y, dx, dy) ? CH_ECALLBACK : CH_OK)
                       : s->generic(s, t, x, y, dx, dy);
    return st ? ch_stepper_rhs_failed(s, st, t) : CH_OK;
}

static inline ch_status ch_stepper_rhs(ch_stepper *s, double t, const double *x,
                                       const double *y, double *dx, double *dy)
{
    return ch_stepper_rhs_by(s, 0, t, x, y, dx, dy);
}

/* Whether the system's fused rhs is set and describes it (ch_system.rhs_system). */
int ch_system_fused(const ch_system *sys);

/* H*, eta, XH through the stepper's counters (H may be NULL). */
ch_status ch_stepper_hamiltonian(ch_stepper *s, double t, const double *x, const double *y,
                                 double *H, double *eta, double *XH);

/* The system's exp action through the stepper's counters. */
ch_status ch_stepper_exp_action(ch_stepper *s, const double *xi, const double *x,
                                double *x_out);

/* Core right-hand side with explicit scratch (F: n*k, F0: n, eta/XH/Q: k, c: k^3, c0: k^2;
 * sparse may be NULL). Counts nothing. */
ch_status ch_rhs_eval(const ch_system *sys, const ch_sparse_structure *sparse, double t,
                      const double *x, const double *y, double *dx, double *dy, double *F,
                      double *F0, double *eta, double *XH, double *Q, double *c, double *c0,
                      unsigned long *hamiltonian_evals);

/* Builds / frees the sparse list of a constant structure table. */
ch_status ch_sparse_structure_build(ch_sparse_structure *sp, int k, const double *c);
void ch_sparse_structure_free(ch_sparse_structure *sp);

/* What ch_system_check_kinds compares (bits). */
enum {
    CH_CHECK_COMMUTATORS = 1u << 0, /* [X_r, X_s] with c_rs^m, [X_0, X_s] with c_0s^m */
    CH_CHECK_DERIVATIVES = 1u << 1, /* eta and X_s H* with differences of H* */
    CH_CHECK_EXP = 1u << 2,         /* the exp action with the operators' flow */
    CH_CHECK_ACTION = 1u << 3,      /* the operator action with F eta */
    CH_CHECK_RHS = 1u << 4,         /* a fused rhs in use with the generic right-hand side */
    CH_CHECK_ALL = 31u
};

/* ch_system_check restricted to the given kinds, at the state and trials - 1 (0..3) of its
 * perturbations, with flow_steps RK4 steps for the reference flow; sys valid, x, y and report
 * non-NULL and finite. The verdict as ch_system_check's. */
ch_status ch_system_check_kinds(const ch_system *sys, double t, const double *x,
                                const double *y, unsigned kinds, int trials, int flow_steps,
                                ch_check_report *report, ch_error *err);

/* The system's declared first integrals while they describe it (the callbacks are still
 * those of first_integrals->system), else NULL. */
const ch_first_integrals *ch_first_integrals_in_use(const ch_system *sys);

/* max(*mismatch, |dI/dt|) over the declared first integrals I at (t, x, y), the rate along
 * the right-hand side by central differences; *scale grows to their sizes. */
ch_status ch_first_integrals_mismatch(const ch_system *sys, double t, const double *x,
                                      const double *y, double *mismatch, double *scale);

/* The one so(3) detector: k = 3 and the constant table is exactly c_rs^m = epsilon_rsm (the
 * rigid body's), the case with closed forms (cross products, Rodrigues' exponential). */
int ch_structure_is_so3(int k, const double *c);

/* The one LU: factorisation with partial pivoting of the d x d row-major A in place (piv: d
 * ints), -1 when singular to working precision; then solves LU x = P b in place, for as many
 * right-hand sides as needed. ch_lu_solve (algebra.h) is the two at once. */
int ch_lu_factor(int d, double *A, int *piv);
void ch_lu_apply(int d, const double *LU, const int *piv, double *b);

/* True when every entry is finite. Inline: the driver checks every step's result. Without a
 * branch per entry: v - v is 0 exactly for a finite v and NaN for an infinity or a NaN, and a
 * sum of them is 0 exactly when every term is. */
static inline int ch_all_finite(int n, const double *v)
{
    double z = 0.0;
    for (int i = 0; i < n; i++)
        z += v[i] - v[i];
    return z == 0.0;
}

#endif
