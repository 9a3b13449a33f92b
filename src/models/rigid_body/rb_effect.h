/* Private: how an effect plugs into the rigid-body model. Each effect contributes its term of
 * H*, of eta = dH* /dy and of X_s H*; a pure potential (no y dependence) also serves the
 * mechanical split. The model evaluates only the effects its parameters enable.
 *
 * A gauge effect adds df/dt to L* (seed 2.2): it supplies X_s f, X_s X_m f, X_0 f and
 * X_s X_0 f, and the model evaluates every other term at Y = y - X f and then forms
 * H* = K(t, x, Y) - X_0 f (seed, after 2.7) with its derivatives. */
#ifndef CH_RB_EFFECT_H
#define CH_RB_EFFECT_H

#include "chetayev/rigid_body.h"

/* Values computed once per evaluation and shared by every effect. */
typedef struct ch_rb_eval {
    double attitude[4]; /* absolute attitude frame(t) (x) lambda (lambda without a rotating
                           frame): body to inertial axes */
    double gamma[3];    /* the upward inertial vertical in body axes, gamma(attitude) */
    double omega[3];    /* the frame's angular velocity omega(t) (zero without a rotating
                           frame); its axis is fixed, so frame and inertial components agree */
} ch_rb_eval;

/* The gauge function's derivatives at (t, x), added to by each gauge effect. */
typedef struct ch_rb_gauge {
    double Xf[3];   /* X_s f */
    double XXf[9];  /* X_s X_m f at [s*3 + m] */
    double X0f;     /* X_0 f = df/dt at fixed x */
    double XX0f[3]; /* X_s X_0 f */
} ch_rb_gauge;

struct ch_rb_effect {
    const char *name;
    const char *term; /* the term it adds to H*, as printed by `chetayev check` */
    /* Adds V(t, x) to *V and X_s V to XV; NULL when the effect's term depends on y. */
    void (*potential)(const ch_rigid_body *rb, double t, const double *x, const ch_rb_eval *ev,
                      double *V, double *XV);
    /* Adds a y-dependent term to *H, eta and XH; NULL for a pure potential. */
    void (*hamiltonian)(const ch_rigid_body *rb, double t, const double *x, const double *y,
                        const ch_rb_eval *ev, double *H, double *eta, double *XH);
    /* Adds the derivatives of its gauge function f(t, x) to g; NULL for other effects. */
    void (*gauge)(const ch_rigid_body *rb, double t, const double *x, const ch_rb_eval *ev,
                  ch_rb_gauge *g);
};

/* Uniform gravity: V = M g r_c . gamma, X_s V = (M g r_c x gamma)_s (seed 1.5-1.7). */
extern const ch_rb_effect ch_rb_effect_gravity;

/* Rotating frame: the term -y . omega_b of H*, omega_b = lambda^-1 omega(t) lambda (from
 * Lambda = T_r + omega . G_r + U*, seed 2.10, with the centrifugal term of U*). */
extern const ch_rb_effect ch_rb_effect_rotating_frame;

/* Accelerating frame: V = M r_c . w0_b(t), the term -M r_c . w0 of U* (seed 2.10). */
extern const ch_rb_effect ch_rb_effect_accelerating_frame;

/* The gauge f = M r_c . v0(t) of the accelerating frame (seed 2.9). */
extern const ch_rb_effect ch_rb_effect_gauge;

/* H*, eta and X_s H* summed over the model's effects list (the general path, for tests of
 * the written-out heavy-top Hamiltonian the model installs when gravity is its only effect);
 * ctx is the ch_rigid_body. */
int ch_rb_hamiltonian_by_effects(void *ctx, double t, const double *x, const double *y,
                                 double *H, double *eta, double *XH);

#endif
