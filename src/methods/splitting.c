/* Splitting methods over a sequence of Hamiltonian pieces with exact flows: Lie-Trotter and
 * Strang (Trotter 1959; Strang, SIAM J. Numer. Anal. 5 (1968) 506; McLachlan & Quispel, Acta
 * Numerica 11 (2002) 341), on the axis splitting of the kinetic energy T = sum y_s^2 / 2 I_s
 * (McLachlan, Phys. Rev. Lett. 71 (1993) 3043; Touma & Wisdom, Astron. J. 107 (1994) 1189;
 * Dullweber, Leimkuhler & McLachlan, J. Chem. Phys. 107 (1997) 5840; axis order: Fasso,
 * J. Comput. Phys. 189 (2003) 527) and on T + V with the exact free rigid body (Celledoni,
 * Fasso, Safstrom & Zanna, SIAM J. Sci. Comput. 30 (2008) 2084). Every flow is exact, so each
 * step is a Poisson map preserving the Casimirs and momentum maps; Strang is symmetric. */
#include <stdio.h>
#include <string.h>

#include "registry.h"
#include "splitting.h"

static ch_status plan_fail(char *msg, size_t len, ch_status st, const char *text,
                           const char *name)
{
    if (msg && len)
        snprintf(msg, len, text, name);
    return st;
}

/* Axes in the order the spec asks for, into plan->kinetic. */
static ch_status resolve_axes(const ch_splitting_spec *spec, const ch_system *sys,
                              ch_split_plan *plan, char *msg, size_t len)
{
    /* Default: the largest moment in the middle of the palindrome, the smallest outermost
     * (docs/methods-splitting.md: measured on the heavy top and the free body). */
    static const int default_rank[3] = {0, 1, 2};
    const int k = sys->k;
    int order[CH_MAX_K];
    ch_axis_naming naming = spec->naming;
    if (spec->n_axes == 0) {
        naming = CH_AXES_BY_INERTIA;
        for (int i = 0; i < k; i++)
            order[i] = k == 3 ? default_rank[i] : i;
    } else if (spec->n_axes != k) {
        if (msg && len)
            snprintf(msg, len, "the axis order names %d axes; the system has k = %d",
                     spec->n_axes, k);
        return CH_EINVAL;
    } else {
        memcpy(order, spec->axis_order, sizeof(int) * (size_t)k);
    }
    int seen[CH_MAX_K] = {0};
    for (int i = 0; i < k; i++) {
        if (order[i] < 0 || order[i] >= k || seen[order[i]]++) {
            if (msg && len)
                snprintf(msg, len, "the axis order is not a permutation of 0..%d (entry %d = %d)",
                         k - 1, i, order[i]);
            return CH_EINVAL;
        }
    }
    if (naming == CH_AXES_BY_INERTIA) {
        /* 1 / I_s from the mechanical split, or else from the axis pieces' moments (a system
         * whose H* has a term in y besides T, e.g. in a rotating frame, has no split) */
        double Iinv[CH_MAX_K];
        for (int s = 0; s < k; s++)
            Iinv[s] = sys->mechanical ? sys->mechanical->inverse_inertia[s * (k + 1)] : 0.0;
        for (int p = 0; !sys->mechanical && p < sys->n_pieces; p++) {
            const ch_piece *pc = &sys->pieces[p];
            if (pc->kind == CH_PIECE_KINETIC_AXIS && pc->axis >= 0 && pc->axis < k &&
                pc->moment > 0.0)
                Iinv[pc->axis] = 1.0 / pc->moment;
        }
        for (int s = 0; s < k; s++)
            if (!(Iinv[s] > 0.0))
                return plan_fail(msg, len, CH_EUNSUPPORTED,
                                 "an axis order by inertia needs the moments of inertia (a "
                                 "mechanical split, or axis pieces with their moments), which "
                                 "%s lacks",
                                 sys->name ? sys->name : "the system");
        /* sorted[r] = the axis of rank r (ascending moment, ties by index). */
        int sorted[CH_MAX_K];
        for (int s = 0; s < k; s++) {
            int j = s;
            while (j > 0 && Iinv[sorted[j - 1]] < Iinv[s]) {
                sorted[j] = sorted[j - 1];
                j--;
            }
            sorted[j] = s;
        }
        for (int i = 0; i < k; i++)
            order[i] = sorted[order[i]];
    }
    for (int i = 0; i < k; i++)
        plan->kinetic[i] = order[i];
    plan->n_kinetic = k;
    return CH_OK;
}

