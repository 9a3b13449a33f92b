/* The generic Chetayev system: validation, the right-hand side of the canonical equations
 * (Rumyantsev 1998, eq. 2.6, forces as in 3.17), the generalized Poisson bracket (after 1.7)
 * and the numerical self-check of a user-defined system. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chetayev/algebra.h"
#include "chetayev/hamel.h"
#include "hamel_form.h"
#include "internal.h"

ch_status ch_system_validate(const ch_system *sys, ch_error *err)
{
    if (!sys)
        return ch_error_set(err, CH_ENULL, "system is NULL");
    if (sys->n < 1 || sys->n > CH_MAX_N)
        return ch_error_set(err, CH_EDIM, "system n = %d out of range 1..%d", sys->n, CH_MAX_N);
    if (sys->k < 1 || sys->k > CH_MAX_K)
        return ch_error_set(err, CH_EDIM, "system k = %d out of range 1..%d", sys->k, CH_MAX_K);
    if (!sys->operators && !sys->hamel)
        return ch_error_set(err, CH_ENULL, "system has no operators callback");
    if (!sys->hamiltonian)
        return ch_error_set(err, CH_ENULL, "system has no hamiltonian callback");
    if (!sys->structure_constants && !sys->structure && !sys->hamel)
        return ch_error_set(err, CH_ENULL,
                            "system has neither structure_constants nor a structure callback");
    if (sys->structure_constants && sys->structure)
        return ch_error_set(err, CH_EINVAL,
                            "system has both structure_constants and a structure callback");
    if (sys->structure_constants) {
        int kk = sys->k * sys->k * sys->k;
        if (!ch_all_finite(kk, sys->structure_constants))
            return ch_error_set(err, CH_ENONFINITE, "structure_constants not finite");
        if (sys->structure_constants_0 &&
            !ch_all_finite(sys->k * sys->k, sys->structure_constants_0))
            return ch_error_set(err, CH_ENONFINITE, "structure_constants_0 not finite");
    }
    if (sys->mechanical && (!sys->mechanical->inertia || !sys->mechanical->inverse_inertia ||
                            !sys->mechanical->potential))
        return ch_error_set(err, CH_ENULL, "mechanical split is missing a field");
    if (sys->n_pieces < 0 || (sys->n_pieces > 0 && !sys->pieces))
        return ch_error_set(err, CH_EDIM, "n_pieces = %d without pieces", sys->n_pieces);
    for (int p = 0; p < sys->n_pieces; p++)
        if (!sys->pieces[p].flow && !sys->pieces[p].system_flow)
            return ch_error_set(err, CH_ENULL, "piece %d has no flow", p);
    if (sys->n_constraints < 0 || (sys->n_constraints > 0 && !sys->constraints))
        return ch_error_set(err, CH_EDIM, "n_constraints = %d without a constraints callback",
                            sys->n_constraints);
    if (sys->n_constraints > CH_MAX_N)
        return ch_error_set(err, CH_EDIM, "n_constraints = %d > %d", sys->n_constraints,
                            CH_MAX_N);
    if (sys->n_invariants < 0 || (sys->n_invariants > 0 && !sys->invariants))
        return ch_error_set(err, CH_EDIM, "n_invariants = %d without an invariants callback",
                            sys->n_invariants);
    const ch_first_integrals *fi = sys->first_integrals;
    if (fi && (fi->n_momenta < 0 || fi->n_momenta > sys->k || (fi->n_momenta && !fi->momenta)))
        return ch_error_set(err, CH_EDIM,
                            "first_integrals: n_momenta = %d (0 .. k = %d, with a momenta "
                            "callback)",
                            fi->n_momenta, sys->k);
    return ch_hamel_validate(sys, err);
}

ch_status ch_sparse_structure_build(ch_sparse_structure *sp, int k, const double *c)
{
    memset(sp, 0, sizeof *sp);
    int count = 0;
    for (int i = 0; i < k * k * k; i++)
        count += c[i] != 0.0;
    sp->r = ch_calloc((size_t)count + 1, sizeof(int));
    sp->s = ch_calloc((size_t)count + 1, sizeof(int));
    sp->m = ch_calloc((size_t)count + 1, sizeof(int));
    sp->value = ch_calloc((size_t)count + 1, sizeof(double));
    if (!sp->r || !sp->s || !sp->m || !sp->value) {
        ch_sparse_structure_free(sp);
        return CH_ENOMEM;
    }
    int j = 0;
    for (int r = 0; r < k; r++)
        for (int s = 0; s < k; s++)
            for (int m = 0; m < k; m++) {
                double v = c[(r * k + s) * k + m];
                if (v != 0.0) {
                    sp->r[j] = r;
                    sp->s[j] = s;
                    sp->m[j] = m;
                    sp->value[j] = v;
                    j++;
                }
            }
    sp->count = count;
    sp->so3 = ch_structure_is_so3(k, c);
    return CH_OK;
}

void ch_sparse_structure_free(ch_sparse_structure *sp)
{
    ch_free(sp->r);
    ch_free(sp->s);
    ch_free(sp->m);
    ch_free(sp->value);
    memset(sp, 0, sizeof *sp);
}

/* The body of ch_rhs_eval for dimensions (n, k): inlined twice below, once with the flagship's
 * (4, 3) as constants so that the compiler can unroll its short loops, once for any (n, k).
 * The system's fields are read into locals once: stores through dx and dy could alias them. */
