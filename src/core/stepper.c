/* The method registry, steppers and the fixed-step driver. A stepper owns all workspace, so
 * ch_step never allocates; a failed step leaves (t, x, y) exactly as they were. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/hamel.h"
#include "internal.h"
#include "registry.h"

#define CH_METHOD_ADDRESS(m) &m,
static const ch_method *const registry[] = {CH_METHOD_LIST(CH_METHOD_ADDRESS)};
#undef CH_METHOD_ADDRESS

int ch_method_count(void) { return (int)(sizeof registry / sizeof registry[0]); }

const ch_method *ch_method_at(int i)
{
    return i >= 0 && i < ch_method_count() ? registry[i] : NULL;
}

const ch_method *ch_method_find(const char *name)
{
    if (!name)
        return NULL;
    for (int i = 0; i < ch_method_count(); i++)
        if (strcmp(registry[i]->name, name) == 0)
            return registry[i];
    return NULL;
}

/* A non-holonomic system has no Lie-algebra action of its free operators and no exact flows:
 * methods built on them would lose order without a word (issue 12). */
int ch_method_takes_nonholonomic(const ch_method *m)
{
    const unsigned group_needs =
        CH_NEED_EXP_ACTION | CH_NEED_CONSTANT_STRUCTURE | CH_NEED_MECHANICAL | CH_NEED_PIECES |
        CH_NEED_LIE_ALGEBRA | CH_NEED_EXP_FLOW;
    return m && !(m->needs & group_needs);
}

ch_status ch_method_supports(const ch_method *m, const ch_system *sys, ch_error *err)
{
    if (!m || !sys)
        return ch_error_set(err, CH_ENULL, "method or system is NULL");
    const char *sname = sys->name ? sys->name : "the system";
    if (sys->hamel && !ch_method_takes_nonholonomic(m))
        return ch_error_set(err, CH_EUNSUPPORTED,
                            "%s relies on a Lie-algebra action or exact flows of the free "
                            "operators; %s is non-holonomic (its free operators do not close), "
                            "use an explicit Runge-Kutta method, rk8 or gauss",
                            m->name, sname);
    if ((m->needs & CH_NEED_EXP_ACTION) && !sys->exp_action)
        return ch_error_set(err, CH_EUNSUPPORTED, "%s needs an exp action, which %s lacks",
                            m->name, sname);
    if ((m->needs & CH_NEED_CONSTANT_STRUCTURE) && !sys->structure_constants)
        return ch_error_set(err, CH_EUNSUPPORTED,
                            "%s needs constant structure coefficients (a Lie algebra); %s has "
                            "coefficients that depend on the state",
                            m->name, sname);
    if ((m->needs & CH_NEED_MECHANICAL) && !sys->mechanical)
        return ch_error_set(err, CH_EUNSUPPORTED,
                            "%s needs a mechanical split H* = y.Iinv.y/2 + V(t, x), which %s "
                            "lacks",
                            m->name, sname);
    if ((m->needs & CH_NEED_PIECES) && sys->n_pieces <= 0)
        return ch_error_set(err, CH_EUNSUPPORTED,
                            "%s needs Hamiltonian pieces with exact flows, which %s lacks",
                            m->name, sname);
    if ((m->needs & CH_NEED_CONSTRAINTS) && sys->n_constraints <= 0)
        return ch_error_set(err, CH_EUNSUPPORTED, "%s needs constraint residuals, which %s lacks",
                            m->name, sname);
    if (m->needs & CH_NEED_HAMEL_LAGRANGIAN) {
        const ch_hamel *h = sys->hamel;
        const char *why = !h                          ? "it is holonomic (no hamel description)"
                          : h->n_quasi != sys->n      ? "its full basis has N != n quasi-velocities "
                                                        "(the constraint one-forms are the rows "
                                                        "of F^-1)"
                          : h->voronets || h->velocity ? "its quasi-velocities are non-linear in "
                                                         "the velocities"
                          : sys->time_operator         ? "its constraints are affine (X_0)"
                          : sys->forces                ? "it has non-potential forces"
                          : !h->metric                 ? "it has no kinetic metric (hamel.metric)"
                          : !h->lagrangian_gradient    ? "it gives no lagrangian_gradient (dL/dx "
                                                         "at fixed xdot)"
                                                       : NULL;
        if (why)
            return ch_error_set(err, CH_EUNSUPPORTED,
                                "%s discretises the Lagrange-d'Alembert principle of a "
                                "mechanical Lagrangian with linear constraints "
                                "(docs/methods-dla.md); %s is refused: %s",
                                m->name, sname, why);
    }
    if ((m->needs & CH_NEED_PROJECTION) && !sys->project)
        return ch_error_set(err, CH_EUNSUPPORTED,
                            "%s needs a projection onto the constraints, which %s lacks",
                            m->name, sname);
    if (m->needs & CH_NEED_FIRST_INTEGRALS) {
        const ch_first_integrals *fi = ch_first_integrals_in_use(sys);
        const char *why = sys->forces          ? "it has non-potential forces"
                          : sys->time_operator ? "it has a time operator X_0"
                          : !fi && sys->first_integrals
                              ? "its first integrals were declared for another system (the ctx "
                                "or a callback differs from first_integrals->system's: a copy), "
                                "so they do not describe it"
                          : !fi ? "it declares no first integrals (ch_system.first_integrals)"
                          : !fi->energy        ? "it does not declare H* conserved"
                          : fi->n_momenta >= sys->k
                              ? "its declared momenta fix y (n_momenta = k): no direction is left "
                                "to correct H* at fixed momenta"
                              : NULL;
        if (why)
            return ch_error_set(err, CH_EUNSUPPORTED,
                                "%s projects onto the level set of a conserved H* and of the "
                                "declared momenta; %s is refused: %s",
                                m->name, sname, why);
    }
    return CH_OK;
}

