/* The heavy rigid body with a fixed point in Rodrigues-Hamilton parameters (Rumyantsev 1998,
 * sec. 1): operators (1.4), structure constants c_12^3 = c_23^1 = c_31^2 = 1, H* as after
 * (1.6), composed from the effects the parameters enable: gravity and, for relative motion in a
 * moving frame (sec. 2), the rotating frame's, the accelerating origin's and the gauge's terms
 * from (2.2)-(2.10); the derivations are beside each effect. Kovalevskaya's integral: Kowalevski,
 * Acta Math. 12 (1889) 177-232, here |(p + i q)^2 - (M g / C)(x0 + i y0)(g1 + i g2)|^2. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/pieces.h"
#include "chetayev/quaternion.h"
#include "internal.h"
#include "rb_effect.h"

/* so(3): c_rs^m = epsilon_rsm, index (r*3 + s)*3 + m. */
static const double so3_structure[27] = {
    /* r=0 */ 0, 0, 0, /* s=1 */ 0, 0, 1, /* s=2 */ 0, -1, 0,
    /* r=1 */ 0, 0, -1, 0, 0, 0, 1, 0, 0,
    /* r=2 */ 0, 1, 0, -1, 0, 0, 0, 0, 0};

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* out += a x b */
static void add_cross(const double a[3], const double b[3], double out[3])
{
    out[0] += a[1] * b[2] - a[2] * b[1];
    out[1] += a[2] * b[0] - a[0] * b[2];
    out[2] += a[0] * b[1] - a[1] * b[0];
}

/* ---- gravity ------------------------------------------------------------------------- */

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

const ch_rb_effect ch_rb_effect_gravity = {
    "gravity", "H* += M g r_c . gamma (gamma: the upward inertial vertical in body axes)",
    gravity_potential, NULL, NULL};

/* ---- rotating frame ------------------------------------------------------------------ */

/* Lambda = 1/2 (eta + omega_b) . I (eta + omega_b) + U gives y = I (eta + omega_b) and
 * H* = 1/2 y . Iinv y - y . omega_b - U: the Coriolis and centrifugal terms of seed 2.10 in
 * one. X_s omega_b = omega_b x e_s (X_s turns the body axes), so X_s (-y . omega_b) =
 * (omega_b x y)_s. */
static void rotating_hamiltonian(const ch_rigid_body *rb, double t, const double *x,
                                 const double *y, const ch_rb_eval *ev, double *H, double *eta,
                                 double *XH)
{
    (void)rb;
    (void)t;
    double wb[3];
    ch_quat_rotate_inverse(x, ev->omega, wb);
    *H -= dot3(y, wb);
    for (int i = 0; i < 3; i++)
        eta[i] -= wb[i];
    add_cross(wb, y, XH);
}

const ch_rb_effect ch_rb_effect_rotating_frame = {
    "rotating_frame",
    "H* += -y . omega_b (omega_b = lambda^-1 omega(t) lambda: Coriolis and centrifugal terms)",
    NULL, rotating_hamiltonian, NULL};

/* ---- accelerating frame -------------------------------------------------------------- */

/* w0(t) in inertial axes. */
static void frame_acceleration(const ch_rigid_body *rb, double t, double w0[3])
{
    const ch_rb_accelerating_frame *f = &rb->frames.accelerating;
    double c = f->amplitude != 0.0 ? f->amplitude * cos(f->frequency * t) : 0.0;
    for (int i = 0; i < 3; i++)
        w0[i] = f->acceleration[i] + c * rb->harmonic_axis[i];
}

/* v0(t) = v0(0) + int_0^t w0 in inertial axes. */
static void frame_velocity(const ch_rigid_body *rb, double t, double v0[3])
{
    const ch_rb_accelerating_frame *f = &rb->frames.accelerating;
    double c = f->amplitude != 0.0 ? f->amplitude / f->frequency * sin(f->frequency * t) : 0.0;
    for (int i = 0; i < 3; i++)
        v0[i] = f->velocity[i] + t * f->acceleration[i] + c * rb->harmonic_axis[i];
}

/* -M r_c . w0 in U* is +M r_c . w0_b in H*; like gravity, X_s V = (M r_c x w0_b)_s. */
static void accelerating_potential(const ch_rigid_body *rb, double t, const double *x,
                                   const ch_rb_eval *ev, double *V, double *XV)
{
    (void)x;
    double w0[3], wb[3];
    frame_acceleration(rb, t, w0);
    ch_quat_rotate_inverse(ev->attitude, w0, wb);
    *V += dot3(rb->mass_moment, wb);
    add_cross(rb->mass_moment, wb, XV);
}

const ch_rb_effect ch_rb_effect_accelerating_frame = {
    "accelerating_frame", "H* += M r_c . w0_b(t) (the term -M r_c . w0 of U*, w0 in body axes)",
    accelerating_potential, NULL, NULL};

/* f = m . b with m = M r_c and b = v0 in body axes. For any vector u fixed in the frame,
 * X_s u_b = u_b x e_s, hence X_s (m . u_b) = (m x u_b)_s and
 * X_s X_m (m . u_b) = u_m m_s - delta_sm (m . u_b). At fixed x, db/dt is the body image of
 * a = w0 - omega x v0 (the frame turns under v0), so X_0 f = m . a_b and X_s X_0 f =
 * (m x a_b)_s. The cross product is formed in inertial axes, which keeps every formula exact
 * off |lambda| = 1 as well. */