ch_status ch_split_plan_build(const ch_splitting_spec *spec, const ch_system *sys,
                              ch_split_plan *plan, char *msg, size_t len)
{
    const char *name = sys->name ? sys->name : "the system";
    memset(plan, 0, sizeof *plan);
    plan->scheme = spec->scheme;
    int axis_piece[CH_MAX_K], kinetic = -1, sym = -1, rem = -1;
    for (int s = 0; s < CH_MAX_K; s++)
        axis_piece[s] = -1;
    for (int p = 0; p < sys->n_pieces; p++) {
        const ch_piece *pc = &sys->pieces[p];
        if (pc->kind == CH_PIECE_KINETIC_AXIS) {
            if (pc->axis < 0 || pc->axis >= sys->k || axis_piece[pc->axis] >= 0) {
                if (msg && len)
                    snprintf(msg, len, "piece %d (%s) has a bad or repeated axis %d", p,
                             pc->name ? pc->name : "?", pc->axis);
                return CH_EINVAL;
            }
            axis_piece[pc->axis] = p;
        } else if (pc->kind == CH_PIECE_KINETIC) {
            if (kinetic < 0)
                kinetic = p;
        } else if (pc->kind == CH_PIECE_KINETIC_SYM || pc->kind == CH_PIECE_KINETIC_REMAINDER) {
            /* parts of T: only the symmetric-top splitting composes them */
            if (pc->kind == CH_PIECE_KINETIC_SYM && sym < 0)
                sym = p;
            if (pc->kind == CH_PIECE_KINETIC_REMAINDER && rem < 0)
                rem = p;
        } else {
            if (plan->n_outer == CH_SPLIT_MAX_OUTER)
                return plan_fail(msg, len, CH_EDIM, "%s has more than 8 outer pieces", name);
            plan->outer[plan->n_outer++] = p;
        }
    }
    if (spec->partition == CH_SPLIT_SYMMETRIC) {
        /* Strang over the palindrome T_R(h/2) T_sym(h) T_R(h/2); a symmetric body has no T_R */
        if (sym < 0)
            return plan_fail(msg, len, CH_EUNSUPPORTED,
                             "the symmetric-top splitting needs the pieces T_sym and T_R, which "
                             "%s lacks",
                             name);
        plan->n_kinetic = 0;
        if (rem >= 0)
            plan->kinetic[plan->n_kinetic++] = rem;
        plan->kinetic[plan->n_kinetic++] = sym;
        return CH_OK;
    }
    if (spec->partition == CH_SPLIT_EXACT) {
        if (kinetic < 0)
            return plan_fail(msg, len, CH_EUNSUPPORTED,
                             "this splitting needs the exact kinetic piece (the free-body "
                             "flow), which %s lacks",
                             name);
        plan->kinetic[0] = kinetic;
        plan->n_kinetic = 1;
        return CH_OK;
    }
    for (int s = 0; s < sys->k; s++)
        if (axis_piece[s] < 0) {
            if (msg && len)
                snprintf(msg, len, "the axis splitting needs the piece y_%d^2/2I_%d, which %s "
                         "lacks", s + 1, s + 1, name);
            return CH_EUNSUPPORTED;
        }
    ch_status st = resolve_axes(spec, sys, plan, msg, len);
    if (st)
        return st;
    for (int i = 0; i < plan->n_kinetic; i++)
        plan->kinetic[i] = axis_piece[plan->kinetic[i]];
    return CH_OK;
}

int ch_split_plan_length(const ch_split_plan *plan)
{
    if (plan->scheme == CH_SPLIT_LIE_TROTTER)
        return plan->n_outer + plan->n_kinetic;
    return 2 * plan->n_outer + 2 * plan->n_kinetic - 1;
}

ch_status ch_split_seq_alloc(ch_split_seq *seq, int cap)
{
    seq->n = 0;
    seq->cap = cap;
    seq->stage = ch_calloc((size_t)(cap > 0 ? cap : 1), sizeof *seq->stage);
    seq->work = ch_calloc(1, sizeof *seq->work);
    if (seq->work)
        seq->work->flow = ch_calloc((size_t)(cap > 0 ? cap : 1), sizeof *seq->work->flow);
    return seq->stage && seq->work && seq->work->flow ? CH_OK : CH_ENOMEM;
}