const char *ch_method_flags_string(unsigned flags, char *buf, size_t len)
{
    static const struct {
        unsigned bit;
        const char *name;
    } names[] = {{CH_METHOD_EXPLICIT, "explicit"},       {CH_METHOD_SYMMETRIC, "symmetric"},
                 {CH_METHOD_SYMPLECTIC, "symplectic"},   {CH_METHOD_GROUP, "group"},
                 {CH_METHOD_QUADRATIC, "quadratic"},     {CH_METHOD_PROJECTION, "projection"},
                 {CH_METHOD_MOMENTUM, "momentum"},       {CH_METHOD_COMPOSITION, "composition"},
                 {CH_METHOD_ENERGY, "energy"}};
    if (!buf || len == 0)
        return "";
    buf[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        if (!(flags & names[i].bit))
            continue;
        int w = snprintf(buf + used, len - used, "%s%s", used ? "," : "", names[i].name);
        if (w < 0 || (size_t)w >= len - used)
            break;
        used += (size_t)w;
    }
    if (used == 0)
        snprintf(buf, len, "implicit");
    return buf;
}

ch_status ch_stepper_fail(ch_stepper *s, ch_status status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->message, sizeof s->message, fmt, ap);
    va_end(ap);
    return status;
}

ch_status ch_stepper_hamiltonian(ch_stepper *s, double t, const double *x, const double *y,
                                 double *H, double *eta, double *XH)
{
    double h;
    s->counters.hamiltonian_evals++;
    if (s->sys->hamiltonian(s->sys->ctx, t, x, y, H ? H : &h, eta, XH))
        return ch_stepper_fail(s, CH_ECALLBACK, "the hamiltonian callback failed at t = %.17g",
                               t);
    return CH_OK;
}

ch_status ch_stepper_exp_action(ch_stepper *s, const double *xi, const double *x,
                                double *x_out)
{
    s->counters.exp_evals++;
    if (s->sys->exp_action(s->sys->ctx, xi, x, x_out))
        return ch_stepper_fail(s, CH_ECALLBACK, "the exp_action callback failed");
    return CH_OK;
}

ch_status ch_stepper_rhs_failed(ch_stepper *s, ch_status st, double t)
{
    return ch_stepper_fail(s, st, "%s at t = %.17g",
                           st == CH_ECALLBACK ? "a system callback failed" : ch_status_string(st),
                           t);
}

/* ---- the generic right-hand side's paths (ch_rhs_path), chosen once in choose_rhs_paths - */

/* The generic path for any system (ch_rhs_eval: dimensions, structure, forces, Hamel). */
static ch_status rhs_general(ch_stepper *s, double t, const double *x, const double *y,
                             double *dx, double *dy)
{
    return ch_rhs_eval(s->sys, s->sys->structure_constants ? &s->sparse : NULL, t, x, y, dx, dy,
                       s->F, s->F0, s->eta, s->XH, s->Q, s->c, s->c0, NULL);
}

/* The generic path for the rigid body's shape: (n, k) = (4, 3), so(3) constants, an operator
 * action, no time operator, no forces. The same operations in the same order as ch_rhs_eval's
 * (so the same bits) with every test of the system's shape done once at creation. */
