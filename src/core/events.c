/* Event location on a step's cubic Hermite dense output (Hairer, Norsett & Wanner, Solving
 * ODEs I, 2nd ed., sec. II.6, eq. 6.7), root by the Illinois regula falsi (Dowell & Jarratt
 * 1971, BIT 11, 168): it keeps the bracket, and halving the stale end's weight makes it
 * superlinear where plain regula falsi would stall on a convex g. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "chetayev/events.h"
#include "internal.h"

void ch_hermite(int m, double h, double theta, const double *z0, const double *f0,
                const double *z1, const double *f1, double *out)
{
    const double th = theta, th2 = th * th, th3 = th2 * th;
    /* the basis h00, h10, h01, h11 of the interval [0, 1]; the slopes scale with h */
    const double h00 = 2.0 * th3 - 3.0 * th2 + 1.0, h10 = th3 - 2.0 * th2 + th;
    const double h01 = -2.0 * th3 + 3.0 * th2, h11 = th3 - th2;
    for (int i = 0; i < m; i++)
        out[i] = h00 * z0[i] + h10 * h * f0[i] + h01 * z1[i] + h11 * h * f1[i];
}

int ch_event_crossed(const ch_event *event, double g0, double g1)
{
    if (!event || !isfinite(g0) || !isfinite(g1) || g0 == 0.0)
        return 0;
    int up = g0 < 0.0 && g1 >= 0.0, down = g0 > 0.0 && g1 <= 0.0;
    return event->direction > 0 ? up : event->direction < 0 ? down : (up || down);
}

/* The interpolated state at theta split into x and y, and g there. */
static double g_at(const ch_system *sys, const ch_event *ev, double t0, double h, double theta,
                   const double *z0, const double *f0, const double *z1, const double *f1,
                   double *z)
{
    const int n = sys->n;
    ch_hermite(n + sys->k, h, theta, z0, f0, z1, f1, z);
    return ev->g(ev->ctx, t0 + theta * h, z, z + n);
}

ch_status ch_event_locate(const ch_system *sys, const ch_event *event, double t0, double h,
                          const double *x0, const double *y0, double g0, const double *x1,
                          const double *y1, double g1, ch_crossing *c, ch_error *err)
{
    if (!sys || !event || !event->g || !x0 || !y0 || !x1 || !y1 || !c)
        return ch_error_set(err, CH_ENULL, "ch_event_locate: NULL argument");
    if (!(g0 < 0.0 && g1 >= 0.0) && !(g0 > 0.0 && g1 <= 0.0))
        return ch_error_set(err, CH_EINVAL, "event: g = %g and %g do not bracket a root", g0,
                            g1);
    const int n = sys->n, k = sys->k, m = n + k;
    double z0[CH_MAX_N + CH_MAX_K], z1[CH_MAX_N + CH_MAX_K], f0[CH_MAX_N + CH_MAX_K],
        f1[CH_MAX_N + CH_MAX_K], z[CH_MAX_N + CH_MAX_K];
    memcpy(z0, x0, sizeof(double) * n);
    memcpy(z0 + n, y0, sizeof(double) * k);
    memcpy(z1, x1, sizeof(double) * n);
    memcpy(z1 + n, y1, sizeof(double) * k);
    if (ch_system_rhs(sys, t0, x0, y0, f0, f0 + n) ||
        ch_system_rhs(sys, t0 + h, x1, y1, f1, f1 + n))
        return ch_error_set(err, CH_ECALLBACK, "event: the right-hand side failed at t = %.17g",
                            t0);
    /* Bracket [a, b] in theta with g(a), g(b) of opposite signs (or g(b) = 0). */
    double a = 0.0, b = 1.0, ga = g0, gb = g1, theta = 1.0;
    int side = 0;
    for (int it = 0; it < 60 && gb != 0.0 && b - a > 4.0 * DBL_EPSILON * b; it++) {
        theta = (a * gb - b * ga) / (gb - ga);
        if (!(theta > a && theta < b))
            theta = 0.5 * (a + b);
        double gt = g_at(sys, event, t0, h, theta, z0, f0, z1, f1, z);
        if (!isfinite(gt))
            return ch_error_set(err, CH_ENONFINITE,
                                "event: g is not finite on the step's interpolant at t = %.17g",
                                t0 + theta * h);
        if ((gt < 0.0) == (ga < 0.0) && gt != 0.0) {
            a = theta;
            ga = gt;
            if (side == -1)
                gb *= 0.5;
            side = -1;
        } else {
            b = theta;
            gb = gt;
            if (side == 1)
                ga *= 0.5;
            side = 1;
        }
    }
    /* b is on the far side of (or on) the root: the crossing's time is where g changed. */
    theta = b;
    ch_hermite(m, h, theta, z0, f0, z1, f1, z);
    c->t = t0 + theta * h;
    memcpy(c->x, z, sizeof(double) * n);
    memcpy(c->y, z + n, sizeof(double) * k);
    c->direction = g0 < 0.0 ? 1 : -1;
    return CH_OK;
}
