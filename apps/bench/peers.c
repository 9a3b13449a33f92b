/* Peer integrators in the same process on the same right-hand side (bench_scene_rhs: the
 * hand-written heavy top of apps/bench/heavy_top.h where it applies, else the model's own):
 * GSL gsl_odeiv2 (Galassi et al., GNU Scientific Library Reference Manual, ch. "Ordinary
 * Differential Equations": rk4 at fixed steps, rk8pd = Prince-Dormand 8(7) adaptive) and SUNDIALS (Hindmarsh et al., ACM TOMS 31 (2005) 363;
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

typedef struct peer_spec peer_spec;

/* One peer: its name, order (0: variable), whether its parameter is a tolerance, and how it is
 * made (the GSL step type or the SUNDIALS integrator it uses). */
struct peer_spec {
    const char *name;
    int order, adaptive;
    const void *(*gsl_type)(void);
    int cvode;
    int (*make)(const bench_scene *sc, bench_solver *sv, const peer_spec *spec);
};

#if defined(CH_HAVE_GSL) || defined(CH_HAVE_SUNDIALS)
/* What every peer solver sets up alike. */
static void peer_init(bench_solver *sv, const peer_spec *spec, void *impl,
                      void (*destroy)(bench_solver *),
                      void (*run)(bench_solver *, const bench_scene *, double, double,
                                  const bench_obs *, bench_result *))
{
    memset(sv, 0, sizeof *sv);
    snprintf(sv->name, sizeof sv->name, "%s", spec->name);
    sv->kind = BENCH_PEER;
    sv->order = spec->order;
    sv->adaptive = spec->adaptive;
    sv->impl = impl;
    sv->destroy = destroy;
    sv->run = run;
}

/* Longest run a peer may take (internal steps), far beyond any configuration swept. */
#define PEER_MAX_STEPS 2000000000L

/* State and counters shared by every peer's right-hand side. */
typedef struct peer_ctx {
    const bench_scene *sc;
    unsigned long evals;
} peer_ctx;

static void load_state(const bench_scene *sc, double *s)
{
    memcpy(s, sc->x0, (size_t)sc->n * sizeof(double));
    memcpy(s + sc->n, sc->y0, (size_t)sc->k * sizeof(double));
}

static void finish(bench_result *out, const bench_scene *sc, const double *s, long steps,
                   unsigned long evals, int status, const char *what)
{
    memcpy(out->x, s, (size_t)sc->n * sizeof(double));
    memcpy(out->y, s + sc->n, (size_t)sc->k * sizeof(double));
    out->steps = steps;
    out->evals = evals;
    out->exp_evals = 0;
    int finite = 1;
    for (int i = 0; i < sc->n + sc->k; i++)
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
    peer_ctx *c = params;
    c->evals++;
    return bench_scene_rhs(c->sc, t, y, f) ? GSL_EBADFUNC : GSL_SUCCESS;
}

static const void *gsl_rk4_type(void) { return gsl_odeiv2_step_rk4; }
static const void *gsl_rk8pd_type(void) { return gsl_odeiv2_step_rk8pd; }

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
    double s[BENCH_MAX_DIM], err[BENCH_MAX_DIM];
    load_state(sc, s);
    p->ctx.evals = 0;
    gsl_odeiv2_step_reset(p->step);
    long n;
    if (ch_step_count(0.0, T, h, &n)) {
        finish(out, sc, s, 0, 0, CH_ESTEP, "no step count for this T and h");
        return;
    }
    int status = 0;
    if (obs)
        obs->fn(obs->ctx, 0.0, s, s + sc->n);
    long i;
    for (i = 0; i < n; i++) {
        double ti = (double)i * h, hi = i == n - 1 ? T - ti : h;
        status = gsl_odeiv2_step_apply(p->step, ti, hi, s, err, NULL, NULL, &p->sys);
        if (status)
            break;
        if (obs)
            obs->fn(obs->ctx, i == n - 1 ? T : (double)(i + 1) * h, s, s + sc->n);
    }
    finish(out, sc, s, i, p->ctx.evals, status, "gsl_odeiv2_step_apply failed");
}

/* Adaptive steps through gsl_odeiv2_evolve_apply with the standard y-control (rel = abs =
 * tol); the last step lands on T. */