void ch_split_seq_free(ch_split_seq *seq)
{
    ch_free(seq->stage);
    if (seq->work)
        ch_free(seq->work->flow);
    ch_free(seq->work);
    seq->stage = NULL;
    seq->work = NULL;
    seq->n = seq->cap = 0;
}

ch_status ch_split_seq_push(ch_split_seq *seq, int piece, double a, double clock)
{
    if (a == 0.0)
        return CH_OK;
    if (seq->n >= seq->cap)
        return CH_EDIM;
    seq->stage[seq->n++] = (ch_split_stage){piece, a, clock, 0.0};
    return CH_OK;
}

ch_status ch_split_seq_append_step(ch_split_seq *seq, const ch_split_plan *plan, double w)
{
    ch_status st = CH_OK;
    const int no = plan->n_outer, nk = plan->n_kinetic;
    if (plan->scheme == CH_SPLIT_LIE_TROTTER) {
        for (int i = 0; i < no && !st; i++)
            st = ch_split_seq_push(seq, plan->outer[i], w, 0.0);
        for (int i = 0; i < nk && !st; i++)
            st = ch_split_seq_push(seq, plan->kinetic[i], w, i == nk - 1 ? w : 0.0);
        return st;
    }
    /* Strang: outer(w/2) [k0(w/2) .. k_last(w) .. k0(w/2)] outer reversed (w/2). */
    for (int i = 0; i < no && !st; i++)
        st = ch_split_seq_push(seq, plan->outer[i], 0.5 * w, 0.0);
    for (int i = 0; i < nk - 1 && !st; i++)
        st = ch_split_seq_push(seq, plan->kinetic[i], 0.5 * w, 0.0);
    if (!st)
        st = ch_split_seq_push(seq, plan->kinetic[nk - 1], w, w);
    for (int i = nk - 2; i >= 0 && !st; i--)
        st = ch_split_seq_push(seq, plan->kinetic[i], 0.5 * w, 0.0);
    for (int i = no - 1; i >= 0 && !st; i--)
        st = ch_split_seq_push(seq, plan->outer[i], 0.5 * w, 0.0);
    return st;
}

void ch_split_seq_finish(ch_split_seq *seq)
{
    int w = 0;
    for (int i = 0; i < seq->n; i++) {
        ch_split_stage cur = seq->stage[i];
        if (cur.a == 0.0)
            continue;
        if (w > 0 && seq->stage[w - 1].piece == cur.piece) {
            /* The flows of one piece form a one-parameter group: phi_a o phi_b = phi_{a+b}. */
            seq->stage[w - 1].a += cur.a;
            seq->stage[w - 1].clock += cur.clock;
            if (seq->stage[w - 1].a == 0.0)
                w--;
            continue;
        }
        seq->stage[w++] = cur;
    }
    seq->n = w;
    if (seq->work)
        seq->work->bound = NULL; /* resolved again at the next run */
    double time = 0.0;
    for (int i = 0; i < seq->n; i++) {
        seq->stage[i].time = time;
        time += seq->stage[i].clock;
    }
}

void ch_split_seq_reset(const ch_split_seq *seq)
{
    if (seq && seq->work)
        seq->work->owned = 0;
}

/* Resolves the sequence's flows against sys (the pieces of an immutable system do not change,
 * so once per system: a stepper runs one system). */
static void seq_bind(const ch_split_seq *seq, const ch_system *sys)
{
    ch_split_work *w = seq->work;
    w->kicks = 0;
    for (int i = 0; i < seq->n; i++) {
        const ch_split_stage *sg = &seq->stage[i];
        const ch_piece *pc = &sys->pieces[sg->piece];
        w->kicks += pc->kind == CH_PIECE_POTENTIAL;
        w->flow[i] = (ch_split_flow){pc,
                                     !seq->plain && pc->increment_flow &&
                                             pc->flow == pc->increment_of
                                         ? pc->increment_flow
                                         : NULL,
                                     pc->system_flow,
                                     pc->flow,
                                     sg->a,
                                     sg->time};
    }
    w->bound = sys;
}

/* Counts the flows run (kicks as Hamiltonian evaluations, the others as exp evaluations):
 * all of them, or up to and including the failed flow `failed`. */