static inline ch_status rhs_body(const ch_system *sys, const ch_sparse_structure *sparse,
                                 const int n, const int k, double t, const double *x,
                                 const double *y, double *dx, double *dy, double *F, double *F0,
                                 double *eta, double *XH, double *Q, double *c, double *c0,
                                 unsigned long *hamiltonian_evals)
{
    void *const ctx = sys->ctx;
    const int time_operator = sys->time_operator != 0;
    double H;
    if (hamiltonian_evals)
        ++*hamiltonian_evals;
    if (sys->hamiltonian(ctx, t, x, y, &H, eta, XH))
        return CH_ECALLBACK;
    if (sys->operator_action && !time_operator) {
        if (sys->operator_action(ctx, t, x, eta, dx))
            return CH_ECALLBACK;
    } else {
        if (sys->operators(ctx, t, x, F, time_operator ? F0 : NULL))
            return CH_ECALLBACK;
        for (int i = 0; i < n; i++) {
            double v = time_operator ? F0[i] : 0.0;
            const double *Fi = F + i * k;
            for (int s = 0; s < k; s++)
                v += Fi[s] * eta[s];
            dx[i] = v;
        }
    }
    for (int s = 0; s < k; s++)
        dy[s] = -XH[s];

    if (sys->structure) {
        double *c0p = time_operator ? c0 : NULL;
        if (sys->structure(ctx, t, x, eta, c, c0p))
            return CH_ECALLBACK;
        for (int r = 0; r < k; r++) {
            if (eta[r] == 0.0)
                continue;
            for (int s = 0; s < k; s++) {
                const double *crs = c + (r * k + s) * k;
                double v = 0.0;
                for (int m = 0; m < k; m++)
                    v += crs[m] * y[m];
                dy[s] += eta[r] * v;
            }
        }
        if (c0p)
            for (int s = 0; s < k; s++)
                for (int m = 0; m < k; m++)
                    dy[s] += c0p[s * k + m] * y[m];
    } else {
        if (sparse && sparse->so3 && k == 3) {
            /* dy_s += eps_rsm eta_r y_m = (y x eta)_s, summed in the order of the general
             * loop below (r ascending) so that both give the same bits */
            dy[0] = (dy[0] - eta[1] * y[2]) + eta[2] * y[1];
            dy[1] = (dy[1] + eta[0] * y[2]) - eta[2] * y[0];
            dy[2] = (dy[2] - eta[0] * y[1]) + eta[1] * y[0];
        } else if (sparse) {
            const int count = sparse->count;
            const int *rr = sparse->r, *ss = sparse->s, *mm = sparse->m;
            const double *value = sparse->value;
            for (int j = 0; j < count; j++)
                dy[ss[j]] += value[j] * eta[rr[j]] * y[mm[j]];
        } else {
            const double *cc = sys->structure_constants;
            for (int r = 0; r < k; r++)
                for (int s = 0; s < k; s++)
                    for (int m = 0; m < k; m++) {
                        double v = cc[(r * k + s) * k + m];
                        if (v != 0.0)
                            dy[s] += v * eta[r] * y[m];
                    }
        }
        const double *cc0 = sys->structure_constants_0;
        if (cc0)
            for (int s = 0; s < k; s++)
                for (int m = 0; m < k; m++)
                    dy[s] += cc0[s * k + m] * y[m];
    }

    if (sys->forces) {
        if (sys->forces(ctx, t, x, y, Q))
            return CH_ECALLBACK;
        for (int s = 0; s < k; s++)
            dy[s] += Q[s];
    }
    return CH_OK;
}