static ch_status rhs_so3_action(ch_stepper *s, double t, const double *x, const double *y,
                                double *dx, double *dy)
{
    const ch_system *sys = s->sys;
    double H, *eta = s->eta, *XH = s->XH;
    if (sys->hamiltonian(sys->ctx, t, x, y, &H, eta, XH) ||
        sys->operator_action(sys->ctx, t, x, eta, dx))
        return CH_ECALLBACK;
    /* dy_s = -X_s H* + eps_rsm eta_r y_m (rhs_body's so(3) sum) */
    dy[0] = (-XH[0] - eta[1] * y[2]) + eta[2] * y[1];
    dy[1] = (-XH[1] + eta[0] * y[2]) - eta[2] * y[0];
    dy[2] = (-XH[2] - eta[0] * y[1]) + eta[1] * y[0];
    return CH_OK;
}

static void choose_rhs_paths(ch_stepper *s)
{
    const ch_system *sys = s->sys;
    const int so3_action = sys->n == 4 && sys->k == 3 && !sys->hamel && !sys->time_operator &&
                           sys->operator_action && !sys->forces && !sys->structure &&
                           sys->structure_constants && !sys->structure_constants_0 &&
                           s->sparse.so3;
    s->generic = so3_action ? rhs_so3_action : rhs_general;
    s->fused = ch_system_fused(sys) ? sys->rhs : NULL;
}

static void stepper_free(ch_stepper *s)
{
    if (!s)
        return;
    if (s->method && s->method->destroy)
        s->method->destroy(s);
    ch_sparse_structure_free(&s->sparse);
    ch_free(s->x_new);
    ch_free(s->y_new);
    ch_free(s->F);
    ch_free(s->F0);
    ch_free(s->eta);
    ch_free(s->XH);
    ch_free(s->Q);
    ch_free(s->c);
    ch_free(s->c0);
    ch_free(s);
}

/* The probe state of the creation check: generic values (no coordinate is zero or equal to
 * another), moved onto the constraints by the system's projection where it has one. */
static ch_status probe_state(const ch_system *sys, double *x, double *y)
{
    for (int i = 0; i < sys->n; i++)
        x[i] = 0.55 + 0.3 * sin(1.7 * i + 0.4);
    for (int s = 0; s < sys->k; s++)
        y[s] = 0.6 * cos(1.3 * s + 0.2);
    if (sys->project && sys->project(sys->ctx, x))
        return CH_ECALLBACK;
    return ch_all_finite(sys->n, x) ? CH_OK : CH_ENONFINITE;
}

/* Reference flow steps of the creation check: RK4 error ~ |xi|^5 / 200^4 ~ 1e-10 of |x|, four
 * orders below CH_CHECK_TOLERANCE, a tenth of ch_system_check's 2000. */
#define CREATE_FLOW_STEPS 200

/* CH_NEED_LIE_ALGEBRA and CH_NEED_EXP_FLOW: ch_system_check's measures, once, at t = 0: the
 * commutators at a probe state and three perturbations of it (cheap: 4 k (k - 1) operator
 * calls each), the exp action at the probe state (4 x CREATE_FLOW_STEPS operator calls, most
 * of the check's cost: about 40 us for the heavy top). */
