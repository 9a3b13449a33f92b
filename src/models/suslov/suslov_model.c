/* The Suslov problem as a model (include/chetayev/model.h; docs/models/suslov.md):
 * [suslov] inertia = I11 I22 I33 I12 I13 I23; [initial] quaternion, angular_velocity = w1 w2;
 * CSV columns lambda0..3, omega1, omega2, energy, omega3, norm_error. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/suslov.h"
#include "internal.h"
#include "models.h"

typedef struct suslov_data {
    ch_suslov s; /* its system points into it */
} suslov_data;

static const ch_model_key keys[] = {
    {"suslov", "inertia", "I11 I22 I33 I12 I13 I23 in body axes, positive definite; "
                          "default 2 2 1.2 0 0.3 -0.5"},
    {"initial", "quaternion", "lambda0..3, normalised on load; default 1 0 0 0"},
    {"initial", "angular_velocity", "omega1 omega2 (omega3 = 0 is the constraint); "
                                    "default 0.3 -0.9"},
    {NULL, NULL, NULL}};
static const char *const required[] = {"suslov", NULL};
static const char *const columns[] = {"lambda0", "lambda1", "lambda2", "lambda3", "omega1",
                                      "omega2",  "energy",  "omega3",  "norm_error"};

static ch_status suslov_build(const ch_scene_text *t, ch_model_instance *inst, ch_error *err)
{
    suslov_data *d = ch_calloc(1, sizeof *d);
    if (!d)
        return ch_error_set(err, CH_ENOMEM, "%s: out of memory", ch_scene_text_name(t));
    inst->data = d;
    double in[6] = {2.0, 2.0, 1.2, 0.0, 0.3, -0.5}, q[4] = {1, 0, 0, 0}, w[2] = {0.3, -0.9};
    ch_status st;
    if ((st = ch_scene_text_numbers(t, "suslov", "inertia", 6, in, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "quaternion", 4, q, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "angular_velocity", 2, w, err)))
        return st;
    const double I[9] = {in[0], in[3], in[4], in[3], in[1], in[5], in[4], in[5], in[2]};
    if (ch_suslov_init(&d->s, I, err))
        return ch_scene_text_locate(t, err);
    const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(n > 0.0) || !isfinite(n))
        return ch_scene_text_fail(t, err, CH_EZEROQUAT, "initial", "quaternion",
                                  "the quaternion is zero");
    for (int i = 0; i < 4; i++)
        q[i] /= n;
    ch_suslov_state(&d->s, q, w[0], w[1], inst->x0, inst->y0);
    inst->system = &d->s.system;
    inst->t0 = 0.0;
    inst->n_columns = (int)(sizeof columns / sizeof columns[0]);
    for (int i = 0; i < inst->n_columns; i++)
        inst->columns[i] = columns[i];
    return CH_OK;
}

static void suslov_destroy(void *data) { ch_free(data); }

static int suslov_row(const void *data, double t, const double *x, const double *y, double *v)
{
    const suslov_data *d = data;
    double inv[CH_SUSLOV_N_INVARIANTS];
    if (ch_system_invariants(&d->s.system, t, x, y, inv))
        return 1;
    memcpy(v, x, sizeof(double) * 4);
    ch_suslov_omega(&d->s, y, v + 4, v + 5);
    v[6] = inv[CH_SUSLOV_ENERGY];
    v[7] = inv[CH_SUSLOV_OMEGA3];
    v[8] = inv[CH_SUSLOV_NORM];
    return 0;
}

static ch_model_keeping suslov_kept(const void *data, int i, char *why, size_t len)
{
    (void)data;
    static const char *const reasons[] = {"the constraint force does no work",
                                          "the constraint, kept by the reduced velocity",
                                          "the quaternion stays unit in the exact motion"};
    if (why && len && i >= 0 && i < CH_SUSLOV_N_INVARIANTS)
        snprintf(why, len, "%s", reasons[i]);
    return i >= 0 && i < CH_SUSLOV_N_INVARIANTS ? CH_MODEL_KEPT : CH_MODEL_NOT_KEPT;
}

static void suslov_describe(const void *data, ch_model_print_fn print, void *ctx)
{
    (void)data;
    print(ctx, "non-holonomic: the rigid body's so(3) basis (N = 3), omega3 = 0, k = 2");
    print(ctx, "  constrained momentum y3 = I31 omega1 + I32 omega2 from the inertia tensor");
}

/* Written out: lambda' = 1/2 lambda (x) (0, w1, w2, 0), y' = (-y3 w2, y3 w1). */
static int suslov_hand_rhs(const void *data, double t, const double *s, double *ds)
{
    (void)t;
    const ch_suslov *m = &((const suslov_data *)data)->s;
    const double *l = s;
    double w1, w2;
    ch_suslov_omega(m, s + 4, &w1, &w2);
    ds[0] = 0.5 * (-l[1] * w1 - l[2] * w2);
    ds[1] = 0.5 * (l[0] * w1 - l[3] * w2);
    ds[2] = 0.5 * (l[3] * w1 + l[0] * w2);
    ds[3] = 0.5 * (-l[2] * w1 + l[1] * w2);
    const double y3 = m->inertia[6] * w1 + m->inertia[7] * w2;
    ds[4] = -y3 * w2;
    ds[5] = y3 * w1;
    return 0;
}

const ch_model ch_model_suslov = {
    .name = "suslov",
    .summary = "the Suslov problem: a rigid body whose angular velocity has no e3 component",
    .keys = keys,
    .required_sections = required,
    .build = suslov_build,
    .destroy = suslov_destroy,
    .row = suslov_row,
    .invariant_kept = suslov_kept,
    .describe = suslov_describe,
    .hand_rhs = suslov_hand_rhs,
    .data_size = sizeof(suslov_data)};
