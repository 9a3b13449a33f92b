/* The rotating-frame effect (Rumyantsev 1998, sec. 2, eq. 2.10): the motion relative to a frame
 * turning about O with omega(t) = omega + angular_acceleration t about a fixed axis. Scene:
 * [rotating_frame] omega (required), angular_acceleration (along omega).
 *
 * Lambda = 1/2 (eta + omega_b) . I (eta + omega_b) + U gives y = I (eta + omega_b) and
 * H* = 1/2 y . Iinv y - y . omega_b - U: the Coriolis and centrifugal terms of seed 2.10 in
 * one. X_s omega_b = omega_b x e_s (X_s turns the body axes), so X_s (-y . omega_b) =
 * (omega_b x y)_s. */
#include <stdio.h>

#include "chetayev/quaternion.h"
#include "internal.h"
#include "rb_effect.h"

const ch_model_key ch_rb_effect_rotating_frame_keys[] = {
    {"rotating_frame", "omega", "the frame's angular velocity at t = 0 (required)"},
    {"rotating_frame", "angular_acceleration", "along omega; default 0 0 0"},
    {NULL, NULL, NULL}};

static ch_status rotating_read(const ch_scene_text *t, ch_scene *sc, ch_error *err)
{
    static const char *const sec = "rotating_frame";
    ch_rb_rotating_frame *r = &sc->frames.rotating;
    r->enabled = ch_scene_text_has(t, sec, NULL);
    ch_status st = ch_scene_text_numbers(t, sec, "omega", 3, r->omega, err);
    if (!st)
        st = ch_scene_text_numbers(t, sec, "angular_acceleration", 3, r->angular_acceleration,
                                   err);
    if (!st && r->enabled && !ch_scene_text_has(t, sec, "omega"))
        st = ch_scene_text_fail(t, err, CH_EPARSE, sec, "", "missing key 'omega'");
    return st;
}

static int rotating_enabled(const ch_rigid_body_params *p, const ch_rb_frames *f)
{
    (void)p;
    return f->rotating.enabled != 0;
}

static ch_status rotating_check(const ch_rigid_body_params *p, const ch_rb_frames *f,
                                ch_error *err)
{
    (void)p;
    const ch_rb_rotating_frame *r = &f->rotating;
    if (!ch_rb_finite3(r->omega) || !ch_rb_finite3(r->angular_acceleration))
        return ch_error_set_at(err, CH_ENONFINITE,
                               ch_rb_finite3(r->omega) ? "rotating_frame.angular_acceleration"
                                                       : "rotating_frame.omega",
                               "rotating frame: omega or angular_acceleration is not finite");
    if (ch_rb_norm3(r->omega) == 0.0 && ch_rb_norm3(r->angular_acceleration) == 0.0)
        return ch_error_set_at(err, CH_EINVAL, "rotating_frame.omega",
                               "rotating frame: omega and angular_acceleration are both zero "
                               "(the frame does not turn)");
    if (!ch_rb_parallel(r->omega, r->angular_acceleration))
        return ch_error_set_at(err, CH_EINVAL, "rotating_frame.angular_acceleration",
                               "rotating frame: angular_acceleration (%g %g %g) is not along "
                               "omega (%g %g %g); the frame's axis must stay fixed",
                               r->angular_acceleration[0], r->angular_acceleration[1],
                               r->angular_acceleration[2], r->omega[0], r->omega[1],
                               r->omega[2]);
    return CH_OK;
}

static void rotating_hamiltonian(const ch_rigid_body *rb, double t, const double *x,
                                 const double *y, const ch_rb_eval *ev, double *H, double *eta,
                                 double *XH)
{
    (void)rb;
    (void)t;
    double wb[3];
    ch_quat_rotate_inverse(x, ev->omega, wb);
    *H -= ch_rb_dot3(y, wb);
    for (int i = 0; i < 3; i++)
        eta[i] -= wb[i];
    ch_rb_add_cross(wb, y, XH);
}

/* The exact flow of the piece -y . omega_b alone: eta = -omega_b and dy/dt = y x eta -
 * omega_b x y = 0, so y stays and lambda' = -1/2 lambda (x) omega_b = -1/2 omega (x) lambda:
 * lambda <- exp(-h omega) (x) lambda, a turn of the body about the frame axis seen from the
 * frame. omega is taken at the piece's time t (for a frame with angular acceleration this is
 * the exact flow in the extended phase space where another piece carries the clock). */
int ch_rb_piece_frame(void *ctx, const ch_piece *piece, double t, double h, double *x,
                      double *y)
{
    (void)piece;
    (void)y;
    ch_rigid_body *rb = ctx;
    const ch_rb_rotating_frame *f = &rb->frames.rotating;
    double th[3], q[4];
    for (int i = 0; i < 3; i++)
        th[i] = -h * (f->omega[i] + t * f->angular_acceleration[i]);
    ch_quat_exp(th, q);
    ch_quat_mul(q, x, x);
    for (int e = 0; e < rb->n_effects; e++)
        if (rb->effects[e] == &ch_rb_effect_rotating_frame && rb->count_effects)
            rb->effect_calls[e]++;
    return 0;
}

/* A changing angular velocity makes -y . omega_b depend on t; the vertical angular momentum
 * is an integral of the relative motion too only when the frame turns about the vertical. */
static ch_rb_keeping rotating_keeps(const ch_rigid_body *rb, int i, char *why, size_t len)
{
    static const double zeta[3] = {0.0, 0.0, 1.0};
    const ch_rb_rotating_frame *rf = &rb->frames.rotating;
    ch_rb_say(why, len, "%s", "");
    if (i == CH_RB_ENERGY) {
        if (ch_rb_norm3(rf->angular_acceleration) > 0.0) {
            ch_rb_say(why, len,
                      "H* depends explicitly on t: the frame's angular velocity changes "
                      "(angular_acceleration), so -y . omega_b depends on t");
            return CH_RB_NOT_KEPT;
        }
        ch_rb_say(why, len, ": the Jacobi integral T_r - omega_b . I omega_b / 2 + V of the "
                            "steadily rotating frame");
    } else if (i == CH_RB_AREA) {
        ch_rb_say(why, len, "%s",
                  ch_rb_parallel(ch_rb_frame_axis(rb), zeta)
                      ? "; the frame axis is vertical, so it is an integral of the relative "
                        "motion too"
                      : "; the frame axis is not vertical, so gamma turns in the frame and "
                        "y . gamma depends explicitly on t");
    }
    return CH_RB_KEPT;
}

const ch_rb_effect ch_rb_effect_rotating_frame = {
    "rotating_frame",
    "H* += -y . omega_b (omega_b = lambda^-1 omega(t) lambda: Coriolis and centrifugal terms)",
    rotating_read,
    rotating_enabled,
    rotating_check,
    NULL,
    NULL,
    rotating_hamiltonian,
    NULL,
    rotating_keeps};