static void seq_count(ch_stepper *st, const ch_split_seq *seq, int failed)
{
    const ch_split_work *w = seq->work;
    unsigned long ran = (unsigned long)seq->n, kicks = (unsigned long)w->kicks;
    if (failed >= 0) {
        ran = (unsigned long)failed + 1;
        kicks = 0;
        for (int i = 0; i <= failed; i++)
            kicks += w->flow[i].piece->kind == CH_PIECE_POTENTIAL;
    }
    st->counters.hamiltonian_evals += kicks;
    st->counters.exp_evals += ran - kicks;
}

static ch_status flow_failed(ch_stepper *st, const ch_split_seq *seq, int i, double tau,
                             double hh)
{
    seq_count(st, seq, i);
    const ch_piece *pc = seq->work->flow[i].piece;
    return ch_stepper_fail(st, CH_ECALLBACK,
                           "the flow of piece %s failed at t = %.17g (flow %d of %d, time %.17g)",
                           pc->name ? pc->name : "?", tau, i + 1, seq->n, hh);
}

/* The in-place flow of f. */
static inline int flow_in_place(const ch_system *sys, const ch_split_flow *f, double tau,
                                double hh, double *xn, double *yn)
{
    return f->system_flow ? f->system_flow(sys, f->piece, tau, hh, xn, yn)
                          : f->flow(sys->ctx, f->piece, tau, hh, xn, yn);
}

/* The flows in place on (xn, yn), one rounding of the state per flow. */
static inline ch_status seq_run_plain(ch_stepper *st, const ch_split_seq *seq, const int n,
                                      const int k, double t, double h, const double *x,
                                      const double *y, double *xn, double *yn)
{
    const ch_system *sys = st->sys;
    const ch_split_flow *flow = seq->work->flow;
    for (int q = 0; q < n; q++)
        xn[q] = x[q];
    for (int q = 0; q < k; q++)
        yn[q] = y[q];
    for (int i = 0; i < seq->n; i++) {
        const ch_split_flow *f = &flow[i];
        const double tau = t + f->time * h, hh = f->a * h;
        if (flow_in_place(sys, f, tau, hh, xn, yn))
            return flow_failed(st, seq, i, tau, hh);
    }
    seq_count(st, seq, -1);
    return CH_OK;
}

/* The run for dimensions (n, k): inlined once with the heavy top's (4, 3) as constants (the
 * compiler then unrolls the sums) and once for any (n, k). */
static inline ch_status seq_run_dims(ch_stepper *st, const ch_split_seq *seq, const int n,
                                     const int k, double t, double h, const double *x,
                                     const double *y, double *xn, double *yn)
{
    const ch_system *sys = st->sys;
    ch_split_work *w = seq->work;
    if (w->bound != sys)
        seq_bind(seq, sys);
    if (seq->plain)
        return seq_run_plain(st, seq, n, k, t, h, x, y, xn, yn);
    const ch_split_flow *flow = w->flow;
    double *dx = w->d, *dy = w->d + n;
    for (int q = 0; q < n + k; q++)
        w->d[q] = 0.0;
    for (int q = 0; q < n; q++)
        xn[q] = x[q];
    for (int q = 0; q < k; q++)
        yn[q] = y[q];
    for (int i = 0; i < seq->n; i++) {
        const ch_split_flow *f = &flow[i];
        const double tau = t + f->time * h, hh = f->a * h;
        if (f->increment) {
            if (f->increment(sys, f->piece, tau, hh, xn, yn, dx, dy))
                return flow_failed(st, seq, i, tau, hh);
            continue;
        }
        if (flow_in_place(sys, f, tau, hh, xn, yn))
            return flow_failed(st, seq, i, tau, hh);
        /* d as the state's difference (exact within a factor 2, Sterbenz): no better than
         * the state for this piece, no worse for the others */
        for (int q = 0; q < n; q++)
            dx[q] = xn[q] - x[q];
        for (int q = 0; q < k; q++)
            dy[q] = yn[q] - y[q];
    }
    seq_count(st, seq, -1);
    /* the step's result start + (d + comp), each component's comp carried while that component
     * is the one the last step returned (a state passed in is finite, so == is identity): a
     * wrapper that moves y alone (the projections) keeps the carry of x. The result and its
     * error go to the slot 1 - cur, kept (cur flipped) when the result is finite (v - v is 0
     * exactly then, NaN otherwise): a non-finite result fails the step (the stepper checks
     * it), and the carried comp stays for a retry. */
    const int cur = w->cur;
    /* restrict: the caller's start and result, and the work's arrays, are distinct (the
     * running state in xn would otherwise have overwritten the start) */
    const double *restrict x0 = x, *restrict y0 = y, *restrict d = w->d;
    const double *restrict comp = w->comp[cur], *restrict last = w->last[cur];
    double *restrict trial = w->comp[1 - cur], *restrict next = w->last[1 - cur];
    double *restrict x1 = xn, *restrict y1 = yn;
    const double carry = w->owned ? 1.0 : 0.0;
    double z = 0.0;
    for (int q = 0; q < n; q++) {
        const double keep = carry * (double)(x0[q] == last[q]);
        const double a = d[q] + keep * comp[q], v = x0[q] + a;
        trial[q] = (x0[q] - v) + a;
        next[q] = v;
        x1[q] = v;
        z += v - v;
    }
    for (int q = 0; q < k; q++) {
        const double keep = carry * (double)(y0[q] == last[n + q]);
        const double a = d[n + q] + keep * comp[n + q], v = y0[q] + a;
        trial[n + q] = (y0[q] - v) + a;
        next[n + q] = v;
        y1[q] = v;
        z += v - v;
    }
    if (z == 0.0) {
        w->cur = 1 - cur;
        w->owned = 1;
    }
    return CH_OK;
}