ch_status ch_rhs_eval(const ch_system *sys, const ch_sparse_structure *sparse, double t,
                      const double *x, const double *y, double *dx, double *dy, double *F,
                      double *F0, double *eta, double *XH, double *Q, double *c, double *c0,
                      unsigned long *hamiltonian_evals)
{
    if (sys->hamel) {
        if (hamiltonian_evals)
            ++*hamiltonian_evals;
        return ch_hamel_rhs(sys, t, x, y, dx, dy);
    }
    if (sys->n == 4 && sys->k == 3)
        return rhs_body(sys, sparse, 4, 3, t, x, y, dx, dy, F, F0, eta, XH, Q, c, c0,
                        hamiltonian_evals);
    return rhs_body(sys, sparse, sys->n, sys->k, t, x, y, dx, dy, F, F0, eta, XH, Q, c, c0,
                    hamiltonian_evals);
}

/* Scratch for one evaluation without a stepper: on the stack for ch_system_rhs (which
 * allocates nothing), on the heap for the bracket and the check, which keep several copies. */
typedef struct eval_scratch {
    double F[CH_MAX_N * CH_MAX_K], F0[CH_MAX_N];
    double eta[CH_MAX_K], XH[CH_MAX_K], Q[CH_MAX_K];
    double c[CH_MAX_K * CH_MAX_K * CH_MAX_K], c0[CH_MAX_K * CH_MAX_K];
} eval_scratch;

/* Whether sys still describes the equations of o (NULL: any): what the generic path reads. */
static int same_equations(const ch_system *sys, const ch_system *o)
{
    return !o || (sys->ctx == o->ctx && sys->n == o->n && sys->k == o->k &&
                  sys->operators == o->operators && sys->time_operator == o->time_operator &&
                  sys->structure_constants == o->structure_constants &&
                  sys->structure_constants_0 == o->structure_constants_0 &&
                  sys->structure == o->structure && sys->hamiltonian == o->hamiltonian &&
                  sys->forces == o->forces && sys->operator_action == o->operator_action &&
                  sys->hamel == o->hamel);
}

int ch_system_fused(const ch_system *sys)
{
    /* the right-hand side must still be the one rhs stands for */
    return sys->rhs && same_equations(sys, sys->rhs_system);
}

const ch_first_integrals *ch_first_integrals_in_use(const ch_system *sys)
{
    const ch_first_integrals *fi = sys->first_integrals;
    return fi && same_equations(sys, fi->system) ? fi : NULL;
}

ch_status ch_system_rhs(const ch_system *sys, double t, const double *x, const double *y,
                        double *dx, double *dy)
{
    ch_status st = ch_system_validate(sys, NULL);
    if (st)
        return st;
    if (!x || !y || !dx || !dy)
        return CH_ENULL;
    if (ch_system_fused(sys))
        return sys->rhs(sys->ctx, t, x, y, dx, dy) ? CH_ECALLBACK : CH_OK;
    eval_scratch w;
    return ch_rhs_eval(sys, NULL, t, x, y, dx, dy, w.F, w.F0, w.eta, w.XH, w.Q, w.c, w.c0,
                       NULL);
}

/* Fills F (operators) and c (structure coefficients at eta = dH/dy) at a state. */
static ch_status operators_and_structure(const ch_system *sys, double t, const double *x,
                                         const double *y, eval_scratch *w, const double **c)
{
    double H;
    if (sys->hamiltonian(sys->ctx, t, x, y, &H, w->eta, w->XH))
        return CH_ECALLBACK;
    if (sys->operators(sys->ctx, t, x, w->F, sys->time_operator ? w->F0 : NULL))
        return CH_ECALLBACK;
    if (sys->structure) {
        if (sys->structure(sys->ctx, t, x, w->eta, w->c, sys->time_operator ? w->c0 : NULL))
            return CH_ECALLBACK;
        *c = w->c;
    } else {
        *c = sys->structure_constants;
    }
    return CH_OK;
}

