/* The accelerating-frame effect (Rumyantsev 1998, sec. 2, eq. 2.10): the fixed point O moves
 * with the absolute acceleration w0(t) = acceleration + amplitude cos(frequency t) axis
 * (inertial axes). The term -M r_c . w0 of U* is +M r_c . w0_b in H*; like gravity,
 * X_s V = (M r_c x w0_b)_s. Scene: [accelerating_frame] acceleration, or amplitude and
 * frequency (and axis); its gauge and velocity keys belong to the gauge effect. */
#include <stdio.h>

#include "chetayev/quaternion.h"
#include "internal.h"
#include "rb_effect.h"

const ch_model_key ch_rb_effect_accelerating_frame_keys[] = {
    {"accelerating_frame", "acceleration", "constant part of w0 (inertial axes)"},
    {"accelerating_frame", "amplitude", "harmonic part a cos(Omega t) of w0"},
    {"accelerating_frame", "frequency", "Omega > 0 with amplitude"},
    {"accelerating_frame", "axis", "direction of the harmonic part; default 0 0 1"},
    {NULL, NULL, NULL}};

/* Which keys go together, each reported at the line of the key. */
static ch_status accelerating_read(const ch_scene_text *t, ch_scene *sc, ch_error *err)
{
    static const char *const acc = "accelerating_frame";
    ch_rb_accelerating_frame *a = &sc->frames.accelerating;
    a->enabled = ch_scene_text_has(t, acc, NULL);
    ch_status st = ch_scene_text_numbers(t, acc, "acceleration", 3, a->acceleration, err);
    if (!st)
        st = ch_scene_text_numbers(t, acc, "amplitude", 1, &a->amplitude, err);
    if (!st)
        st = ch_scene_text_numbers(t, acc, "frequency", 1, &a->frequency, err);
    if (!st)
        st = ch_scene_text_numbers(t, acc, "axis", 3, a->axis, err);
    if (st || !a->enabled)
        return st;
    const int amplitude = ch_scene_text_has(t, acc, "amplitude");
    if (!amplitude && !ch_scene_text_has(t, acc, "acceleration"))
        return ch_scene_text_fail(t, err, CH_EPARSE, acc, "",
                                  "needs 'acceleration' (constant w0) or 'amplitude' and "
                                  "'frequency' (harmonic w0)");
    if (amplitude && !ch_scene_text_has(t, acc, "frequency"))
        return ch_scene_text_fail(t, err, CH_EPARSE, acc, "amplitude",
                                  "needs 'frequency' as well");
    if (!amplitude && ch_scene_text_has(t, acc, "frequency"))
        return ch_scene_text_fail(t, err, CH_EPARSE, acc, "frequency",
                                  "is only used with 'amplitude'");
    if (!amplitude && ch_scene_text_has(t, acc, "axis"))
        return ch_scene_text_fail(t, err, CH_EPARSE, acc, "axis",
                                  "is only used with 'amplitude'");
    return CH_OK;
}

static int accelerating_enabled(const ch_rigid_body_params *p, const ch_rb_frames *f)
{
    (void)p;
    return f->accelerating.enabled != 0;
}

static ch_status accelerating_check(const ch_rigid_body_params *p, const ch_rb_frames *f,
                                    ch_error *err)
{
    (void)p;
    const ch_rb_accelerating_frame *a = &f->accelerating;
    if (!ch_rb_finite3(a->acceleration) || !isfinite(a->amplitude) || !isfinite(a->frequency) ||
        !ch_rb_finite3(a->axis) || !ch_rb_finite3(a->velocity))
        return ch_error_set_at(err, CH_ENONFINITE, "accelerating_frame",
                               "accelerating frame: a parameter is not finite");
    if (a->amplitude != 0.0 && !(a->frequency > 0.0))
        return ch_error_set_at(err, CH_EINVAL, "accelerating_frame.frequency",
                               "accelerating frame: frequency = %g must be positive with a "
                               "harmonic amplitude",
                               a->frequency);
    if (a->amplitude != 0.0 && ch_rb_norm3(a->axis) == 0.0)
        return ch_error_set_at(err, CH_EINVAL, "accelerating_frame.axis",
                               "accelerating frame: the harmonic axis is zero");
    return CH_OK;
}

