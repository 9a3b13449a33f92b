/* The vertical rolling disk as a model (include/chetayev/model.h; docs/models/rolling_disk.md):
 * [disk] mass, radius, inertia = I_roll I_turn; [initial] position = x y phi theta,
 * velocity = theta_dot phi_dot; CSV columns x, y, phi, theta, theta_dot, phi_dot, energy,
 * slip_x, slip_y; the closed form as reference. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/rolling_disk.h"
#include "internal.h"
#include "models.h"

typedef struct disk_data {
    ch_disk d; /* its system points into it */
    double position[4], theta_dot, phi_dot;
} disk_data;

static const ch_model_key keys[] = {
    {"disk", "mass", "m > 0; default 1"},
    {"disk", "radius", "R > 0; default 1"},
    {"disk", "inertia", "I_roll I_turn > 0: about the axle, about the vertical diameter; "
                        "default 0.5 0.25 (a thin uniform disk of unit mass and radius)"},
    {"initial", "position", "x y phi theta: contact point, heading, roll angle; default 0"},
    {"initial", "velocity", "theta_dot phi_dot: roll and turning rates; default 1 1"},
    {NULL, NULL, NULL}};
static const char *const required[] = {"disk", NULL};
static const char *const columns[] = {"x",       "y",      "phi",    "theta", "theta_dot",
                                      "phi_dot", "energy", "slip_x", "slip_y"};

static ch_status disk_build(const ch_scene_text *t, ch_model_instance *inst, ch_error *err)
{
    disk_data *d = ch_calloc(1, sizeof *d);
    if (!d)
        return ch_error_set(err, CH_ENOMEM, "%s: out of memory", ch_scene_text_name(t));
    inst->data = d;
    double m = 1.0, R = 1.0, I[2] = {0.5, 0.25}, vel[2] = {1.0, 1.0};
    ch_status st;
    if ((st = ch_scene_text_numbers(t, "disk", "mass", 1, &m, err)) ||
        (st = ch_scene_text_numbers(t, "disk", "radius", 1, &R, err)) ||
        (st = ch_scene_text_numbers(t, "disk", "inertia", 2, I, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "position", 4, d->position, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "velocity", 2, vel, err)))
        return st;
    if (ch_disk_init(&d->d, m, R, I[0], I[1], err))
        return ch_scene_text_locate(t, err);
    d->theta_dot = vel[0], d->phi_dot = vel[1];
    inst->system = &d->d.system;
    inst->t0 = 0.0;
    ch_disk_state(&d->d, d->position, d->theta_dot, d->phi_dot, inst->x0, inst->y0);
    inst->n_columns = (int)(sizeof columns / sizeof columns[0]);
    for (int i = 0; i < inst->n_columns; i++)
        inst->columns[i] = columns[i];
    return CH_OK;
}

static void disk_destroy(void *data) { ch_free(data); }

static int disk_row(const void *data, double t, const double *x, const double *y, double *v)
{
    const disk_data *d = data;
    double inv[CH_DISK_N_INVARIANTS];
    if (ch_system_invariants(&d->d.system, t, x, y, inv))
        return 1;
    memcpy(v, x, sizeof(double) * 4);
    ch_disk_rates(&d->d, y, v + 4, v + 5);
    v[6] = inv[CH_DISK_ENERGY];
    v[7] = inv[CH_DISK_SLIP_X];
    v[8] = inv[CH_DISK_SLIP_Y];
    return 0;
}

static ch_model_keeping disk_kept(const void *data, int i, char *why, size_t len)
{
    (void)data;
    if (why && len)
        snprintf(why, len, "%s",
                 i == CH_DISK_ENERGY ? "the rolling constraints do no work"
                                     : "the reduced velocity rolls without slipping");
    return i >= 0 && i < CH_DISK_N_INVARIANTS ? CH_MODEL_KEPT : CH_MODEL_NOT_KEPT;
}

static void disk_describe(const void *data, ch_model_print_fn print, void *ctx)
{
    (void)data;
    print(ctx, "non-holonomic: N = 4 quasi-velocities (theta', phi', two slip speeds), k = 2");
    print(ctx, "  [X1, X2] = R sin phi X3 - R cos phi X4: structure depends on phi (callback)");
    print(ctx, "  constrained momenta y3, y4 = m R theta' (cos phi, sin phi) from the metric");
    print(ctx, "  both rates are constant; methods built on a Lie-algebra action refuse it");
}

static int disk_reference(const void *data, double t, double *x, double *y)
{
    const disk_data *d = data;
    double pos[4];
    ch_disk_exact(&d->d, d->position, d->theta_dot, d->phi_dot, t, pos);
    ch_disk_state(&d->d, pos, d->theta_dot, d->phi_dot, x, y);
    return 0;
}

/* The rolling disk written out: x' = R theta' cos phi, y' = R theta' sin phi, rates constant. */
static int disk_hand_rhs(const void *data, double t, const double *s, double *ds)
{
    (void)t;
    const ch_disk *d = &((const disk_data *)data)->d;
    double td, pd;
    ch_disk_rates(d, s + 4, &td, &pd);
    ds[0] = d->radius * td * cos(s[2]);
    ds[1] = d->radius * td * sin(s[2]);
    ds[2] = pd;
    ds[3] = td;
    ds[4] = ds[5] = 0.0;
    return 0;
}

const ch_model ch_model_rolling_disk = {
    .name = "rolling_disk",
    .summary = "a vertical disk rolling without slipping on a plane",
    .keys = keys,
    .required_sections = required,
    .build = disk_build,
    .destroy = disk_destroy,
    .row = disk_row,
    .invariant_kept = disk_kept,
    .describe = disk_describe,
    .reference = disk_reference,
    .hand_rhs = disk_hand_rhs,
    .data_size = sizeof(disk_data)};
