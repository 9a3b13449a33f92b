/* Integration methods: const descriptors, one per method, registered in one list.
 * Steppers (a method bound to a system, with all workspace allocated once) and the driver. */
#ifndef CHETAYEV_METHOD_H
#define CHETAYEV_METHOD_H

#include <stddef.h>

#include "chetayev/system.h"

#ifdef __cplusplus
extern "C" {
#endif
#include "chetayev/api_begin.h"

/* Properties a method promises. */
enum ch_method_flag {
    CH_METHOD_EXPLICIT = 1u << 0,    /* no implicit solve */
    CH_METHOD_SYMMETRIC = 1u << 1,   /* Phi_{-h} o Phi_h = id: time-reversible */
    CH_METHOD_SYMPLECTIC = 1u << 2,  /* a symplectic / Poisson map of the state */
    CH_METHOD_GROUP = 1u << 3,       /* configuration moves by the group action only */
    CH_METHOD_QUADRATIC = 1u << 4,   /* preserves every quadratic invariant exactly */
    CH_METHOD_PROJECTION = 1u << 5,  /* projects onto the constraint manifold after a step */
    CH_METHOD_MOMENTUM = 1u << 6,    /* preserves the momentum maps (Casimirs, area integral) */
    CH_METHOD_COMPOSITION = 1u << 7, /* a composition of a base method with a weight table */
    CH_METHOD_ENERGY = 1u << 8       /* keeps H* exactly (to its solver's round-off) */
};

/* Capabilities of a system that a method needs. */
enum ch_method_need {
    CH_NEED_EXP_ACTION = 1u << 0,         /* sys->exp_action */
    CH_NEED_CONSTANT_STRUCTURE = 1u << 1, /* sys->structure_constants (a Lie algebra) */
    CH_NEED_MECHANICAL = 1u << 2,         /* sys->mechanical */
    CH_NEED_PIECES = 1u << 3,             /* sys->pieces */
    CH_NEED_CONSTRAINTS = 1u << 4,        /* sys->constraints */
    CH_NEED_PROJECTION = 1u << 5,         /* sys->project */
    /* Checked numerically when a stepper is created (ch_system_check's measures at a probe
     * state, CH_CHECK_TOLERANCE; CH_EUNSUPPORTED naming the mismatch and its figure): */
    CH_NEED_LIE_ALGEBRA = 1u << 6, /* [X_r, X_s] = c_rs^m X_m (and [X_0, X_s] = c_0s^m X_m) */
    CH_NEED_EXP_FLOW = 1u << 7,    /* exp_action, where the system has one, is the flow of
                                      sum_s xi_s X_s for unit time */
    /* A non-holonomic system with a mechanical Lagrangian in the coordinates: hamel with a
     * square full basis (N = n), linear quasi-velocities and constraints (no voronets,
     * velocity or time operator), no forces, the kinetic metric and lagrangian_gradient
     * (include/chetayev/hamel.h; the discrete Lagrange-d'Alembert methods, rdla). */
    CH_NEED_HAMEL_LAGRANGIAN = 1u << 8,
    /* sys->first_integrals with energy declared (the projection methods) */
    CH_NEED_FIRST_INTEGRALS = 1u << 9
};

/* Work counters of a stepper. */
typedef struct ch_counters {
    unsigned long steps;               /* accepted steps */
    unsigned long hamiltonian_evals;   /* calls of sys->hamiltonian (or potential) */
    unsigned long operator_evals;      /* calls of sys->operators */
    unsigned long exp_evals;           /* calls of sys->exp_action or exact piece flows */
    unsigned long solver_iterations;   /* Newton / fixed-point iterations */
    unsigned long failed_steps;        /* steps that failed, state left untouched */
} ch_counters;

typedef struct ch_stepper ch_stepper;
typedef struct ch_method ch_method;

/* A method descriptor. Methods live in src/methods/, one file per family. */
struct ch_method {
    const char *name;      /* unique, lower case, as used by --method */
    const char *summary;   /* one line: what it is */
    const char *reference; /* the literature it follows */
    int order;             /* classical order */
    int stages;            /* stages (or exponentials, or compositions) per step */
    unsigned flags;        /* ch_method_flag bits */
    unsigned needs;        /* ch_method_need bits */
    const void *data;      /* the method's coefficient table */
    /* Allocates the method's private state (stepper->impl); called once at creation. */
    ch_status (*create)(ch_stepper *stepper);
    /* One step of size h from (t, x, y) into (x_new, y_new); must not touch x, y. */
    ch_status (*step)(ch_stepper *stepper, double t, double h, const double *x, const double *y,
                      double *x_new, double *y_new);
    /* Forgets history (warm starts); may be NULL. */
    void (*reset)(ch_stepper *stepper);
    /* Frees the private state; may be NULL. */
    void (*destroy)(ch_stepper *stepper);
};

/* Number of registered methods. */
int ch_method_count(void);

/* The i-th registered method (0 <= i < ch_method_count()), or NULL. */
const ch_method *ch_method_at(int i);

/* The method with this name, or NULL. */
const ch_method *ch_method_find(const char *name);

/* CH_OK when the system declares everything the method needs; otherwise CH_EUNSUPPORTED with
 * err naming the missing capability. The numerical needs (CH_NEED_LIE_ALGEBRA,
 * CH_NEED_EXP_FLOW) are checked by ch_stepper_create, not here. */
ch_status ch_method_supports(const ch_method *method, const ch_system *sys, ch_error *err);

/* Non-zero when the method takes non-holonomic systems (ch_system.hamel, include/chetayev/
 * hamel.h): it needs nothing a non-holonomic system cannot have (an exp action or exact flows,
 * a Lie algebra of the free operators, a mechanical split, pieces). */
int ch_method_takes_nonholonomic(const ch_method *method);

/* Short comma-separated text of a method's flags ("explicit,symmetric,..."), never NULL. */
const char *ch_method_flags_string(unsigned flags, char *buf, size_t len);

/* Binds a method to a system, allocating every workspace now (ch_step never allocates). */
ch_status ch_stepper_create(const ch_method *method, const ch_system *sys, ch_stepper **out,
                            ch_error *err);

/* ch_stepper_create for the method of this name (CH_ENOMETHOD when there is none). */
ch_status ch_stepper_create_by_name(const char *name, const ch_system *sys, ch_stepper **out,
                                    ch_error *err);

/* Frees a stepper (NULL is allowed). */
void ch_stepper_destroy(ch_stepper *stepper);

/* Forgets warm-start history and zeroes the counters. */
void ch_stepper_reset(ch_stepper *stepper);

/* One step of size h (h may be negative, for reversibility checks). On success *t += h and
 * (x, y) hold the new state; on failure (t, x, y) are exactly as they were. */
ch_status ch_step(ch_stepper *stepper, double *t, double h, double *x, double *y);

/* The stepper's counters. */
const ch_counters *ch_stepper_counters(const ch_stepper *stepper);

/* The stepper's last error message ("" after success). */
const char *ch_stepper_message(const ch_stepper *stepper);

/* The method and system a stepper was created from. */
const ch_method *ch_stepper_method(const ch_stepper *stepper);
const ch_system *ch_stepper_system(const ch_stepper *stepper);

/* Checks a state before integration: finite values and constraint residuals within tol
 * (e.g. |lambda|^2 - 1 within 1e-12). CH_ENONFINITE / CH_ENOTUNIT with a message. */
ch_status ch_state_validate(const ch_system *sys, const double *x, const double *y, double tol,
                            ch_error *err);

/* Observer called by the driver: return non-zero to stop the integration early. */
typedef int (*ch_observer_fn)(void *ctx, double t, const double *x, const double *y);

/* Observer and how often it is called: at t0, every `every` steps, and at the final time. */
typedef struct ch_observer {
    ch_observer_fn fn;
    void *ctx;
    long every;
} ch_observer;

/* The number of fixed steps of size h > 0 from t0 to t1 (0 when t1 == t0), into *nsteps: the
 * smallest n with n h >= |t1 - t0|, up to a slack of min(1e-12 n, 1e-6) steps that absorbs the
 * rounding of the span and of the division (so T = N h gives N steps and never N - 1 or
 * N + 1, for any t0). The step i starts at t0 + i h, the last one is trimmed to land on t1.
 * CH_ESTEP when h is not positive and finite or the count exceeds 9e15 (double cannot count
 * further), CH_ENONFINITE when t0 or t1 is not finite. Used by ch_integrate and the bench. */
ch_status ch_step_count(double t0, double t1, double h, long *nsteps);

/* Fixed-step driver from *t to t1 with step h > 0 (direction from the sign of t1 - *t); the
 * last step is trimmed to land on t1, and times are t0 + i h (not accumulated). The state is
 * validated first (finite, constraints within 1e-12) unless it is the state this stepper last
 * returned (a continued integration). On failure *t, x, y hold the last good
 * state and the stepper's message says which step failed. obs may be NULL. */
ch_status ch_integrate(ch_stepper *stepper, double *t, double t1, double h, double *x, double *y,
                       const ch_observer *obs);

/* Allocator hooks (for embedding and for out-of-memory tests); NULL restores malloc/free. */
typedef struct ch_allocator {
    void *(*alloc)(void *ctx, size_t size);
    void (*release)(void *ctx, void *ptr);
    void *ctx;
} ch_allocator;

/* Replaces the allocator used by every create function (not thread-safe; set it at start). */
void ch_set_allocator(const ch_allocator *allocator);

#include "chetayev/api_end.h"
#ifdef __cplusplus
}
#endif
#endif
