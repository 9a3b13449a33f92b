/* The scenes the bench runs (see scenes.h), all built through the model descriptor
 * (chetayev/model.h): scene text -> ch_model_build -> instance. What the bench may use for a
 * scene is decided from the descriptor: its reference solution (ch_model_reference), its
 * hand-written right-hand side (ch_model_hand_rhs), and, for the fused kernels written for the
 * rigid body, that the model is the rigid body with gravity as its only effect. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "metrics.h"
#include "scenes.h"

#define MAX_INVARIANTS 32

static int invariant_index(const ch_system *sys, const char *name)
{
    for (int i = 0; i < sys->n_invariants; i++)
        if (sys->invariant_names && sys->invariant_names[i] &&
            !strcmp(sys->invariant_names[i], name))
            return i;
    return -1;
}

int bench_scene_rhs(const bench_scene *sc, double t, const double *s, double *ds)
{
    if (sc->hand_ok) {
        bench_rhs(&sc->body, s, ds);
        return 0;
    }
    if (sc->hand_rhs)
        return ch_model_hand_rhs(&sc->inst, t, s, ds) != CH_OK;
    return ch_system_rhs(sc->system, t, s, s + sc->n, ds, ds + sc->n) != CH_OK;
}

double bench_scene_error(const bench_scene *sc, const double *x, const double *y,
                         const double *xr, const double *yr, double *xe, double *ye)
{
    double a = sc->attitude ? bench_attitude_error(x, xr) : bench_vector_error(sc->n, x, xr);
    double m = bench_vector_error(sc->k, y, yr);
    if (xe)
        *xe = a;
    if (ye)
        *ye = m;
    if (isnan(a) || isnan(m))
        return NAN;
    return a > m ? a : m;
}

const char *bench_scene_rhs_name(const bench_scene *sc)
{
    if (sc->hand_ok)
        return "bench_rhs (apps/bench/heavy_top.h), the heavy top's formula written out by hand "
               "and inlined";
    if (sc->hand_rhs)
        return "the model's hand-written right-hand side (ch_model_hand_rhs)";
    return "ch_system_rhs of the scene's system (the model has no hand-written one)";
}

/* The fused kernels are the rigid body's (heavy_top.h): they apply to a rigid-body instance
 * whose only effect is gravity (bench_body_from_model refuses any other), and only when their
 * formula gives the descriptor's hand-written right-hand side at the start. */
static int fused_applies(bench_scene *sc)
{
    if (!sc->attitude || !sc->hand_rhs)
        return 0;
    /* the rigid body's system carries its model as its context */
    const ch_rigid_body *rb = sc->system->ctx;
    if (bench_body_from_model(rb, &sc->body))
        return 0;
    double s[7], a[7], b[7];
    memcpy(s, sc->x0, 4 * sizeof(double));
    memcpy(s + 4, sc->y0, 3 * sizeof(double));
    bench_rhs(&sc->body, s, a);
    if (ch_model_hand_rhs(&sc->inst, 0.0, s, b))
        return 0;
    for (int i = 0; i < 7; i++)
        if (!(fabs(a[i] - b[i]) <= 1e-13 * (1.0 + fabs(b[i]))))
            return 0;
    return 1;
}

/* Finishes a scene whose instance is built: its start, what the descriptor offers, the
 * invariants the monitor reads. */
