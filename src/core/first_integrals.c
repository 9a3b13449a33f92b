/* The check of a system's declared first integrals (ch_system.first_integrals): H* and the
 * momenta J_j = a_j(t, x) . y must not change along the right-hand side. */
#include <math.h>

#include "internal.h"

/* Central-difference step along the flow, as the rest of ch_system_check: truncation e^2
 * times third derivatives, round-off eps / e, both about 1e-10 of quantities of unit size. */
#define FI_STEP 1e-5

/* The declared quantities at (t, x, y): H* first when energy is declared, then the momenta. */
static ch_status integrals_at(const ch_system *sys, double t, const double *x, const double *y,
                              double *v, int *count)
{
    const ch_first_integrals *fi = ch_first_integrals_in_use(sys);
    const int k = sys->k;
    int c = 0;
    if (fi->energy) {
        double eta[CH_MAX_K], XH[CH_MAX_K];
        if (sys->hamiltonian(sys->ctx, t, x, y, &v[c], eta, XH))
            return CH_ECALLBACK;
        c++;
    }
    if (fi->n_momenta > 0) {
        double a[CH_MAX_K * CH_MAX_K];
        if (fi->momenta(sys->ctx, t, x, a))
            return CH_ECALLBACK;
        for (int j = 0; j < fi->n_momenta; j++, c++) {
            double J = 0.0;
            for (int s = 0; s < k; s++)
                J += a[j * k + s] * y[s];
            v[c] = J;
        }
    }
    *count = c;
    return CH_OK;
}

ch_status ch_first_integrals_mismatch(const ch_system *sys, double t, const double *x,
                                      const double *y, double *mismatch, double *scale)
{
    const int n = sys->n, k = sys->k;
    double dx[CH_MAX_N], dy[CH_MAX_K], xp[CH_MAX_N], xm[CH_MAX_N], yp[CH_MAX_K], ym[CH_MAX_K];
    double v0[CH_MAX_K + 1], vp[CH_MAX_K + 1], vm[CH_MAX_K + 1];
    ch_status st = ch_system_rhs(sys, t, x, y, dx, dy);
    if (st)
        return st;
    const double e = FI_STEP;
    for (int i = 0; i < n; i++) {
        xp[i] = x[i] + e * dx[i];
        xm[i] = x[i] - e * dx[i];
    }
    for (int s = 0; s < k; s++) {
        yp[s] = y[s] + e * dy[s];
        ym[s] = y[s] - e * dy[s];
    }
    int c0, cp, cm;
    if ((st = integrals_at(sys, t, x, y, v0, &c0)) ||
        (st = integrals_at(sys, t + e, xp, yp, vp, &cp)) ||
        (st = integrals_at(sys, t - e, xm, ym, vm, &cm)))
        return st;
    if (*mismatch < 0.0)
        *mismatch = 0.0;
    for (int j = 0; j < c0; j++) {
        /* the rate against the sizes it is a difference of */
        const double rate = (vp[j] - vm[j]) / (2 * e);
        if (fabs(v0[j]) > *scale)
            *scale = fabs(v0[j]);
        if (fabs(rate) > *mismatch || isnan(rate))
            *mismatch = fabs(rate);
    }
    return CH_OK;
}
