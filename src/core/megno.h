/* Private to the core: MEGNO along a trajectory from a renormalised shadow trajectory
 * (ensemble.h describes the indicator; ensemble.c drives it step by step). */
#ifndef CH_MEGNO_H
#define CH_MEGNO_H

#include "chetayev/ensemble.h"

typedef struct ch_megno_state {
    ch_stepper *shadow; /* the shadow's own stepper: same method, same system */
    const ch_system *sys;
    double d0;          /* the distance the shadow is renormalised to */
    double dist;        /* |shadow - main| after the last renormalisation */
    double t0;
    double tau;         /* t - t0 at the last step */
    double log_growth;  /* sum of ln(|delta_after| / |delta_before|) */
    double weighted;    /* int_0^tau s d(ln |delta|), ln |delta| linear within each step */
    double Y, integral_Y;
    double xs[CH_MAX_N], ys[CH_MAX_K];
} ch_megno_state;

/* Starts the shadow at d0 from (x, y) along a fixed pseudo-random direction (projected onto
 * the constraints when the system can project): every member starts alike. */
ch_status ch_megno_start(ch_megno_state *ms, const ch_system *sys, const ch_method *method,
                         double t0, const double *x, const double *y, double d0, ch_error *err);

/* Advances the shadow by the main trajectory's step from t (size h) to the main's new state
 * (x, y), accumulates Y and <Y>, and renormalises. */
ch_status ch_megno_step(ch_megno_state *ms, double t, double h, const double *x,
                        const double *y, ch_error *err);

/* The indicator so far. */
void ch_megno_read(const ch_megno_state *ms, ch_megno *out);

/* Frees the shadow's stepper. */
void ch_megno_free(ch_megno_state *ms);

#endif
