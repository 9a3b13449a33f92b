/* The spherical pendulum as a Chetayev system: a point mass m on a massless rod of length l
 * about a fixed pivot, in uniform gravity g along -e3.
 *
 * x in R^3 is the unit vector from the pivot to the bob (n = 3, the sphere |x| = 1 an
 * invariant manifold); the operators are so(3) acting on the sphere, X_s x = e_s x x (the
 * rotations about the fixed axes), so the quasi-velocities eta are the rod's angular velocity
 * in space and dx/dt = eta x x. For linear vector fields [X_A, X_B] = X_{BA - AB}, so with
 * [skew e_r, skew e_s] = skew(e_r x e_s) the structure is c_rs^m = -epsilon_rsm (the rigid
 * body's operators act on the right and have +epsilon). With L* = 1/2 m l^2 |eta|^2 - V
 * (the spin about the rod is a decoupled, conserved extra; its momentum y . x starts at 0),
 * y = m l^2 eta is the angular momentum about the pivot and
 *     H* = |y|^2 / (2 m l^2) + m g l e3 . x,
 * X_s H* = m g l e3 . (e_s x x) = m g l (x x e3)_s, so the Chetayev equations (Rumyantsev
 * 1998, eq. 2.6) give dy/dt = -(eta x y) - m g l x x e3 = m g l e3 x x, the torque of
 * gravity. Invariants: H*, the vertical angular momentum y3 (gravity has no moment about e3)
 * and |x|^2 - 1. */
#include <math.h>
#include <string.h>

#include "chetayev/pieces.h"
#include "internal.h"
#include "spherical_pendulum.h"

/* c_rs^m = -epsilon_rsm at (r*3 + s)*3 + m. */
static const double structure[27] = {
    /* r=0 */ 0, 0, 0, /* s=1 */ 0, 0, -1, /* s=2 */ 0, 1, 0,
    /* r=1 */ 0, 0, 1, 0, 0, 0, -1, 0, 0,
    /* r=2 */ 0, -1, 0, 1, 0, 0, 0, 0, 0};

static const char *const invariant_names[] = {"energy", "vertical_momentum", "norm_error"};

static int sp_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx;
    (void)t;
    (void)F0;
    /* column s is e_s x x */
    F[0] = 0.0, F[1] = x[2], F[2] = -x[1];
    F[3] = -x[2], F[4] = 0.0, F[5] = x[0];
    F[6] = x[1], F[7] = -x[0], F[8] = 0.0;
    return 0;
}

static int sp_operator_action(void *ctx, double t, const double *x, const double *e,
                              double *dx)
{
    (void)ctx;
    (void)t;
    dx[0] = e[1] * x[2] - e[2] * x[1];
    dx[1] = e[2] * x[0] - e[0] * x[2];
    dx[2] = e[0] * x[1] - e[1] * x[0];
    return 0;
}

static int sp_potential(void *ctx, double t, const double *x, double *V, double *XV)
{
    (void)t;
    const ch_spherical_pendulum *p = ctx;
    const double w = p->weight; /* m g l */
    *V = w * x[2];
    XV[0] = w * x[1]; /* m g l (x x e3) = m g l (x2, -x1, 0) */
    XV[1] = -w * x[0];
    XV[2] = 0.0;
    return 0;
}

static int sp_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                          double *eta, double *XH)
{
    const ch_spherical_pendulum *p = ctx;
    double V;
    sp_potential(ctx, t, x, &V, XH);
    for (int s = 0; s < 3; s++)
        eta[s] = p->inverse_moment * y[s];
    *H = 0.5 * (eta[0] * y[0] + eta[1] * y[1] + eta[2] * y[2]) + V;
    return 0;
}

/* exp(skew xi) x by Rodrigues' formula, with the series of sin(a)/a and (1 - cos a)/a^2 near 0
 * (truncated where the next term is below 1e-17 for a < 1e-4). */
static int sp_exp_action(void *ctx, const double *xi, const double *x, double *out)
{
    (void)ctx;
    const double a2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    const double a = sqrt(a2);
    double s, c;
    if (a < 1e-4) {
        s = 1.0 - a2 / 6.0;
        c = 0.5 - a2 / 24.0;
    } else {
        s = sin(a) / a;
        c = (1.0 - cos(a)) / a2;
    }
    const double v[3] = {x[0], x[1], x[2]};
    const double k[3] = {xi[1] * v[2] - xi[2] * v[1], xi[2] * v[0] - xi[0] * v[2],
                         xi[0] * v[1] - xi[1] * v[0]};
    const double kk[3] = {xi[1] * k[2] - xi[2] * k[1], xi[2] * k[0] - xi[0] * k[2],
                          xi[0] * k[1] - xi[1] * k[0]};
    for (int i = 0; i < 3; i++)
        out[i] = v[i] + s * k[i] + c * kk[i];
    return 0;
}