/* The almost-Poisson bracket grad f . B grad g of a non-holonomic system (hamel_bracket.c):
 * the holonomic formula below with the free operators and the y_m of all N quasi-velocities. */
static ch_status almost_poisson_bracket(const ch_system *sys, double t, const double *x,
                                        const double *y, const double *fx, const double *fy,
                                        const double *gx, const double *gy, double *out)
{
    ch_status st = ch_bracket_form_supported(sys, NULL);
    if (st)
        return st;
    ch_bracket_form *f = ch_alloc(sizeof *f);
    if (!f)
        return CH_ENOMEM;
    st = ch_bracket_form_eval(sys, t, x, y, f);
    if (!st) {
        const int n = sys->n, k = sys->k;
        double b = 0.0;
        for (int s = 0; s < k; s++) {
            double Xf = 0.0, Xg = 0.0, Cg = 0.0;
            for (int i = 0; i < n; i++) {
                Xf += f->F[i * k + s] * fx[i];
                Xg += f->F[i * k + s] * gx[i];
            }
            for (int p = 0; p < k; p++)
                Cg += f->C[s * k + p] * gy[p];
            b += gy[s] * Xf - fy[s] * Xg + fy[s] * Cg;
        }
        *out = b;
    }
    ch_free(f);
    return st;
}

ch_status ch_poisson_bracket(const ch_system *sys, double t, const double *x, const double *y,
                             const double *fx, const double *fy, const double *gx,
                             const double *gy, double *out)
{
    ch_status st = ch_system_validate(sys, NULL);
    if (st)
        return st;
    if (!x || !y || !fx || !fy || !gx || !gy || !out)
        return CH_ENULL;
    if (sys->hamel)
        return almost_poisson_bracket(sys, t, x, y, fx, fy, gx, gy, out);
    eval_scratch *w = ch_alloc(sizeof *w);
    if (!w)
        return CH_ENOMEM;
    const double *c = NULL;
    st = operators_and_structure(sys, t, x, y, w, &c);
    if (!st) {
        const int n = sys->n, k = sys->k;
        double b = 0.0;
        /* sum_s (dphi/dy_s X_s f - df/dy_s X_s phi) with X_s f = F_is df/dx_i */
        for (int s = 0; s < k; s++) {
            double Xf = 0.0, Xg = 0.0;
            for (int i = 0; i < n; i++) {
                Xf += w->F[i * k + s] * fx[i];
                Xg += w->F[i * k + s] * gx[i];
            }
            b += gy[s] * Xf - fy[s] * Xg;
        }
        /* + sum c_sr^m df/dy_r dphi/dy_s y_m */
        for (int s = 0; s < k; s++)
            for (int r = 0; r < k; r++) {
                const double *csr = c + (s * k + r) * k;
                double v = 0.0;
                for (int m = 0; m < k; m++)
                    v += csr[m] * y[m];
                b += v * fy[r] * gy[s];
            }
        *out = b;
    }
    ch_free(w);
    return st;
}

ch_status ch_system_invariants(const ch_system *sys, double t, const double *x, const double *y,
                               double *values)
{
    if (!sys || !x || !y || !values)
        return CH_ENULL;
    if (sys->n_invariants <= 0)
        return CH_OK;
    return sys->invariants(sys->ctx, t, x, y, values) ? CH_ECALLBACK : CH_OK;
}

/* ---- self-check ---------------------------------------------------------------------- */

/* out_i = sum_s F_is v_s: the operators (an n x k matrix F) applied to v, as the checks
 * compare them with the exp action's flow and the operator action. */
static void apply_operators(int n, int k, const double *F, const double *v, double *out)
{
    for (int i = 0; i < n; i++) {
        double f = 0.0;
        for (int s = 0; s < k; s++)
            f += F[i * k + s] * v[s];
        out[i] = f;
    }
}

/* max(|a|, b) for a mismatch: a NaN stays (a NaN figure must fail the verdict, not vanish). */
static double max_abs(double a, double b) { return fabs(a) > b || isnan(a) ? fabs(a) : b; }

/* Central-difference step for first derivatives: balances truncation O(e^2) against
 * round-off O(eps/e) for quantities of unit size. */