static void gauge_terms(const ch_rigid_body *rb, double t, const double *x, const ch_rb_eval *ev,
                        ch_rb_gauge *g)
{
    (void)x;
    const double *m = rb->mass_moment;
    double v0[3], a[3], b[3], ab[3];
    frame_velocity(rb, t, v0);
    frame_acceleration(rb, t, a);
    a[0] -= ev->omega[1] * v0[2] - ev->omega[2] * v0[1];
    a[1] -= ev->omega[2] * v0[0] - ev->omega[0] * v0[2];
    a[2] -= ev->omega[0] * v0[1] - ev->omega[1] * v0[0];
    ch_quat_rotate_inverse(ev->attitude, v0, b);
    ch_quat_rotate_inverse(ev->attitude, a, ab);
    double mb = dot3(m, b);
    add_cross(m, b, g->Xf);
    for (int s = 0; s < 3; s++)
        for (int j = 0; j < 3; j++)
            g->XXf[s * 3 + j] += b[j] * m[s] - (s == j ? mb : 0.0);
    g->X0f += dot3(m, ab);
    add_cross(m, ab, g->XX0f);
}

const ch_rb_effect ch_rb_effect_gauge = {
    "gauge", "H*(y) = K(y - X f) - X_0 f, f = M r_c . v0(t) (adds df/dt to L*)", NULL, NULL,
    gauge_terms};

/* ---- callbacks of the system --------------------------------------------------------- */

static int rb_operators(void *ctx, double t, const double *l, double *F, double *F0)
{
    (void)ctx;
    (void)t;
    (void)F0;
    /* X_s x = 1/2 lambda (x) e_s: rows i = 0..3, columns s = 1..3 (seed 1.3-1.4). */
    F[0] = -0.5 * l[1], F[1] = -0.5 * l[2], F[2] = -0.5 * l[3];
    F[3] = 0.5 * l[0], F[4] = -0.5 * l[3], F[5] = 0.5 * l[2];
    F[6] = 0.5 * l[3], F[7] = 0.5 * l[0], F[8] = -0.5 * l[1];
    F[9] = -0.5 * l[2], F[10] = 0.5 * l[1], F[11] = 0.5 * l[0];
    return 0;
}

/* sum_s eta_s X_s lambda = 1/2 lambda (x) (0, eta): rb_operators' F times eta, written out
 * with the same products and sums in the same order (so the same bits as F eta). */
static int rb_operator_action(void *ctx, double t, const double *l, const double *e,
                              double *dx)
{
    (void)ctx;
    (void)t;
    dx[0] = ((0.0 + (-0.5 * l[1]) * e[0]) + (-0.5 * l[2]) * e[1]) + (-0.5 * l[3]) * e[2];
    dx[1] = ((0.0 + (0.5 * l[0]) * e[0]) + (-0.5 * l[3]) * e[1]) + (0.5 * l[2]) * e[2];
    dx[2] = ((0.0 + (0.5 * l[3]) * e[0]) + (0.5 * l[0]) * e[1]) + (-0.5 * l[1]) * e[2];
    dx[3] = ((0.0 + (-0.5 * l[2]) * e[0]) + (0.5 * l[1]) * e[1]) + (0.5 * l[0]) * e[2];
    return 0;
}

void ch_rigid_body_frame_attitude(const ch_rigid_body *rb, double t, double q[4])
{
    q[0] = 1.0;
    q[1] = q[2] = q[3] = 0.0;
    if (!rb || !rb->frames.rotating.enabled)
        return;
    const ch_rb_rotating_frame *f = &rb->frames.rotating;
    double th[3];
    for (int i = 0; i < 3; i++)
        th[i] = t * (f->omega[i] + 0.5 * t * f->angular_acceleration[i]);
    ch_quat_exp(th, q);
}

/* The shared values of one evaluation: the frame's motion only when a frame rotates. */
static void rb_prepare(const ch_rigid_body *rb, double t, const double *x, ch_rb_eval *ev)
{
    if (rb->frames.rotating.enabled) {
        const ch_rb_rotating_frame *f = &rb->frames.rotating;
        double q[4];
        ch_rigid_body_frame_attitude(rb, t, q);
        ch_quat_mul(q, x, ev->attitude);
        for (int i = 0; i < 3; i++)
            ev->omega[i] = f->omega[i] + t * f->angular_acceleration[i];
    } else {
        for (int i = 0; i < 4; i++)
            ev->attitude[i] = x[i];
        ev->omega[0] = ev->omega[1] = ev->omega[2] = 0.0;
    }
    ch_quat_vertical(ev->attitude, ev->gamma);
}

static int rb_potential(void *ctx, double t, const double *x, double *V, double *XV)
{
    ch_rigid_body *rb = ctx;
    ch_rb_eval ev;
    rb_prepare(rb, t, x, &ev);
    *V = 0.0;
    XV[0] = XV[1] = XV[2] = 0.0;
    for (int e = 0; e < rb->n_effects; e++) {
        if (!rb->effects[e]->potential)
            continue; /* only the potential terms: this is V of H* = T + V + (the rest) */
        if (rb->count_effects)
            rb->effect_calls[e]++;
        rb->effects[e]->potential(rb, t, x, &ev, V, XV);
    }
    return 0;
}

