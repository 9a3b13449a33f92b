/* Self-check of a non-holonomic Chetayev system (include/chetayev/hamel.h) by central
 * differences: the commutators of the full basis against c_rs^m over all N operators (3.10 and
 * after), the free operators against the first k full ones, dH* /dy and X_s H*, the momenta
 * y_r = dL* /d eta_r on the constraint (3.15), the inverse pair (3.1)/(3.2) with (3.3), and
 * Chetayev's condition (3.21): the virtual displacements X_s, s < k, satisfy
 * df_j/dxdot_i X_s x_i = 0 for every constraint j >= k. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/hamel.h"
#include "internal.h"

#define NQ CH_HAMEL_MAX_N

/* Central-difference step: truncation O(e^2) against round-off O(eps/e) at unit scale. */
#define FD_STEP 1e-5

static double upd(double v, double acc) { return fabs(v) > acc ? fabs(v) : acc; }

/* The full structure c (N^3) and c0 (N^2, zero without a time operator) at (t, x, eta). */
static ch_status full_structure(const ch_system *sys, double t, const double *x,
                                const double *eta, double *c, double *c0)
{
    const ch_hamel *h = sys->hamel;
    const int N = h->n_quasi;
    memset(c0, 0, sizeof(double) * N * N);
    if (h->structure_constants) {
        memcpy(c, h->structure_constants, sizeof(double) * N * N * N);
        if (h->structure_constants_0)
            memcpy(c0, h->structure_constants_0, sizeof(double) * N * N);
        return CH_OK;
    }
    return h->structure(sys->ctx, t, x, eta, c, sys->time_operator ? c0 : NULL) ? CH_ECALLBACK
                                                                               : CH_OK;
}

/* dF/de along x + e d at fixed eta and time t + e dt (central difference), n x N. */
static ch_status operator_derivative(const ch_system *sys, double t, double dt, const double *x,
                                     const double *d, const double *eta, double *dF,
                                     double *dF0)
{
    const int n = sys->n, N = sys->hamel->n_quasi;
    const double e = FD_STEP;
    double xp[CH_MAX_N], xm[CH_MAX_N], Fp[CH_MAX_N * NQ], Fm[CH_MAX_N * NQ];
    double F0p[CH_MAX_N], F0m[CH_MAX_N];
    for (int i = 0; i < n; i++) {
        xp[i] = x[i] + e * d[i];
        xm[i] = x[i] - e * d[i];
    }
    const int to = sys->time_operator;
    if (sys->hamel->operators(sys->ctx, t + e * dt, xp, eta, Fp, to ? F0p : NULL) ||
        sys->hamel->operators(sys->ctx, t - e * dt, xm, eta, Fm, to ? F0m : NULL))
        return CH_ECALLBACK;
    for (int j = 0; j < n * N; j++)
        dF[j] = (Fp[j] - Fm[j]) / (2 * e);
    if (dF0)
        for (int i = 0; i < n; i++)
            dF0[i] = to ? (F0p[i] - F0m[i]) / (2 * e) : 0.0;
    return CH_OK;
}

/* [X_r, X_s] x_i = X_r(F_is) - X_s(F_ir) against c_rs^m F_im over all r, s, m < N, and with a
 * time operator [X_0, X_s] x_i = X_0(F_is) - X_s(F_i0) against c_0s^m F_im. */
