/* The spherical pendulum as a model (include/chetayev/model.h, docs/models/
 * spherical_pendulum.md): [pendulum] mass, length, g; [initial] position (the rod's direction
 * from the pivot), velocity (the bob's); CSV columns x1..x3 (the unit direction), L1..L3 (the
 * angular momentum y about the pivot), energy, vertical_momentum, norm_error. No closed-form
 * reference (the general motion needs hyperelliptic quadratures). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "models.h"
#include "spherical_pendulum.h"

typedef struct sp_data {
    ch_spherical_pendulum p;
} sp_data;

static const ch_model_key keys[] = {
    {"pendulum", "mass", "m > 0; default 1"},
    {"pendulum", "length", "l > 0, pivot to bob; default 1"},
    {"pendulum", "g", "gravity along -z; default 9.81"},
    {"initial", "position", "direction of the rod from the pivot (normalised); default 1 0 0"},
    {"initial", "velocity", "the bob's velocity, perpendicular to the rod; default 0 0 0"},
    {NULL, NULL, NULL}};
static const char *const required[] = {"pendulum", NULL};
static const char *const columns[] = {"x1", "x2", "x3", "L1", "L2", "L3",
                                      "energy", "vertical_momentum", "norm_error"};

static void finish(sp_data *d, ch_model_instance *inst)
{
    inst->system = &d->p.system;
    inst->n_columns = (int)(sizeof columns / sizeof columns[0]);
    for (int i = 0; i < inst->n_columns; i++)
        inst->columns[i] = columns[i];
}

static ch_status sp_build(const ch_scene_text *t, ch_model_instance *inst, ch_error *err)
{
    sp_data *d = ch_calloc(1, sizeof *d);
    if (!d)
        return ch_error_set(err, CH_ENOMEM, "%s: out of memory", ch_scene_text_name(t));
    inst->data = d;
    double mass = 1.0, length = 1.0, g = 9.81;
    double position[3] = {1.0, 0.0, 0.0}, velocity[3] = {0.0, 0.0, 0.0};
    ch_status st = ch_scene_text_numbers(t, "pendulum", "mass", 1, &mass, err);
    if (!st)
        st = ch_scene_text_numbers(t, "pendulum", "length", 1, &length, err);
    if (!st)
        st = ch_scene_text_numbers(t, "pendulum", "g", 1, &g, err);
    if (!st)
        st = ch_scene_text_numbers(t, "initial", "position", 3, position, err);
    if (!st)
        st = ch_scene_text_numbers(t, "initial", "velocity", 3, velocity, err);
    if (st)
        return st;
    if (ch_spherical_pendulum_init(&d->p, mass, length, g, err) ||
        ch_spherical_pendulum_state(&d->p, position, velocity, inst->x0, inst->y0, err))
        return ch_scene_text_locate(t, err);
    const double r2 = position[0] * position[0] + position[1] * position[1] +
                      position[2] * position[2];
    if (fabs(r2 - 1.0) > 1e-12) /* reported as the quaternion is, beyond 1e-12 */
        snprintf(inst->notice, sizeof inst->notice,
                 "%s: position had length %.17g; normalised on load", ch_scene_text_name(t),
                 sqrt(r2));
    finish(d, inst);
    return CH_OK;
}

/* 60 degrees from the lowest point, swinging sideways: a bounded, non-planar motion. */
static ch_status sp_build_default(ch_model_instance *inst, ch_error *err)
{
    sp_data *d = ch_calloc(1, sizeof *d);
    if (!d)
        return ch_error_set(err, CH_ENOMEM, "out of memory");
    inst->data = d;
    const double position[3] = {0.8660254037844386, 0.0, -0.5}, velocity[3] = {0.0, 2.0, 0.0};
    ch_status st = ch_spherical_pendulum_init(&d->p, 1.0, 1.0, 9.81, err);
    if (!st)
        st = ch_spherical_pendulum_state(&d->p, position, velocity, inst->x0, inst->y0, err);
    if (!st)
        finish(d, inst);
    return st;
}

static void sp_destroy(void *data) { ch_free(data); }

static int sp_row(const void *data, double t, const double *x, const double *y, double *v)
{
    const sp_data *d = data;
    for (int i = 0; i < 3; i++) {
        v[i] = x[i];
        v[3 + i] = y[i];
    }
    return ch_system_invariants(&d->p.system, t, x, y, v + 6) != CH_OK;
}

static ch_model_keeping sp_kept(const void *data, int i, char *why, size_t len)
{
    (void)data;
    static const char *const reasons[] = {
        "H* has no explicit t dependence",
        "y3, the angular momentum about the vertical: gravity along -z has no moment about it",
        "the operators X_s x = e_s x x are tangent to the sphere; a method moves off it unless "
        "it is a group or projection method"};
    if (i < 0 || i > 2) {
        if (why && len)
            snprintf(why, len, "no invariant of index %d", i);
        return CH_MODEL_NOT_KEPT;
    }
    if (why && len)
        snprintf(why, len, "%s", reasons[i]);
    return CH_MODEL_KEPT;
}

static void sp_describe(const void *data, ch_model_print_fn print, void *ctx)
{
    const sp_data *d = data;
    char line[200];
    print(ctx, "terms: H* = |y|^2 / (2 m l^2) + m g l e3 . x, X_s x = e_s x x, "
               "c_rs^m = -epsilon_rsm");
    snprintf(line, sizeof line, "  m = %g, l = %g, g = %g: m l^2 = %g, m g l = %g", d->p.mass,
             d->p.length, d->p.g, d->p.moment, d->p.weight);
    print(ctx, line);
    print(ctx, "capabilities:");
    print(ctx, "  exp_action       yes (Rodrigues' rotation of x)");
    print(ctx, "  operator_action  yes (eta x x, in place of F eta)");
    print(ctx, "  mechanical split yes: H* = 1/2 y . y / (m l^2) + m g l x3");
    snprintf(line, sizeof line, "  pieces           %d with exact flows (generic kick and axes)",
             d->p.system.n_pieces);
    print(ctx, line);
}

/* dx = eta x x, dy = -(eta x y) - m g l x x e3 with eta = y / (m l^2): ch_system_rhs's
 * formula written out on s = (x, y). */
static int sp_hand_rhs(const void *data, double t, const double *s, double *ds)
{
    (void)t;
    const sp_data *d = data;
    const double *x = s, *y = s + 3, w = d->p.weight;
    const double e[3] = {d->p.inverse_moment * y[0], d->p.inverse_moment * y[1],
                         d->p.inverse_moment * y[2]};
    ds[0] = e[1] * x[2] - e[2] * x[1];
    ds[1] = e[2] * x[0] - e[0] * x[2];
    ds[2] = e[0] * x[1] - e[1] * x[0];
    ds[3] = -(e[1] * y[2] - e[2] * y[1]) - w * x[1];
    ds[4] = -(e[2] * y[0] - e[0] * y[2]) + w * x[0];
    ds[5] = -(e[0] * y[1] - e[1] * y[0]);
    return 0;
}

const ch_model ch_model_spherical_pendulum = {
    "spherical_pendulum",
    "a point mass on a rod about a fixed pivot in gravity: x on the unit sphere, so(3) acting",
    keys,
    required,
    sp_build,
    sp_destroy,
    sp_row,
    sp_kept,
    sp_describe,
    NULL,
    sp_hand_rhs,
    sp_build_default,
    sizeof(sp_data)};
