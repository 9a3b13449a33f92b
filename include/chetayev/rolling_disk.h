/* The vertical rolling disk as a non-holonomic Chetayev system (Rumyantsev 1998, sec. 3):
 * q = (x, y, phi, theta), the contact point, the heading and the roll angle; eta_1 = theta',
 * eta_2 = phi', and the rolling constraints eta_3 = x' - R theta' cos phi = 0,
 * eta_4 = y' - R theta' sin phi = 0. */
#ifndef CHETAYEV_ROLLING_DISK_H
#define CHETAYEV_ROLLING_DISK_H

#include "chetayev/hamel.h"
#include "chetayev/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#include "chetayev/api_begin.h"

/* Invariants of the disk, in ch_system_invariants order: energy and the two slip speeds. */
enum { CH_DISK_ENERGY = 0, CH_DISK_SLIP_X = 1, CH_DISK_SLIP_Y = 2, CH_DISK_N_INVARIANTS = 3 };

/* A disk of mass m, radius R, inertia I_roll about the axle and I_turn about the vertical
 * diameter. Holds its system; do not copy after ch_disk_init. */
typedef struct ch_disk {
    double mass, radius, inertia_roll, inertia_turn;
    ch_hamel hamel;
    ch_system system;
} ch_disk;

/* Fills the disk (all parameters positive and finite); CH_EINVAL naming the field. */
ch_status ch_disk_init(ch_disk *d, double mass, double radius, double inertia_roll,
                       double inertia_turn, ch_error *err);

/* x = (x, y, phi, theta), y = ((I_roll + m R^2) theta', I_turn phi'). */
void ch_disk_state(const ch_disk *d, const double position[4], double theta_dot,
                   double phi_dot, double *x, double *y);

/* theta' and phi' of a state. */
void ch_disk_rates(const ch_disk *d, const double *y, double *theta_dot, double *phi_dot);

/* The closed form at time t: both rates constant, the contact point on a circle of radius
 * R theta'/phi' (a straight line when phi' = 0). position0 and position as in ch_disk_state. */
void ch_disk_exact(const ch_disk *d, const double position0[4], double theta_dot,
                   double phi_dot, double t, double position[4]);

#include "chetayev/api_end.h"

#ifdef __cplusplus
}
#endif
#endif