static ch_status check_commutators(const ch_system *sys, double t, const double *x,
                                   const double *eta, const double *F, const double *F0,
                                   ch_check_report *rep)
{
    const int n = sys->n, N = sys->hamel->n_quasi;
    double c[NQ * NQ * NQ], c0[NQ * NQ], col[CH_MAX_N];
    double dFall[NQ][CH_MAX_N * NQ], dF0s[NQ][CH_MAX_N];
    ch_status st = full_structure(sys, t, x, eta, c, c0);
    for (int r = 0; r < N && !st; r++) {
        for (int i = 0; i < n; i++)
            col[i] = F[i * N + r];
        st = operator_derivative(sys, t, 0.0, x, col, eta, dFall[r], dF0s[r]);
    }
    if (st)
        return st;
    for (int r = 0; r < N; r++)
        for (int s = r + 1; s < N; s++)
            for (int i = 0; i < n; i++) {
                double v = dFall[r][i * N + s] - dFall[s][i * N + r];
                for (int m = 0; m < N; m++)
                    v -= c[(r * N + s) * N + m] * F[i * N + m];
                rep->commutator = upd(v, rep->commutator);
            }
    if (sys->time_operator) {
        double dF[CH_MAX_N * NQ];
        st = operator_derivative(sys, t, 1.0, x, F0, eta, dF, NULL);
        if (st)
            return st;
        for (int s = 0; s < N; s++)
            for (int i = 0; i < n; i++) {
                double v = dF[i * N + s] - dF0s[s][i];
                for (int m = 0; m < N; m++)
                    v -= c0[s * N + m] * F[i * N + m];
                rep->commutator_0 = upd(v, rep->commutator_0);
            }
    }
    return CH_OK;
}

/* eta_s against dH* /dy_s, and X_s H* against the derivative of H* along X_s x. */
static ch_status check_hamiltonian(const ch_system *sys, double t, const double *x,
                                   const double *y, const double *F, ch_check_report *rep)
{
    const int n = sys->n, k = sys->k, N = sys->hamel->n_quasi;
    const double e = FD_STEP;
    double H, Hp, Hm, eta[CH_MAX_K], XH[CH_MAX_K], et[CH_MAX_K], XHt[CH_MAX_K];
    double yp[CH_MAX_K], ym[CH_MAX_K], xp[CH_MAX_N], xm[CH_MAX_N];
    if (sys->hamiltonian(sys->ctx, t, x, y, &H, eta, XH))
        return CH_ECALLBACK;
    rep->scale = upd(H, rep->scale);
    for (int s = 0; s < k; s++) {
        memcpy(yp, y, sizeof(double) * k);
        memcpy(ym, y, sizeof(double) * k);
        yp[s] += e;
        ym[s] -= e;
        if (sys->hamiltonian(sys->ctx, t, x, yp, &Hp, et, XHt) ||
            sys->hamiltonian(sys->ctx, t, x, ym, &Hm, et, XHt))
            return CH_ECALLBACK;
        rep->eta = upd(eta[s] - (Hp - Hm) / (2 * e), rep->eta);
        for (int i = 0; i < n; i++) {
            xp[i] = x[i] + e * F[i * N + s];
            xm[i] = x[i] - e * F[i * N + s];
        }
        if (sys->hamiltonian(sys->ctx, t, xp, y, &Hp, et, XHt) ||
            sys->hamiltonian(sys->ctx, t, xm, y, &Hm, et, XHt))
            return CH_ECALLBACK;
        rep->XH = upd(XH[s] - (Hp - Hm) / (2 * e), rep->XH);
    }
    return CH_OK;
}

/* y_r = dL* /d eta_r at (eta_free, 0) for every r < N: the free momenta of H* and the
 * constrained momenta the reduced equations use. */
static ch_status check_momenta(const ch_system *sys, double t, const double *x, const double *y,
                               const double *eta, ch_check_report *rep)
{
    const int k = sys->k, N = sys->hamel->n_quasi;
    const double e = FD_STEP;
    double ym[NQ], ep[NQ], em[NQ], Lp, Lm;
    memcpy(ym, y, sizeof(double) * k);
    ch_status st = ch_hamel_constrained_momenta(sys, t, x, y, ym + k);
    if (st)
        return st;
    for (int r = 0; r < N; r++) {
        memcpy(ep, eta, sizeof(double) * N);
        memcpy(em, eta, sizeof(double) * N);
        ep[r] += e;
        em[r] -= e;
        if (sys->hamel->lagrangian(sys->ctx, t, x, ep, &Lp) ||
            sys->hamel->lagrangian(sys->ctx, t, x, em, &Lm))
            return CH_ECALLBACK;
        rep->constrained_momenta = upd(ym[r] - (Lp - Lm) / (2 * e), rep->constrained_momenta);
    }
    return CH_OK;
}

