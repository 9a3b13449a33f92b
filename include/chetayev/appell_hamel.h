/* The Appell-Hamel particle as a non-holonomic Chetayev system with a constraint non-linear in
 * the velocities (Rumyantsev 1998, sec. 3, eqs. 3.17, 3.19, 3.21; Appell 1911, Hamel 1949):
 * q = (x, y, z), eta_1 = x', eta_2 = y', eta_3 = z' - a sqrt(x'^2 + y'^2) = 0, gravity along -z.
 * The equations are smooth only while the horizontal speed u = |(x', y')| is positive: the
 * callbacks fail (CH_ECALLBACK, never a NaN) at u = 0 and at a horizontal velocity turned
 * against the start's, i.e. on a step that crosses the stop; ch_appell_hamel_stop_time gives
 * the time u reaches 0. */
#ifndef CHETAYEV_APPELL_HAMEL_H
#define CHETAYEV_APPELL_HAMEL_H

#include "chetayev/hamel.h"
#include "chetayev/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#include "chetayev/api_begin.h"

/* Invariants, in ch_system_invariants order: energy and the constraint residual. */
enum { CH_AH_ENERGY = 0, CH_AH_CONSTRAINT = 1, CH_AH_N_INVARIANTS = 2 };

/* A particle of mass m on the constraint z' = a |(x', y')| under gravity g. Holds its system;
 * do not copy after ch_appell_hamel_init. */
typedef struct ch_appell_hamel {
    double mass, slope, gravity;
    double direction[2]; /* of the start's horizontal velocity (0, 0: any) */
    ch_hamel hamel;
    ch_system system;
} ch_appell_hamel;

/* Fills the model (mass > 0, slope and g finite, g >= 0); CH_EINVAL naming the field. */
ch_status ch_appell_hamel_init(ch_appell_hamel *p, double mass, double slope, double gravity,
                               ch_error *err);

/* x = (x, y, z), y = m (1 + a^2) (vx, vy); records (vx, vy)'s direction, against which the
 * callbacks fail (the motion has passed its stop). */
void ch_appell_hamel_state(ch_appell_hamel *p, const double position[3], double vx, double vy,
                           double *x, double *y);

/* The horizontal velocity (vx, vy) of a state. */
void ch_appell_hamel_velocity(const ch_appell_hamel *p, const double *y, double *vx,
                              double *vy);

/* The closed form at time t <= stop time: the horizontal direction fixed, the horizontal speed
 * u = u0 - a g t / (1 + a^2), z = z0 + a (u0 t - a g t^2 / 2(1 + a^2)). */
void ch_appell_hamel_exact(const ch_appell_hamel *p, const double position0[3], double vx0,
                           double vy0, double t, double position[3], double *vx, double *vy);

/* The time at which the horizontal speed reaches 0 (u0 (1 + a^2) / a g; +Inf when a g <= 0,
 * where it never does). */
double ch_appell_hamel_stop_time(const ch_appell_hamel *p, double vx0, double vy0);

#include "chetayev/api_end.h"

#ifdef __cplusplus
}
#endif
#endif
