/* Private: the spherical pendulum's system (see spherical_pendulum.c for the derivation). */
#ifndef CH_SPHERICAL_PENDULUM_H
#define CH_SPHERICAL_PENDULUM_H

#include "chetayev/model.h"
#include "chetayev/pieces.h"

/* The model's data; its system points into it, so it never moves after init. */
typedef struct ch_spherical_pendulum {
    double mass, length, g;
    double moment;         /* m l^2 */
    double inverse_moment; /* 1 / (m l^2) */
    double weight;         /* m g l */
    double inertia[9], inverse_inertia[9];
    ch_mechanical mechanical;
    ch_piece_set pieces;
    ch_system system;
} ch_spherical_pendulum;

/* Validates m > 0, l > 0, finite g (errors name pendulum.KEY) and builds the system. */
ch_status ch_spherical_pendulum_init(ch_spherical_pendulum *p, double mass, double length,
                                     double g, ch_error *err);

/* The state from the direction of the rod (any non-zero vector, normalised) and the bob's
 * velocity (perpendicular to the rod): x = unit direction, y = m l x x v. */
ch_status ch_spherical_pendulum_state(const ch_spherical_pendulum *p, const double direction[3],
                                      const double velocity[3], double x[3], double y[3],
                                      ch_error *err);

#endif