static ch_status check_structure_needs(const ch_method *m, const ch_system *sys, ch_error *err)
{
    unsigned kinds = 0;
    if (m->needs & CH_NEED_LIE_ALGEBRA)
        kinds |= CH_CHECK_COMMUTATORS;
    if ((m->needs & CH_NEED_EXP_FLOW) && sys->exp_action)
        kinds |= CH_CHECK_EXP;
    if (!kinds)
        return CH_OK;
    const char *sname = sys->name ? sys->name : "the system";
    double x[CH_MAX_N], y[CH_MAX_K];
    ch_status sp = probe_state(sys, x, y);
    if (sp)
        return ch_error_set(err, sp,
                            "%s needs its operators checked, but %s's projection failed at "
                            "the probe state",
                            m->name, sname);
    ch_check_report r = {.commutator = -1.0, .commutator_0 = -1.0}, rx = {.exp_action = -1.0};
    ch_error e;
    /* the verdicts are the statuses (CH_ECHECK also for a NaN figure) */
    ch_status sc = CH_OK, sx = CH_OK;
    if (kinds & CH_CHECK_COMMUTATORS)
        sc = ch_system_check_kinds(sys, 0.0, x, y, CH_CHECK_COMMUTATORS, 4, CREATE_FLOW_STEPS, &r,
                                   &e);
    if ((!sc || sc == CH_ECHECK) && (kinds & CH_CHECK_EXP))
        sx = ch_system_check_kinds(sys, 0.0, x, y, CH_CHECK_EXP, 1, CREATE_FLOW_STEPS, &rx, &e);
    if (sc == CH_ENOMEM || sx == CH_ENOMEM)
        return ch_error_set(err, CH_ENOMEM, "out of memory checking %s for %s", sname, m->name);
    /* a callback's failure, not a missing capability: the probe is off the constraints unless
     * the system projects, and a callback may rightly refuse such a state */
    if ((sc && sc != CH_ECHECK) || (sx && sx != CH_ECHECK))
        return ch_error_set(err, (sc && sc != CH_ECHECK) ? sc : sx,
                            "%s needs its operators checked, but a callback of %s failed at "
                            "the probe state%s",
                            m->name, sname,
                            sys->n_constraints && !sys->project
                                ? " (generic values, off the constraints: give the system a "
                                  "project callback to move the probe onto them)"
                                : "");
    if (sc == CH_ECHECK)
        return ch_error_set(err, CH_EUNSUPPORTED,
                            "%s needs [X_r, X_s] = c_rs^m X_m (a Lie-algebra action); %s's "
                            "commutators miss by %.3g (tolerance %.2g)",
                            m->name, sname, r.commutator > r.commutator_0 ? r.commutator
                                                                          : r.commutator_0,
                            r.tolerance);
    if (sx == CH_ECHECK)
        return ch_error_set(err, CH_EUNSUPPORTED,
                            "%s needs exp_action to be the flow of sum xi_s X_s; %s's misses "
                            "it by %.3g (tolerance %.2g)",
                            m->name, sname, rx.exp_action, rx.tolerance);
    return CH_OK;
}

ch_status ch_stepper_create(const ch_method *method, const ch_system *sys, ch_stepper **out,
                            ch_error *err)
{
    if (!out)
        return ch_error_set(err, CH_ENULL, "output stepper pointer is NULL");
    *out = NULL;
    if (!method)
        return ch_error_set(err, CH_ENULL, "method is NULL");
    ch_status st = ch_system_validate(sys, err);
    if (st)
        return st;
    st = ch_method_supports(method, sys, err);
    if (st)
        return st;
    ch_stepper *s = ch_calloc(1, sizeof *s);
    if (!s)
        return ch_error_set(err, CH_ENOMEM, "out of memory creating a %s stepper", method->name);
    s->sys = sys;
    const size_t n = (size_t)sys->n, k = (size_t)sys->k;
    s->x_new = ch_calloc(n, sizeof(double));
    s->y_new = ch_calloc(k, sizeof(double));
    s->F = ch_calloc(n * k, sizeof(double));
    s->F0 = ch_calloc(n, sizeof(double));
    s->eta = ch_calloc(k, sizeof(double));
    s->XH = ch_calloc(k, sizeof(double));
    s->Q = ch_calloc(k, sizeof(double));
    s->c = ch_calloc(k * k * k, sizeof(double));
    s->c0 = ch_calloc(k * k, sizeof(double));
    st = (!s->x_new || !s->y_new || !s->F || !s->F0 || !s->eta || !s->XH || !s->Q || !s->c ||
          !s->c0)
             ? CH_ENOMEM
             : CH_OK;
    if (!st && sys->structure_constants)
        st = ch_sparse_structure_build(&s->sparse, sys->k, sys->structure_constants);
    if (!st)
        choose_rhs_paths(s);
    if (!st) {
        s->method = method;
        st = method->create ? method->create(s) : CH_OK;
    }
    if (st) {
        if (s->message[0])
            ch_error_set(err, st, "%s", s->message);
        else
            ch_error_set(err, st, "%s stepper: %s", method->name, ch_status_string(st));
        stepper_free(s);
        return st;
    }
    /* after the method's own (structural) refusals, which are cheaper and more specific */
    st = check_structure_needs(method, sys, err);
    if (st) {
        stepper_free(s);
        return st;
    }
    *out = s;
    return CH_OK;
}

ch_status ch_stepper_create_by_name(const char *name, const ch_system *sys, ch_stepper **out,
                                    ch_error *err)
{
    if (out)
        *out = NULL;
    if (!name)
        return ch_error_set(err, CH_ENULL, "method name is NULL");
    const ch_method *m = ch_method_find(name);
    if (!m)
        return ch_error_set(err, CH_ENOMETHOD,
                            "unknown method '%s' (`chetayev methods` lists them)", name);
    return ch_stepper_create(m, sys, out, err);
}

