/* The gravity effect (Rumyantsev 1998, eqs. 1.5-1.7): uniform gravity g along -zeta of the
 * inertial frame, V = M g r_c . gamma with gamma the upward vertical in body axes, and
 * X_s V = (M g r_c x gamma)_s. Scene: [gravity] g (the section enables it). */
#include <stdio.h>

#include "internal.h"
#include "rb_effect.h"

const ch_model_key ch_rb_effect_gravity_keys[] = {
    {"gravity", "g", "the section enables gravity along -zeta; g default 9.81"},
    {NULL, NULL, NULL}};

static ch_status gravity_read(const ch_scene_text *t, ch_scene *sc, ch_error *err)
{
    sc->body.gravity = ch_scene_text_has(t, "gravity", NULL);
    return ch_scene_text_numbers(t, "gravity", "g", 1, &sc->body.g, err);
}

static int gravity_enabled(const ch_rigid_body_params *p, const ch_rb_frames *f)
{
    (void)f;
    return p->gravity != 0;
}

static void gravity_setup(ch_rigid_body *rb)
{
    const ch_rigid_body_params *p = &rb->params;
    for (int i = 0; i < 3; i++)
        rb->weight_moment[i] = p->mass * p->g * p->center_of_mass[i];
}

static void gravity_potential(const ch_rigid_body *rb, double t, const double *x,
                              const ch_rb_eval *ev, double *V, double *XV)
{
    (void)t;
    (void)x;
    const double *w = rb->weight_moment, *g = ev->gamma;
    *V += w[0] * g[0] + w[1] * g[1] + w[2] * g[2];
    XV[0] += w[1] * g[2] - w[2] * g[1];
    XV[1] += w[2] * g[0] - w[0] * g[2];
    XV[2] += w[0] * g[1] - w[1] * g[0];
}

/* The vertical is fixed in the inertial frame: seen from a frame that turns about another
 * axis, gravity turns, and V depends on t. Gravity has no moment about the vertical. */
static ch_rb_keeping gravity_keeps(const ch_rigid_body *rb, int i, char *why, size_t len)
{
    static const double zeta[3] = {0.0, 0.0, 1.0};
    ch_rb_say(why, len, "%s", "");
    if (i == CH_RB_ENERGY && rb->frames.rotating.enabled &&
        ch_rb_norm3(rb->weight_moment) > 0.0 && !ch_rb_parallel(ch_rb_frame_axis(rb), zeta)) {
        ch_rb_say(why, len,
                  "H* depends explicitly on t: the frame axis is not vertical: gravity turns in "
                  "the frame, so M g r_c . gamma depends on t");
        return CH_RB_NOT_KEPT;
    }
    return CH_RB_KEPT;
}

const ch_rb_effect ch_rb_effect_gravity = {
    "gravity",
    "H* += M g r_c . gamma (gamma: the upward inertial vertical in body axes)",
    gravity_read,
    gravity_enabled,
    NULL,
    gravity_setup,
    gravity_potential,
    NULL,
    NULL,
    gravity_keeps};