#define CHECK_FD_STEP 1e-5

/* The scale grows with the finite sizes only: a NaN shows in its mismatch. */
static void grow(double *scale, int n, const double *v)
{
    for (int i = 0; i < n; i++)
        if (fabs(v[i]) > *scale)
            *scale = fabs(v[i]);
}

/* |rhs - generic| at one state into rep->rhs, the values' sizes into rep->scale. */
static ch_status fused_rhs_mismatch(const ch_system *sys, double t, const double *x,
                                    const double *y, eval_scratch *w, ch_check_report *rep)
{
    const int n = sys->n, k = sys->k;
    double dx[CH_MAX_N], dy[CH_MAX_K], gx[CH_MAX_N], gy[CH_MAX_K];
    if (sys->rhs(sys->ctx, t, x, y, dx, dy))
        return CH_ECALLBACK;
    ch_status st = ch_rhs_eval(sys, NULL, t, x, y, gx, gy, w->F, w->F0, w->eta, w->XH, w->Q,
                               w->c, w->c0, NULL);
    if (st)
        return st;
    grow(&rep->scale, n, gx);
    grow(&rep->scale, k, gy);
    for (int i = 0; i < n; i++)
        rep->rhs = max_abs(dx[i] - gx[i], rep->rhs);
    for (int s = 0; s < k; s++)
        rep->rhs = max_abs(dy[s] - gy[s], rep->rhs);
    return CH_OK;
}

