/* The benchmark's error measures (see metrics.h). */
#include "metrics.h"

#include <math.h>
#include <string.h>

#include "chetayev/quaternion.h"

double bench_attitude_error(const double lambda[4], const double ref[4])
{
    double a[4], b[4];
    double na = sqrt(ch_quat_norm2(lambda)), nb = sqrt(ch_quat_norm2(ref));
    if (!(na > 0.0) || !(nb > 0.0) || !isfinite(na) || !isfinite(nb))
        return NAN;
    for (int i = 0; i < 4; i++) {
        a[i] = lambda[i] / na;
        b[i] = ref[i] / nb;
    }
    return ch_quat_distance(a, b);
}

double bench_momentum_error(const double y[3], const double ref[3])
{
    return bench_vector_error(3, y, ref);
}

double bench_vector_error(int n, const double *y, const double *ref)
{
    double d2 = 0.0, r2 = 0.0;
    for (int i = 0; i < n; i++) {
        double d = y[i] - ref[i];
        d2 += d * d;
        r2 += ref[i] * ref[i];
    }
    double d = sqrt(d2);
    if (!isfinite(d))
        return NAN;
    return r2 > 0.0 ? d / sqrt(r2) : d;
}

double bench_state_error(const double lambda[4], const double y[3], const double lambda_ref[4],
                         const double y_ref[3])
{
    double a = bench_attitude_error(lambda, lambda_ref);
    double m = bench_momentum_error(y, y_ref);
    if (isnan(a) || isnan(m))
        return NAN;
    return a > m ? a : m;
}

double bench_relative_error(double v, double v0)
{
    if (!isfinite(v))
        return NAN;
    double d = fabs(v - v0);
    return v0 != 0.0 ? d / fabs(v0) : d;
}

/* Running maximum where a non-finite value (a blown-up run) wins and sticks. */
static double worst(double current, double v)
{
    if (!isfinite(v) || isinf(current))
        return INFINITY;
    return v > current ? v : current;
}

void bench_track_init(bench_track *tr, double energy0, double area0, double norm0,
                      bench_drift *drift, double t_first, int per_decade)
{
    tr->e0 = energy0;
    tr->a0 = area0;
    tr->max_energy = isnan(energy0) ? NAN : 0.0;
    tr->max_area = isnan(area0) ? NAN : 0.0;
    tr->max_norm = isnan(norm0) ? NAN : fabs(norm0);
    tr->updates = 0;
    tr->drift = drift;
    if (drift) {
        memset(drift, 0, sizeof *drift);
        drift->next_t = t_first;
        drift->factor = pow(10.0, 1.0 / (per_decade > 0 ? per_decade : 10));
    }
}

static void drift_sample(bench_drift *d, double t)
{
    if (d->n < BENCH_DRIFT_MAX) {
        d->t[d->n] = t;
        d->energy[d->n] = d->win_e;
        d->area[d->n] = d->win_a;
        d->norm[d->n] = d->win_n;
        d->n++;
    }
    d->win_e = d->win_a = d->win_n = 0.0;
    while (d->next_t <= t)
        d->next_t *= d->factor;
}

void bench_track_update(bench_track *tr, double t, double energy, double area, double norm)
{
    double e = isnan(tr->e0) ? NAN : bench_relative_error(energy, tr->e0);
    double a = isnan(tr->a0) ? NAN : (isfinite(area) ? fabs(area - tr->a0) : NAN);
    double n = isnan(tr->max_norm) ? NAN : (isfinite(norm) ? fabs(norm) : NAN);
    if (!isnan(tr->e0))
        tr->max_energy = worst(tr->max_energy, e);
    if (!isnan(tr->a0))
        tr->max_area = worst(tr->max_area, a);
    if (!isnan(tr->max_norm))
        tr->max_norm = worst(tr->max_norm, n);
    tr->updates++;
    bench_drift *d = tr->drift;
    if (!d)
        return;
    d->win_e = worst(d->win_e, isnan(tr->e0) ? 0.0 : e);
    d->win_a = worst(d->win_a, isnan(tr->a0) ? 0.0 : a);
    d->win_n = worst(d->win_n, isnan(tr->max_norm) ? 0.0 : n);
    if (t >= d->next_t)
        drift_sample(d, t);
}

void bench_track_finish(bench_track *tr, double t)
{
    bench_drift *d = tr->drift;
    if (d && (d->n == 0 || d->t[d->n - 1] < t))
        drift_sample(d, t);
}

double bench_slope(int n, const double *h, const double *err, double lo, double hi, int tail,
                   int *used)
{
    int idx[64], m = 0;
    for (int i = 0; i < n && m < 64; i++)
        if (err[i] > lo && err[i] < hi && h[i] > 0.0 && isfinite(h[i]))
            idx[m++] = i;
    /* insertion sort by h, smallest first, then keep the tail */
    for (int i = 1; i < m; i++) {
        int v = idx[i], j = i - 1;
        for (; j >= 0 && h[idx[j]] > h[v]; j--)
            idx[j + 1] = idx[j];
        idx[j + 1] = v;
    }
    if (tail > 0 && m > tail)
        m = tail;
    if (used)
        *used = m;
    if (m < 3)
        return NAN;
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    for (int i = 0; i < m; i++) {
        double x = log(h[idx[i]]), y = log(err[idx[i]]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    double den = m * sxx - sx * sx;
    if (!(den > 0.0))
        return NAN;
    return (m * sxy - sx * sy) / den;
}

/* The slope a method of this order must reach: p - 0.3, and p - 0.7 from order 10 on, whose
 * errors fall 2^p per halving and reach round-off while the slope is still pre-asymptotic
 * (gauss10 9.65, gauss12 11.5 on the pendulum; test_gauss_fixed_point pins their orders). */
double bench_order_slack(int order)
{
    return order >= 10 ? 0.7 : 0.3;
}

int bench_order_ok(int n, const double *h, const double *err, double lo, double hi, int tail,
                   int order, double *slope, int *used)
{
    int m = 0;
    double s = bench_slope(n, h, err, lo, hi, tail, &m);
    if (slope)
        *slope = s;
    if (used)
        *used = m;
    if (m < 3 || isnan(s))
        return -1;
    return s >= order - bench_order_slack(order) ? 1 : 0;
}

int bench_cheapest(int n, const double *cost, const double *err, double level)
{
    int best = -1;
    for (int i = 0; i < n; i++) {
        if (!isfinite(cost[i]) || !isfinite(err[i]) || !(err[i] <= level))
            continue;
        if (best < 0 || cost[i] < cost[best])
            best = i;
    }
    return best;
}
