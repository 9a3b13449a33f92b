/* A planar particle in a central potential in non-linear quasi-velocities (Rumyantsev 1998,
 * sec. 3, eqs. 3.1-3.18, holonomic): eta_1 = x' + eps y'^2, eta_2 = y'. The operators depend on
 * eta, the Voronets-Hamel coefficients hold deta/dt and the canonical equations are linearly
 * implicit in y' (solved by the core). V = k r^2 / 2 + c r^4 / 4. The Legendre map is regular
 * while 1 - 2 eps x' > 0; the callbacks fail outside. */
#ifndef CHETAYEV_QUASI_PARTICLE_H
#define CHETAYEV_QUASI_PARTICLE_H

#include "chetayev/hamel.h"
#include "chetayev/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#include "chetayev/api_begin.h"

/* Invariants: the energy m |q'|^2 / 2 + V (not H*, which is not conserved here). */
enum { CH_QP_ENERGY = 0, CH_QP_N_INVARIANTS = 1 };

/* Which form of the Voronets-Hamel term the system uses: (3.17) with W from f = eta(q'), or
 * (3.18) with Chaplygin's T from F = q'(eta); both give the same right-hand side. */
typedef enum ch_qp_form { CH_QP_FORM_317 = 0, CH_QP_FORM_318 = 1 } ch_qp_form;

/* The particle. Holds its system; do not copy after ch_quasi_particle_init. */
typedef struct ch_quasi_particle {
    double mass, epsilon, stiffness, quartic;
    ch_hamel hamel;
    ch_system system;
} ch_quasi_particle;

/* Fills the particle (mass > 0, all finite); CH_EINVAL naming the field. */
ch_status ch_quasi_particle_init(ch_quasi_particle *p, double mass, double epsilon,
                                 double stiffness, double quartic, ch_qp_form form,
                                 ch_error *err);

/* x = (x, y), y = (dL* /d eta_1, dL* /d eta_2) = (m vx, m vy (1 - 2 eps vx)) from (vx, vy);
 * CH_EINVAL when 1 - 2 eps vx <= 0 (the Legendre map is singular). */
ch_status ch_quasi_particle_state(const ch_quasi_particle *p, const double position[2],
                                  double vx, double vy, double *x, double *y);

/* The Cartesian velocity (vx, vy) of a state. */
void ch_quasi_particle_velocity(const ch_quasi_particle *p, const double *y, double *vx,
                                double *vy);

#include "chetayev/api_end.h"

#ifdef __cplusplus
}
#endif
#endif