static ch_status check_at(const ch_system *sys, double t, const double *x, const double *y,
                          unsigned kinds, int flow_steps, eval_scratch *w, ch_check_report *rep)
{
    const int n = sys->n, k = sys->k;
    double xp[CH_MAX_N], xm[CH_MAX_N], yp[CH_MAX_K], ym[CH_MAX_K];
    double Fp[CH_MAX_N * CH_MAX_K], Fm[CH_MAX_N * CH_MAX_K];
    double F[CH_MAX_N * CH_MAX_K], eta[CH_MAX_K], XH[CH_MAX_K], H, Hp, Hm;
    double etap[CH_MAX_K], XHp[CH_MAX_K];
    const double *c = NULL;
    const double e = CHECK_FD_STEP;
    ch_status st = operators_and_structure(sys, t, x, y, w, &c);
    if (st)
        return st;
    memcpy(F, w->F, sizeof(double) * n * k);
    if (sys->hamiltonian(sys->ctx, t, x, y, &H, eta, XH))
        return CH_ECALLBACK;
    grow(&rep->scale, 1, &H);
    grow(&rep->scale, n, x);
    grow(&rep->scale, n * k, F);
    grow(&rep->scale, k, eta);
    grow(&rep->scale, k, XH);

    /* [X_r, X_s] x_i = X_r(F_is) - X_s(F_ir), with X_r(F_is) the derivative along F_.r. */
    for (int r = 0; r < k && (kinds & CH_CHECK_COMMUTATORS); r++)
        for (int s = r + 1; s < k; s++) {
            double dr[CH_MAX_N * CH_MAX_K], ds[CH_MAX_N * CH_MAX_K];
            for (int pass = 0; pass < 2; pass++) {
                int a = pass ? s : r;
                double *d = pass ? ds : dr;
                for (int i = 0; i < n; i++) {
                    xp[i] = x[i] + e * F[i * k + a];
                    xm[i] = x[i] - e * F[i * k + a];
                }
                if (sys->operators(sys->ctx, t, xp, Fp, sys->time_operator ? w->F0 : NULL) ||
                    sys->operators(sys->ctx, t, xm, Fm, sys->time_operator ? w->F0 : NULL))
                    return CH_ECALLBACK;
                for (int j = 0; j < n * k; j++)
                    d[j] = (Fp[j] - Fm[j]) / (2 * e);
                grow(&rep->scale, n * k, d);
            }
            for (int i = 0; i < n; i++) {
                double lhs = dr[i * k + s] - ds[i * k + r];
                double rhs = 0.0;
                for (int m = 0; m < k; m++)
                    rhs += c[(r * k + s) * k + m] * F[i * k + m];
                rep->commutator = max_abs(lhs - rhs, rep->commutator);
            }
        }

    /* [X_0, X_s] x_i = X_0(F_is) - X_s(F_i0), X_0 = d/dt + F_j0 d/dx_j; c_0s^m from the
     * callback, the constant table, or zero. */
    if (sys->time_operator && (kinds & CH_CHECK_COMMUTATORS)) {
        double F0[CH_MAX_N], F0p[CH_MAX_N], F0m[CH_MAX_N], c0z[CH_MAX_K * CH_MAX_K] = {0};
        if (sys->operators(sys->ctx, t, x, Fp, F0))
            return CH_ECALLBACK;
        const double *c0 = sys->structure ? w->c0
                           : sys->structure_constants_0 ? sys->structure_constants_0
                                                        : c0z;
        for (int i = 0; i < n; i++) {
            xp[i] = x[i] + e * F0[i];
            xm[i] = x[i] - e * F0[i];
        }
        double F0dir[CH_MAX_N * CH_MAX_K];
        if (sys->operators(sys->ctx, t + e, xp, Fp, F0p) ||
            sys->operators(sys->ctx, t - e, xm, Fm, F0m))
            return CH_ECALLBACK;
        for (int j = 0; j < n * k; j++)
            F0dir[j] = (Fp[j] - Fm[j]) / (2 * e);
        for (int s = 0; s < k; s++) {
            for (int i = 0; i < n; i++) {
                xp[i] = x[i] + e * F[i * k + s];
                xm[i] = x[i] - e * F[i * k + s];
            }
            if (sys->operators(sys->ctx, t, xp, Fp, F0p) ||
                sys->operators(sys->ctx, t, xm, Fm, F0m))
                return CH_ECALLBACK;
            for (int i = 0; i < n; i++) {
                double lhs = F0dir[i * k + s] - (F0p[i] - F0m[i]) / (2 * e);
                double rhs = 0.0;
                for (int m = 0; m < k; m++)
                    rhs += c0[s * k + m] * F[i * k + m];
                rep->commutator_0 = max_abs(lhs - rhs, rep->commutator_0);
            }
        }
    }

    /* eta_s against dH/dy_s. */
    for (int s = 0; s < k && (kinds & CH_CHECK_DERIVATIVES); s++) {
        memcpy(yp, y, sizeof(double) * k);
        memcpy(ym, y, sizeof(double) * k);
        yp[s] += e;
        ym[s] -= e;
        if (sys->hamiltonian(sys->ctx, t, x, yp, &Hp, etap, XHp) ||
            sys->hamiltonian(sys->ctx, t, x, ym, &Hm, etap, XHp))
            return CH_ECALLBACK;
        rep->eta = max_abs(eta[s] - (Hp - Hm) / (2 * e), rep->eta);
    }
    /* X_s H against the derivative of H along F_.s. */
    for (int s = 0; s < k && (kinds & CH_CHECK_DERIVATIVES); s++) {
        for (int i = 0; i < n; i++) {
            xp[i] = x[i] + e * F[i * k + s];
            xm[i] = x[i] - e * F[i * k + s];
        }
        if (sys->hamiltonian(sys->ctx, t, xp, y, &Hp, etap, XHp) ||
            sys->hamiltonian(sys->ctx, t, xm, y, &Hm, etap, XHp))
            return CH_ECALLBACK;
        rep->XH = max_abs(XH[s] - (Hp - Hm) / (2 * e), rep->XH);
    }

    /* exp action against the flow of xi.X for unit time (classical RK4, flow_steps steps:
     * error ~ |xi|^5 / flow_steps^4, far below the tolerance). */
    if (sys->exp_action && (kinds & CH_CHECK_EXP)) {
        double xi[CH_MAX_K], xe[CH_MAX_N], xr[CH_MAX_N], kx[4][CH_MAX_N], xs[CH_MAX_N];
        for (int s = 0; s < k; s++)
            xi[s] = 0.3 + 0.2 * s - 0.15 * (s % 2);
        if (sys->exp_action(sys->ctx, xi, x, xe))
            return CH_ECALLBACK;
        memcpy(xr, x, sizeof(double) * n);
        const int steps = flow_steps;
        const double hh = 1.0 / steps;
        static const double a[4] = {0.0, 0.5, 0.5, 1.0};
        for (int it = 0; it < steps; it++) {
            for (int st4 = 0; st4 < 4; st4++) {
                for (int i = 0; i < n; i++)
                    xs[i] = xr[i] + (st4 ? a[st4] * hh * kx[st4 - 1][i] : 0.0);
                if (sys->operators(sys->ctx, t, xs, Fp, NULL))
                    return CH_ECALLBACK;
                apply_operators(n, k, Fp, xi, kx[st4]);
            }
            for (int i = 0; i < n; i++)
                xr[i] += hh / 6.0 * (kx[0][i] + 2 * kx[1][i] + 2 * kx[2][i] + kx[3][i]);
        }
        grow(&rep->scale, n, xe);
        for (int i = 0; i < n; i++)
            rep->exp_action = max_abs(xe[i] - xr[i], rep->exp_action);
    }

    /* a fused rhs against the generic path (the same function: they differ by rounding) */
    if ((kinds & CH_CHECK_RHS) && ch_system_fused(sys)) {
        st = fused_rhs_mismatch(sys, t, x, y, w, rep);
        if (st)
            return st;
    }

    /* operator action against F eta, for eta from H* and for each unit vector */
    if (sys->operator_action && (kinds & CH_CHECK_ACTION)) {
        double v[CH_MAX_K], dx[CH_MAX_N], Fv[CH_MAX_N];
        for (int trial = 0; trial <= k; trial++) {
            for (int s = 0; s < k; s++)
                v[s] = trial == 0 ? eta[s] : (s == trial - 1 ? 1.0 : 0.0);
            if (sys->operator_action(sys->ctx, t, x, v, dx))
                return CH_ECALLBACK;
            apply_operators(n, k, F, v, Fv);
            grow(&rep->scale, n, Fv);
            for (int i = 0; i < n; i++)
                rep->operator_action = max_abs(dx[i] - Fv[i], rep->operator_action);
        }
    }
    return CH_OK;
}

