/* A planar particle in non-linear quasi-velocities (Rumyantsev 1998, sec. 3; Hamel,
 * Theoretische Mechanik, 1949): eta = f(q') = (x' + eps y'^2, y'), q' = F(eta) =
 * (eta_1 - eps eta_2^2, eta_2), L* = m |F(eta)|^2 / 2 - V(r).
 *
 * Legendre (3.15): y_1 = m x', y_2 = m y' (1 - 2 eps x'), so
 *     H* = y_1^2 / 2m + y_2^2 / 2(m - 2 eps y_1) + V,  eta_2 = y_2 / (m - 2 eps y_1).
 * Operators (3.10): X_1 = d/dx, X_2 = -2 eps eta_2 d/dx + d/dy (they depend on eta).
 * The eta-rate part of the coefficients, since f and F do not depend on q or t:
 *   (3.17) W_s^r = F_is d/dt df_r/dq'_i = sum_p [F_is (d2 f_r/dq'_i dq'_j) F_jp] deta_p/dt,
 *   (3.18) -y_i T_s^r f_ir with T_s^r = d/dt dF_r/deta_s = sum_p (d2 F_r/deta_s deta_p) deta_p/dt,
 * i.e. the same equations with W_s^i = -sum_r f_ir T_s^r; both are computed here from the
 * second derivatives of f and F, and tests compare them. */
#include <math.h>
#include <string.h>

#include "chetayev/quasi_particle.h"
#include "internal.h"

static const char *const qp_invariant_names[CH_QP_N_INVARIANTS] = {"energy"};

/* V and its gradient. */
static void potential(const ch_quasi_particle *p, const double *x, double *V, double *dV)
{
    const double r2 = x[0] * x[0] + x[1] * x[1], f = p->stiffness + p->quartic * r2;
    *V = 0.5 * p->stiffness * r2 + 0.25 * p->quartic * r2 * r2;
    dV[0] = f * x[0];
    dV[1] = f * x[1];
}

static int qp_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                          double *eta, double *XH)
{
    const ch_quasi_particle *p = ctx;
    (void)t;
    const double d = p->mass - 2.0 * p->epsilon * y[0];
    if (!(d > 0.0) || !isfinite(d))
        return 1; /* 1 - 2 eps x' <= 0: the Legendre map (3.15) is singular */
    double V, dV[2];
    potential(p, x, &V, dV);
    eta[1] = y[1] / d;
    eta[0] = y[0] / p->mass + p->epsilon * eta[1] * eta[1];
    *H = 0.5 * y[0] * y[0] / p->mass + 0.5 * y[1] * y[1] / d + V;
    XH[0] = dV[0];
    XH[1] = -2.0 * p->epsilon * eta[1] * dV[0] + dV[1];
    return 0;
}

static int qp_operators(void *ctx, double t, const double *x, const double *eta, double *F,
                        double *F0)
{
    const ch_quasi_particle *p = ctx;
    (void)t, (void)x, (void)F0;
    F[0] = 1.0, F[1] = -2.0 * p->epsilon * eta[1];
    F[2] = 0.0, F[3] = 1.0;
    return 0;
}

static int qp_velocity(void *ctx, double t, const double *x, const double *eta, double *dx)
{
    const ch_quasi_particle *p = ctx;
    (void)t, (void)x;
    dx[0] = eta[0] - p->epsilon * eta[1] * eta[1];
    dx[1] = eta[1];
    return 0;
}

/* Second derivatives: d2f[(r*2 + i)*2 + j] = d2 f_r / dq'_i dq'_j and
 * d2F[(r*2 + s)*2 + p] = d2 F_r / deta_s deta_p (constants here), and the Jacobian
 * f_ir = df_i/dq'_r at q' = F(eta). */
static void second_derivatives(const ch_quasi_particle *p, const double *eta, double *d2f,
                               double *d2F, double *fq)
{
    memset(d2f, 0, sizeof(double) * 8);
    memset(d2F, 0, sizeof(double) * 8);
    d2f[(0 * 2 + 1) * 2 + 1] = 2.0 * p->epsilon;  /* f_1 = x' + eps y'^2 */
    d2F[(0 * 2 + 1) * 2 + 1] = -2.0 * p->epsilon; /* F_1 = eta_1 - eps eta_2^2 */
    fq[0] = 1.0, fq[1] = 2.0 * p->epsilon * eta[1];
    fq[2] = 0.0, fq[3] = 1.0;
}

static int qp_voronets_317(void *ctx, double t, const double *x, const double *eta, double *W0,
                           double *V)
{
    const ch_quasi_particle *p = ctx;
    double d2f[8], d2F[8], fq[4], F[4];
    second_derivatives(p, eta, d2f, d2F, fq);
    qp_operators(ctx, t, x, eta, F, NULL);
    memset(W0, 0, sizeof(double) * 4);
    for (int s = 0; s < 2; s++)
        for (int r = 0; r < 2; r++)
            for (int q = 0; q < 2; q++) {
                double v = 0.0;
                for (int i = 0; i < 2; i++)
                    for (int j = 0; j < 2; j++)
                        v += F[i * 2 + s] * d2f[(r * 2 + i) * 2 + j] * F[j * 2 + q];
                V[(s * 2 + r) * 2 + q] = v;
            }
    return 0;
}