static void gsl_adaptive_run(bench_solver *sv, const bench_scene *sc, double T, double tol,
                             const bench_obs *obs, bench_result *out)
{
    gsl_peer *p = sv->impl;
    double s[BENCH_MAX_DIM], t = 0.0, h = 1e-3;
    load_state(sc, s);
    p->ctx.evals = 0;
    gsl_odeiv2_step_reset(p->step);
    gsl_odeiv2_evolve_reset(p->evolve);
    gsl_odeiv2_control *c = gsl_odeiv2_control_y_new(tol, tol);
    int status = c ? 0 : CH_ENOMEM;
    long steps = 0;
    if (obs)
        obs->fn(obs->ctx, 0.0, s, s + sc->n);
    while (!status && t < T && steps < PEER_MAX_STEPS) {
        status = gsl_odeiv2_evolve_apply(p->evolve, c, p->step, &p->sys, &t, T, &h, s);
        steps++;
        if (!status && obs)
            obs->fn(obs->ctx, t, s, s + sc->n);
    }
    if (c)
        gsl_odeiv2_control_free(c);
    finish(out, sc, s, steps, p->ctx.evals, status, "gsl_odeiv2_evolve_apply failed");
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

static int gsl_make(const bench_scene *sc, bench_solver *sv, const peer_spec *spec)
{
    gsl_peer *p = calloc(1, sizeof *p);
    if (!p)
        return 0;
    peer_init(sv, spec, p, gsl_destroy, spec->adaptive ? gsl_adaptive_run : gsl_fixed_run);
    p->ctx.sc = sc;
    p->sys.function = gsl_rhs;
    p->sys.jacobian = NULL;
    const size_t dim = (size_t)(sc->n + sc->k);
    p->sys.dimension = dim;
    p->sys.params = &p->ctx;
    p->step = gsl_odeiv2_step_alloc(spec->gsl_type(), dim);
    if (spec->adaptive)
        p->evolve = gsl_odeiv2_evolve_alloc(dim);
    if (!p->step || (spec->adaptive && !p->evolve)) {
        gsl_destroy(sv);
        return 0;
    }
    return 1;
}
#endif

#ifdef CH_HAVE_SUNDIALS
static int sun_rhs(realtype t, N_Vector y, N_Vector ydot, void *user_data)
{
    peer_ctx *c = user_data;
    c->evals++;
    /* a positive return asks SUNDIALS to retry with a smaller step; the failure is final */
    return bench_scene_rhs(c->sc, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? -1 : 0;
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

/* The settings CVODE and ARKODE's ERKStep share, each integrator's own function. */
typedef struct sun_api {
    int (*tolerances)(void *mem, realtype rel, realtype abs);
    int (*user_data)(void *mem, void *data);
    int (*max_steps)(void *mem, long steps);
    int (*err_handler)(void *mem, void (*fn)(int, const char *, const char *, char *, void *),
                       void *data);
    int (*hnil_warns)(void *mem, int n);
    int (*stop_time)(void *mem, realtype t);
} sun_api;

static const sun_api cvode_api = {CVodeSStolerances,     CVodeSetUserData,
                                  CVodeSetMaxNumSteps,   CVodeSetErrHandlerFn,
                                  CVodeSetMaxHnilWarns,  CVodeSetStopTime};
static const sun_api erk_api = {ERKStepSStolerances,    ERKStepSetUserData,
                                ERKStepSetMaxNumSteps,  ERKStepSetErrHandlerFn,
                                ERKStepSetMaxHnilWarns, ERKStepSetStopTime};

/* Creates the integrator for tolerance tol; returns a SUNDIALS status. */
static int sun_create(sun_peer *p, double tol)
{
    const sun_api *api = p->cvode ? &cvode_api : &erk_api;
    int r = 0;
    if (p->cvode) {
        if (!(p->mem = CVodeCreate(CV_ADAMS, p->sunctx)))
            return -1;
        r = CVodeInit(p->mem, sun_rhs, 0.0, p->y);
        if (!r && !(p->nls = SUNNonlinSol_FixedPoint(p->y, 0, p->sunctx)))
            r = -1;
        if (!r)
            r = CVodeSetNonlinearSolver(p->mem, p->nls);
    } else {
        if (!(p->mem = ERKStepCreate(sun_rhs, 0.0, p->y, p->sunctx)))
            return -1;
        r = ERKStepSetTableNum(p->mem, ARKODE_FEHLBERG_13_7_8);
    }
    if (!r)
        r = api->tolerances(p->mem, tol, tol);
    if (!r)
        r = api->user_data(p->mem, &p->ctx);
    if (!r)
        r = api->max_steps(p->mem, PEER_MAX_STEPS);
    if (!r)
        r = api->err_handler(p->mem, sun_quiet, NULL);
    if (!r)
        r = api->hnil_warns(p->mem, -1);
    if (!r)
        p->tol = tol;
    return r;
}

/* (Re)initialises the integrator at t = 0 from the scene; creates it when the tolerance
 * changed. Returns a SUNDIALS status. */
static int sun_start(sun_peer *p, double T, double tol)
{
    int r = 0;
    if (p->mem && p->tol != tol)
        sun_free_mem(p);
    if (!p->mem)
        r = sun_create(p, tol);
    else
        r = p->cvode ? CVodeReInit(p->mem, 0.0, p->y) : ERKStepReInit(p->mem, sun_rhs, 0.0, p->y);
    if (r)
        return r;
    return (p->cvode ? &cvode_api : &erk_api)->stop_time(p->mem, T);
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
        obs->fn(obs->ctx, 0.0, s, s + sc->n);
    while (!r && t < T && steps < PEER_MAX_STEPS) {
        r = p->cvode ? CVode(p->mem, T, p->y, &t, CV_ONE_STEP)
                     : ERKStepEvolve(p->mem, T, p->y, &t, ARK_ONE_STEP);
        if (r == CV_TSTOP_RETURN || r == ARK_TSTOP_RETURN)
            r = 0, t = T;
        steps++;
        if (!r && obs)
            obs->fn(obs->ctx, t, s, s + sc->n);
    }
    finish(out, sc, s, steps, p->ctx.evals, r < 0 ? r : 0,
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

static int sun_make(const bench_scene *sc, bench_solver *sv, const peer_spec *spec)
{
    sun_peer *p = calloc(1, sizeof *p);
    if (!p)
        return 0;
    peer_init(sv, spec, p, sun_destroy, sun_run);
    p->ctx.sc = sc;
    p->cvode = spec->cvode;
    p->tol = NAN;
    if (SUNContext_Create(NULL, &p->sunctx) || !(p->y = N_VNew_Serial(sc->n + sc->k, p->sunctx))) {
        sun_destroy(sv);
        return 0;
    }
    return 1;
}
#endif

/* The peers, in the order they are listed. */
static const peer_spec peers[] = {
#ifdef CH_HAVE_GSL
    {"gsl-rk4", 4, 0, gsl_rk4_type, 0, gsl_make},
    {"gsl-rk8pd", 8, 1, gsl_rk8pd_type, 0, gsl_make},
#endif
#ifdef CH_HAVE_SUNDIALS
    {"arkode-erk8", 8, 1, NULL, 0, sun_make},
    {"cvode-adams", 0, 1, NULL, 1, sun_make},
#endif
    {NULL, 0, 0, NULL, 0, NULL}};

int bench_peer_solvers(const bench_scene *sc, bench_solver *sv, char *what, size_t len)
{
    int n = 0;
    what[0] = '\0';
#ifdef CH_HAVE_GSL
    gsl_set_error_handler_off();
    snprintf(what + strlen(what), len - strlen(what), "GSL %s (gsl_odeiv2 rk4, rk8pd)",
             GSL_VERSION);
#endif
#ifdef CH_HAVE_SUNDIALS
    snprintf(what + strlen(what), len - strlen(what),
             "%sSUNDIALS %s (ARKODE ERK Fehlberg 13-7-8, CVODE Adams)", what[0] ? "; " : "",
             SUNDIALS_VERSION);
#endif
    if (!what[0])
        snprintf(what, len, "none (neither GSL nor SUNDIALS was found by CMake)");
    for (int i = 0; peers[i].name && n < BENCH_MAX_PEERS; i++)
        n += peers[i].make(sc, sv + n, &peers[i]);
    (void)sv;
    return n;
}
