/* Peer integrators in the same process on the same right-hand side (bench_rhs of
 * apps/bench/model.h, the hand-written heavy top): GSL gsl_odeiv2 (Galassi et al., GNU Scientific
 * Library Reference Manual, ch. "Ordinary Differential Equations": rk4 at fixed steps, rk8pd
 * = Prince-Dormand 8(7) adaptive) and SUNDIALS (Hindmarsh et al., ACM TOMS 31 (2005) 363;
 * ARKODE ERKStep with the Fehlberg 13-stage 8(7) table, and CVODE's Adams-Moulton methods of
 * orders 1-12 with fixed-point iteration). Each is compiled in only when CMake found it
 * (CH_HAVE_GSL, CH_HAVE_SUNDIALS). Tolerances are relative and absolute alike (the state is
 * of unit size). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver.h"

#ifdef CH_HAVE_GSL
#include <gsl/gsl_errno.h>
#include <gsl/gsl_version.h>
#include <gsl/gsl_odeiv2.h>
#endif
#ifdef CH_HAVE_SUNDIALS
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#endif

#if defined(CH_HAVE_GSL) || defined(CH_HAVE_SUNDIALS)
/* Longest run a peer may take (internal steps), far beyond any configuration swept. */
#define PEER_MAX_STEPS 2000000000L

/* State and counters shared by every peer's right-hand side. */
typedef struct peer_ctx {
    const bench_body *body;
    unsigned long evals;
} peer_ctx;

static void load_state(const bench_scene *sc, double *s)
{
    memcpy(s, sc->x0, 4 * sizeof(double));
    memcpy(s + 4, sc->y0, 3 * sizeof(double));
}

static void finish(bench_result *out, const double *s, long steps, unsigned long evals, int status,
                   const char *what)
{
    memcpy(out->x, s, 4 * sizeof(double));
    memcpy(out->y, s + 4, 3 * sizeof(double));
    out->steps = steps;
    out->evals = evals;
    out->exp_evals = 0;
    int finite = 1;
    for (int i = 0; i < 7; i++)
        finite &= isfinite(s[i]) != 0;
    if (!status && !finite)
        status = CH_ENONFINITE, what = "non-finite state";
    out->status = status;
    if (status)
        snprintf(out->message, sizeof out->message, "%s (code %d)", what, status);
    else
        out->message[0] = '\0';
}
#endif

#ifdef CH_HAVE_GSL
static int gsl_rhs(double t, const double y[], double f[], void *params)
{
    (void)t;
    peer_ctx *c = params;
    c->evals++;
    bench_rhs(c->body, y, f);
    return GSL_SUCCESS;
}

typedef struct gsl_peer {
    peer_ctx ctx;
    gsl_odeiv2_system sys;
    gsl_odeiv2_step *step;
    gsl_odeiv2_evolve *evolve; /* adaptive only */
} gsl_peer;

/* Fixed steps h through gsl_odeiv2_step_apply, with the step sequence of ch_integrate. */
static void gsl_fixed_run(bench_solver *sv, const bench_scene *sc, double T, double h,
                          const bench_obs *obs, bench_result *out)
{
    gsl_peer *p = sv->impl;
    double s[7], err[7];
    load_state(sc, s);
    p->ctx.evals = 0;
    gsl_odeiv2_step_reset(p->step);
    long n;
    if (ch_step_count(0.0, T, h, &n)) {
        finish(out, s, 0, 0, CH_ESTEP, "no step count for this T and h");
        return;
    }
    int status = 0;
    if (obs)
        obs->fn(obs->ctx, 0.0, s, s + 4);
    long i;
    for (i = 0; i < n; i++) {
        double ti = (double)i * h, hi = i == n - 1 ? T - ti : h;
        status = gsl_odeiv2_step_apply(p->step, ti, hi, s, err, NULL, NULL, &p->sys);
        if (status)
            break;
        if (obs)
            obs->fn(obs->ctx, i == n - 1 ? T : (double)(i + 1) * h, s, s + 4);
    }
    finish(out, s, i, p->ctx.evals, status, "gsl_odeiv2_step_apply failed");
}

/* Adaptive steps through gsl_odeiv2_evolve_apply with the standard y-control (rel = abs =
 * tol); the last step lands on T. */