/* H*, eta and X_s H* from every active effect; calls (one counter per effect) may be NULL. */
static void rb_evaluate(const ch_rigid_body *rb, unsigned long *calls, double t, const double *x,
                        const double *y, double *H, double *eta, double *XH)
{
    const double *Iinv = rb->inverse_inertia;
    if (rb->n_effects == 0) {
        eta[0] = Iinv[0] * y[0];
        eta[1] = Iinv[4] * y[1];
        eta[2] = Iinv[8] * y[2];
        *H = 0.5 * (eta[0] * y[0] + eta[1] * y[1] + eta[2] * y[2]);
        XH[0] = XH[1] = XH[2] = 0.0;
        return;
    }
    ch_rb_eval ev;
    rb_prepare(rb, t, x, &ev);
    ch_rb_gauge g;
    int gauged = 0;
    double Y[3] = {y[0], y[1], y[2]};
    for (int e = 0; e < rb->n_effects; e++)
        if (rb->effects[e]->gauge) {
            if (!gauged)
                memset(&g, 0, sizeof g);
            gauged = 1;
            rb->effects[e]->gauge(rb, t, x, &ev, &g);
        }
    if (gauged)
        for (int i = 0; i < 3; i++)
            Y[i] = y[i] - g.Xf[i];
    eta[0] = Iinv[0] * Y[0];
    eta[1] = Iinv[4] * Y[1];
    eta[2] = Iinv[8] * Y[2];
    double h = 0.5 * (eta[0] * Y[0] + eta[1] * Y[1] + eta[2] * Y[2]);
    XH[0] = XH[1] = XH[2] = 0.0;
    for (int e = 0; e < rb->n_effects; e++) {
        const ch_rb_effect *eff = rb->effects[e];
        if (calls)
            calls[e]++;
        if (eff->potential)
            eff->potential(rb, t, x, &ev, &h, XH);
        if (eff->hamiltonian)
            eff->hamiltonian(rb, t, x, Y, &ev, &h, eta, XH);
    }
    /* H*(t, x, y) = K(t, x, y - X f) - X_0 f: X_s acts on K through Y as well. */
    if (gauged) {
        h -= g.X0f;
        for (int s = 0; s < 3; s++)
            XH[s] -= eta[0] * g.XXf[s * 3] + eta[1] * g.XXf[s * 3 + 1] +
                     eta[2] * g.XXf[s * 3 + 2] + g.XX0f[s];
    }
    *H = h;
}

static int rb_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                          double *eta, double *XH)
{
    ch_rigid_body *rb = ctx;
    rb_evaluate(rb, rb->count_effects ? rb->effect_calls : NULL, t, x, y, H, eta, XH);
    return 0;
}

/* The heavy top in the inertial frame, gravity its only effect: what rb_evaluate computes for
 * that list, written out (the same operations in the same order, so the same bits: test_system
 * compares the two), because this is the flagship's hot path. */
static int rb_hamiltonian_gravity(void *ctx, double t, const double *x, const double *y,
                                  double *H, double *eta, double *XH)
{
    (void)t;
    ch_rigid_body *rb = ctx;
    const double *Iinv = rb->inverse_inertia, *w = rb->weight_moment;
    double g[3];
    if (rb->count_effects)
        rb->effect_calls[0]++;
    ch_quat_vertical(x, g);
    eta[0] = Iinv[0] * y[0];
    eta[1] = Iinv[4] * y[1];
    eta[2] = Iinv[8] * y[2];
    double h = 0.5 * (eta[0] * y[0] + eta[1] * y[1] + eta[2] * y[2]);
    h += w[0] * g[0] + w[1] * g[1] + w[2] * g[2];
    XH[0] = 0.0 + (w[1] * g[2] - w[2] * g[1]);
    XH[1] = 0.0 + (w[2] * g[0] - w[0] * g[2]);
    XH[2] = 0.0 + (w[0] * g[1] - w[1] * g[0]);
    *H = h;
    return 0;
}

int ch_rb_hamiltonian_by_effects(void *ctx, double t, const double *x, const double *y,
                                 double *H, double *eta, double *XH)
{
    return rb_hamiltonian(ctx, t, x, y, H, eta, XH);
}

/* ---- the rotating frame's splitting piece ---------------------------------------------- */

/* The exact flow of the piece -y . omega_b alone: eta = -omega_b and dy/dt = y x eta -
 * omega_b x y = 0, so y stays and lambda' = -1/2 lambda (x) omega_b = -1/2 omega (x) lambda:
 * lambda <- exp(-h omega) (x) lambda, a turn of the body about the frame axis seen from the
 * frame. omega is taken at the piece's time t (for a frame with angular acceleration this is
 * the exact flow in the extended phase space where another piece carries the clock). */
