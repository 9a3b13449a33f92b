/* The heavy rigid body with a fixed point in Rodrigues-Hamilton parameters (Rumyantsev 1998,
 * sec. 1) as a Chetayev system: x = lambda (n = 4), y = (A p, B q, C r) (k = 3),
 * X_s from (1.4), c_rs^m = epsilon_rsm, and H* = 1/2 (y1^2/A + y2^2/B + y3^2/C) + effect terms.
 *
 * The model is built from the effects its parameters enable, and only those: a body without
 * gravity has no gravity term at all (not a zero one). In a moving frame (sec. 2, eq. 2.10)
 * lambda and eta are relative to the frame, y = dL* /d eta is the absolute angular momentum
 * in body axes, and the frame adds its terms to H* (docs/scenes.md lists each term). */
#ifndef CHETAYEV_RIGID_BODY_H
#define CHETAYEV_RIGID_BODY_H

#include <stddef.h>

#include "chetayev/system.h"

#ifdef __cplusplus
extern "C" {
#endif
#include "chetayev/api_begin.h"

#define CH_RB_MAX_EFFECTS 8
#define CH_RB_MAX_INVARIANTS 8
#define CH_RB_MAX_PIECES 8

/* A reference frame turning about O with omega(t) = omega + angular_acceleration t (seed sec. 2),
 * the two vectors along one fixed axis, in the frame's axes; frame and inertial axes coincide
 * at t = 0, so the frame's attitude is exp(omega t + angular_acceleration t^2 / 2). */
typedef struct ch_rb_rotating_frame {
    int enabled;
    double omega[3];
    double angular_acceleration[3];
} ch_rb_rotating_frame;

/* The origin O (the body's fixed point) moves with the absolute acceleration
 * w0(t) = acceleration + amplitude cos(frequency t) axis (inertial axes, axis normalised on
 * init, frequency in rad per unit time). With gauge, df/dt is added to L*, f = M r_c . v0,
 * v0(t) = velocity + int_0^t w0: the momenta change by X_s f, the motion does not. */
typedef struct ch_rb_accelerating_frame {
    int enabled;
    double acceleration[3];
    double amplitude;
    double frequency;
    double axis[3];
    int gauge;
    double velocity[3];
} ch_rb_accelerating_frame;

/* What a body is and which effects act on it. */
typedef struct ch_rigid_body_params {
    double inertia[3];        /* principal moments A, B, C about the fixed point */
    double mass;              /* M */
    double center_of_mass[3]; /* (x0, y0, z0) in body axes */
    int gravity;              /* non-zero: uniform gravity along -zeta (inertial frame) */
    double g;                 /* gravitational acceleration */
    /* Non-zero: skip the triangle inequality A + B >= C (and cyclic). No physical body breaks
     * it, but classical test problems do (Hairer-Lubich-Wanner's free body I = (2, 1, 2/3)):
     * the equations stay well defined for any positive moments. */
    int allow_nonphysical_inertia;
} ch_rigid_body_params;

/* The moving frame in which x (and the initial state) are given: zero-initialised, the frame is
 * the inertial one. */
typedef struct ch_rb_frames {
    ch_rb_rotating_frame rotating;         /* the frame turns about O (when enabled) */
    ch_rb_accelerating_frame accelerating; /* O, the body's fixed point, accelerates */
} ch_rb_frames;

typedef struct ch_rb_effect ch_rb_effect;

/* Special cases detected from the parameters (they add invariants). */
enum ch_rb_case {
    CH_RB_LAGRANGE = 1u << 0,    /* A = B, x0 = y0 = 0, with gravity: y3 is conserved */
    CH_RB_KOVALEVSKAYA = 1u << 1 /* A = B = 2C, z0 = 0, with gravity: the fourth integral */
};

/* Indices of the invariants every rigid body reports (further ones follow in cases). */
enum ch_rb_invariant {
    CH_RB_ENERGY = 0,     /* H* */
    CH_RB_AREA = 1,       /* y . gamma, the vertical angular momentum */
    CH_RB_NORM = 2,       /* |lambda|^2 - 1 */
    CH_RB_GAMMA_NORM = 3  /* |gamma|^2 - 1 */
};

/* Whether the exact motion keeps an invariant (ch_rigid_body_invariant_kept). */
typedef enum ch_rb_keeping {
    CH_RB_NOT_KEPT = 0,
    CH_RB_KEPT = 1
} ch_rb_keeping;

/* The model. Caller-owned; its `system` points back into it, so do not move it after
 * ch_rigid_body_init (copy by re-initialising). Read-only after init: any number of steppers
 * (threads, ensemble members) may evaluate one body at once. The one exception is the
 * diagnostic ch_rigid_body_count_effects, off unless asked for. */
typedef struct ch_rigid_body {
    ch_rigid_body_params params;
    ch_rb_frames frames;
    double inertia_matrix[9];   /* diag(A, B, C) */
    double inverse_inertia[9];  /* diag(1/A, 1/B, 1/C) */
    double weight_moment[3];    /* M g r_c, the gravity effect's constant */
    double mass_moment[3];      /* M r_c, the accelerating frame's and the gauge's constant */
    double harmonic_axis[3];    /* the accelerating frame's unit axis of a cos(Omega t) */
    double kovalevskaya_g;      /* the effective g of Kovalevskaya's integral */
    char name[96];              /* the system's name */
    unsigned cases;             /* ch_rb_case bits */
    int n_effects;
    const ch_rb_effect *effects[CH_RB_MAX_EFFECTS];
    /* Evaluations of each effect's terms, counted only while count_effects is set (a
     * single-threaded diagnostic: counting writes to the body during evaluation). */
    unsigned long effect_calls[CH_RB_MAX_EFFECTS];
    int count_effects;
    const char *invariant_names[CH_RB_MAX_INVARIANTS];
    ch_mechanical mechanical;
    ch_piece pieces[CH_RB_MAX_PIECES];
    /* What the kinetic and potential pieces' flows see: the system with the mechanical split of
     * T + V (set when H* is T + V plus terms that have pieces of their own). */
    ch_system piece_system;
    ch_system system;
    /* What system.first_integrals points to: H* when the model keeps it and the momenta
     * when the model keeps the area (a body without a gravity torque: the three components
     * of the absolute angular momentum R y; the heavy top: the vertical one y . gamma, in a
     * frame turning about the vertical with the absolute attitude at t). */
    ch_first_integrals first_integrals;
} ch_rigid_body;

/* Validates the parameters (positive finite inertia obeying A + B >= C and cyclic, equality
 * allowed, unless allow_nonphysical_inertia; finite mass >= 0 and centre of mass; g finite)
 * and builds the model. */
ch_status ch_rigid_body_init(ch_rigid_body *rb, const ch_rigid_body_params *params,
                             ch_error *err);

/* As ch_rigid_body_init, with the motion described in a moving frame (frames may be NULL: the
 * inertial frame). Rejects non-finite frame parameters, a rotating frame that does not turn or
 * whose angular_acceleration is not along omega, and a harmonic w0 without a positive frequency
 * or a non-zero axis. */
ch_status ch_rigid_body_init_in_frame(ch_rigid_body *rb, const ch_rigid_body_params *params,
                                      const ch_rb_frames *frames, ch_error *err);

/* The state (x, y) at t = 0 from an attitude quaternion (unit within 1e-12) and body angular
 * velocity omega, both relative to the frame when a frame moves: y = dL* /d eta at eta = omega
 * (y = I (omega + omega_b) + X f, omega_b the frame's angular velocity in body axes). */
ch_status ch_rigid_body_state(const ch_rigid_body *rb, const double quaternion[4],
                              const double omega[3], double x[4], double y[3], ch_error *err);

/* The body angular velocity omega = eta = dH* /dy from a state (relative to the frame). */
void ch_rigid_body_omega(const ch_rigid_body *rb, double t, const double x[4], const double y[3],
                         double omega[3]);

/* Name of the i-th active effect ("gravity", "rotating_frame", "accelerating_frame", "gauge"),
 * or NULL past the last. */
const char *ch_rigid_body_effect_name(const ch_rigid_body *rb, int i);

/* The term the i-th active effect adds to H* (one line of text), or NULL past the last. */
const char *ch_rigid_body_effect_term(const ch_rigid_body *rb, int i);

/* Starts (on non-zero) or stops counting effect evaluations, and zeroes the counts. Counting
 * writes to the body while it is evaluated: use it with one stepper in one thread only (tests
 * that an absent effect is never evaluated); it is off after init, so a body is read-only. */
void ch_rigid_body_count_effects(ch_rigid_body *rb, int on);

/* How often the effect of this name was evaluated through the system's callbacks (hamiltonian,
 * mechanical potential, invariants, pieces) since ch_rigid_body_count_effects turned counting
 * on; 0 for an effect the model does not contain, and 0 when counting is off. */
unsigned long ch_rigid_body_effect_calls(const ch_rigid_body *rb, const char *name);

/* Whether the exact motion of this model keeps invariant i (an index into
 * system.invariant_names), with the reason written into why (len bytes, may be NULL). */
ch_rb_keeping ch_rigid_body_invariant_kept(const ch_rigid_body *rb, int i, char *why,
                                           size_t len);

/* The frame's attitude exp(omega t + angular_acceleration t^2 / 2) at time t (frame to
 * inertial axes; the identity without a rotating frame). */
void ch_rigid_body_frame_attitude(const ch_rigid_body *rb, double t, double q[4]);

#include "chetayev/api_end.h"
#ifdef __cplusplus
}
#endif
#endif
