/* Adaptive step-size control for explicit Runge-Kutta methods with an embedded pair: the
 * error norm and controller of DOP853 (Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed.
 * (1993), sec. II.4 (starting step, standard controller) and II.10 (the 8(5,3) estimate
 * err = |h| E5^2 / sqrt(E5^2 + 0.01 E3^2) in the scaled RMS norm, which behaves like an
 * order-8 estimate and does not underestimate when E5 happens to be small)). The steps are
 * the method's own (explicit_rk.c, with its compensated update); a rejected step leaves
 * nothing behind. Not structure-preserving (include/chetayev/adaptive.h). */
#include <float.h>
#include <math.h>
#include <string.h>

#include "chetayev/adaptive.h"
#include "explicit_rk.h"
#include "registry.h"
#include "tableaux.h"

#define SAFE 0.9
#define FAC_MIN (1.0 / 3.0) /* smallest factor h_new / h */
#define FAC_MAX 6.0         /* largest */
#define DEFAULT_MAX_STEPS 100000L

/* The methods with an embedded pair: stages and order (the weights are in tableaux.c). */
typedef struct embedded_pair {
    const ch_method *method;
    int stages;
    int order;
} embedded_pair;

static const embedded_pair *pair_of(const ch_method *m)
{
    static const embedded_pair pairs[] = {{&ch_method_dop853, 12, 8}};
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++)
        if (pairs[i].method == m)
            return &pairs[i];
    return NULL;
}

/* sqrt(mean((v_i / sk_i)^2)) */
static double rms(int N, const double *v, const double *sk)
{
    double sum = 0.0;
    for (int i = 0; i < N; i++)
        sum += (v[i] / sk[i]) * (v[i] / sk[i]);
    return sqrt(sum / N);
}

static ch_status check_options(ch_stepper *st, const ch_adaptive_options *o)
{
    if (!o)
        return ch_stepper_fail(st, CH_ENULL, "ch_integrate_adaptive: options is NULL");
    if (!(isfinite(o->atol) && o->atol >= 0.0) || !(isfinite(o->rtol) && o->rtol >= 0.0) ||
        (o->atol == 0.0 && o->rtol == 0.0))
        return ch_stepper_fail(st, CH_EINVAL,
                               "atol = %g, rtol = %g: each must be finite and >= 0, not both 0",
                               o->atol, o->rtol);
    if (!(isfinite(o->h0) && o->h0 >= 0.0))
        return ch_stepper_fail(st, CH_ESTEP, "h0 = %g must be 0 (automatic) or positive", o->h0);
    if (!(isfinite(o->hmax) && o->hmax >= 0.0))
        return ch_stepper_fail(st, CH_ESTEP, "hmax = %g must be 0 (none) or positive", o->hmax);
    if (o->max_steps < 0)
        return ch_stepper_fail(st, CH_EINVAL, "max_steps = %ld must be >= 0", o->max_steps);
    return CH_OK;
}

/* Hairer-Norsett-Wanner I, sec. II.4: h from |z|, |f(z)| and a difference quotient of f. */
static ch_status starting_step(ch_stepper *st, double t, const double *z, const double *f0,
                               const double *sk, double hmax, double dir, int order,
                               double *h_out, double *work, double *f1)
{
    const int n = st->sys->n, N = n + st->sys->k;
    const double d0 = rms(N, z, sk), d1 = rms(N, f0, sk);
    double h0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
    h0 = fmin(h0, hmax);
    for (int i = 0; i < N; i++)
        work[i] = z[i] + dir * h0 * f0[i];
    ch_status r = ch_stepper_rhs(st, t + dir * h0, work, work + n, f1, f1 + n);
    if (r)
        return r;
    for (int i = 0; i < N; i++)
        work[i] = f1[i] - f0[i];
    const double d2 = rms(N, work, sk) / h0, m = fmax(d1, d2);
    const double h1 = m <= 1e-15 ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / m, 1.0 / (order + 1));
    *h_out = fmin(fmin(100.0 * h0, h1), hmax);
    return CH_OK;
}

