/* MEGNO (Cincotta & Simo 2000, Astron. Astrophys. Suppl. 147, 205, eqs. 2-4) from a shadow
 * trajectory renormalised to distance d0 after every step (Benettin, Galgani, Giorgilli &
 * Strelcyn 1980, Meccanica 15, 9): within the linear regime the renormalised difference is the
 * tangent vector up to a scale, so d/dt ln |delta| and with it Y are those of the variational
 * equations, with O(d0) relative error from the neglected quadratic terms. */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "megno.h"

/* The offset shadow - main into dir (n + k values) and its length. With a projection, both
 * states are projected first: a method that drifts off the constraints (rk4 off |lambda| = 1)
 * moves the main and the shadow alike, and that common drift is not a tangent direction. */
static ch_status offset(const ch_megno_state *ms, const double *x, const double *y, double *dir,
                        double *len, ch_error *err)
{
    const int n = ms->sys->n, k = ms->sys->k;
    double xm[CH_MAX_N], xs[CH_MAX_N];
    memcpy(xm, x, sizeof(double) * n);
    memcpy(xs, ms->xs, sizeof(double) * n);
    if (ms->sys->project &&
        (ms->sys->project(ms->sys->ctx, xm) || ms->sys->project(ms->sys->ctx, xs)))
        return ch_error_set(err, CH_ECALLBACK, "megno: the projection callback failed");
    double s = 0.0;
    for (int i = 0; i < n; i++) {
        dir[i] = xs[i] - xm[i];
        s += dir[i] * dir[i];
    }
    for (int i = 0; i < k; i++) {
        dir[n + i] = ms->ys[i] - y[i];
        s += dir[n + i] * dir[n + i];
    }
    *len = sqrt(s);
    if (!(*len > 0.0) || !isfinite(*len))
        return ch_error_set(err, CH_ENONFINITE,
                            "megno: the shadow trajectory coincides with the main one or is "
                            "not finite (distance %g)",
                            *len);
    return CH_OK;
}

/* Puts the shadow at distance d0 from (x, y) along dir (of length len), and measures the
 * distance it really has (the offset as offset() sees it). */
static ch_status place(ch_megno_state *ms, const double *x, const double *y, const double *dir,
                       double len, ch_error *err)
{
    const int n = ms->sys->n, k = ms->sys->k;
    const double scale = ms->d0 / len;
    for (int i = 0; i < n; i++)
        ms->xs[i] = x[i] + dir[i] * scale;
    for (int i = 0; i < k; i++)
        ms->ys[i] = y[i] + dir[n + i] * scale;
    double d[CH_MAX_N + CH_MAX_K];
    return offset(ms, x, y, d, &ms->dist, err);
}

ch_status ch_megno_start(ch_megno_state *ms, const ch_system *sys, const ch_method *method,
                         double t0, const double *x, const double *y, double d0, ch_error *err)
{
    memset(ms, 0, sizeof *ms);
    ms->sys = sys;
    ms->d0 = d0;
    ms->t0 = t0;
    const int m = sys->n + sys->k;
    double dir[CH_MAX_N + CH_MAX_K], len = 0.0;
    /* A fixed direction in general position (no symmetry of a model singles it out): a
     * 64-bit linear congruential sequence (Knuth's MMIX constants), the same for every member. */
    unsigned long long r = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < m; i++) {
        r = r * 6364136223846793005ull + 1442695040888963407ull;
        dir[i] = (double)(r >> 11) / 9007199254740992.0 - 0.5;
        len += dir[i] * dir[i];
    }
    /* the direction as the constraints see it: the offset of a trial shadow along dir */
    ch_status st = place(ms, x, y, dir, sqrt(len), err);
    if (!st)
        st = offset(ms, x, y, dir, &len, err);
    if (!st)
        st = place(ms, x, y, dir, len, err);
    if (st)
        return st;
    st = ch_stepper_create(method, sys, &ms->shadow, err);
    return st;
}

ch_status ch_megno_step(ch_megno_state *ms, double t, double h, const double *x,
                        const double *y, ch_error *err)
{
    double ts = t;
    ch_status st = ch_step(ms->shadow, &ts, h, ms->xs, ms->ys);
    if (st)
        return ch_error_set(err, st, "megno: shadow trajectory: %s",
                            ch_stepper_message(ms->shadow));
    double dir[CH_MAX_N + CH_MAX_K], len;
    st = offset(ms, x, y, dir, &len, err);
    if (st)
        return st;
    const double dl = log(len / ms->dist);
    const double tau0 = ms->tau, tau1 = (t + h) - ms->t0;
    ms->log_growth += dl;
    /* int s d(ln|delta|) over the step with ln|delta| linear in s: dl times the mid time */
    ms->weighted += dl * 0.5 * (tau0 + tau1);
    const double Y1 = tau1 != 0.0 ? 2.0 * ms->weighted / tau1 : 0.0;
    ms->integral_Y += 0.5 * (ms->Y + Y1) * (tau1 - tau0);
    ms->Y = Y1;
    ms->tau = tau1;
    return place(ms, x, y, dir, len, err);
}

void ch_megno_read(const ch_megno_state *ms, ch_megno *out)
{
    out->Y = ms->Y;
    out->mean_Y = ms->tau != 0.0 ? ms->integral_Y / ms->tau : 0.0;
    out->log_growth = ms->log_growth;
    out->lyapunov = ms->tau != 0.0 ? ms->log_growth / ms->tau : 0.0;
}

void ch_megno_free(ch_megno_state *ms)
{
    ch_stepper_destroy(ms->shadow);
    ms->shadow = NULL;
}
