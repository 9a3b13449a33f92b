/* Commutator-free Lie group methods: E. Celledoni, A. Marthinsen, B. Owren, Commutator-free Lie
 * group methods, Future Generation Computer Systems 19 (2003) 341-352 (cf3 and cf4 below are
 * the third- and fourth-order schemes given there); order theory: B. Owren, Order conditions
 * for commutator-free Lie group methods, J. Phys. A 39 (2006) 5585-5599.
 *
 * Each stage point, and the new point, is the start point (or an earlier stage point) moved by
 * a short product of flows exp_action(h sum_j alpha_j F_j), F_j = eta at stage j: no
 * commutators and no dexp^{-1}, only the group action, so the configuration stays on its
 * orbit (|lambda| = 1) at any step size. The momenta y live in an abelian factor R^k, where
 * the flows compose by adding their arguments: y advances by the abelian reduction of the
 * scheme (ch_cf_abelian_tableau), which for cf3 and cf4 is Heun's third-order method and the
 * classical RK4. */
#include <string.h>

#include "lie_group.h"

/* cf3, CMO 2003: Y2 = exp(h/3 F1) p, Y3 = exp(2h/3 F2) p,
 * y1 = exp(h (-F1/12 + 3 F3/4)) Y2 (reusing Y2: three exponentials). */
static const double cf3_c[] = {0.0, 1.0 / 3.0, 2.0 / 3.0};
static const double cf3_a2[] = {1.0 / 3.0, 0.0, 0.0};
static const double cf3_a3[] = {0.0, 2.0 / 3.0, 0.0};
static const double cf3_out[] = {-1.0 / 12.0, 0.0, 3.0 / 4.0};
static const ch_cf_point cf3_points[] = {
    {-1, 0, NULL}, {-1, 1, cf3_a2}, {-1, 1, cf3_a3}, {1, 1, cf3_out}};
const ch_cf_scheme ch_cf_scheme_cf3 = {"cf3", 3, 3, 3, cf3_c, cf3_points};

/* cf4, CMO 2003: Y2 = exp(h/2 F1) p, Y3 = exp(h/2 F2) p, Y4 = exp(h (F3 - F1/2)) Y2,
 * y1 = exp(h/12 (-F1 + 2 F2 + 2 F3 + 3 F4)) exp(h/12 (3 F1 + 2 F2 + 2 F3 - F4)) p: the right
 * factor acts first. Five exponentials. */
static const double cf4_c[] = {0.0, 0.5, 0.5, 1.0};
static const double cf4_a2[] = {0.5, 0.0, 0.0, 0.0};
static const double cf4_a3[] = {0.0, 0.5, 0.0, 0.0};
static const double cf4_a4[] = {-0.5, 0.0, 1.0, 0.0};
static const double cf4_out[] = {3.0 / 12.0,  2.0 / 12.0, 2.0 / 12.0, -1.0 / 12.0,
                                 -1.0 / 12.0, 2.0 / 12.0, 2.0 / 12.0, 3.0 / 12.0};
static const ch_cf_point cf4_points[] = {
    {-1, 0, NULL}, {-1, 1, cf4_a2}, {-1, 1, cf4_a3}, {1, 1, cf4_a4}, {-1, 2, cf4_out}};
const ch_cf_scheme ch_cf_scheme_cf4 = {"cf4", 4, 4, 5, cf4_c, cf4_points};

/* Row i of the abelian reduction: the alphas of point i and of its chain of bases, summed. */
static void abelian_row(const ch_cf_scheme *cf, int i, double *row)
{
    const int s = cf->stages;
    for (int j = 0; j < s; j++)
        row[j] = 0.0;
    for (int p = i; p >= 0; p = cf->point[p].base)
        for (int l = 0; l < cf->point[p].n_exp; l++)
            for (int j = 0; j < s; j++)
                row[j] += cf->point[p].alpha[l * s + j];
}

void ch_cf_abelian_tableau(const ch_cf_scheme *cf, double *a, double *b)
{
    for (int i = 0; i < cf->stages; i++)
        abelian_row(cf, i, a + i * cf->stages);
    abelian_row(cf, cf->stages, b);
}

typedef struct cf_state {
    double *F;     /* stages x k: eta at the stages */
    double *L;     /* stages x k: dy at the stages */
    double *X;     /* stages x n: the stage points (kept for reuse as bases) */
    double *ys;    /* k: stage momenta */
    double *xi;    /* k: the argument of one exponential */
    double *dx;    /* n: unused dx of the core right-hand side */
    double *abar;  /* stages x stages: abelian reduction, for y */
    double *bbar;  /* stages */
} cf_state;

static void cf_destroy(ch_stepper *st)
{
    cf_state *w = st->impl;
    if (!w)
        return;
    ch_free(w->F);
    ch_free(w->L);
    ch_free(w->X);
    ch_free(w->ys);
    ch_free(w->xi);
    ch_free(w->dx);
    ch_free(w->abar);
    ch_free(w->bbar);
    ch_free(w);
    st->impl = NULL;
}