/* f(t, x, xdot(eta)) = eta for eta on the constraint, J = df/dxdot at that velocity with
 * J F = I (3.3), and Chetayev's condition (3.21): (J F)_js = 0 for j >= k, s < k, i.e. the
 * virtual displacements X_s annihilate the constraints' velocity gradients. */
static ch_status check_quasi_velocities(const ch_system *sys, double t, const double *x,
                                        const double *eta, const double *F, const double *dx,
                                        ch_check_report *rep)
{
    const ch_hamel *h = sys->hamel;
    const int n = sys->n, k = sys->k, N = h->n_quasi;
    const double e = FD_STEP;
    double f[CH_MAX_N], fp[CH_MAX_N], fm[CH_MAX_N], vp[CH_MAX_N], vm[CH_MAX_N];
    double J[CH_MAX_N * CH_MAX_N];
    if (n != N)
        return CH_OK; /* f is square (3.1) only when the defining coordinates are independent */
    if (h->quasi_velocities(sys->ctx, t, x, dx, f))
        return CH_ECALLBACK;
    for (int r = 0; r < N; r++)
        rep->quasi_inverse = upd(f[r] - eta[r], rep->quasi_inverse);
    for (int i = 0; i < n; i++) {
        memcpy(vp, dx, sizeof(double) * n);
        memcpy(vm, dx, sizeof(double) * n);
        vp[i] += e;
        vm[i] -= e;
        if (h->quasi_velocities(sys->ctx, t, x, vp, fp) ||
            h->quasi_velocities(sys->ctx, t, x, vm, fm))
            return CH_ECALLBACK;
        for (int r = 0; r < N; r++)
            J[r * n + i] = (fp[r] - fm[r]) / (2 * e);
    }
    for (int r = 0; r < N; r++)
        for (int s = 0; s < N; s++) {
            double v = r == s ? -1.0 : 0.0;
            for (int i = 0; i < n; i++)
                v += J[r * n + i] * F[i * N + s];
            rep->quasi_inverse = upd(v, rep->quasi_inverse);
            if (r >= k && s < k)
                rep->chetayev = upd(v, rep->chetayev);
        }
    return CH_OK;
}

static ch_status check_at(const ch_system *sys, double t, const double *x, const double *y,
                          ch_check_report *rep)
{
    const ch_hamel *h = sys->hamel;
    const int n = sys->n, k = sys->k, N = h->n_quasi;
    double H, eta[NQ], XH[CH_MAX_K], F[CH_MAX_N * NQ], Fk[CH_MAX_N * CH_MAX_K];
    double F0[CH_MAX_N], dx[CH_MAX_N], dy[CH_MAX_K];
    if (sys->hamiltonian(sys->ctx, t, x, y, &H, eta, XH))
        return CH_ECALLBACK;
    for (int j = k; j < N; j++)
        eta[j] = 0.0;
    if (h->operators(sys->ctx, t, x, eta, F, sys->time_operator ? F0 : NULL))
        return CH_ECALLBACK;
    /* the verdict's scale: the sizes of the compared quantities (H* in check_hamiltonian) */
    for (int s = 0; s < k; s++)
        rep->scale = upd(eta[s], upd(XH[s], upd(y[s], rep->scale)));
    for (int i = 0; i < n; i++) {
        rep->scale = upd(x[i], rep->scale);
        for (int r = 0; r < N; r++)
            rep->scale = upd(F[i * N + r], rep->scale);
    }
    if (sys->operators) {
        double F0k[CH_MAX_N];
        if (sys->operators(sys->ctx, t, x, Fk, sys->time_operator ? F0k : NULL))
            return CH_ECALLBACK;
        for (int i = 0; i < n; i++) {
            for (int s = 0; s < k; s++)
                rep->free_operators = upd(Fk[i * k + s] - F[i * N + s], rep->free_operators);
            if (sys->time_operator)
                rep->free_operators = upd(F0k[i] - F0[i], rep->free_operators);
        }
    }
    ch_status st = check_hamiltonian(sys, t, x, y, F, rep);
    if (!st && !h->voronets)
        st = check_commutators(sys, t, x, eta, F, F0, rep);
    if (!st && h->lagrangian)
        st = check_momenta(sys, t, x, y, eta, rep);
    if (!st && h->quasi_velocities) {
        /* the velocity the reduced equations move x with */
        st = ch_hamel_rhs(sys, t, x, y, dx, dy);
        if (!st)
            st = check_quasi_velocities(sys, t, x, eta, F, dx, rep);
    }
    return st;
}