static int qp_voronets_318(void *ctx, double t, const double *x, const double *eta, double *W0,
                           double *V)
{
    const ch_quasi_particle *p = ctx;
    (void)t, (void)x;
    double d2f[8], d2F[8], fq[4];
    second_derivatives(p, eta, d2f, d2F, fq);
    memset(W0, 0, sizeof(double) * 4);
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < 2; i++)
            for (int q = 0; q < 2; q++) {
                double v = 0.0;
                for (int r = 0; r < 2; r++)
                    v -= fq[i * 2 + r] * d2F[(r * 2 + s) * 2 + q];
                V[(s * 2 + i) * 2 + q] = v;
            }
    return 0;
}

/* deta/dt = (d2 H* /dy dy) dy/dt: H* has no (q, t)-dependent momentum part, so g = 0. */
static int qp_eta_rate(void *ctx, double t, const double *x, const double *y, const double *dx,
                       double *G, double *g)
{
    const ch_quasi_particle *p = ctx;
    (void)t, (void)x, (void)dx;
    const double d = p->mass - 2.0 * p->epsilon * y[0];
    if (!(d > 0.0))
        return 1;
    const double e = p->epsilon;
    G[0] = 1.0 / p->mass + 4.0 * e * e * y[1] * y[1] / (d * d * d);
    G[1] = G[2] = 2.0 * e * y[1] / (d * d);
    G[3] = 1.0 / d;
    g[0] = g[1] = 0.0;
    return 0;
}

static int qp_lagrangian(void *ctx, double t, const double *x, const double *eta, double *L)
{
    const ch_quasi_particle *p = ctx;
    double v[2], V, dV[2];
    qp_velocity(ctx, t, x, eta, v);
    potential(p, x, &V, dV);
    *L = 0.5 * p->mass * (v[0] * v[0] + v[1] * v[1]) - V;
    return 0;
}

static int qp_quasi_velocities(void *ctx, double t, const double *x, const double *xdot,
                               double *eta)
{
    const ch_quasi_particle *p = ctx;
    (void)t, (void)x;
    eta[0] = xdot[0] + p->epsilon * xdot[1] * xdot[1];
    eta[1] = xdot[1];
    return 0;
}

/* The energy m |q'|^2 / 2 + V. Not H*: with q' non-linear in eta, sum_s y_s eta_s is not
 * dL/dq'.q' (F is not homogeneous of degree 1 in eta), so H* = y.eta - L* is not the Jacobi
 * integral and is not conserved. */
static int qp_invariants(void *ctx, double t, const double *x, const double *y, double *values)
{
    const ch_quasi_particle *p = ctx;
    double H, eta[2], XH[2], v[2], V, dV[2];
    if (qp_hamiltonian(ctx, t, x, y, &H, eta, XH))
        return 1;
    qp_velocity(ctx, t, x, eta, v);
    potential(p, x, &V, dV);
    values[CH_QP_ENERGY] = 0.5 * p->mass * (v[0] * v[0] + v[1] * v[1]) + V;
    return 0;
}

ch_status ch_quasi_particle_init(ch_quasi_particle *p, double mass, double epsilon,
                                 double stiffness, double quartic, ch_qp_form form,
                                 ch_error *err)
{
    if (!p)
        return ch_error_set(err, CH_ENULL, "particle is NULL");
    if (!(mass > 0.0) || !isfinite(mass))
        return ch_error_set_at(err, CH_EINVAL, "particle.mass",
                               "mass must be positive and finite, got %g", mass);
    if (!isfinite(epsilon) || !isfinite(stiffness) || !isfinite(quartic))
        return ch_error_set(err, CH_EINVAL, "epsilon, stiffness and quartic must be finite");
    *p = (ch_quasi_particle){.mass = mass, .epsilon = epsilon, .stiffness = stiffness,
                             .quartic = quartic};
    p->hamel = (ch_hamel){.n_quasi = 2,
                          .operators = qp_operators,
                          .voronets = form == CH_QP_FORM_318 ? qp_voronets_318 : qp_voronets_317,
                          .eta_rate = qp_eta_rate,
                          .velocity = qp_velocity,
                          .lagrangian = qp_lagrangian,
                          .quasi_velocities = qp_quasi_velocities};
    p->system = (ch_system){.name = "particle in non-linear quasi-velocities",
                            .n = 2,
                            .k = 2,
                            .ctx = p,
                            .hamiltonian = qp_hamiltonian,
                            .n_invariants = CH_QP_N_INVARIANTS,
                            .invariant_names = qp_invariant_names,
                            .invariants = qp_invariants,
                            .hamel = &p->hamel};
    return CH_OK;
}

ch_status ch_quasi_particle_state(const ch_quasi_particle *p, const double position[2],
                                  double vx, double vy, double *x, double *y)
{
    if (!(1.0 - 2.0 * p->epsilon * vx > 0.0))
        return CH_EINVAL;
    x[0] = position[0], x[1] = position[1];
    y[0] = p->mass * vx;
    y[1] = p->mass * vy * (1.0 - 2.0 * p->epsilon * vx);
    return CH_OK;
}

void ch_quasi_particle_velocity(const ch_quasi_particle *p, const double *y, double *vx,
                                double *vy)
{
    *vx = y[0] / p->mass;
    *vy = y[1] / (p->mass - 2.0 * p->epsilon * y[0]);
}