static int rb_piece_frame(void *ctx, const ch_piece *piece, double t, double h, double *x,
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

static int rb_exp_action(void *ctx, const double *xi, const double *x, double *x_out)
{
    (void)ctx;
    ch_quat_exp_action(xi, x, x_out);
    return 0;
}

static int rb_constraints(void *ctx, const double *x, double *res)
{
    (void)ctx;
    res[0] = ch_quat_norm2(x) - 1.0;
    return 0;
}

static int rb_project(void *ctx, const double *xin, double *x);

static int rb_project_inplace(void *ctx, double *x) { return rb_project(ctx, x, x); }

static int rb_project(void *ctx, const double *xin, double *x)
{
    (void)ctx;
    double n = sqrt(ch_quat_norm2(xin));
    if (!(n > 0.0))
        return 1;
    for (int i = 0; i < 4; i++)
        x[i] = xin[i] / n;
    return 0;
}

static int rb_invariants(void *ctx, double t, const double *x, const double *y, double *v)
{
    ch_rigid_body *rb = ctx;
    double H, eta[3], XH[3], g[3], attitude[4];
    rb_hamiltonian(ctx, t, x, y, &H, eta, XH);
    /* gamma is the inertial vertical: in a rotating frame it turns with the frame. */
    if (rb->frames.rotating.enabled) {
        ch_rigid_body_frame_attitude(rb, t, attitude);
        ch_quat_mul(attitude, x, attitude);
        ch_quat_vertical(attitude, g);
    } else {
        ch_quat_vertical(x, g);
    }
    v[CH_RB_ENERGY] = H;
    v[CH_RB_AREA] = y[0] * g[0] + y[1] * g[1] + y[2] * g[2];
    v[CH_RB_NORM] = ch_quat_norm2(x) - 1.0;
    v[CH_RB_GAMMA_NORM] = g[0] * g[0] + g[1] * g[1] + g[2] * g[2] - 1.0;
    int i = CH_RB_GAMMA_NORM + 1;
    if (rb->cases & CH_RB_LAGRANGE)
        v[i++] = y[2];
    if (rb->cases & CH_RB_KOVALEVSKAYA) {
        const double *I = rb->params.inertia;
        double p = y[0] / I[0], q = y[1] / I[1];
        double kappa = rb->params.mass * rb->kovalevskaya_g / I[2];
        double c0 = rb->params.center_of_mass[0], c1 = rb->params.center_of_mass[1];
        /* xi^2 - kappa c Gamma with xi = p + i q, c = x0 + i y0, Gamma = g1 + i g2 */
        double re = p * p - q * q - kappa * (c0 * g[0] - c1 * g[1]);
        double im = 2.0 * p * q - kappa * (c0 * g[1] + c1 * g[0]);
        v[i++] = re * re + im * im;
    }
    return 0;
}

static int near(double a, double b) { return fabs(a - b) <= 1e-12 * (fabs(a) + fabs(b)); }

static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }

/* a and b along one line (a zero vector counts as along every line): |a x b| <= 1e-12 |a||b|,
 * the rounding of inputs written to about 15 digits. */
static int parallel(const double a[3], const double b[3])
{
    double c[3] = {0.0, 0.0, 0.0};
    add_cross(a, b, c);
    return norm3(c) <= 1e-12 * norm3(a) * norm3(b);
}

static int all_finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static ch_status check_frames(const ch_rb_frames *p, ch_error *err)
{
    const ch_rb_rotating_frame *r = &p->rotating;
    if (r->enabled) {
        if (!all_finite3(r->omega) || !all_finite3(r->angular_acceleration))
            return ch_error_set_at(err, CH_ENONFINITE,
                                   all_finite3(r->omega) ? "rotating_frame.angular_acceleration"
                                                         : "rotating_frame.omega",
                                   "rotating frame: omega or angular_acceleration is not finite");
        if (norm3(r->omega) == 0.0 && norm3(r->angular_acceleration) == 0.0)
            return ch_error_set_at(err, CH_EINVAL, "rotating_frame.omega",
                                "rotating frame: omega and angular_acceleration are both zero "
                                "(the frame does not turn)");
        if (!parallel(r->omega, r->angular_acceleration))
            return ch_error_set_at(err, CH_EINVAL, "rotating_frame.angular_acceleration",
                                "rotating frame: angular_acceleration (%g %g %g) is not along "
                                "omega (%g %g %g); the frame's axis must stay fixed",
                                r->angular_acceleration[0], r->angular_acceleration[1],
                                r->angular_acceleration[2], r->omega[0], r->omega[1],
                                r->omega[2]);
    }
    const ch_rb_accelerating_frame *a = &p->accelerating;
    if (a->enabled) {
        if (!all_finite3(a->acceleration) || !isfinite(a->amplitude) ||
            !isfinite(a->frequency) || !all_finite3(a->axis) || !all_finite3(a->velocity))
            return ch_error_set_at(err, CH_ENONFINITE, "accelerating_frame",
                                   "accelerating frame: a parameter is not finite");
        if (a->amplitude != 0.0 && !(a->frequency > 0.0))
            return ch_error_set_at(err, CH_EINVAL, "accelerating_frame.frequency",
                                "accelerating frame: frequency = %g must be positive with a "
                                "harmonic amplitude",
                                a->frequency);
        if (a->amplitude != 0.0 && norm3(a->axis) == 0.0)
            return ch_error_set_at(err, CH_EINVAL, "accelerating_frame.axis",
                                   "accelerating frame: the harmonic axis is zero");
    }
    return CH_OK;
}