/* The verdict: every mismatch that was checked against report->tolerance; err names each
 * failed check with its figure. */
static ch_status check_verdict(const ch_system *sys, ch_check_report *rep, ch_error *err)
{
    static const char *const what[] = {
        "commutators [X_r, X_s] against c_rs^m X_m", "commutators [X_0, X_s] against c_0s^m X_m",
        "eta against dH*/dy", "X_s H* against differences of H*",
        "exp action against the operators' flow", "operator action against F eta",
        "fused rhs against the generic right-hand side",
        "declared first integrals' rate of change along the flow"};
    const double figure[] = {rep->commutator, rep->commutator_0, rep->eta,
                             rep->XH,         rep->exp_action,   rep->operator_action,
                             rep->rhs,        rep->first_integrals};
    rep->tolerance = CH_CHECK_TOLERANCE * rep->scale;
    char list[240] = "";
    size_t used = 0;
    int failed = 0;
    for (int i = 0; i < 8; i++) {
        /* negative: not checked; NaN fails */
        if (figure[i] < 0.0 || figure[i] <= rep->tolerance)
            continue;
        failed++;
        int w = snprintf(list + used, sizeof list - used, "%s%s %.3g", used ? "; " : "",
                         what[i], figure[i]);
        if (w < 0 || (size_t)w >= sizeof list - used)
            break;
        used += (size_t)w;
    }
    if (!failed)
        return CH_OK;
    return ch_error_set(err, CH_ECHECK, "%s fails its self-check (tolerance %.2g = %.0e x scale "
                        "%.3g): %s", sys->name ? sys->name : "the system", rep->tolerance,
                        CH_CHECK_TOLERANCE, rep->scale, list);
}

/* The check's sample states: trial 0 is (x, y), trials 1..3 deterministic perturbations. */
static void trial_state(const ch_system *sys, const double *x, const double *y, int trial,
                        double *xq, double *yq)
{
    for (int i = 0; i < sys->n; i++)
        xq[i] = x[i] * (1.0 + (trial ? 1e-3 * sin(7.0 * trial + i) : 0.0));
    for (int s = 0; s < sys->k; s++)
        yq[s] = y[s] + (trial ? 0.1 * cos(3.0 * trial + s) : 0.0);
}

/* A non-holonomic system's fused rhs against its generic path at the check's sample states
 * (ch_hamel_check has verified the rest and set report's scale); the verdict as
 * ch_system_check's. */
