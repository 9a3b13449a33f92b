/* MEGNO (Cincotta & Simo 2000, Astron. Astrophys. Suppl. 147, 205, eqs. 2-4) from a shadow
 * trajectory renormalised to distance d0 after every step (Benettin, Galgani, Giorgilli &
 * Strelcyn 1980, Meccanica 15, 9): within the linear regime the renormalised difference is the
 * tangent vector up to a scale, so d/dt ln |delta| and with it Y are those of the variational
 * equations, with O(d0) relative error from the neglected quadratic terms. */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "megno.h"

static double distance(const ch_megno_state *ms, const double *x, const double *y)
{
    double s = 0.0;
    for (int i = 0; i < ms->sys->n; i++)
        s += (ms->xs[i] - x[i]) * (ms->xs[i] - x[i]);
    for (int i = 0; i < ms->sys->k; i++)
        s += (ms->ys[i] - y[i]) * (ms->ys[i] - y[i]);
    return sqrt(s);
}

/* Puts the shadow at distance d0 from (x, y) along its current offset (dir) and projects it. */
static ch_status place(ch_megno_state *ms, const double *x, const double *y, const double *dir,
                       double len, ch_error *err)
{
    const int n = ms->sys->n, k = ms->sys->k;
    const double scale = ms->d0 / len;
    for (int i = 0; i < n; i++)
        ms->xs[i] = x[i] + dir[i] * scale;
    for (int i = 0; i < k; i++)
        ms->ys[i] = y[i] + dir[n + i] * scale;
    if (ms->sys->project && ms->sys->project(ms->sys->ctx, ms->xs))
        return ch_error_set(err, CH_ECALLBACK, "megno: the projection callback failed");
    ms->dist = distance(ms, x, y);
    if (!(ms->dist > 0.0) || !isfinite(ms->dist))
        return ch_error_set(err, CH_ENONFINITE,
                            "megno: the shadow trajectory coincides with the main one or is "
                            "not finite (distance %g)",
                            ms->dist);
    return CH_OK;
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
    ch_status st = place(ms, x, y, dir, sqrt(len), err);
    if (st)
        return st;
    st = ch_stepper_create(method, sys, &ms->shadow, err);
    return st;
}

ch_status ch_megno_step(ch_megno_state *ms, double t, double h, const double *x,
                        const double *y, ch_error *err)
{
    const int n = ms->sys->n, k = ms->sys->k;
    double ts = t;
    ch_status st = ch_step(ms->shadow, &ts, h, ms->xs, ms->ys);
    if (st)
        return ch_error_set(err, st, "megno: shadow trajectory: %s",
                            ch_stepper_message(ms->shadow));
    const double len = distance(ms, x, y);
    if (!(len > 0.0) || !isfinite(len))
        return ch_error_set(err, CH_ENONFINITE,
                            "megno: shadow distance %g at t = %.17g (not positive and finite)",
                            len, t + h);
    const double dl = log(len / ms->dist);
    const double tau0 = ms->tau, tau1 = (t + h) - ms->t0;
    ms->log_growth += dl;
    /* int s d(ln|delta|) over the step with ln|delta| linear in s: dl times the mid time */
    ms->weighted += dl * 0.5 * (tau0 + tau1);
    const double Y1 = tau1 != 0.0 ? 2.0 * ms->weighted / tau1 : 0.0;
    ms->integral_Y += 0.5 * (ms->Y + Y1) * (tau1 - tau0);
    ms->Y = Y1;
    ms->tau = tau1;
    double dir[CH_MAX_N + CH_MAX_K];
    for (int i = 0; i < n; i++)
        dir[i] = ms->xs[i] - x[i];
    for (int i = 0; i < k; i++)
        dir[n + i] = ms->ys[i] - y[i];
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