/* ---- splitting pieces (docs/methods-splitting.md) ------------------------------------- */

/* The exact flow of T_a = y_a^2 / 2 I_a (what ch_piece_axis_flow computes from the system's
 * structure constants and exp action, written out for the quaternion): omega = (y_a / I_a) e_a
 * is constant, y turns by -theta about e_a and lambda <- lambda (x) (cos theta/2, sin theta/2
 * e_a), theta = h y_a / I_a. One sine and cosine of theta / 2 serve both: y's rotation takes
 * the double-angle forms. */
static inline void axis_turn(const ch_rigid_body *rb, const int a, double h, double *x,
                             double *y)
{
    const int p = (a + 1) % 3, q = (a + 2) % 3;
    const double half = 0.5 * (h * (rb->inverse_inertia[4 * a] * y[a]));
    const double c2 = cos(half), s2 = sin(half);
    const double co = 1.0 - 2.0 * s2 * s2, si = 2.0 * s2 * c2;
    const double yp = y[p], yq = y[q];
    y[p] = co * yp + si * yq;
    y[q] = co * yq - si * yp;
    const double l0 = x[0], la = x[1 + a], lp = x[1 + p], lq = x[1 + q];
    x[0] = c2 * l0 - s2 * la;
    x[1 + a] = c2 * la + s2 * l0;
    x[1 + p] = c2 * lp + s2 * lq;
    x[1 + q] = c2 * lq - s2 * lp;
}

static int rb_piece_axis(void *ctx, const ch_piece *piece, double t, double h, double *x,
                         double *y)
{
    (void)t;
    const ch_rigid_body *rb = ctx;
    /* one instance per axis, so that the indices are constants */
    switch (piece->axis) {
    case 0:
        axis_turn(rb, 0, h, x, y);
        return 0;
    case 1:
        axis_turn(rb, 1, h, x, y);
        return 0;
    case 2:
        axis_turn(rb, 2, h, x, y);
        return 0;
    default:
        return 1;
    }
}

static int rb_piece_kick(void *ctx, const ch_piece *piece, double t, double h, double *x,
                         double *y)
{
    (void)piece;
    ch_rigid_body *rb = ctx;
    if (rb->n_effects == 1 && rb->effects[0] == &ch_rb_effect_gravity) {
        /* gravity alone: ch_piece_kick_flow's y -= h X V with rb_potential's X V written out
         * (the same operations, so the same bits) */
        const double *w = rb->weight_moment;
        double g[3];
        if (rb->count_effects)
            rb->effect_calls[0]++;
        ch_quat_vertical(x, g);
        y[0] -= h * (0.0 + (w[1] * g[2] - w[2] * g[1]));
        y[1] -= h * (0.0 + (w[2] * g[0] - w[0] * g[2]));
        y[2] -= h * (0.0 + (w[0] * g[1] - w[1] * g[0]));
        return 0;
    }
    return ch_piece_kick_flow(&rb->piece_system, t, h, x, y) != CH_OK;
}

static int rb_piece_free_body(void *ctx, const ch_piece *piece, double t, double h, double *x,
                              double *y)
{
    (void)piece;
    (void)t;
    ch_rigid_body *rb = ctx;
    return ch_piece_free_body_flow(rb->params.inertia, h, x, y) != CH_OK;
}

/* Appends the pieces with exact flows when H* = T + V + (terms with pieces of their own): the
 * potential kick (only with a potential effect), the rotations T1, T2, T3 about the body axes
 * and the whole kinetic energy T, whose flow is the exact free rigid body. The kick and axis
 * flows see piece_system, the system with the mechanical split of T + V: the system itself
 * has none when a y-dependent term (the rotating frame's -y . omega_b) has its own piece. */
static void rb_attach_pieces(ch_rigid_body *rb)
{
    static const char *const axis_name[3] = {"T1", "T2", "T3"};
    ch_system *s = &rb->system;
    if (!rb->piece_system.mechanical || s->n_pieces + 5 > CH_RB_MAX_PIECES)
        return;
    ch_piece *p = rb->pieces + s->n_pieces;
    int n = 0, potentials = 0;
    for (int e = 0; e < rb->n_effects; e++)
        potentials += rb->effects[e]->potential != NULL;
    if (potentials > 0)
        p[n++] = (ch_piece){"V", CH_PIECE_POTENTIAL, -1, rb_piece_kick};
    for (int a = 0; a < 3; a++)
        p[n++] = (ch_piece){axis_name[a], CH_PIECE_KINETIC_AXIS, a, rb_piece_axis,
                            rb->params.inertia[a]};
    p[n++] = (ch_piece){"T", CH_PIECE_KINETIC, -1, rb_piece_free_body};
    s->pieces = rb->pieces;
    s->n_pieces += n;
}

ch_status ch_rigid_body_init(ch_rigid_body *rb, const ch_rigid_body_params *p, ch_error *err)
{
    return ch_rigid_body_init_in_frame(rb, p, NULL, err);
}