static ch_status hamel_fused_check(const ch_system *sys, double t, const double *x,
                                   const double *y, ch_check_report *report, ch_error *err)
{
    eval_scratch *w = ch_alloc(sizeof *w);
    if (!w)
        return ch_error_set(err, CH_ENOMEM, "out of memory");
    double xq[CH_MAX_N], yq[CH_MAX_K];
    ch_status st = CH_OK;
    report->rhs = 0.0;
    for (int trial = 0; trial < 4 && !st; trial++) {
        trial_state(sys, x, y, trial, xq, yq);
        st = fused_rhs_mismatch(sys, t, xq, yq, w, report);
    }
    ch_free(w);
    if (st)
        return ch_error_set(err, st, "a system callback failed during the check");
    report->tolerance = CH_CHECK_TOLERANCE * report->scale;
    if (report->rhs <= report->tolerance)
        return CH_OK;
    return ch_error_set(err, CH_ECHECK, "%s fails its self-check (tolerance %.2g = %.0e x scale "
                        "%.3g): fused rhs against the generic right-hand side %.3g",
                        sys->name ? sys->name : "the system", report->tolerance,
                        CH_CHECK_TOLERANCE, report->scale, report->rhs);
}

ch_status ch_system_check_kinds(const ch_system *sys, double t, const double *x,
                                const double *y, unsigned kinds, int trials, int flow_steps,
                                ch_check_report *report, ch_error *err)
{
    report->commutator = kinds & CH_CHECK_COMMUTATORS ? 0.0 : -1.0;
    report->commutator_0 = sys->time_operator && (kinds & CH_CHECK_COMMUTATORS) ? 0.0 : -1.0;
    report->eta = report->XH = kinds & CH_CHECK_DERIVATIVES ? 0.0 : -1.0;
    report->exp_action = sys->exp_action && (kinds & CH_CHECK_EXP) ? 0.0 : -1.0;
    report->operator_action = sys->operator_action && (kinds & CH_CHECK_ACTION) ? 0.0 : -1.0;
    report->rhs = ch_system_fused(sys) && (kinds & CH_CHECK_RHS) ? 0.0 : -1.0;
    report->scale = report->tolerance = 0.0;
    report->free_operators = report->constrained_momenta = -1.0;
    report->chetayev = report->quasi_inverse = -1.0;
    eval_scratch *w = ch_alloc(sizeof *w);
    if (!w)
        return ch_error_set(err, CH_ENOMEM, "out of memory");
    /* The given state and three deterministic perturbations of it. */
    double xq[CH_MAX_N], yq[CH_MAX_K];
    ch_status st = CH_OK;
    for (int trial = 0; trial < trials && trial < 4 && !st; trial++) {
        trial_state(sys, x, y, trial, xq, yq);
        st = check_at(sys, t, xq, yq, kinds, flow_steps, w, report);
    }
    ch_free(w);
    report->first_integrals = -1.0;
    for (int trial = 0; trial < trials && trial < 4 && !st && ch_first_integrals_in_use(sys);
         trial++) {
        trial_state(sys, x, y, trial, xq, yq);
        st = ch_first_integrals_mismatch(sys, t, xq, yq, &report->first_integrals,
                                         &report->scale);
    }
    if (st)
        return ch_error_set(err, st, "a system callback failed during the check");
    return check_verdict(sys, report, err);
}

ch_status ch_system_check(const ch_system *sys, double t, const double *x, const double *y,
                          ch_check_report *report, ch_error *err)
{
    ch_status st = ch_system_validate(sys, err);
    if (st)
        return st;
    if (!x || !y || !report)
        return ch_error_set(err, CH_ENULL, "x, y or report is NULL");
    if (!ch_all_finite(sys->n, x) || !ch_all_finite(sys->k, y) || !isfinite(t))
        return ch_error_set(err, CH_ENONFINITE, "check state is not finite");
    if (sys->hamel) {
        report->rhs = -1.0;
        report->first_integrals = -1.0; /* the projection methods refuse these systems */
        st = ch_hamel_check(sys, t, x, y, report, err);
        return st || !ch_system_fused(sys) ? st : hamel_fused_check(sys, t, x, y, report, err);
    }
    return ch_system_check_kinds(sys, t, x, y, CH_CHECK_ALL, 4, 2000, report, err);
}