/* As ch_system_check's verdict: each checked mismatch within CH_CHECK_TOLERANCE * scale; err
 * names every failed check with its figure. */
static ch_status verdict(const ch_system *sys, ch_check_report *rep, ch_error *err)
{
    static const char *const what[] = {
        "commutators over all N operators", "commutators [X_0, X_s] over all N",
        "eta against dH*/dy", "X_s H* against differences of H*",
        "free operators against the full ones", "momenta against dL*/deta on the constraint",
        "Chetayev's condition (3.21)", "quasi-velocities against the operators (3.3)"};
    const double figure[] = {rep->commutator, rep->commutator_0,     rep->eta,
                             rep->XH,         rep->free_operators,   rep->constrained_momenta,
                             rep->chetayev,   rep->quasi_inverse};
    rep->tolerance = CH_CHECK_TOLERANCE * rep->scale;
    char list[200] = "";
    size_t used = 0;
    for (size_t i = 0; i < sizeof figure / sizeof figure[0]; i++) {
        if (figure[i] < 0.0 || figure[i] <= rep->tolerance) /* negative: not checked */
            continue;
        int w = snprintf(list + used, sizeof list - used, "%s%s %.3g", used ? "; " : "",
                         what[i], figure[i]);
        if (w < 0 || (size_t)w >= sizeof list - used)
            break;
        used += (size_t)w;
    }
    if (!list[0])
        return CH_OK;
    return ch_error_set(err, CH_ECHECK, "%s fails its self-check (tolerance %.2g = %.0e x scale "
                        "%.3g): %s", sys->name ? sys->name : "the system", rep->tolerance,
                        CH_CHECK_TOLERANCE, rep->scale, list);
}

ch_status ch_hamel_check(const ch_system *sys, double t, const double *x, const double *y,
                         ch_check_report *rep, ch_error *err)
{
    const ch_hamel *h = sys->hamel;
    rep->commutator = h->voronets ? -1.0 : 0.0;
    rep->commutator_0 = sys->time_operator && !h->voronets ? 0.0 : -1.0;
    rep->eta = rep->XH = rep->scale = 0.0;
    rep->free_operators = sys->operators ? 0.0 : -1.0;
    rep->exp_action = rep->operator_action = -1.0;
    rep->constrained_momenta = h->lagrangian ? 0.0 : -1.0;
    rep->chetayev = rep->quasi_inverse =
        h->quasi_velocities && sys->n == h->n_quasi ? 0.0 : -1.0;
    /* The given state and three deterministic perturbations of it, as for a holonomic system. */
    double xq[CH_MAX_N], yq[CH_MAX_K];
    ch_status st = CH_OK;
    for (int trial = 0; trial < 4 && !st; trial++) {
        for (int i = 0; i < sys->n; i++)
            xq[i] = x[i] * (1.0 + (trial ? 1e-3 * sin(7.0 * trial + i) : 0.0));
        for (int s = 0; s < sys->k; s++)
            yq[s] = y[s] + (trial ? 0.1 * cos(3.0 * trial + s) : 0.0);
        st = check_at(sys, t, xq, yq, rep);
    }
    if (st)
        return ch_error_set(err, st, "%s: a callback of the non-holonomic system failed during "
                                     "the check (%s)",
                            sys->name ? sys->name : "system", ch_status_string(st));
    return verdict(sys, rep, err);
}
