/* The gauge effect of the accelerating frame (Rumyantsev 1998, eqs. 2.2 and 2.9): df/dt added
 * to L* with f = M r_c . v0(t), v0(t) = velocity + int_0^t w0. The momenta change by X_s f,
 * the motion does not. Scene: [accelerating_frame] gauge = true, velocity.
 *
 * f = m . b with m = M r_c and b = v0 in body axes. For any vector u fixed in the frame,
 * X_s u_b = u_b x e_s, hence X_s (m . u_b) = (m x u_b)_s and
 * X_s X_m (m . u_b) = u_m m_s - delta_sm (m . u_b). At fixed x, db/dt is the body image of
 * a = w0 - omega x v0 (the frame turns under v0), so X_0 f = m . a_b and X_s X_0 f =
 * (m x a_b)_s. The cross product is formed in inertial axes, which keeps every formula exact
 * off |lambda| = 1 as well. */
#include <stdio.h>

#include "chetayev/quaternion.h"
#include "internal.h"
#include "rb_effect.h"

const ch_model_key ch_rb_effect_gauge_keys[] = {
    {"accelerating_frame", "gauge", "true: add df/dt, f = M r_c . v0, to L*; default false"},
    {"accelerating_frame", "velocity", "v0(0) with gauge = true; default 0 0 0"},
    {NULL, NULL, NULL}};

static ch_status gauge_read(const ch_scene_text *t, ch_scene *sc, ch_error *err)
{
    static const char *const acc = "accelerating_frame";
    ch_rb_accelerating_frame *a = &sc->frames.accelerating;
    ch_status st = ch_scene_text_bool(t, acc, "gauge", &a->gauge, err);
    if (!st)
        st = ch_scene_text_numbers(t, acc, "velocity", 3, a->velocity, err);
    if (!st && ch_scene_text_has(t, acc, NULL) && !a->gauge &&
        ch_scene_text_has(t, acc, "velocity"))
        st = ch_scene_text_fail(t, err, CH_EPARSE, acc, "velocity",
                                "is only used with gauge = true");
    return st;
}

static int gauge_enabled(const ch_rigid_body_params *p, const ch_rb_frames *f)
{
    (void)p;
    return f->accelerating.enabled && f->accelerating.gauge;
}

static void gauge_terms(const ch_rigid_body *rb, double t, const double *x, const ch_rb_eval *ev,
                        ch_rb_gauge *g)
{
    (void)x;
    const double *m = rb->mass_moment;
    double v0[3], a[3], b[3], ab[3];
    ch_rb_frame_velocity(rb, t, v0);
    ch_rb_frame_acceleration(rb, t, a);
    a[0] -= ev->omega[1] * v0[2] - ev->omega[2] * v0[1];
    a[1] -= ev->omega[2] * v0[0] - ev->omega[0] * v0[2];
    a[2] -= ev->omega[0] * v0[1] - ev->omega[1] * v0[0];
    ch_quat_rotate_inverse(ev->attitude, v0, b);
    ch_quat_rotate_inverse(ev->attitude, a, ab);
    double mb = ch_rb_dot3(m, b);
    ch_rb_add_cross(m, b, g->Xf);
    for (int s = 0; s < 3; s++)
        for (int j = 0; j < 3; j++)
            g->XXf[s * 3 + j] += b[j] * m[s] - (s == j ? mb : 0.0);
    g->X0f += ch_rb_dot3(m, ab);
    ch_rb_add_cross(m, ab, g->XX0f);
}

/* H* = K - X_0 f depends on t unless df/dt is constant along the motion; y . gamma shifts by
 * X f . gamma, which is zero only for a vertical v0. */
static ch_rb_keeping gauge_keeps(const ch_rigid_body *rb, int i, char *why, size_t len)
{
    static const double zeta[3] = {0.0, 0.0, 1.0};
    const ch_rb_accelerating_frame *af = &rb->frames.accelerating;
    const ch_rb_rotating_frame *rf = &rb->frames.rotating;
    const int massive = ch_rb_norm3(rb->mass_moment) > 0.0;
    ch_rb_say(why, len, "%s", "");
    if (!massive)
        return CH_RB_KEPT;
    const int w0_zero = ch_rb_norm3(af->acceleration) == 0.0 && af->amplitude == 0.0;
    if (i == CH_RB_ENERGY &&
        (!w0_zero || (rf->enabled && !ch_rb_parallel(af->velocity, ch_rb_frame_axis(rb))))) {
        ch_rb_say(why, len,
                  "the gauge makes H* = K - X_0 f depend on t (f = M r_c . v0(t)); K, the H* of "
                  "this scene without the gauge, is kept, and the motion (x, eta) is the same");
        return CH_RB_NOT_KEPT;
    }
    if (i == CH_RB_AREA && !ch_rb_parallel(af->velocity, zeta)) {
        ch_rb_say(why, len,
                  "the gauge shifts y by X f = M r_c x v0_b, which has a vertical component when "
                  "v0 is not vertical (Y . gamma is kept instead)");
        return CH_RB_NOT_KEPT;
    }
    return CH_RB_KEPT;
}

const ch_rb_effect ch_rb_effect_gauge = {
    "gauge",
    "H*(y) = K(y - X f) - X_0 f, f = M r_c . v0(t) (adds df/dt to L*)",
    gauge_read,
    gauge_enabled,
    NULL,
    NULL,
    NULL,
    NULL,
    gauge_terms,
    gauge_keeps};
