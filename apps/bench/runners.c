/* Solvers for chetayev methods (through the library's generic path: ch_integrate on the
 * model's ch_system) and for the fused kernels (apps/bench/fused.c on apps/bench/heavy_top.h). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fused.h"
#include "solver.h"

double bench_cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- chetayev methods -------------------------------------------------------------------- */

typedef struct obs_bridge {
    const bench_obs *obs;
} obs_bridge;

static int bridge_fn(void *ctx, double t, const double *x, const double *y)
{
    const bench_obs *o = ((obs_bridge *)ctx)->obs;
    o->fn(o->ctx, t, x, y);
    return 0;
}

static void chetayev_run(bench_solver *sv, const bench_scene *sc, double T, double h,
                         const bench_obs *obs, bench_result *out)
{
    ch_stepper *st = sv->impl;
    memcpy(out->x, sc->x0, sizeof out->x);
    memcpy(out->y, sc->y0, sizeof out->y);
    ch_stepper_reset(st);
    double t = 0.0;
    obs_bridge br = {obs};
    ch_observer o = {bridge_fn, &br, 1};
    ch_status s = ch_integrate(st, &t, T, h, out->x, out->y, obs ? &o : NULL);
    const ch_counters *c = ch_stepper_counters(st);
    out->status = s;
    out->steps = (long)c->steps;
    out->evals = c->hamiltonian_evals;
    out->exp_evals = c->exp_evals;
    if (s)
        snprintf(out->message, sizeof out->message, "%s: %s", ch_status_string(s),
                 ch_stepper_message(st));
    else
        out->message[0] = '\0';
}

static void chetayev_destroy(bench_solver *sv)
{
    ch_stepper_destroy(sv->impl);
    sv->impl = NULL;
}

int bench_chetayev_solver(const ch_method *m, const bench_scene *sc, bench_solver *sv,
                          char *msg, size_t len)
{
    ch_error err = {0, ""};
    memset(sv, 0, sizeof *sv);
    ch_status s = ch_method_supports(m, sc->system, &err);
    ch_stepper *st = NULL;
    if (!s)
        s = ch_stepper_create(m, sc->system, &st, &err);
    if (s) {
        snprintf(msg, len, "%s", err.message);
        return s;
    }
    snprintf(sv->name, sizeof sv->name, "%s", m->name);
    sv->kind = BENCH_CHETAYEV;
    sv->order = m->order;
    sv->bounded_energy =
        (m->flags & (CH_METHOD_SYMPLECTIC | CH_METHOD_QUADRATIC | CH_METHOD_ENERGY)) != 0;
    sv->method = m;
    sv->impl = st;
    sv->run = chetayev_run;
    sv->destroy = chetayev_destroy;
    return 0;
}

/* ---- fused kernels ----------------------------------------------------------------------- */

typedef void (*fused_step_fn)(const bench_body *b, double h, double *s);

typedef struct fused_impl {
    fused_step_fn step;
    int evals;
} fused_impl;

/* The same step sequence as ch_integrate: t_i = i h, the last step trimmed to land on T. */
static void fused_run(bench_solver *sv, const bench_scene *sc, double T, double h,
                      const bench_obs *obs, bench_result *out)
{
    const fused_impl *f = sv->impl;
    double s[7];
    memcpy(s, sc->x0, 4 * sizeof(double));
    memcpy(s + 4, sc->y0, 3 * sizeof(double));
    long n;
    if (ch_step_count(0.0, T, h, &n)) {
        out->status = CH_ESTEP;
        snprintf(out->message, sizeof out->message, "no step count for T = %g, h = %g", T, h);
        out->steps = 0;
        return;
    }
    if (obs)
        obs->fn(obs->ctx, 0.0, s, s + 4);
    for (long i = 0; i < n; i++) {
        double ti = (double)i * h;
        double hi = i == n - 1 ? T - ti : h;
        f->step(&sc->body, hi, s);
        if (obs)
            obs->fn(obs->ctx, i == n - 1 ? T : (double)(i + 1) * h, s, s + 4);
    }
    memcpy(out->x, s, 4 * sizeof(double));
    memcpy(out->y, s + 4, 3 * sizeof(double));
    int finite = 1;
    for (int i = 0; i < 7; i++)
        finite &= isfinite(s[i]) != 0;
    out->status = finite ? 0 : CH_ENONFINITE;
    snprintf(out->message, sizeof out->message, "%s", finite ? "" : "non-finite state");
    out->steps = n;
    out->evals = (unsigned long)(n * f->evals);
    out->exp_evals = 0;
}

static const fused_impl fused_rk4 = {bench_fused_rk4_step, BENCH_FUSED_RK4_EVALS};
static const fused_impl fused_strang = {bench_fused_strang_step, BENCH_FUSED_STRANG_EVALS};
static const fused_impl fused_strang_free = {bench_fused_strang_step, 0};

int bench_fused_solvers(const bench_scene *sc, bench_solver *sv)
{
    if (!sc->hand_ok)
        return 0;
    memset(sv, 0, 2 * sizeof *sv);
    snprintf(sv[0].name, sizeof sv[0].name, "fused-rk4");
    sv[0].order = 4;
    sv[0].impl = (void *)&fused_rk4;
    snprintf(sv[1].name, sizeof sv[1].name, "fused-strang");
    sv[1].order = 2;
    sv[1].bounded_energy = 1;
    sv[1].impl = (void *)(sc->body.gravity ? &fused_strang : &fused_strang_free);
    for (int i = 0; i < 2; i++) {
        sv[i].kind = BENCH_FUSED;
        sv[i].run = fused_run;
    }
    return 2;
}