ch_status ch_rigid_body_init_in_frame(ch_rigid_body *rb, const ch_rigid_body_params *p,
                                      const ch_rb_frames *frames, ch_error *err)
{
    static const ch_rb_frames inertial;
    if (!rb || !p)
        return ch_error_set(err, CH_ENULL, "rigid body or parameters are NULL");
    const double *I = p->inertia;
    for (int i = 0; i < 3; i++) {
        if (!isfinite(I[i]))
            return ch_error_set_at(err, CH_ENONFINITE, "body.inertia", "inertia[%d] is not finite",
                                   i);
        if (!(I[i] > 0.0))
            return ch_error_set_at(err, CH_EINERTIA, "body.inertia",
                                   "inertia[%d] = %g is not positive", i, I[i]);
    }
    /* Triangle inequality of principal moments; equality is a planar body and valid. The
     * slack 1e-12 (A + B + C) admits equality up to the rounding of the inputs. */
    double sum = I[0] + I[1] + I[2];
    for (int i = 0; i < 3 && !p->allow_nonphysical_inertia; i++) {
        double other = sum - 2.0 * I[i]; /* (I_j + I_k) - I_i */
        if (other < -1e-12 * sum)
            return ch_error_set_at(err, CH_EINERTIA, "body.inertia",
                                "inertia violates the triangle inequality: %g + %g < %g",
                                I[(i + 1) % 3], I[(i + 2) % 3], I[i]);
    }
    if (!isfinite(p->mass) || !isfinite(p->g) || !all_finite3(p->center_of_mass))
        return ch_error_set_at(err, CH_ENONFINITE,
                               !isfinite(p->mass) ? "body.mass"
                               : !isfinite(p->g)  ? "gravity.g"
                                                  : "body.center_of_mass",
                               "mass, g or centre of mass is not finite");
    if (p->mass < 0.0)
        return ch_error_set_at(err, CH_EINVAL, "body.mass", "mass = %g is negative", p->mass);
    if (!frames)
        frames = &inertial;
    ch_status fst = check_frames(frames, err);
    if (fst)
        return fst;

    memset(rb, 0, sizeof *rb);
    rb->params = *p;
    rb->frames = *frames;
    for (int i = 0; i < 3; i++) {
        rb->inertia_matrix[4 * i] = I[i];
        rb->inverse_inertia[4 * i] = 1.0 / I[i];
        rb->mass_moment[i] = p->mass * p->center_of_mass[i];
    }
    const ch_rb_accelerating_frame *af = &frames->accelerating;
    const int rotating = frames->rotating.enabled, accelerating = af->enabled;
    if (accelerating && af->amplitude != 0.0) {
        double n = norm3(af->axis);
        for (int i = 0; i < 3; i++)
            rb->harmonic_axis[i] = af->axis[i] / n;
    }
    /* The gauge comes first: every other term is evaluated at Y = y - X f. */
    if (accelerating && af->gauge)
        rb->effects[rb->n_effects++] = &ch_rb_effect_gauge;
    if (p->gravity) {
        for (int i = 0; i < 3; i++)
            rb->weight_moment[i] = p->mass * p->g * p->center_of_mass[i];
        rb->effects[rb->n_effects++] = &ch_rb_effect_gravity;
    }
    if (rotating)
        rb->effects[rb->n_effects++] = &ch_rb_effect_rotating_frame;
    if (accelerating)
        rb->effects[rb->n_effects++] = &ch_rb_effect_accelerating_frame;

    const double *rc = p->center_of_mass;
    if (near(I[0], I[1]) && rc[0] == 0.0 && rc[1] == 0.0)
        rb->cases |= CH_RB_LAGRANGE;
    /* Kovalevskaya's integral in absolute variables (y and gamma are absolute, so a rotating
     * frame keeps it); a constant vertical w0 only changes g to g + w0_zeta. */
    int kova_field = !accelerating || (af->amplitude == 0.0 && !af->gauge &&
                                       af->acceleration[0] == 0.0 && af->acceleration[1] == 0.0);
    rb->kovalevskaya_g = p->g + (accelerating ? af->acceleration[2] : 0.0);
    if (p->gravity && kova_field && near(I[0], I[1]) && near(I[0], 2.0 * I[2]) && rc[2] == 0.0)
        rb->cases |= CH_RB_KOVALEVSKAYA;

    int ni = 0;
    rb->invariant_names[ni++] = "energy";
    rb->invariant_names[ni++] = "area";
    rb->invariant_names[ni++] = "norm_error";
    rb->invariant_names[ni++] = "gamma_norm_error";
    if (rb->cases & CH_RB_LAGRANGE)
        rb->invariant_names[ni++] = "lagrange_y3";
    if (rb->cases & CH_RB_KOVALEVSKAYA)
        rb->invariant_names[ni++] = "kovalevskaya";

    int potential_only = 1;
    for (int e = 0; e < rb->n_effects; e++)
        potential_only &= rb->effects[e]->potential != NULL && !rb->effects[e]->hamiltonian &&
                          !rb->effects[e]->gauge;
    rb->mechanical.inertia = rb->inertia_matrix;
    rb->mechanical.inverse_inertia = rb->inverse_inertia;
    rb->mechanical.potential = rb_potential;

    snprintf(rb->name, sizeof rb->name, "%s rigid body%s%s%s", p->gravity ? "heavy" : "free",
             rotating ? " in a rotating frame" : "",
             accelerating ? (rotating ? " with an accelerating origin"
                                      : " in an accelerating frame")
                          : "",
             accelerating && af->gauge ? " (gauge f = M r_c . v0)" : "");

    ch_system *s = &rb->system;
    s->name = rb->name;
    s->n = 4;
    s->k = 3;
    s->ctx = rb;
    s->operators = rb_operators;
    s->structure_constants = so3_structure;
    s->hamiltonian = rb->n_effects == 1 && rb->effects[0] == &ch_rb_effect_gravity
                         ? rb_hamiltonian_gravity
                         : rb_hamiltonian;
    s->exp_action = rb_exp_action;
    s->operator_action = rb_operator_action;
    s->mechanical = potential_only ? &rb->mechanical : NULL;
    s->n_constraints = 1;
    s->constraints = rb_constraints;
    static const char *const constraint_name[1] = {"|lambda|^2 - 1 (unit quaternion)"};
    s->constraint_names = constraint_name;
    s->project = rb_project_inplace;
    s->n_invariants = ni;
    s->invariant_names = rb->invariant_names;
    s->invariants = rb_invariants;
    /* The frame piece is exact on its own; with the gauge no term of H* separates from y. */
    const int frame_piece = rotating && !(accelerating && af->gauge);
    if (frame_piece) {
        rb->pieces[s->n_pieces] = (ch_piece){"frame", CH_PIECE_OTHER, -1, rb_piece_frame};
        s->pieces = rb->pieces;
        s->n_pieces++;
    }
    if (s->mechanical || frame_piece) {
        rb->piece_system = *s;
        rb->piece_system.mechanical = &rb->mechanical;
        rb->piece_system.n_pieces = 0;
        rb->piece_system.pieces = NULL;
    }
    rb_attach_pieces(rb);
    return CH_OK;
}

