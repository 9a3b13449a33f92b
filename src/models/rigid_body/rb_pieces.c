/* The rigid body's splitting pieces (docs/methods-splitting.md): the rotations about the body
 * axes, the potential kick, and the exact free body (Celledoni, Fasso, Safstrom, Zanna 2008,
 * through ch_piece_free_body_flow). The rotating frame's own piece is in
 * effect_rotating_frame.c. */
#include <math.h>

#include "chetayev/pieces.h"
#include "chetayev/quaternion.h"
#include "internal.h"
#include "quaternion_inline.h"
#include "rb_effect.h"

/* The exact flow of T_a = y_a^2 / 2 I_a (what ch_piece_axis_flow computes from the system's
 * structure constants and exp action, written out for the quaternion): omega = (y_a / I_a) e_a
 * is constant, y turns by -theta about e_a and lambda <- lambda (x) (cos theta/2, sin theta/2
 * e_a), theta = h y_a / I_a. One sine and cosine of theta / 2 serve both: y's rotation takes
 * the double-angle forms. Each entry moves by its increment (R - I)(x, y), also added to
 * (dx, dy): with cos theta - 1 = -2 sin^2(theta/2) and cos(theta/2) - 1 =
 * -sin^2(theta/2) / (1 + cos(theta/2)) (while cos(theta/2) > 0; beyond, c - 1 has no
 * cancellation) its rounding is relative to the increment, and the
 * rounding of the cosine itself cancels to first order in |R x|^2 (the derivative in c of
 * (1 + (c - 1))^2 + s^2 with c - 1 = -s^2 / (1 + c) vanishes where c^2 + s^2 = 1). */
static inline void axis_turn(const ch_rigid_body *rb, const int a, double h, double *x,
                             double *y, double *dx, double *dy)
{
    const int p = (a + 1) % 3, q = (a + 2) % 3;
    const double half = 0.5 * (h * (rb->inverse_inertia[4 * a] * y[a]));
    const double c2 = cos(half), s2 = sin(half);
    /* past a quarter turn of the half angle 1 + c2 cancels instead, and c2 - 1 does not */
    const double cm = c2 > 0.0 ? -(s2 * s2) / (1.0 + c2) : c2 - 1.0;
    const double com = -2.0 * (s2 * s2), si = 2.0 * s2 * c2;
    const double yp = y[p], yq = y[q];
    const double dp = com * yp + si * yq, dq = com * yq - si * yp;
    y[p] = yp + dp;
    y[q] = yq + dq;
    dy[p] += dp;
    dy[q] += dq;
    const double l0 = x[0], la = x[1 + a], lp = x[1 + p], lq = x[1 + q];
    const double d0 = cm * l0 - s2 * la, da = cm * la + s2 * l0;
    const double dpp = cm * lp + s2 * lq, dqq = cm * lq - s2 * lp;
    x[0] = l0 + d0;
    x[1 + a] = la + da;
    x[1 + p] = lp + dpp;
    x[1 + q] = lq + dqq;
    dx[0] += d0;
    dx[1 + a] += da;
    dx[1 + p] += dpp;
    dx[1 + q] += dqq;
}

/* The same turn in place as R (x, y), for callers that round the state at every flow anyway
 * (split-axes-plain, direct callers): fewer operations, the state's rounding per entry. */
static inline void axis_turn_in_place(const ch_rigid_body *rb, const int a, double h, double *x,
                                      double *y)
{
    ch_rb_turn_in_place(a, h * (rb->inverse_inertia[4 * a] * y[a]), x, y);
}

static int rb_piece_axis(void *ctx, const ch_piece *piece, double t, double h, double *x,
                         double *y)
{
    (void)t;
    const ch_rigid_body *rb = ctx;
    /* one instance per axis, so that the indices are constants */
    switch (piece->axis) {
    case 0:
        axis_turn_in_place(rb, 0, h, x, y);
        return 0;
    case 1:
        axis_turn_in_place(rb, 1, h, x, y);
        return 0;
    case 2:
        axis_turn_in_place(rb, 2, h, x, y);
        return 0;
    default:
        return 1;
    }
}

/* The increment forms, one function per axis (no dispatch on the axis in the step). */
#define RB_AXIS_INCREMENT(a)                                                                   \
    static int rb_axis_increment_##a(const ch_system *sys, const ch_piece *piece, double t,   \
                                     double h, double *x, double *y, double *dx, double *dy)  \
    {                                                                                          \
        (void)piece;                                                                           \
        (void)t;                                                                               \
        axis_turn(sys->ctx, a, h, x, y, dx, dy);                                               \
        return 0;                                                                              \
    }
