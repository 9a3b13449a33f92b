/* The Suslov problem as a non-holonomic Chetayev system (Suslov 1946; Rumyantsev 1998, sec. 3):
 * a free rigid body with the constraint that its angular velocity has no component along the
 * body axis e3, omega_3 = 0. Coordinates: the unit quaternion (Rodrigues-Hamilton parameters,
 * seed 1.1-1.4); N = 3 quasi-velocities (body rates), k = 2 free. */
#ifndef CHETAYEV_SUSLOV_H
#define CHETAYEV_SUSLOV_H

#include "chetayev/hamel.h"
#include "chetayev/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#include "chetayev/api_begin.h"

/* Invariants, in ch_system_invariants order. */
enum { CH_SUSLOV_ENERGY = 0, CH_SUSLOV_OMEGA3 = 1, CH_SUSLOV_NORM = 2, CH_SUSLOV_N_INVARIANTS = 3 };

/* A body of inertia tensor I (symmetric positive definite, body axes) with omega_3 = 0. Holds
 * its system; do not copy after ch_suslov_init. */
typedef struct ch_suslov {
    double inertia[9];
    double free_inverse[4]; /* the inverse of I's upper-left 2 x 2 block */
    ch_hamel hamel;
    ch_system system;
} ch_suslov;

/* Fills the model; CH_EINVAL when I is not symmetric positive definite (field inertia). */
ch_status ch_suslov_init(ch_suslov *s, const double inertia[9], ch_error *err);

/* x = lambda, y = the free momenta (I omega)_{1,2} at omega = (w1, w2, 0). */
void ch_suslov_state(const ch_suslov *s, const double quaternion[4], double w1, double w2,
                     double *x, double *y);

/* omega_1, omega_2 of a state. */
void ch_suslov_omega(const ch_suslov *s, const double *y, double *w1, double *w2);

/* The closed form of (omega_1, omega_2) for I_11 = I_22, I_12 = 0: |omega| is constant and its
 * angle phi obeys phi' = |omega| (I_13 cos phi + I_23 sin phi) / I_11 (a Gudermannian in t).
 * CH_EINVAL for another inertia. */
ch_status ch_suslov_exact(const ch_suslov *s, double w1, double w2, double t, double *w1_t,
                          double *w2_t);

#include "chetayev/api_end.h"

#ifdef __cplusplus
}
#endif
#endif