static ch_status cf_create(ch_stepper *st)
{
    const ch_cf_scheme *cf = st->method->data;
    ch_status r = ch_lie_check_system(st);
    if (r)
        return r;
    const size_t n = (size_t)st->sys->n, k = (size_t)st->sys->k, s = (size_t)cf->stages;
    cf_state *w = ch_calloc(1, sizeof *w);
    if (!w)
        return CH_ENOMEM;
    st->impl = w;
    w->F = ch_calloc(s * k, sizeof(double));
    w->L = ch_calloc(s * k, sizeof(double));
    w->X = ch_calloc(s * n, sizeof(double));
    w->ys = ch_calloc(k, sizeof(double));
    w->xi = ch_calloc(k, sizeof(double));
    w->dx = ch_calloc(n, sizeof(double));
    w->abar = ch_calloc(s * s, sizeof(double));
    w->bbar = ch_calloc(s, sizeof(double));
    if (!w->F || !w->L || !w->X || !w->ys || !w->xi || !w->dx || !w->abar || !w->bbar)
        return CH_ENOMEM;
    ch_cf_abelian_tableau(cf, w->abar, w->bbar);
    return CH_OK;
}

/* Moves point p of the scheme: from its base (x or an earlier stage point) through its flows
 * into out. */
static ch_status cf_move(ch_stepper *st, const ch_cf_point *pt, double h, const double *x,
                         double *out)
{
    const ch_cf_scheme *cf = st->method->data;
    cf_state *w = st->impl;
    const int n = st->sys->n, k = st->sys->k, s = cf->stages;
    const double *from = pt->base < 0 ? x : w->X + pt->base * n;
    if (pt->n_exp == 0) {
        memcpy(out, from, sizeof(double) * n);
        return CH_OK;
    }
    for (int l = 0; l < pt->n_exp; l++) {
        const double *al = pt->alpha + l * s;
        for (int m = 0; m < k; m++)
            w->xi[m] = 0.0;
        for (int j = 0; j < s; j++) {
            if (al[j] == 0.0)
                continue;
            for (int m = 0; m < k; m++)
                w->xi[m] += h * al[j] * w->F[j * k + m];
        }
        /* exp_action may alias its input and output, so the chain runs in place in out */
        ch_status r = ch_stepper_exp_action(st, w->xi, l == 0 ? from : out, out);
        if (r)
            return r;
    }
    return CH_OK;
}

static ch_status cf_step(ch_stepper *st, double t, double h, const double *x, const double *y,
                         double *xn, double *yn)
{
    const ch_cf_scheme *cf = st->method->data;
    cf_state *w = st->impl;
    const int n = st->sys->n, k = st->sys->k, s = cf->stages;
    for (int i = 0; i < s; i++) {
        double *Xi = w->X + i * n;
        ch_status r = cf_move(st, &cf->point[i], h, x, Xi);
        if (r)
            return r;
        ch_lie_advance_y(i, k, h, w->abar + i * s, w->L, y, w->ys);
        r = ch_lie_stage(st, t + cf->c[i] * h, Xi, w->ys, w->dx, w->F + i * k, w->L + i * k);
        if (r)
            return r;
    }
    ch_status r = cf_move(st, &cf->point[s], h, x, xn);
    if (r)
        return r;
    ch_lie_advance_y(s, k, h, w->bbar, w->L, y, yn);
    return CH_OK;
}

#define CF_FLAGS (CH_METHOD_EXPLICIT | CH_METHOD_GROUP)
/* The order conditions (Celledoni, Marthinsen & Owren 2003) hold for a Lie-algebra action
 * whose exponentials are the operators' flows: both are checked when a stepper is created. */
#define CF_NEEDS                                                                               \
    (CH_NEED_EXP_ACTION | CH_NEED_CONSTANT_STRUCTURE | CH_NEED_LIE_ALGEBRA | CH_NEED_EXP_FLOW)

const ch_method ch_method_cf3 = {
    "cf3", "commutator-free Lie group method, 3 stages, 3 exponentials",
    "Celledoni, Marthinsen, Owren, Future Gener. Comput. Syst. 19 (2003) 341-352", 3, 3,
    CF_FLAGS, CF_NEEDS, &ch_cf_scheme_cf3, cf_create, cf_step, NULL, cf_destroy};

const ch_method ch_method_cf4 = {
    "cf4", "commutator-free Lie group method, 4 stages, 5 exponentials",
    "Celledoni, Marthinsen, Owren, Future Gener. Comput. Syst. 19 (2003) 341-352", 4, 4,
    CF_FLAGS, CF_NEEDS, &ch_cf_scheme_cf4, cf_create, cf_step, NULL, cf_destroy};