static void accelerating_setup(ch_rigid_body *rb)
{
    const ch_rb_accelerating_frame *af = &rb->frames.accelerating;
    if (af->amplitude != 0.0) {
        double n = ch_rb_norm3(af->axis);
        for (int i = 0; i < 3; i++)
            rb->harmonic_axis[i] = af->axis[i] / n;
    }
}

void ch_rb_frame_acceleration(const ch_rigid_body *rb, double t, double w0[3])
{
    const ch_rb_accelerating_frame *f = &rb->frames.accelerating;
    double c = f->amplitude != 0.0 ? f->amplitude * cos(f->frequency * t) : 0.0;
    for (int i = 0; i < 3; i++)
        w0[i] = f->acceleration[i] + c * rb->harmonic_axis[i];
}

void ch_rb_frame_velocity(const ch_rigid_body *rb, double t, double v0[3])
{
    const ch_rb_accelerating_frame *f = &rb->frames.accelerating;
    double c = f->amplitude != 0.0 ? f->amplitude / f->frequency * sin(f->frequency * t) : 0.0;
    for (int i = 0; i < 3; i++)
        v0[i] = f->velocity[i] + t * f->acceleration[i] + c * rb->harmonic_axis[i];
}

static void accelerating_potential(const ch_rigid_body *rb, double t, const double *x,
                                   const ch_rb_eval *ev, double *V, double *XV)
{
    (void)x;
    double w0[3], wb[3];
    ch_rb_frame_acceleration(rb, t, w0);
    ch_quat_rotate_inverse(ev->attitude, w0, wb);
    *V += ch_rb_dot3(rb->mass_moment, wb);
    ch_rb_add_cross(rb->mass_moment, wb, XV);
}

/* A harmonic w0, or a constant one that turns in a rotating frame, makes V depend on t; a
 * horizontal w0 has a moment about the vertical. */
static ch_rb_keeping accelerating_keeps(const ch_rigid_body *rb, int i, char *why, size_t len)
{
    static const double zeta[3] = {0.0, 0.0, 1.0};
    const ch_rb_accelerating_frame *af = &rb->frames.accelerating;
    const int massive = ch_rb_norm3(rb->mass_moment) > 0.0;
    ch_rb_say(why, len, "%s", "");
    if (i == CH_RB_ENERGY && massive) {
        if (af->amplitude != 0.0) {
            ch_rb_say(why, len,
                      "H* depends explicitly on t: w0 is harmonic in t, and so is M r_c . w0_b");
            return CH_RB_NOT_KEPT;
        }
        if (rb->frames.rotating.enabled &&
            !ch_rb_parallel(af->acceleration, ch_rb_frame_axis(rb))) {
            ch_rb_say(why, len,
                      "H* depends explicitly on t: w0 is not along the frame axis: it turns in "
                      "the frame, so M r_c . w0_b depends on t");
            return CH_RB_NOT_KEPT;
        }
    }
    if (i == CH_RB_ENERGY)
        ch_rb_say(why, len, " (with the acceleration's potential M r_c . w0_b)");
    if (i == CH_RB_AREA && massive) {
        const int vertical = ch_rb_parallel(af->acceleration, zeta) &&
                             (af->amplitude == 0.0 || ch_rb_parallel(rb->harmonic_axis, zeta));
        if (!vertical) {
            ch_rb_say(why, len,
                      "w0 has a horizontal part: the moment of the inertial force -M w0 about O "
                      "has a vertical component");
            return CH_RB_NOT_KEPT;
        }
    }
    return CH_RB_KEPT;
}

const ch_rb_effect ch_rb_effect_accelerating_frame = {
    "accelerating_frame",
    "H* += M r_c . w0_b(t) (the term -M r_c . w0 of U*, w0 in body axes)",
    accelerating_read,
    accelerating_enabled,
    accelerating_check,
    accelerating_setup,
    accelerating_potential,
    NULL,
    NULL,
    accelerating_keeps};
