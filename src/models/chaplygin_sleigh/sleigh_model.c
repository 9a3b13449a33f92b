/* The Chaplygin sleigh as a model (include/chetayev/model.h; docs/models/chaplygin_sleigh.md):
 * [sleigh] mass, inertia, offset; [initial] position = x y theta, velocity = v omega; CSV
 * columns x, y, theta, v, omega, energy, side_speed; the closed form as reference. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/chaplygin_sleigh.h"
#include "internal.h"
#include "models.h"

typedef struct sleigh_data {
    ch_sleigh sl; /* its system points into it: the data never moves after build */
    double position[3], v0, omega0;
} sleigh_data;

static const ch_model_key keys[] = {
    {"sleigh", "mass", "m > 0; default 1"},
    {"sleigh", "inertia", "J > 0 about the centre of mass; default 1"},
    {"sleigh", "offset", "a: centre of mass ahead of the contact point on the runner; "
                         "default 0.5"},
    {"initial", "position", "x y theta: contact point and heading; default 0 0 0"},
    {"initial", "velocity", "v omega: forward speed of the contact point, theta'; "
                            "default 1 1"},
    {NULL, NULL, NULL}};
static const char *const required[] = {"sleigh", NULL};
static const char *const columns[] = {"x", "y", "theta", "v", "omega", "energy", "side_speed"};

static ch_status sleigh_build(const ch_scene_text *t, ch_model_instance *inst, ch_error *err)
{
    sleigh_data *d = ch_calloc(1, sizeof *d);
    if (!d)
        return ch_error_set(err, CH_ENOMEM, "%s: out of memory", ch_scene_text_name(t));
    inst->data = d;
    double p[3] = {1.0, 1.0, 0.5}, vel[2] = {1.0, 1.0};
    ch_status st;
    if ((st = ch_scene_text_numbers(t, "sleigh", "mass", 1, p, err)) ||
        (st = ch_scene_text_numbers(t, "sleigh", "inertia", 1, p + 1, err)) ||
        (st = ch_scene_text_numbers(t, "sleigh", "offset", 1, p + 2, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "position", 3, d->position, err)) ||
        (st = ch_scene_text_numbers(t, "initial", "velocity", 2, vel, err)))
        return st;
    if (ch_sleigh_init(&d->sl, p[0], p[1], p[2], err))
        return ch_scene_text_locate(t, err);
    d->v0 = vel[0], d->omega0 = vel[1];
    inst->system = &d->sl.system;
    inst->t0 = 0.0;
    ch_sleigh_state(&d->sl, d->position, d->v0, d->omega0, inst->x0, inst->y0);
    inst->n_columns = (int)(sizeof columns / sizeof columns[0]);
    for (int i = 0; i < inst->n_columns; i++)
        inst->columns[i] = columns[i];
    return CH_OK;
}

static void sleigh_destroy(void *data) { ch_free(data); }

static int sleigh_row(const void *data, double t, const double *x, const double *y, double *v)
{
    const sleigh_data *d = data;
    double inv[CH_SLEIGH_N_INVARIANTS];
    if (ch_system_invariants(&d->sl.system, t, x, y, inv))
        return 1;
    v[0] = x[0], v[1] = x[1], v[2] = x[2];
    ch_sleigh_velocity(&d->sl, y, v + 3, v + 4);
    v[5] = inv[CH_SLEIGH_ENERGY];
    v[6] = inv[CH_SLEIGH_SIDE_SPEED];
    return 0;
}

static ch_model_keeping sleigh_kept(const void *data, int i, char *why, size_t len)
{
    (void)data;
    if (why && len)
        snprintf(why, len, "%s",
                 i == CH_SLEIGH_ENERGY ? "the constraint forces do no work"
                                       : "the reduced velocity has no side component");
    return i == CH_SLEIGH_ENERGY || i == CH_SLEIGH_SIDE_SPEED ? CH_MODEL_KEPT
                                                              : CH_MODEL_NOT_KEPT;
}

static void sleigh_describe(const void *data, ch_model_print_fn print, void *ctx)
{
    const sleigh_data *d = data;
    char line[200];
    print(ctx, "non-holonomic: N = 3 quasi-velocities (v, theta', side speed), k = 2 free");
    print(ctx, "  [X1, X2] = -X3, [X2, X3] = -X1: the free operators do not close");
    snprintf(line, sizeof line, "  constrained momentum y3 = m a theta' = %.17g (from the metric)",
             d->sl.mass * d->sl.offset * d->omega0);
    print(ctx, line);
    print(ctx, "  H* = y1^2/2m + y2^2/2(J + m a^2); methods built on a Lie-algebra action "
               "refuse it");
}

/* The closed form for (v, omega, theta) and the contact point by composite 5-point
 * Gauss-Legendre quadrature of x' = v cos theta, y' = v sin theta (panels of at most 0.05:
 * error ~ 0.05^10 times the tenth derivative, far below the integrators' at any step). */
static int sleigh_reference(const void *data, double t, double *x, double *y)
{
    static const double gn[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                 0.5384693101056831, 0.9061798459386640};
    static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                 0.4786286704993665, 0.2369268850561891};
    const sleigh_data *d = data;
    double v, w, th;
    const int panels = 1 + (int)ceil(fabs(t) / 0.05);
    if (!isfinite(t) || panels > 100000000)
        return 1;
    const double hp = t / panels;
    double X = d->position[0], Y = d->position[1];
    for (int p = 0; p < panels; p++)
        for (int j = 0; j < 5; j++) {
            const double tj = (p + 0.5) * hp + 0.5 * hp * gn[j];
            ch_sleigh_exact(&d->sl, d->v0, d->omega0, d->position[2], tj, &v, &w, &th);
            X += 0.5 * hp * gw[j] * v * cos(th);
            Y += 0.5 * hp * gw[j] * v * sin(th);
        }
    ch_sleigh_exact(&d->sl, d->v0, d->omega0, d->position[2], t, &v, &w, &th);
    const double pos[3] = {X, Y, th};
    ch_sleigh_state(&d->sl, pos, v, w, x, y);
    return 0;
}

/* The sleigh's equations written out in (x, y, theta, y1, y2) (Neimark & Fufaev ch. II):
 * m v' = m a omega^2, J' omega' = -m a v omega. */
static int sleigh_hand_rhs(const void *data, double t, const double *s, double *ds)
{
    (void)t;
    const ch_sleigh *sl = &((const sleigh_data *)data)->sl;
    const double v = s[3] / sl->mass, w = s[4] / sl->inertia_contact;
    ds[0] = v * cos(s[2]);
    ds[1] = v * sin(s[2]);
    ds[2] = w;
    ds[3] = sl->mass * sl->offset * w * w;
    ds[4] = -sl->mass * sl->offset * v * w;
    return 0;
}

const ch_model ch_model_chaplygin_sleigh = {
    .name = "chaplygin_sleigh",
    .summary = "the Chaplygin sleigh: a knife edge with its centre of mass off the contact point",
    .keys = keys,
    .required_sections = required,
    .build = sleigh_build,
    .destroy = sleigh_destroy,
    .row = sleigh_row,
    .invariant_kept = sleigh_kept,
    .describe = sleigh_describe,
    .reference = sleigh_reference,
    .hand_rhs = sleigh_hand_rhs,
    .data_size = sizeof(sleigh_data)};
