/* The Chaplygin sleigh as a non-holonomic Chetayev system (Rumyantsev 1998, sec. 3; the
 * worked example in docs/hamel.md): q = (x, y, theta), the contact point and the heading;
 * eta_1 = forward speed of the contact point, eta_2 = theta', eta_3 = side speed = 0. */
#ifndef CHETAYEV_CHAPLYGIN_SLEIGH_H
#define CHETAYEV_CHAPLYGIN_SLEIGH_H

#include "chetayev/hamel.h"
#include "chetayev/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#include "chetayev/api_begin.h"

/* Invariants of the sleigh, in ch_system_invariants order. */
enum { CH_SLEIGH_ENERGY = 0, CH_SLEIGH_SIDE_SPEED = 1, CH_SLEIGH_N_INVARIANTS = 2 };

/* A sleigh: mass m, inertia J about the centre of mass, which sits a ahead of the contact
 * point along the runner. Holds its system; do not copy after ch_sleigh_init. */
typedef struct ch_sleigh {
    double mass, inertia, offset;
    double inertia_contact; /* J' = J + m a^2, about the contact point */
    double metric[9];       /* the kinetic-energy metric of L* over (eta_1, eta_2, eta_3) */
    ch_hamel hamel;
    ch_system system;
} ch_sleigh;

/* Fills the sleigh (mass > 0, inertia > 0, offset finite); CH_EINVAL naming the field. */
ch_status ch_sleigh_init(ch_sleigh *sl, double mass, double inertia, double offset,
                         ch_error *err);

/* The state x = (x, y, theta), y = (m v, J' omega) from the forward speed v and theta' = omega. */
void ch_sleigh_state(const ch_sleigh *sl, const double position[3], double v, double omega,
                     double *x, double *y);

/* The forward speed v and the turning rate omega of a state. */
void ch_sleigh_velocity(const ch_sleigh *sl, const double *y, double *v, double *omega);

/* The closed form (v, omega, theta at time t) from v0, omega0, theta0 at time 0:
 * v = v_inf tanh(kappa t + c0), omega = omega0 cosh c0 / cosh(kappa t + c0) with
 * v_inf = sqrt(2E/m), kappa = a m v_inf / J', c0 = atanh(v0 / v_inf). */
void ch_sleigh_exact(const ch_sleigh *sl, double v0, double omega0, double theta0, double t,
                     double *v, double *omega, double *theta);

#include "chetayev/api_end.h"

#ifdef __cplusplus
}
#endif
#endif