static int sp_constraints(void *ctx, const double *x, double *res)
{
    (void)ctx;
    res[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - 1.0;
    return 0;
}

static int sp_project(void *ctx, double *x)
{
    (void)ctx;
    const double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (!(r > 0.0))
        return 1;
    for (int i = 0; i < 3; i++)
        x[i] /= r;
    return 0;
}

static int sp_invariants(void *ctx, double t, const double *x, const double *y, double *v)
{
    double eta[3], XH[3];
    sp_hamiltonian(ctx, t, x, y, &v[0], eta, XH);
    v[1] = y[2];
    v[2] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - 1.0;
    return 0;
}

ch_status ch_spherical_pendulum_init(ch_spherical_pendulum *p, double mass, double length,
                                     double g, ch_error *err)
{
    if (!p)
        return ch_error_set(err, CH_ENULL, "pendulum is NULL");
    if (!isfinite(mass) || !(mass > 0.0))
        return ch_error_set_at(err, isfinite(mass) ? CH_EINVAL : CH_ENONFINITE,
                               "pendulum.mass", "mass = %g must be positive and finite", mass);
    if (!isfinite(length) || !(length > 0.0))
        return ch_error_set_at(err, isfinite(length) ? CH_EINVAL : CH_ENONFINITE,
                               "pendulum.length", "length = %g must be positive and finite",
                               length);
    if (!isfinite(g))
        return ch_error_set_at(err, CH_ENONFINITE, "pendulum.g", "g is not finite");
    const double moment = mass * length * length, weight = mass * g * length;
    if (!(moment > 0.0) || !isfinite(moment) || !isfinite(weight))
        return ch_error_set_at(err, CH_EINVAL, "pendulum.length",
                               "m l^2 = %g or m g l = %g is out of range", moment, weight);
    memset(p, 0, sizeof *p);
    p->mass = mass;
    p->length = length;
    p->g = g;
    p->moment = moment;
    p->inverse_moment = 1.0 / moment;
    p->weight = weight;
    for (int i = 0; i < 3; i++) {
        p->inertia[4 * i] = moment;
        p->inverse_inertia[4 * i] = p->inverse_moment;
    }
    p->mechanical.inertia = p->inertia;
    p->mechanical.inverse_inertia = p->inverse_inertia;
    p->mechanical.potential = sp_potential;
    ch_system *s = &p->system;
    s->name = "spherical pendulum";
    s->n = 3;
    s->k = 3;
    s->ctx = p;
    s->operators = sp_operators;
    s->structure_constants = structure;
    s->hamiltonian = sp_hamiltonian;
    s->exp_action = sp_exp_action;
    s->operator_action = sp_operator_action;
    s->mechanical = &p->mechanical;
    s->n_constraints = 1;
    s->constraints = sp_constraints;
    s->project = sp_project;
    s->n_invariants = 3;
    s->invariant_names = invariant_names;
    s->invariants = sp_invariants;
    /* the kick and the three axis rotations, generic over the structure and exp action */
    return ch_piece_set_attach(&p->pieces, s, err);
}

ch_status ch_spherical_pendulum_state(const ch_spherical_pendulum *p, const double direction[3],
                                      const double velocity[3], double x[3], double y[3],
                                      ch_error *err)
{
    if (!p || !direction || !velocity || !x || !y)
        return ch_error_set(err, CH_ENULL, "NULL argument");
    if (!ch_all_finite(3, direction) || !ch_all_finite(3, velocity))
        return ch_error_set_at(err, CH_ENONFINITE,
                               ch_all_finite(3, direction) ? "initial.velocity"
                                                           : "initial.position",
                               "position or velocity is not finite");
    double big = 0.0;
    for (int i = 0; i < 3; i++)
        big = fmax(big, fabs(direction[i]));
    if (!(big > 0.0))
        return ch_error_set_at(err, CH_EINVAL, "initial.position",
                               "the position is the zero vector (no direction from the pivot)");
    /* divided by the largest component first: |d|^2 neither overflows nor underflows */
    double d[3], r2 = 0.0;
    for (int i = 0; i < 3; i++) {
        d[i] = direction[i] / big;
        r2 += d[i] * d[i];
    }
    const double r = sqrt(r2);
    for (int i = 0; i < 3; i++)
        x[i] = d[i] / r;
    const double radial = x[0] * velocity[0] + x[1] * velocity[1] + x[2] * velocity[2];
    const double speed = sqrt(velocity[0] * velocity[0] + velocity[1] * velocity[1] +
                              velocity[2] * velocity[2]);
    /* the slack admits a tangent velocity written to about 12 digits */
    if (fabs(radial) > 1e-12 * speed && fabs(radial) > 0.0)
        return ch_error_set_at(err, CH_EINVAL, "initial.velocity",
                               "has a component %.3g along the rod (the rod's length is fixed: "
                               "the velocity must be perpendicular to the position)",
                               radial);
    /* y = m l^2 eta with eta = x x (v / l): eta x x = v / l when v . x = 0 */
    const double c = p->mass * p->length;
    y[0] = c * (x[1] * velocity[2] - x[2] * velocity[1]);
    y[1] = c * (x[2] * velocity[0] - x[0] * velocity[2]);
    y[2] = c * (x[0] * velocity[1] - x[1] * velocity[0]);
    return CH_OK;
}