static void gsl_adaptive_run(bench_solver *sv, const bench_scene *sc, double T, double tol,
                             const bench_obs *obs, bench_result *out)
{
    gsl_peer *p = sv->impl;
    double s[7], t = 0.0, h = 1e-3;
    load_state(sc, s);
    p->ctx.evals = 0;
    gsl_odeiv2_step_reset(p->step);
    gsl_odeiv2_evolve_reset(p->evolve);
    gsl_odeiv2_control *c = gsl_odeiv2_control_y_new(tol, tol);
    int status = c ? 0 : CH_ENOMEM;
    long steps = 0;
    if (obs)
        obs->fn(obs->ctx, 0.0, s, s + 4);
    while (!status && t < T && steps < PEER_MAX_STEPS) {
        status = gsl_odeiv2_evolve_apply(p->evolve, c, p->step, &p->sys, &t, T, &h, s);
        steps++;
        if (!status && obs)
            obs->fn(obs->ctx, t, s, s + 4);
    }
    if (c)
        gsl_odeiv2_control_free(c);
    finish(out, s, steps, p->ctx.evals, status, "gsl_odeiv2_evolve_apply failed");
}

static void gsl_destroy(bench_solver *sv)
{
    gsl_peer *p = sv->impl;
    if (!p)
        return;
    if (p->evolve)
        gsl_odeiv2_evolve_free(p->evolve);
    if (p->step)
        gsl_odeiv2_step_free(p->step);
    free(p);
    sv->impl = NULL;
}

static int gsl_make(const bench_scene *sc, bench_solver *sv, const char *name,
                    const gsl_odeiv2_step_type *type, int order, int adaptive)
{
    gsl_peer *p = calloc(1, sizeof *p);
    if (!p)
        return 0;
    p->ctx.body = &sc->body;
    p->sys.function = gsl_rhs;
    p->sys.jacobian = NULL;
    p->sys.dimension = 7;
    p->sys.params = &p->ctx;
    p->step = gsl_odeiv2_step_alloc(type, 7);
    if (adaptive)
        p->evolve = gsl_odeiv2_evolve_alloc(7);
    memset(sv, 0, sizeof *sv);
    sv->impl = p;
    sv->destroy = gsl_destroy;
    if (!p->step || (adaptive && !p->evolve)) {
        gsl_destroy(sv);
        return 0;
    }
    snprintf(sv->name, sizeof sv->name, "%s", name);
    sv->kind = BENCH_PEER;
    sv->order = order;
    sv->adaptive = adaptive;
    sv->run = adaptive ? gsl_adaptive_run : gsl_fixed_run;
    return 1;
}
#endif

