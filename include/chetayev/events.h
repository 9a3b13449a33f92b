/* Event location: where a step crosses a surface g(t, x, y) = 0 (a Poincare section), found on
 * the step's dense output, so that it works the same for every method.
 *
 * Dense output is the cubic Hermite interpolant of the step from the states and right-hand
 * sides at both ends (Hairer, Norsett & Wanner, Solving ODEs I, sec. II.6, eq. 6.7): its error
 * is at most h^4 / 384 max |z''''| per component, so a crossing time is located to about
 * h^4 |z''''| / (384 |dg/dt|) plus the method's own error at the two ends. The root of g on the
 * interpolant is found by the Illinois variant of regula falsi (bracketing, superlinear). */
#ifndef CHETAYEV_EVENTS_H
#define CHETAYEV_EVENTS_H

#include "chetayev/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#include "chetayev/api_begin.h"

/* The event function: the section is g = 0. */
typedef double (*ch_event_fn)(void *ctx, double t, const double *x, const double *y);

/* A surface and the direction of crossing that counts. */
typedef struct ch_event {
    ch_event_fn g;
    void *ctx;
    int direction; /* +1: g goes from < 0 to >= 0; -1: from > 0 to <= 0; 0: either */
} ch_event;

/* One located crossing: the time, the interpolated state there and the direction (+1, -1). */
typedef struct ch_crossing {
    double t;
    double x[CH_MAX_N];
    double y[CH_MAX_K];
    int direction;
} ch_crossing;

/* The cubic Hermite interpolant of a step from (t0, z0, f0) to (t0 + h, z1, f1) at
 * t0 + theta h, for m components (z = (x, y) stacked, f their time derivatives). */
void ch_hermite(int m, double h, double theta, const double *z0, const double *f0,
                const double *z1, const double *f1, double *out);

/* Whether a step from g0 to g1 crosses the event in its direction (g0 exactly 0 never counts:
 * that crossing was the previous step's). */
int ch_event_crossed(const ch_event *event, double g0, double g1);

/* Locates the crossing inside the step from (t0, x0, y0) to (t0 + h, x1, y1), which
 * ch_event_crossed found, on the step's Hermite interpolant: evaluates the right-hand side at
 * both ends, then brackets the root of g to a relative width of 4 ulp in theta (or 60
 * iterations). Fills c; CH_EINVAL when g0, g1 do not bracket a root, CH_ECALLBACK when the
 * right-hand side fails, CH_ENONFINITE when g is not finite on the interpolant. */
ch_status ch_event_locate(const ch_system *sys, const ch_event *event, double t0, double h,
                          const double *x0, const double *y0, double g0, const double *x1,
                          const double *y1, double g1, ch_crossing *c, ch_error *err);

#include "chetayev/api_end.h"

#ifdef __cplusplus
}
#endif
#endif
