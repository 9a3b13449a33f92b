/* Ensembles: one member at a time, each with its own system, stepper, shadow and workspace,
 * through the fixed-step driver (so a member takes exactly the steps `chetayev run` takes).
 * Everything a member touches lives in this call's frame or in the caller's per-member
 * storage: members can run concurrently with no locks and give the same bits in any order. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/ensemble.h"
#include "internal.h"
#include "megno.h"

ch_status ch_ensemble_validate(const ch_ensemble *e, ch_error *err)
{
    if (!e)
        return ch_error_set(err, CH_ENULL, "ensemble is NULL");
    if (!e->method)
        return ch_error_set(err, CH_ENULL, "ensemble: method is NULL");
    if (!e->build)
        return ch_error_set(err, CH_ENULL, "ensemble: build is NULL");
    if (e->count < 0)
        return ch_error_set(err, CH_EINVAL, "ensemble: count %ld is negative", e->count);
    if (!isfinite(e->step) || !(e->step > 0.0))
        return ch_error_set(err, CH_ESTEP, "ensemble: step %g must be positive and finite",
                            e->step);
    if (!isfinite(e->duration) || !(e->duration >= 0.0))
        return ch_error_set(err, CH_EINVAL, "ensemble: duration %g must be finite and >= 0",
                            e->duration);
    if (e->event && !e->event->g)
        return ch_error_set(err, CH_ENULL, "ensemble: event without a function g");
    if (e->megno && !(e->megno_d0 == 0.0 || (e->megno_d0 > 0.0 && e->megno_d0 <= 1e-2)))
        return ch_error_set(err, CH_EINVAL, "ensemble: megno_d0 %g is not in (0, 1e-2]",
                            e->megno_d0);
    return CH_OK;
}

/* What the driver's observer carries for one member. */
typedef struct member_run {
    const ch_ensemble *e;
    long index;
    const ch_member *m;
    void *acc;
    ch_member_result *r;
    int started;
    double t_prev, g_prev;
    double x_prev[CH_MAX_N], y_prev[CH_MAX_K];
    ch_megno_state *megno;
    ch_event event; /* the ensemble's, with the member's event_ctx */
    ch_status status; /* a failure inside the observer (which stops the driver) */
    ch_error err;
} member_run;

static int on_state(void *ctx, double t, const double *x, const double *y)
{
    member_run *w = ctx;
    const ch_ensemble *e = w->e;
    const ch_system *sys = w->m->sys;
    double g = 0.0;
    if (e->event)
        g = w->event.g(w->event.ctx, t, x, y);
    if (w->started) {
        if (w->megno && (w->status = ch_megno_step(w->megno, w->t_prev, t - w->t_prev, x, y,
                                                   &w->err)))
            return 1;
        if (e->event && ch_event_crossed(&w->event, w->g_prev, g)) {
            ch_crossing c;
            w->status = ch_event_locate(sys, &w->event, w->t_prev, t - w->t_prev, w->x_prev,
                                        w->y_prev, w->g_prev, x, y, g, &c, &w->err);
            if (w->status)
                return 1;
            w->r->crossings++;
            if (e->on_crossing && e->on_crossing(e->ctx, w->index, w->m, w->acc, &c)) {
                w->status = ch_error_set(&w->err, CH_ECALLBACK,
                                         "the crossing callback stopped the member at t = "
                                         "%.17g",
                                         c.t);
                return 1;
            }
        }
    }
    if (e->observe && e->observe(e->ctx, w->index, w->m, w->acc, t, x, y)) {
        w->status = ch_error_set(&w->err, CH_ECALLBACK,
                                 "the observer stopped the member at t = %.17g", t);
        return 1;
    }
    w->started = 1;
    w->t_prev = t;
    w->g_prev = g;
    memcpy(w->x_prev, x, sizeof(double) * sys->n);
    memcpy(w->y_prev, y, sizeof(double) * sys->k);
    return 0;
}

