/* Private: an explicit RK step with embedded error estimates, for the adaptive driver
 * (adaptive.c). The step is a trial: the compensated update's error term is carried on only
 * once the driver accepts it. */
#ifndef CH_EXPLICIT_RK_H
#define CH_EXPLICIT_RK_H

#include "internal.h"

/* One trial step of the stepper's explicit tableau into (xn, yn), and the error estimates
 * err5 = sum_i e5_i k_i and err3 = sum_i e3_i k_i over the stages (n + k each, not scaled by
 * h). The stepper must be of an explicit Runge-Kutta method (explicit_rk.c). */
ch_status ch_erk_embedded_step(ch_stepper *st, double t, double h, const double *x,
                               const double *y, double *xn, double *yn, const double *e5,
                               const double *e3, double *err5, double *err3);

/* Accepts the last trial step, whose result is (xn, yn). */
void ch_erk_embedded_accept(ch_stepper *st, const double *xn, const double *yn);

#endif