#ifdef CH_HAVE_SUNDIALS
static int sun_rhs(realtype t, N_Vector y, N_Vector ydot, void *user_data)
{
    (void)t;
    peer_ctx *c = user_data;
    c->evals++;
    bench_rhs(c->body, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
}

/* SUNDIALS would print warnings and errors to stderr; the failing call's return value is
 * what the benchmark reports. */
static void sun_quiet(int code, const char *module, const char *function, char *msg, void *data)
{
    (void)code;
    (void)module;
    (void)function;
    (void)msg;
    (void)data;
}

typedef struct sun_peer {
    peer_ctx ctx;
    SUNContext sunctx;
    N_Vector y;
    int cvode; /* 0: ARKODE ERKStep, 1: CVODE Adams */
    void *mem;
    SUNNonlinearSolver nls;
    double tol; /* tolerance mem was created for (NaN: none yet) */
} sun_peer;

static void sun_free_mem(sun_peer *p)
{
    if (p->mem) {
        if (p->cvode)
            CVodeFree(&p->mem);
        else
            ERKStepFree(&p->mem);
    }
    if (p->nls)
        SUNNonlinSolFree(p->nls);
    p->mem = NULL;
    p->nls = NULL;
    p->tol = NAN;
}

/* (Re)initialises the integrator at t = 0 from the scene; creates it when the tolerance
 * changed. Returns a SUNDIALS status. */
static int sun_start(sun_peer *p, double T, double tol)
{
    int r = 0;
    if (p->mem && p->tol != tol)
        sun_free_mem(p);
    if (!p->mem) {
        if (p->cvode) {
            p->mem = CVodeCreate(CV_ADAMS, p->sunctx);
            if (!p->mem)
                return -1;
            r = CVodeInit(p->mem, sun_rhs, 0.0, p->y);
            if (!r)
                r = CVodeSStolerances(p->mem, tol, tol);
            if (!r && !(p->nls = SUNNonlinSol_FixedPoint(p->y, 0, p->sunctx)))
                r = -1;
            if (!r)
                r = CVodeSetNonlinearSolver(p->mem, p->nls);
            if (!r)
                r = CVodeSetUserData(p->mem, &p->ctx);
            if (!r)
                r = CVodeSetMaxNumSteps(p->mem, PEER_MAX_STEPS);
            if (!r)
                r = CVodeSetErrHandlerFn(p->mem, sun_quiet, NULL);
            if (!r)
                r = CVodeSetMaxHnilWarns(p->mem, -1);
        } else {
            p->mem = ERKStepCreate(sun_rhs, 0.0, p->y, p->sunctx);
            if (!p->mem)
                return -1;
            r = ERKStepSetTableNum(p->mem, ARKODE_FEHLBERG_13_7_8);
            if (!r)
                r = ERKStepSStolerances(p->mem, tol, tol);
            if (!r)
                r = ERKStepSetUserData(p->mem, &p->ctx);
            if (!r)
                r = ERKStepSetMaxNumSteps(p->mem, PEER_MAX_STEPS);
            if (!r)
                r = ERKStepSetErrHandlerFn(p->mem, sun_quiet, NULL);
            if (!r)
                r = ERKStepSetMaxHnilWarns(p->mem, -1);
        }
        if (r)
            return r;
        p->tol = tol;
    } else {
        r = p->cvode ? CVodeReInit(p->mem, 0.0, p->y)
                     : ERKStepReInit(p->mem, sun_rhs, 0.0, p->y);
        if (r)
            return r;
    }
    return p->cvode ? CVodeSetStopTime(p->mem, T) : ERKStepSetStopTime(p->mem, T);
}

/* One internal step at a time (ONE_STEP mode) up to the stop time T, so that every step's
 * state is observed and the last one lands on T. */
static void sun_run(bench_solver *sv, const bench_scene *sc, double T, double tol,
                    const bench_obs *obs, bench_result *out)
{
    sun_peer *p = sv->impl;
    double *s = N_VGetArrayPointer(p->y);
    load_state(sc, s);
    p->ctx.evals = 0;
    int r = sun_start(p, T, tol);
    long steps = 0;
    double t = 0.0;
    if (obs)
        obs->fn(obs->ctx, 0.0, s, s + 4);
    while (!r && t < T && steps < PEER_MAX_STEPS) {
        r = p->cvode ? CVode(p->mem, T, p->y, &t, CV_ONE_STEP)
                     : ERKStepEvolve(p->mem, T, p->y, &t, ARK_ONE_STEP);
        if (r == CV_TSTOP_RETURN || r == ARK_TSTOP_RETURN)
            r = 0, t = T;
        steps++;
        if (!r && obs)
            obs->fn(obs->ctx, t, s, s + 4);
    }
    finish(out, s, steps, p->ctx.evals, r < 0 ? r : 0,
           p->cvode ? "CVode failed" : "ERKStepEvolve failed");
}

static void sun_destroy(bench_solver *sv)
{
    sun_peer *p = sv->impl;
    if (!p)
        return;
    sun_free_mem(p);
    if (p->y)
        N_VDestroy(p->y);
    if (p->sunctx)
        SUNContext_Free(&p->sunctx);
    free(p);
    sv->impl = NULL;
}

static int sun_make(const bench_scene *sc, bench_solver *sv, const char *name, int cvode,
                    int order)
{
    sun_peer *p = calloc(1, sizeof *p);
    if (!p)
        return 0;
    p->ctx.body = &sc->body;
    p->cvode = cvode;
    p->tol = NAN;
    memset(sv, 0, sizeof *sv);
    sv->impl = p;
    sv->destroy = sun_destroy;
    if (SUNContext_Create(NULL, &p->sunctx) || !(p->y = N_VNew_Serial(7, p->sunctx))) {
        sun_destroy(sv);
        return 0;
    }
    snprintf(sv->name, sizeof sv->name, "%s", name);
    sv->kind = BENCH_PEER;
    sv->order = order;
    sv->adaptive = 1;
    sv->run = sun_run;
    return 1;
}
#endif

int bench_peer_solvers(const bench_scene *sc, bench_solver *sv, int max, char *what,
                       size_t len)
{
    int n = 0;
    what[0] = '\0';
    (void)sv;
    (void)max;
#ifdef CH_HAVE_GSL
    gsl_set_error_handler_off();
    snprintf(what + strlen(what), len - strlen(what), "GSL %s (gsl_odeiv2 rk4, rk8pd)",
             GSL_VERSION);
    if (sc->hand_ok && n < max)
        n += gsl_make(sc, sv + n, "gsl-rk4", gsl_odeiv2_step_rk4, 4, 0);
    if (sc->hand_ok && n < max)
        n += gsl_make(sc, sv + n, "gsl-rk8pd", gsl_odeiv2_step_rk8pd, 8, 1);
#endif
#ifdef CH_HAVE_SUNDIALS
    snprintf(what + strlen(what), len - strlen(what),
             "%sSUNDIALS %s (ARKODE ERK Fehlberg 13-7-8, CVODE Adams)", what[0] ? "; " : "",
             SUNDIALS_VERSION);
    if (sc->hand_ok && n < max)
        n += sun_make(sc, sv + n, "arkode-erk8", 0, 8);
    if (sc->hand_ok && n < max)
        n += sun_make(sc, sv + n, "cvode-adams", 1, 0);
#endif
    if (!what[0])
        snprintf(what, len, "none (neither GSL nor SUNDIALS was found by CMake)");
    (void)sc;
    return n;
}