void ch_stepper_destroy(ch_stepper *s) { stepper_free(s); }

void ch_stepper_reset(ch_stepper *s)
{
    if (!s)
        return;
    memset(&s->counters, 0, sizeof s->counters);
    s->message[0] = '\0';
    if (s->method->reset)
        s->method->reset(s);
}

const ch_counters *ch_stepper_counters(const ch_stepper *s) { return s ? &s->counters : NULL; }
const char *ch_stepper_message(const ch_stepper *s) { return s ? s->message : ""; }
const ch_method *ch_stepper_method(const ch_stepper *s) { return s ? s->method : NULL; }
const ch_system *ch_stepper_system(const ch_stepper *s) { return s ? s->sys : NULL; }

/* Whether the candidate (x_new, y_new) is finite, for dimensions (n, k): inlined with the heavy
 * top's (4, 3) as constants (no loop left) and once for any (n, k). */
static inline int candidate_finite(const ch_stepper *s, const int n, const int k)
{
    return ch_all_finite(n, s->x_new) && ch_all_finite(k, s->y_new);
}

/* One step whose arguments are known valid (h finite and non-zero; t, x, y finite): the
 * method's step into the stepper's candidate, checked, then copied out. */
static ch_status step_valid(ch_stepper *s, double *t, double h, double *x, double *y)
{
    s->message[0] = '\0';
    ch_status st = s->method->step(s, *t, h, x, y, s->x_new, s->y_new);
    /* read after the call: nothing to keep in a register across it */
    const int n = s->sys->n, k = s->sys->k;
    if (!st && !(n == 4 && k == 3 ? candidate_finite(s, 4, 3) : candidate_finite(s, n, k)))
        st = ch_stepper_fail(s, CH_ENONFINITE,
                             "%s step of h = %g from t = %.17g produced a non-finite state",
                             s->method->name, h, *t);
    if (st) {
        s->have_last = 0;
        s->counters.failed_steps++;
        if (!s->message[0])
            ch_stepper_fail(s, st, "%s step failed: %s", s->method->name, ch_status_string(st));
        return st;
    }
    if (n == 4 && k == 3) {
        memcpy(x, s->x_new, sizeof(double) * 4);
        memcpy(y, s->y_new, sizeof(double) * 3);
    } else {
        memcpy(x, s->x_new, sizeof(double) * n);
        memcpy(y, s->y_new, sizeof(double) * k);
    }
    s->have_last = 1;
    *t += h;
    s->counters.steps++;
    return CH_OK;
}

ch_status ch_step(ch_stepper *s, double *t, double h, double *x, double *y)
{
    if (!s || !t || !x || !y)
        return s ? ch_stepper_fail(s, CH_ENULL, "ch_step: NULL t, x or y") : CH_ENULL;
    if (!isfinite(h) || h == 0.0)
        return ch_stepper_fail(s, CH_ESTEP, "step size h = %g is zero or not finite", h);
    if (!isfinite(*t) || !ch_all_finite(s->sys->n, x) || !ch_all_finite(s->sys->k, y))
        return ch_stepper_fail(s, CH_ENONFINITE, "state at t = %g is not finite", *t);
    return step_valid(s, t, h, x, y);
}

ch_status ch_state_validate(const ch_system *sys, const double *x, const double *y, double tol,
                            ch_error *err)
{
    if (!sys || !x || !y)
        return ch_error_set(err, CH_ENULL, "system or state is NULL");
    if (!ch_all_finite(sys->n, x) || !ch_all_finite(sys->k, y))
        return ch_error_set(err, CH_ENONFINITE, "state has a NaN or Inf");
    if (sys->n_constraints > 0) {
        double res[CH_MAX_N];
        if (sys->constraints(sys->ctx, x, res))
            return ch_error_set(err, CH_ECALLBACK, "the constraints callback failed");
        for (int i = 0; i < sys->n_constraints; i++) {
            if (!isfinite(res[i]))
                return ch_error_set(err, CH_ENONFINITE, "constraint %d is not finite", i);
            /* a residual of exactly -1 is |lambda|^2 = 0 for the quaternion constraint */
            if (fabs(res[i]) > tol) {
                char numbered[32];
                snprintf(numbered, sizeof numbered, "constraint %d", i);
                const char *cname = sys->constraint_names && sys->constraint_names[i]
                                        ? sys->constraint_names[i]
                                        : numbered;
                return ch_error_set(err, res[i] == -1.0 ? CH_EZEROQUAT : CH_ENOTUNIT,
                                    "%s of %s: residual %.3e exceeds %.1e (x is off the "
                                    "constraint manifold)",
                                    cname, sys->name ? sys->name : "the system", res[i], tol);
            }
        }
    }
    return CH_OK;
}