ch_status ch_rigid_body_state(const ch_rigid_body *rb, const double q[4], const double omega[3],
                              double x[4], double y[3], ch_error *err)
{
    if (!rb || !q || !omega || !x || !y)
        return ch_error_set(err, CH_ENULL, "NULL argument");
    if (!ch_all_finite(4, q) || !ch_all_finite(3, omega))
        return ch_error_set_at(err, CH_ENONFINITE,
                               ch_all_finite(4, q) ? "initial.angular_velocity"
                                                   : "initial.quaternion",
                               "quaternion or angular velocity not finite");
    double n2 = ch_quat_norm2(q);
    if (n2 == 0.0)
        return ch_error_set_at(err, CH_EZEROQUAT, "initial.quaternion", "quaternion is zero");
    if (fabs(n2 - 1.0) > 1e-12)
        return ch_error_set_at(err, CH_ENOTUNIT, "initial.quaternion", "quaternion is not unit: |q|^2 - 1 = %.3e",
                            n2 - 1.0);
    for (int i = 0; i < 4; i++)
        x[i] = q[i];
    /* eta = Iinv y + eta(y = 0) for every effect (they shift y, never scale it), so the
     * momentum with eta = omega is y = I (omega - eta(y = 0)): I omega without a frame. */
    double eta0[3] = {0.0, 0.0, 0.0}, H, XH[3];
    const double zero[3] = {0.0, 0.0, 0.0};
    if (rb->n_effects > 0)
        rb_evaluate(rb, NULL, 0.0, x, zero, &H, eta0, XH);
    for (int i = 0; i < 3; i++)
        y[i] = rb->params.inertia[i] * (omega[i] - eta0[i]);
    return CH_OK;
}

void ch_rigid_body_omega(const ch_rigid_body *rb, double t, const double x[4], const double y[3],
                         double omega[3])
{
    double H, XH[3];
    rb_evaluate(rb, NULL, t, x, y, &H, omega, XH);
}

const char *ch_rigid_body_effect_name(const ch_rigid_body *rb, int i)
{
    if (!rb || i < 0 || i >= rb->n_effects)
        return NULL;
    return rb->effects[i]->name;
}

const char *ch_rigid_body_effect_term(const ch_rigid_body *rb, int i)
{
    if (!rb || i < 0 || i >= rb->n_effects)
        return NULL;
    return rb->effects[i]->term;
}

void ch_rigid_body_count_effects(ch_rigid_body *rb, int on)
{
    if (!rb)
        return;
    rb->count_effects = on != 0;
    memset(rb->effect_calls, 0, sizeof rb->effect_calls);
}

unsigned long ch_rigid_body_effect_calls(const ch_rigid_body *rb, const char *name)
{
    if (!rb || !name)
        return 0;
    for (int e = 0; e < rb->n_effects; e++)
        if (strcmp(rb->effects[e]->name, name) == 0)
            return rb->effect_calls[e];
    return 0;
}

/* ---- which invariants the exact motion keeps ----------------------------------------- */