ch_status ch_split_seq_run(ch_stepper *st, const ch_split_seq *seq, double t, double h,
                           const double *x, const double *y, double *xn, double *yn)
{
    if (st->sys->n == 4 && st->sys->k == 3)
        return seq_run_dims(st, seq, 4, 3, t, h, x, y, xn, yn);
    return seq_run_dims(st, seq, st->sys->n, st->sys->k, t, h, x, y, xn, yn);
}

/* ---- the method family ---------------------------------------------------------------- */

static ch_status split_create(ch_stepper *st)
{
    ch_split_seq *seq = ch_calloc(1, sizeof *seq);
    if (!seq)
        return CH_ENOMEM;
    st->impl = seq;
    ch_split_plan plan;
    ch_status r = ch_split_plan_build(st->method->data, st->sys, &plan, st->message,
                                      sizeof st->message);
    if (r)
        return r;
    r = ch_split_seq_alloc(seq, ch_split_plan_length(&plan));
    if (!r)
        r = ch_split_seq_append_step(seq, &plan, 1.0);
    if (r)
        return r;
    ch_split_seq_finish(seq);
    seq->plain = ((const ch_splitting_spec *)st->method->data)->plain;
    return CH_OK;
}

static ch_status split_step(ch_stepper *st, double t, double h, const double *x, const double *y,
                            double *xn, double *yn)
{
    return ch_split_seq_run(st, st->impl, t, h, x, y, xn, yn);
}

static void split_reset(ch_stepper *st)
{
    ch_split_seq_reset(st->impl);
}

static void split_destroy(ch_stepper *st)
{
    ch_split_seq *seq = st->impl;
    if (!seq)
        return;
    ch_split_seq_free(seq);
    ch_free(seq);
    st->impl = NULL;
}

const ch_splitting_spec *ch_splitting_spec_of(const ch_method *m)
{
    return m && m->create == split_create ? m->data : NULL;
}

#define SPLIT_LIE_FLAGS                                                                        \
    (CH_METHOD_EXPLICIT | CH_METHOD_SYMPLECTIC | CH_METHOD_GROUP | CH_METHOD_MOMENTUM)

static const char split_reference[] =
    "Trotter 1959; Strang 1968; McLachlan, PRL 71 (1993) 3043; Fasso, JCP 189 (2003) 527";
static const char exact_reference[] =
    "Strang 1968; Celledoni, Fasso, Safstrom, Zanna, SIAM J. Sci. Comput. 30 (2008) 2084";

static const char sym_reference[] =
    "Strang 1968; Touma & Wisdom, AJ 107 (1994) 1189; Dullweber, Leimkuhler, McLachlan, JCP 107 "
    "(1997) 5840";

static const ch_splitting_spec spec_lie = {CH_SPLIT_AXES, CH_SPLIT_LIE_TROTTER,
                                           CH_AXES_BY_INERTIA, 0, {0}};
static const ch_splitting_spec spec_axes = {CH_SPLIT_AXES, CH_SPLIT_STRANG, CH_AXES_BY_INERTIA,
                                            0, {0}};