static int scene_finish(bench_scene *sc, char *msg, size_t len)
{
    const ch_system *sys = sc->system = sc->inst.system;
    if (sys->n > BENCH_MAX_N || sys->k > BENCH_MAX_K) {
        snprintf(msg, len, "%s: model %s has states of (n, k) = (%d, %d); the bench runs n <= %d, "
                           "k <= %d",
                 sc->name, sc->inst.model->name, sys->n, sys->k, BENCH_MAX_N, BENCH_MAX_K);
        return -1;
    }
    sc->n = sys->n;
    sc->k = sys->k;
    /* the rigid body's x is its attitude: the fused kernels and the attitude error are its */
    const ch_model *rigid = ch_model_find("rigid_body");
    sc->attitude = rigid && sc->inst.model == rigid && sc->n == 4 && sc->k == 3;
    if (sys->n_invariants > MAX_INVARIANTS) {
        snprintf(msg, len, "%s: %d invariants, more than the %d the bench reads", sc->name,
                 sys->n_invariants, MAX_INVARIANTS);
        return -1;
    }
    memcpy(sc->x0, sc->inst.x0, (size_t)sc->n * sizeof(double));
    memcpy(sc->y0, sc->inst.y0, (size_t)sc->k * sizeof(double));
    double x[CH_MAX_N], y[CH_MAX_K], s[BENCH_MAX_DIM], ds[BENCH_MAX_DIM];
    sc->exact = ch_model_reference(&sc->inst, 1.0, x, y) == CH_OK;
    memcpy(s, sc->x0, (size_t)sc->n * sizeof(double));
    memcpy(s + sc->n, sc->y0, (size_t)sc->k * sizeof(double));
    sc->hand_rhs = ch_model_hand_rhs(&sc->inst, 0.0, s, ds) == CH_OK;
    sc->hand_ok = fused_applies(sc);
    sc->ie = invariant_index(sys, "energy");
    sc->ia = invariant_index(sys, "area");
    sc->in = invariant_index(sys, "norm_error");
    for (int i = 0; i < sys->n_invariants && sc->ia < 0; i++)
        if (i != sc->ie && i != sc->in)
            sc->ia = i;
    sc->area_name = sc->ia >= 0 && sys->invariant_names && sys->invariant_names[sc->ia]
                        ? sys->invariant_names[sc->ia]
                        : "-";
    double v[MAX_INVARIANTS];
    if (ch_system_invariants(sys, 0.0, sc->x0, sc->y0, v)) {
        snprintf(msg, len, "%s: the invariants callback failed", sc->name);
        return -1;
    }
    sc->inv0[0] = sc->ie >= 0 ? v[sc->ie] : NAN;
    sc->inv0[1] = sc->ia >= 0 ? v[sc->ia] : NAN;
    sc->inv0[2] = sc->in >= 0 ? v[sc->in] : NAN;
    return 0;
}

static int built(bench_scene *sc, ch_status st, const ch_error *err, char *msg, size_t len)
{
    if (st) {
        snprintf(msg, len, "%.*s", (int)(len ? len - 1 : 0), err->message);
        return -1;
    }
    if (sc->inst.notice[0])
        fprintf(stderr, "chetayev bench: %s\n", sc->inst.notice);
    return scene_finish(sc, msg, len);
}

int bench_scene_heavy_top(bench_scene *sc, char *msg, size_t len)
{
    ch_error err = {0, ""};
    snprintf(sc->name, sizeof sc->name, "heavy-top");
    snprintf(sc->title, sizeof sc->title,
             "default asymmetric heavy top: I = (1, 2, 3), r_c = (0, 0, 1), Mg = 1, "
             "lambda0 = 0.5 rad about x, y0 = (1, 1, 1)");
    return built(sc, ch_model_default(NULL, &sc->inst, &err), &err, msg, len);
}

int bench_scene_free_body(bench_scene *sc, char *msg, size_t len)
{
    /* Hairer-Lubich-Wanner's test body: 1 + 2/3 < 2 breaks the triangle inequality; y0 =
     * (cos 1.1, 0, sin 1.1) given as the body rates y0 / I (y0 to an ulp) */
    char text[400];
    snprintf(text, sizeof text,
             "[body]\ninertia = 2 1 %.17g\nallow_nonphysical_inertia = true\n"
             "[initial]\nquaternion = 1 0 0 0\nangular_velocity = %.17g 0 %.17g\n",
             2.0 / 3.0, cos(1.1) / 2.0, sin(1.1) / (2.0 / 3.0));
    ch_error err = {0, ""};
    snprintf(sc->name, sizeof sc->name, "free-body");
    snprintf(sc->title, sizeof sc->title,
             "free body: I = (2, 1, 2/3), lambda0 = identity, y0 = (cos 1.1, 0, sin 1.1)");
    return built(sc, ch_model_parse(text, "free-body", NULL, 0, &sc->inst, &err), &err, msg,
                 len);
}

int bench_scene_file(bench_scene *sc, const char *path, char *msg, size_t len)
{
    ch_error err = {0, ""};
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(sc->name, sizeof sc->name, "%s", base);
    char *dot = strrchr(sc->name, '.');
    if (dot && dot != sc->name)
        *dot = '\0';
    ch_status st = ch_model_load(path, NULL, 0, &sc->inst, &err);
    if (!st)
        snprintf(sc->title, sizeof sc->title, "scene file %s: model %s (%s), system %s", base,
                 sc->inst.model->name, sc->inst.model->summary,
                 sc->inst.system->name ? sc->inst.system->name : "unnamed");
    return built(sc, st, &err, msg, len);
}

void bench_scene_release(bench_scene *sc) { ch_model_instance_free(&sc->inst); }