RB_AXIS_INCREMENT(0)
RB_AXIS_INCREMENT(1)
RB_AXIS_INCREMENT(2)
#undef RB_AXIS_INCREMENT

/* The kick of gravity alone: ch_piece_kick_increment with rb_potential's X V written out (the
 * same operations, so the same bits; y + (-d) is y - d), its increment -h X V added to dy
 * (when not NULL). */
static inline void gravity_kick(ch_rigid_body *rb, double h, const double *x, double *y,
                                double *dy)
{
    const double *w = rb->weight_moment;
    double g[3];
    if (rb->count_effects)
        rb->effect_calls[0]++;
    ch_quat_vertical_inline(x, g);
    const double d0 = -(h * (0.0 + (w[1] * g[2] - w[2] * g[1])));
    const double d1 = -(h * (0.0 + (w[2] * g[0] - w[0] * g[2])));
    const double d2 = -(h * (0.0 + (w[0] * g[1] - w[1] * g[0])));
    y[0] += d0;
    y[1] += d1;
    y[2] += d2;
    if (dy) {
        dy[0] += d0;
        dy[1] += d1;
        dy[2] += d2;
    }
}

/* The kick y <- y - h X V(t, x) of any potential effects, its increment -h X V added to dy
 * (when not NULL). */
static int kick(ch_rigid_body *rb, double t, double h, const double *x, double *y, double *dy)
{
    double scratch[3] = {0};
    return ch_piece_kick_increment(&rb->piece_system, t, h, x, y, dy ? dy : scratch) != CH_OK;
}

static int rb_kick_increment(const ch_system *sys, const ch_piece *piece, double t, double h,
                             double *x, double *y, double *dx, double *dy)
{
    (void)piece;
    (void)dx;
    return kick(sys->ctx, t, h, x, y, dy);
}

static int rb_piece_kick(void *ctx, const ch_piece *piece, double t, double h, double *x,
                         double *y)
{
    (void)piece;
    return kick(ctx, t, h, x, y, NULL);
}

/* The same for a body whose only effect is gravity (chosen when the pieces are attached: the
 * effects do not change after), without the general path's look-ups. */
static int rb_gravity_kick_increment(const ch_system *sys, const ch_piece *piece, double t,
                                     double h, double *x, double *y, double *dx, double *dy)
{
    (void)piece;
    (void)t;
    (void)dx;
    gravity_kick(sys->ctx, h, x, y, dy);
    return 0;
}

static int rb_piece_gravity_kick(void *ctx, const ch_piece *piece, double t, double h,
                                 double *x, double *y)
{
    (void)piece;
    (void)t;
    gravity_kick(ctx, h, x, y, NULL);
    return 0;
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
void ch_rb_attach_pieces(ch_rigid_body *rb)
{
    static const char *const axis_name[3] = {"T1", "T2", "T3"};
    static int (*const axis_incr[3])(const ch_system *, const ch_piece *, double, double,
                                     double *, double *, double *,
                                     double *) = {rb_axis_increment_0, rb_axis_increment_1,
                                                  rb_axis_increment_2};
    ch_system *s = &rb->system;
    if (!rb->piece_system.mechanical || s->n_pieces + 5 > CH_RB_MAX_PIECES)
        return;
    ch_piece *p = rb->pieces + s->n_pieces;
    int n = 0, potentials = 0;
    for (int e = 0; e < rb->n_effects; e++)
        potentials += rb->effects[e]->potential != NULL;
    const int gravity_only = rb->n_effects == 1 && rb->effects[0] == &ch_rb_effect_gravity;
    if (potentials > 0 && gravity_only)
        p[n++] = (ch_piece){"V", CH_PIECE_POTENTIAL, -1, rb_piece_gravity_kick, 0.0, NULL,
                            rb_gravity_kick_increment, rb_piece_gravity_kick};
    else if (potentials > 0)
        p[n++] = (ch_piece){"V", CH_PIECE_POTENTIAL, -1, rb_piece_kick, 0.0, NULL,
                            rb_kick_increment, rb_piece_kick};
    for (int a = 0; a < 3; a++)
        p[n++] = (ch_piece){axis_name[a], CH_PIECE_KINETIC_AXIS, a, rb_piece_axis,
                            rb->params.inertia[a], NULL, axis_incr[a], rb_piece_axis};
    p[n++] = (ch_piece){"T", CH_PIECE_KINETIC, -1, rb_piece_free_body};
    s->pieces = rb->pieces;
    s->n_pieces += n;
}