static const ch_splitting_spec spec_exact = {CH_SPLIT_EXACT, CH_SPLIT_STRANG,
                                             CH_AXES_BY_INERTIA, 0, {0}};
static const ch_splitting_spec spec_axes_plain = {CH_SPLIT_AXES, CH_SPLIT_STRANG,
                                                  CH_AXES_BY_INERTIA, 0, {0}, 1};

static const ch_splitting_spec spec_sym = {CH_SPLIT_SYMMETRIC, CH_SPLIT_STRANG,
                                           CH_AXES_BY_INERTIA, 0, {0}};

const ch_method ch_method_split_lie = {
    "split-lie", "Lie-Trotter splitting: kick V(h), then rotations about the body axes",
    split_reference, 1, 4, SPLIT_LIE_FLAGS, CH_SPLIT_NEEDS, &spec_lie, split_create,
    split_step, split_reset, split_destroy};

const ch_method ch_method_split_axes = {
    "split-axes", "Strang splitting V/2, axis rotations as a palindrome, V/2", split_reference,
    2, 7, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS, &spec_axes, split_create, split_step,
    split_reset, split_destroy};

/* split-axes without the compensated sum: the per-step floor of the formula (the bench's
 * fused Strang kernel is this sum too), for runs short enough that round-off does not matter. */
const ch_method ch_method_split_axes_plain = {
    "split-axes-plain",
    "split-axes with each flow rounded into the state in place (no compensated sum)",
    split_reference, 2, 7, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS, &spec_axes_plain,
    split_create, split_step, split_reset, split_destroy};

const ch_method ch_method_split_exact = {
    "split-exact", "Strang splitting V/2, exact free rigid body T(h), V/2", exact_reference, 2,
    3, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS, &spec_exact, split_create, split_step,
    split_reset, split_destroy};

const ch_method ch_method_split_sym = {
    "split-sym", "Strang splitting V/2, T_R/2, symmetric top T_sym(h), T_R/2, V/2", sym_reference,
    2, 5, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS, &spec_sym, split_create, split_step, NULL,
    split_destroy};

ch_status ch_splitting_method_init(ch_method *method, const char *name, const char *summary,
                                   const ch_splitting_spec *spec, ch_error *err)
{
    if (!method || !name || !spec)
        return ch_error_set(err, CH_ENULL, "method, name or spec is NULL");
    if (spec->partition != CH_SPLIT_AXES && spec->partition != CH_SPLIT_EXACT &&
        spec->partition != CH_SPLIT_SYMMETRIC)
        return ch_error_set(err, CH_EINVAL, "spec partition %d is not a ch_split_partition",
                            (int)spec->partition);
    if (spec->scheme != CH_SPLIT_LIE_TROTTER && spec->scheme != CH_SPLIT_STRANG)
        return ch_error_set(err, CH_EINVAL, "spec scheme %d is not a ch_split_scheme",
                            (int)spec->scheme);
    if (spec->naming != CH_AXES_LITERAL && spec->naming != CH_AXES_BY_INERTIA)
        return ch_error_set(err, CH_EINVAL, "spec naming %d is not a ch_axis_naming",
                            (int)spec->naming);
    if (spec->n_axes < 0 || spec->n_axes > CH_MAX_K)
        return ch_error_set(err, CH_EDIM, "spec n_axes = %d out of range 0..%d", spec->n_axes,
                            CH_MAX_K);
    const int strang = spec->scheme == CH_SPLIT_STRANG;
    const int axes = spec->partition == CH_SPLIT_AXES       ? (spec->n_axes ? spec->n_axes : 3)
                     : spec->partition == CH_SPLIT_SYMMETRIC ? 2
                                                             : 1;
    /* Flows per step with one potential piece: Strang 2 + (2 axes - 1), Lie 1 + axes. */
    *method = (ch_method){name,
                          summary ? summary : "splitting method",
                          spec->partition == CH_SPLIT_AXES       ? split_reference
                          : spec->partition == CH_SPLIT_SYMMETRIC ? sym_reference
                                                                  : exact_reference,
                          strang ? 2 : 1,
                          strang ? 2 * axes + 1 : axes + 1,
                          strang ? CH_SPLIT_STRANG_FLAGS : SPLIT_LIE_FLAGS,
                          CH_SPLIT_NEEDS,
                          spec,
                          split_create,
                          split_step,
                          split_reset,
                          split_destroy};
    return CH_OK;
}
