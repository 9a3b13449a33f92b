/* The Appell-Hamel particle as a model (include/chetayev/model.h;
 * docs/models/appell_hamel.md): [particle] mass, slope, g; [initial] position = x y z,
 * velocity = vx vy (z' follows from the constraint); CSV columns x, y, z, vx, vy, energy,
 * constraint; the closed form as reference up to the stop time. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/appell_hamel.h"
#include "internal.h"
#include "models.h"

typedef struct ah_data {
    ch_appell_hamel p; /* its system points into it */
    double position[3], vx0, vy0, stop;
} ah_data;

static const ch_model_key keys[] = {
    {"particle", "mass", "m > 0; default 1"},
    {"particle", "slope", "a in z' = a |(x', y')|; default 1"},
    {"particle", "g", "gravity along -z, >= 0; default 9.81"},
    {"initial", "position", "x y z; default 0 0 0"},
    {"initial", "velocity", "vx vy, not both zero (z' = a |(vx, vy)|); default 1 0"},
    {NULL, NULL, NULL}};
static const char *const required[] = {"particle", NULL};
static const char *const columns[] = {"x", "y", "z", "vx", "vy", "energy", "constraint"};

static ch_status ah_build(const ch_scene_text *t, ch_model_instance *inst, ch_error *err)
{
    ah_data *d = ch_calloc(1, sizeof *d);
    if (!d)
        return ch_error_set(err, CH_ENOMEM, "%s: out of memory", ch_scene_text_name(t));
    inst->data = d;
    double m = 1.0, a = 1.0, g = 9.81, vel[2] = {1.0, 0.0};
    ch_status st;
    if ((st = ch_scene_text_numbers(t, "particle", "mass", 1, &m, err)) ||
        (st = ch_scene_text_numbers(t, "particle", "slope", 1, &a, err)) ||
        (st = ch_scene_text_numbers(t, "particle", "g", 1, &g, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "position", 3, d->position, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "velocity", 2, vel, err)))
        return st;
    if (ch_appell_hamel_init(&d->p, m, a, g, err))
        return ch_scene_text_locate(t, err);
    if (!(hypot(vel[0], vel[1]) > 0.0))
        return ch_scene_text_fail(t, err, CH_EINVAL, "initial", "velocity",
                                  "the horizontal speed must be positive: at rest the "
                                  "constraint z' = a |(x', y')| is not smooth");
    d->vx0 = vel[0], d->vy0 = vel[1];
    d->stop = ch_appell_hamel_stop_time(&d->p, d->vx0, d->vy0);
    inst->system = &d->p.system;
    inst->t0 = 0.0;
    ch_appell_hamel_state(&d->p, d->position, d->vx0, d->vy0, inst->x0, inst->y0);
    inst->n_columns = (int)(sizeof columns / sizeof columns[0]);
    for (int i = 0; i < inst->n_columns; i++)
        inst->columns[i] = columns[i];
    if (isfinite(d->stop))
        snprintf(inst->notice, sizeof inst->notice,
                 "%s: the horizontal speed reaches 0 at t = %.17g, where the motion stops and "
                 "the constraint is not smooth: a run past it fails at the step that crosses",
                 ch_scene_text_name(t), d->stop);
    return CH_OK;
}

static void ah_destroy(void *data) { ch_free(data); }

static int ah_row(const void *data, double t, const double *x, const double *y, double *v)
{
    const ah_data *d = data;
    double inv[CH_AH_N_INVARIANTS];
    if (ch_system_invariants(&d->p.system, t, x, y, inv))
        return 1;
    memcpy(v, x, sizeof(double) * 3);
    ch_appell_hamel_velocity(&d->p, y, v + 3, v + 4);
    v[5] = inv[CH_AH_ENERGY];
    v[6] = inv[CH_AH_CONSTRAINT];
    return 0;
}

static ch_model_keeping ah_kept(const void *data, int i, char *why, size_t len)
{
    (void)data;
    if (why && len)
        snprintf(why, len, "%s",
                 i == CH_AH_ENERGY ? "Chetayev's constraint forces do no work"
                                   : "the reduced velocity satisfies the constraint");
    return i >= 0 && i < CH_AH_N_INVARIANTS ? CH_MODEL_KEPT : CH_MODEL_NOT_KEPT;
}

static void ah_describe(const void *data, ch_model_print_fn print, void *ctx)
{
    const ah_data *d = data;
    char line[200];
    print(ctx, "non-holonomic, non-linear constraint: eta_3 = z' - a |(x', y')| = 0, k = 2");
    print(ctx, "  operators depend on eta; W_s^3 = -a d/dt(eta_s / u): linearly implicit in "
               "y', solved at each evaluation");
    print(ctx, "  virtual displacements by Chetayev's condition: dz = a (x' dx + y' dy) / u");
    snprintf(line, sizeof line, "  stop time (horizontal speed 0): %.17g", d->stop);
    print(ctx, line);
}

static int ah_reference(const void *data, double t, double *x, double *y)
{
    const ah_data *d = data;
    if (!(t < d->stop))
        return 1;
    double pos[3], vx, vy;
    ch_appell_hamel_exact(&d->p, d->position, d->vx0, d->vy0, t, pos, &vx, &vy);
    const double mu = d->p.mass * (1.0 + d->p.slope * d->p.slope);
    memcpy(x, pos, sizeof pos);
    y[0] = mu * vx;
    y[1] = mu * vy;
    return 0;
}

/* Written out in (x, y, z, y1, y2): eta = y / m (1 + a^2), z' = a u,
 * y' = -m g a eta / u (Neimark & Fufaev ch. I sec. 3). */
static int ah_hand_rhs(const void *data, double t, const double *s, double *ds)
{
    (void)t;
    const ch_appell_hamel *p = &((const ah_data *)data)->p;
    const double mu = p->mass * (1.0 + p->slope * p->slope);
    const double e0 = s[3] / mu, e1 = s[4] / mu, u = hypot(e0, e1);
    if (!(u > 0.0))
        return 1;
    ds[0] = e0;
    ds[1] = e1;
    ds[2] = p->slope * u;
    ds[3] = -p->mass * p->gravity * p->slope * e0 / u;
    ds[4] = -p->mass * p->gravity * p->slope * e1 / u;
    return 0;
}

const ch_model ch_model_appell_hamel = {
    .name = "appell_hamel",
    .summary = "the Appell-Hamel particle: the constraint z' = a |(x', y')| under gravity",
    .keys = keys,
    .required_sections = required,
    .build = ah_build,
    .destroy = ah_destroy,
    .row = ah_row,
    .invariant_kept = ah_kept,
    .describe = ah_describe,
    .reference = ah_reference,
    .hand_rhs = ah_hand_rhs,
    .data_size = sizeof(ah_data)};