ch_status ch_integrate_adaptive(ch_stepper *st, double *t, double t1, double *x, double *y,
                                const ch_adaptive_options *options, ch_adaptive_stats *stats)
{
    if (!st)
        return CH_ENULL;
    if (!t || !x || !y)
        return ch_stepper_fail(st, CH_ENULL, "ch_integrate_adaptive: NULL t, x or y");
    st->message[0] = '\0';
    ch_status r = check_options(st, options);
    if (r)
        return r;
    const embedded_pair *pair = pair_of(st->method);
    if (!pair)
        return ch_stepper_fail(st, CH_EUNSUPPORTED,
                               "%s has no embedded error estimate; adaptive steps need one "
                               "(dop853)",
                               st->method->name);
    if (!isfinite(*t) || !isfinite(t1))
        return ch_stepper_fail(st, CH_ENONFINITE, "start or end time is not finite");
    const int n = st->sys->n, k = st->sys->k, N = n + k;
    const size_t nb = sizeof(double) * (size_t)n, kb = sizeof(double) * (size_t)k;
    const int continued = st->have_last && !memcmp(x, st->x_new, nb) && !memcmp(y, st->y_new, kb);
    ch_error e;
    r = continued ? CH_OK : ch_state_validate(st->sys, x, y, 1e-12, &e);
    if (r)
        return ch_stepper_fail(st, r, "initial state rejected: %s", e.message);
    if (stats)
        *stats = (ch_adaptive_stats){0, 0, 0.0};
    if (t1 == *t)
        return CH_OK;

    double z[CH_MAX_N + CH_MAX_K], zn[CH_MAX_N + CH_MAX_K], sk[CH_MAX_N + CH_MAX_K];
    double err5[CH_MAX_N + CH_MAX_K], err3[CH_MAX_N + CH_MAX_K];
    double f0[CH_MAX_N + CH_MAX_K], f1[CH_MAX_N + CH_MAX_K];
    double e5[16], e3[16];
    const ch_butcher *tab = st->method->data;
    for (int i = 0; i < pair->stages; i++) {
        e5[i] = ch_dop853_err5[i];
        e3[i] = tab->b[i] - ch_dop853_bhh[i];
    }
    memcpy(z, x, nb);
    memcpy(z + n, y, kb);
    const double dir = t1 > *t ? 1.0 : -1.0, span = fabs(t1 - *t);
    const double hmax = options->hmax > 0.0 ? fmin(options->hmax, span) : span;
    const long budget = options->max_steps > 0 ? options->max_steps : DEFAULT_MAX_STEPS;
    double h = options->h0;
    for (int i = 0; i < N; i++)
        sk[i] = options->atol + options->rtol * fabs(z[i]);
    if (h == 0.0) {
        r = ch_stepper_rhs(st, *t, z, z + n, f0, f0 + n);
        if (!r)
            r = starting_step(st, *t, z, f0, sk, hmax, dir, pair->order, &h, zn, f1);
        if (r)
            return ch_stepper_fail(st, r, "adaptive start at t = %.17g: %s", *t, st->message);
    }
    h = fmin(h, hmax);
    long accepted = 0, rejected = 0;
    int last_rejected = 0;
    double tc = *t;
    while (dir * (t1 - tc) > 0.0) {
        if (accepted + rejected >= budget) {
            r = ch_stepper_fail(st, CH_ESTEP,
                                "step budget of %ld steps spent at t = %.17g (h = %g) before "
                                "t1 = %.17g",
                                budget, tc, h, t1);
            break;
        }
        /* land on t1: the last step takes what is left when it is within 1% of h */
        const int last = fabs(t1 - tc) <= 1.01 * h;
        const double hs = last ? t1 - tc : dir * h;
        if (fabs(hs) <= 16.0 * DBL_EPSILON * fabs(tc)) {
            r = ch_stepper_fail(st, CH_ESTEP,
                                "step size %g below 16 ulps of t = %.17g: the tolerance cannot "
                                "be met",
                                fabs(hs), tc);
            break;
        }
        st->message[0] = '\0';
        r = ch_erk_embedded_step(st, tc, hs, z, z + n, zn, zn + n, e5, e3, err5, err3);
        if (r) {
            ch_stepper_fail(st, r, "adaptive step at t = %.17g, h = %g: %s", tc, hs,
                            st->message);
            break;
        }
        double s5 = 0.0, s3 = 0.0;
        int finite = 1;
        for (int i = 0; i < N; i++) {
            const double sc = options->atol + options->rtol * fmax(fabs(z[i]), fabs(zn[i]));
            s5 += (err5[i] / sc) * (err5[i] / sc);
            s3 += (err3[i] / sc) * (err3[i] / sc);
            finite &= isfinite(zn[i]);
        }
        double deno = s5 + 0.01 * s3;
        if (!(deno > 0.0))
            deno = 1.0;
        double err = fabs(hs) * s5 / sqrt(N * deno);
        if (!finite || !isfinite(err))
            err = INFINITY; /* an overflowing trial: reject and shrink by the largest factor */
        const double grow = err > 0.0 ? SAFE * pow(err, -1.0 / pair->order) : FAC_MAX;
        if (err <= 1.0) {
            ch_erk_embedded_accept(st, zn, zn + n);
            memcpy(z, zn, sizeof(double) * (size_t)N);
            tc = last ? t1 : tc + hs;
            accepted++;
            st->counters.steps++;
            double fac = fmin(FAC_MAX, fmax(FAC_MIN, grow));
            if (last_rejected)
                fac = fmin(fac, 1.0);
            h = fmin(fabs(hs) * fac, hmax);
            last_rejected = 0;
        } else {
            rejected++;
            st->counters.failed_steps++;
            h = fabs(hs) * fmax(FAC_MIN, fmin(1.0, grow));
            last_rejected = 1;
        }
    }
    /* the last accepted state, whatever stopped the loop */
    memcpy(x, z, nb);
    memcpy(y, z + n, kb);
    memcpy(st->x_new, z, nb);
    memcpy(st->y_new, z + n, kb);
    st->have_last = accepted > 0 || continued;
    *t = tc;
    if (stats)
        *stats = (ch_adaptive_stats){accepted, rejected, h};
    return r;
}