/* Why K (H* without the gauge) depends explicitly on t, or NULL when it does not. */
static const char *frame_time_dependence(const ch_rigid_body *rb)
{
    const ch_rigid_body_params *p = &rb->params;
    const ch_rb_rotating_frame *rf = &rb->frames.rotating;
    const ch_rb_accelerating_frame *af = &rb->frames.accelerating;
    const double *axis = norm3(rf->omega) > 0.0 ? rf->omega : rf->angular_acceleration;
    const double zeta[3] = {0.0, 0.0, 1.0};
    const int massive = norm3(rb->mass_moment) > 0.0;
    if (rf->enabled && norm3(rf->angular_acceleration) > 0.0)
        return "the frame's angular velocity changes (angular_acceleration), so -y . omega_b "
               "depends on t";
    if (p->gravity && rf->enabled && norm3(rb->weight_moment) > 0.0 && !parallel(axis, zeta))
        return "the frame axis is not vertical: gravity turns in the frame, so M g r_c . gamma "
               "depends on t";
    if (af->enabled && massive && af->amplitude != 0.0)
        return "w0 is harmonic in t, and so is M r_c . w0_b";
    if (af->enabled && massive && rf->enabled && !parallel(af->acceleration, axis))
        return "w0 is not along the frame axis: it turns in the frame, so M r_c . w0_b depends "
               "on t";
    return NULL;
}

static void say(char *why, size_t len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void say(char *why, size_t len, const char *fmt, ...)
{
    if (!why || !len)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, len, fmt, ap);
    va_end(ap);
}

ch_rb_keeping ch_rigid_body_invariant_kept(const ch_rigid_body *rb, int i, char *why, size_t len)
{
    say(why, len, "%s", "");
    if (!rb || i < 0 || i >= rb->system.n_invariants) {
        say(why, len, "no invariant of index %d", i);
        return CH_RB_NOT_KEPT;
    }
    const ch_rb_rotating_frame *rf = &rb->frames.rotating;
    const ch_rb_accelerating_frame *af = &rb->frames.accelerating;
    const double *axis = norm3(rf->omega) > 0.0 ? rf->omega : rf->angular_acceleration;
    const double zeta[3] = {0.0, 0.0, 1.0};
    const int massive = norm3(rb->mass_moment) > 0.0;
    const char *name = rb->invariant_names[i];
    if (i == CH_RB_ENERGY) {
        const char *t = frame_time_dependence(rb);
        if (t) {
            say(why, len, "H* depends explicitly on t: %s", t);
            return CH_RB_NOT_KEPT;
        }
        int w0_zero = norm3(af->acceleration) == 0.0 && af->amplitude == 0.0;
        if (af->enabled && af->gauge && massive &&
            (!w0_zero || (rf->enabled && !parallel(af->velocity, axis)))) {
            say(why, len,
                "the gauge makes H* = K - X_0 f depend on t (f = M r_c . v0(t)); K, the H* of "
                "this scene without the gauge, is kept, and the motion (x, eta) is the same");
            return CH_RB_NOT_KEPT;
        }
        say(why, len, "H* has no explicit t dependence%s%s",
            rf->enabled ? ": the Jacobi integral T_r - omega_b . I omega_b / 2 + V of the "
                          "steadily rotating frame"
                        : "",
            af->enabled ? " (with the acceleration's potential M r_c . w0_b)" : "");
        return CH_RB_KEPT;
    }
    if (i == CH_RB_AREA) {
        int w0_vertical = parallel(af->acceleration, zeta) &&
                          (af->amplitude == 0.0 || parallel(rb->harmonic_axis, zeta));
        if (af->enabled && massive && !w0_vertical) {
            say(why, len,
                "w0 has a horizontal part: the moment of the inertial force -M w0 about O has a "
                "vertical component");
            return CH_RB_NOT_KEPT;
        }
        if (af->enabled && af->gauge && massive && !parallel(af->velocity, zeta)) {
            say(why, len,
                "the gauge shifts y by X f = M r_c x v0_b, which has a vertical component when "
                "v0 is not vertical (Y . gamma is kept instead)");
            return CH_RB_NOT_KEPT;
        }
        say(why, len,
            "y . gamma, the vertical component of the absolute angular momentum: no applied "
            "moment about the vertical%s%s",
            rf->enabled && !parallel(axis, zeta)
                ? "; the frame axis is not vertical, so gamma turns in the frame and y . gamma "
                  "depends explicitly on t"
                : "",
            rf->enabled && parallel(axis, zeta) ? "; the frame axis is vertical, so it is an "
                                                  "integral of the relative motion too"
                                                : "");
        return CH_RB_KEPT;
    }
    if (i == CH_RB_NORM) {
        say(why, len,
            "the operators X_s keep |lambda| = 1; a method moves off it unless it is a group "
            "or projection method");
        return CH_RB_KEPT;
    }
    if (i == CH_RB_GAMMA_NORM) {
        say(why, len, "|gamma| = |lambda|^2, kept with the norm");
        return CH_RB_KEPT;
    }
    if (!strcmp(name, "lagrange_y3")) {
        say(why, len,
            "A = B and r_c on the symmetry axis: neither gravity nor w0 has a moment about it, "
            "and the frame and gauge terms leave y3 alone");
        return CH_RB_KEPT;
    }
    if (!strcmp(name, "kovalevskaya")) {
        say(why, len,
            "A = B = 2C, z0 = 0 (Kovalevskaya 1889), in absolute variables y, gamma; the "
            "effective g includes a constant vertical w0");
        return CH_RB_KEPT;
    }
    say(why, len, "%s: nothing is known about it", name);
    return CH_RB_NOT_KEPT;
}