static ch_status fail_result(ch_member_result *r, ch_status st, const char *what,
                             const char *message)
{
    r->status = st;
    snprintf(r->message, sizeof r->message, "%s%s", what, message);
    return st;
}

ch_status ch_ensemble_run_member(const ch_ensemble *e, long member, void *acc,
                                 ch_member_result *r)
{
    if (!r)
        return CH_ENULL;
    memset(r, 0, sizeof *r);
    ch_error err = {0, ""};
    ch_status st = ch_ensemble_validate(e, &err);
    if (st)
        return fail_result(r, st, "", err.message);
    if (member < 0 || member >= e->count)
        return fail_result(r, CH_EINVAL, "", "ensemble: member index out of range");
    ch_member m;
    memset(&m, 0, sizeof m);
    st = e->build(e->ctx, member, &m, &err);
    if (!st && !m.sys)
        st = ch_error_set(&err, CH_ENULL, "the builder gave no system");
    if (st) {
        if (m.sys && e->release)
            e->release(e->ctx, member, &m);
        return fail_result(r, st, "", err.message[0] ? err.message : ch_status_string(st));
    }
    r->n = m.sys->n;
    r->k = m.sys->k;
    r->t = m.t0;
    memcpy(r->x, m.x, sizeof(double) * m.sys->n);
    memcpy(r->y, m.y, sizeof(double) * m.sys->k);
    ch_stepper *stepper = NULL;
    ch_megno_state megno;
    memset(&megno, 0, sizeof megno);
    member_run w;
    memset(&w, 0, sizeof w);
    w.e = e;
    w.index = member;
    w.m = &m;
    w.acc = acc;
    w.r = r;
    if (e->event) {
        w.event = *e->event;
        if (m.event_ctx)
            w.event.ctx = m.event_ctx;
    }
    st = ch_stepper_create(e->method, m.sys, &stepper, &err);
    if (st) {
        fail_result(r, st, "", err.message);
        goto done;
    }
    if (e->megno) {
        st = ch_state_validate(m.sys, m.x, m.y, 1e-12, &err);
        if (!st)
            st = ch_megno_start(&megno, m.sys, e->method, m.t0, m.x, m.y,
                                e->megno_d0 > 0.0 ? e->megno_d0 : 1e-7, &err);
        if (st) {
            fail_result(r, st, "", err.message);
            ch_megno_free(&megno);
            goto done;
        }
        w.megno = &megno;
    }
    ch_observer obs = {on_state, &w, 1};
    double t = m.t0;
    st = ch_integrate(stepper, &t, m.t0 + e->duration, e->step, r->x, r->y, &obs);
    r->t = t;
    r->steps = ch_stepper_counters(stepper)->steps;
    if (st)
        fail_result(r, st, "", ch_stepper_message(stepper));
    else if (w.status)
        fail_result(r, st = w.status, "", w.err.message);
    if (w.megno) {
        ch_megno_read(&megno, &r->megno);
        r->has_megno = 1;
        ch_megno_free(&megno);
    }
done:
    ch_stepper_destroy(stepper);
    if (e->release)
        e->release(e->ctx, member, &m);
    return st;
}

ch_status ch_ensemble_run(const ch_ensemble *e, long first, long count,
                          ch_member_result *results, void *const *accs, ch_error *err)
{
    ch_status st = ch_ensemble_validate(e, err);
    if (st)
        return st;
    if (!results)
        return ch_error_set(err, CH_ENULL, "ensemble: results is NULL");
    if (first < 0 || count < 0 || first > e->count - count)
        return ch_error_set(err, CH_EINVAL, "ensemble: members %ld .. %ld are not in 0 .. %ld",
                            first, first + count - 1, e->count - 1);
    for (long j = 0; j < count; j++)
        ch_ensemble_run_member(e, first + j, accs ? accs[j] : NULL, &results[j]);
    return CH_OK;
}
