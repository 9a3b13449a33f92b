/* Adaptive step-size control for explicit Runge-Kutta methods with an embedded error
 * estimate (today: dop853), for short, accurate runs. NOT structure-preserving: the energy,
 * the momentum maps and |lambda| = 1 drift at the size of the tolerance, and the variable step
 * destroys the bounded-error behaviour of the symmetric methods over long times (use a
 * fixed-step symmetric method for those, docs/methods.md). */
#ifndef CHETAYEV_ADAPTIVE_H
#define CHETAYEV_ADAPTIVE_H

#include "chetayev/method.h"

#ifdef __cplusplus
extern "C" {
#endif

#include "chetayev/api_begin.h"

/* What the controller keeps: per component z_i of z = (x, y), the local error estimate
 * within atol + rtol max(|z_i|, |z_i new|) in the root-mean-square norm. */
typedef struct ch_adaptive_options {
    double atol, rtol; /* >= 0, finite, not both zero */
    double h0;         /* first step size (> 0); 0: chosen from f (Hairer-Norsett-Wanner II.4) */
    double hmax;       /* largest step size (> 0); 0: |t1 - t0| */
    long max_steps;    /* accepted plus rejected steps allowed (> 0); 0: 100000 */
} ch_adaptive_options;

/* What the controller did. */
typedef struct ch_adaptive_stats {
    long accepted;  /* accepted steps */
    long rejected;  /* rejected (repeated) steps */
    double h_next;  /* the step size it would try next (for a continued integration) */
} ch_adaptive_stats;

/* Integrates from *t to t1 (either direction) with step sizes chosen from the method's
 * embedded error estimates (Hairer, Norsett & Wanner, Solving ODEs I, sec. II.4 and II.10:
 * DOP853's error norm combining the orders 5 and 3 estimators, the standard controller with
 * safety 0.9 and factors within [1/3, 6], no growth right after a rejection). The stepper must
 * be of a method with an embedded pair (dop853), else CH_EUNSUPPORTED. The state is
 * validated first as by ch_integrate. On success *t = t1; on failure (a callback failure, a
 * step size below 16 ulps of t, the step budget) *t, x, y hold the last accepted state and the
 * stepper's message says why. stats may be NULL. */
ch_status ch_integrate_adaptive(ch_stepper *stepper, double *t, double t1, double *x, double *y,
                                const ch_adaptive_options *options, ch_adaptive_stats *stats);

#include "chetayev/api_end.h"

#ifdef __cplusplus
}
#endif
#endif
