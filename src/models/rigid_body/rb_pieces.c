/* The rigid body's splitting pieces (docs/methods-splitting.md): the rotations about the body
 * axes, the potential kick, and the exact free body (Celledoni, Fasso, Safstrom, Zanna 2008,
 * through ch_piece_free_body_flow). The rotating frame's own piece is in
 * effect_rotating_frame.c. */
#include <math.h>

#include "chetayev/pieces.h"
#include "chetayev/quaternion.h"
#include "internal.h"
#include "rb_effect.h"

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
void ch_rb_attach_pieces(ch_rigid_body *rb)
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
