/* The particle in non-linear quasi-velocities as a model (include/chetayev/model.h;
 * docs/models/quasi_particle.md): [particle] mass, epsilon, stiffness, quartic;
 * [initial] position = x y, velocity = vx vy; CSV columns x, y, vx, vy, energy. No closed
 * form; the hand-written right-hand side is Newton's equations carried into (x, y) by hand. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/quasi_particle.h"
#include "internal.h"
#include "models.h"

typedef struct qp_data {
    ch_quasi_particle p; /* its system points into it */
} qp_data;

static const ch_model_key keys[] = {
    {"particle", "mass", "m > 0; default 1"},
    {"particle", "epsilon", "eps in eta_1 = x' + eps y'^2; default 0.2"},
    {"particle", "stiffness", "k in V = k r^2/2 + c r^4/4; default 1"},
    {"particle", "quartic", "c in V; default 0.5"},
    {"initial", "position", "x y; default 1 0"},
    {"initial", "velocity", "vx vy with 1 - 2 eps vx > 0; default 0.3 0.9"},
    {NULL, NULL, NULL}};
static const char *const required[] = {"particle", NULL};
static const char *const columns[] = {"x", "y", "vx", "vy", "energy"};

static ch_status qp_build(const ch_scene_text *t, ch_model_instance *inst, ch_error *err)
{
    qp_data *d = ch_calloc(1, sizeof *d);
    if (!d)
        return ch_error_set(err, CH_ENOMEM, "%s: out of memory", ch_scene_text_name(t));
    inst->data = d;
    double par[4] = {1.0, 0.2, 1.0, 0.5}, pos[2] = {1.0, 0.0}, vel[2] = {0.3, 0.9};
    ch_status st;
    if ((st = ch_scene_text_numbers(t, "particle", "mass", 1, par, err)) ||
        (st = ch_scene_text_numbers(t, "particle", "epsilon", 1, par + 1, err)) ||
        (st = ch_scene_text_numbers(t, "particle", "stiffness", 1, par + 2, err)) ||
        (st = ch_scene_text_numbers(t, "particle", "quartic", 1, par + 3, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "position", 2, pos, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "velocity", 2, vel, err)))
        return st;
    if (ch_quasi_particle_init(&d->p, par[0], par[1], par[2], par[3], CH_QP_FORM_317, err))
        return ch_scene_text_locate(t, err);
    if (ch_quasi_particle_state(&d->p, pos, vel[0], vel[1], inst->x0, inst->y0))
        return ch_scene_text_fail(t, err, CH_EINVAL, "initial", "velocity",
                                  "1 - 2 epsilon vx must be positive (the Legendre map of the "
                                  "quasi-velocities is singular there)");
    inst->system = &d->p.system;
    inst->t0 = 0.0;
    inst->n_columns = (int)(sizeof columns / sizeof columns[0]);
    for (int i = 0; i < inst->n_columns; i++)
        inst->columns[i] = columns[i];
    return CH_OK;
}

static void qp_destroy(void *data) { ch_free(data); }

static int qp_row(const void *data, double t, const double *x, const double *y, double *v)
{
    const qp_data *d = data;
    double e;
    if (ch_system_invariants(&d->p.system, t, x, y, &e))
        return 1;
    v[0] = x[0], v[1] = x[1];
    ch_quasi_particle_velocity(&d->p, y, v + 2, v + 3);
    v[4] = e;
    return 0;
}

static ch_model_keeping qp_kept(const void *data, int i, char *why, size_t len)
{
    (void)data;
    if (why && len)
        snprintf(why, len, "the energy of a conservative particle (H* is not it here)");
    return i == CH_QP_ENERGY ? CH_MODEL_KEPT : CH_MODEL_NOT_KEPT;
}

static void qp_describe(const void *data, ch_model_print_fn print, void *ctx)
{
    (void)data;
    print(ctx, "holonomic, non-linear quasi-velocities eta = (x' + eps y'^2, y'), N = k = 2");
    print(ctx, "  operators depend on eta; W_2^1 = 2 eps deta_2/dt: linearly implicit in y', "
               "solved at each evaluation");
}

/* Newton's equations carried into (x, y, y1 = m x', y2 = m y' (1 - 2 eps x')) by hand:
 * y1' = -V_x, y2' = -V_y (1 - 2 eps x') + 2 eps y' V_x. */
static int qp_hand_rhs(const void *data, double t, const double *s, double *ds)
{
    (void)t;
    const ch_quasi_particle *p = &((const qp_data *)data)->p;
    const double d = p->mass - 2.0 * p->epsilon * s[2];
    if (!(d > 0.0))
        return 1;
    const double vx = s[2] / p->mass, vy = s[3] / d;
    const double r2 = s[0] * s[0] + s[1] * s[1], f = p->stiffness + p->quartic * r2;
    const double Vx = f * s[0], Vy = f * s[1];
    ds[0] = vx;
    ds[1] = vy;
    ds[2] = -Vx;
    ds[3] = -Vy * (1.0 - 2.0 * p->epsilon * vx) + 2.0 * p->epsilon * vy * Vx;
    return 0;
}

const ch_model ch_model_quasi_particle = {
    .name = "quasi_particle",
    .summary = "a planar particle in non-linear quasi-velocities (seed sec. 3, holonomic)",
    .keys = keys,
    .required_sections = required,
    .build = qp_build,
    .destroy = qp_destroy,
    .row = qp_row,
    .invariant_kept = qp_kept,
    .describe = qp_describe,
    .hand_rhs = qp_hand_rhs,
    .data_size = sizeof(qp_data)};