ch_status ch_step_count(double t0, double t1, double h, long *nsteps)
{
    if (!nsteps)
        return CH_ENULL;
    *nsteps = 0;
    if (!isfinite(h) || !(h > 0.0))
        return CH_ESTEP;
    if (!isfinite(t0) || !isfinite(t1))
        return CH_ENONFINITE;
    const double ratio = fabs(t1 - t0) / h;
    if (!(ratio <= 9.0e15))
        return CH_ESTEP;
    double n = ceil(ratio);
    /* a relative slack alone (the former ratio (1 - 1e-12)) drops steps once ratio > 1e12 */
    const double slack = fmin(1e-12 * ratio, 1e-6);
    if (n >= 1.0 && ratio - (n - 1.0) <= slack)
        n -= 1.0;
    *nsteps = (long)n;
    return CH_OK;
}

ch_status ch_integrate(ch_stepper *s, double *t, double t1, double h, double *x, double *y,
                       const ch_observer *obs)
{
    if (!s)
        return CH_ENULL;
    if (!t || !x || !y)
        return ch_stepper_fail(s, CH_ENULL, "ch_integrate: NULL t, x or y");
    if (!isfinite(h) || !(h > 0.0))
        return ch_stepper_fail(s, CH_ESTEP, "step size h = %g must be positive and finite", h);
    if (!isfinite(*t) || !isfinite(t1))
        return ch_stepper_fail(s, CH_ENONFINITE, "start or end time is not finite");
    /* A state passed in is checked against the constraints; one this stepper returned itself
     * (a continued integration) is not: a method that drifts off |lambda| = 1 may go on. */
    const size_t nb = sizeof(double) * (size_t)s->sys->n, kb = sizeof(double) * (size_t)s->sys->k;
    int continued = s->have_last && !memcmp(x, s->x_new, nb) && !memcmp(y, s->y_new, kb);
    ch_error e;
    ch_status st = continued ? CH_OK : ch_state_validate(s->sys, x, y, 1e-12, &e);
    if (st)
        return ch_stepper_fail(s, st, "initial state rejected: %s", e.message);
    const double t0 = *t, span = t1 - t0, dir = span < 0 ? -1.0 : 1.0;
    long nsteps;
    if (ch_step_count(t0, t1, h, &nsteps))
        return ch_stepper_fail(s, CH_ESTEP,
                               "too many steps: |t1 - t0| / h = %g exceeds 9e15 (h = %g)",
                               fabs(span) / h, h);
    /* a call that takes no step succeeds: no earlier failure shows */
    s->message[0] = '\0';
    long every = obs && obs->every > 0 ? obs->every : 1;
    if (obs && obs->fn && obs->fn(obs->ctx, t0, x, y))
        return CH_OK;
    const double step = dir * h;
    /* ti = t0 + dir i h, computed once per step: the end of step i is the start of step i + 1 */
    double ti = t0;
    for (long i = 0; i < nsteps; i++) {
        const int final = i == nsteps - 1;
        /* the last step from the count, not from t1 - ti: where h is below the spacing of
         * doubles near t0, ti is rounded and t1 - ti would be a step of the wrong size (or 0) */
        double hi = final ? dir * (fabs(span) - (double)i * h) : step;
        double tc = ti;
        /* the first step checks the state; later ones start from a state the last step
         * checked (the observer sees it read-only) */
        st = i > 0 && hi != 0.0 ? step_valid(s, &tc, hi, x, y) : ch_step(s, &tc, hi, x, y);
        if (st) {
            *t = ti;
            char inner[sizeof s->message];
            memcpy(inner, s->message, sizeof inner);
            ch_stepper_fail(s, st, "step %ld at t = %.17g: %s", i + 1, ti, inner);
            return st;
        }
        ti = final ? t1 : t0 + dir * (double)(i + 1) * h;
        *t = ti;
        if (obs && obs->fn && ((i + 1) % every == 0 || final))
            if (obs->fn(obs->ctx, ti, x, y))
                return CH_OK;
    }
    return CH_OK;
}
