/* The Appell-Hamel particle: a constraint non-linear in the velocities with Chetayev's
 * virtual displacements (Rumyantsev 1998, sec. 3, eqs. 3.2, 3.11, 3.17, 3.19, 3.21; Appell,
 * Rend. Circ. Mat. Palermo 32, 1911; Hamel, Theoretische Mechanik, 1949; Neimark & Fufaev,
 * Dynamics of Nonholonomic Systems, 1972, ch. I sec. 3).
 *
 * xdot = F(eta) = (eta_1, eta_2, eta_3 + a u), u = |(eta_1, eta_2)|, so the operators
 * X_s = dF/deta_s depend on eta: X1 = d/dx + a eta_1/u d/dz, X2 = d/dy + a eta_2/u d/dz,
 * X3 = d/dz, and the virtual displacements delta z = a (x' delta x + y' delta y)/u are
 * Chetayev's (3.21). Of the Voronets-Hamel coefficients (3.11) only W_s^3 is non-zero:
 * df_3/dxdot = (-a x'/u, -a y'/u, 1), so W_s^3 = -a d/dt(eta_s/u)
 *     = -a sum_p (delta_sp/u - eta_s eta_p/u^3) deta_p/dt,
 * linear in deta/dt; the constrained momentum is y3 = dL* /deta_3 = m (eta_3 + a u) = m a u. */
#include <math.h>
#include <string.h>

#include "chetayev/appell_hamel.h"
#include "internal.h"

static const char *const ah_invariant_names[CH_AH_N_INVARIANTS] = {"energy", "constraint"};

/* The horizontal speed, or 0 where the constraint is not smooth (callers fail there): at
 * u = 0, and once the horizontal velocity has turned against the start's direction (along the
 * exact motion it never does: a stage that shows it has stepped past the stop, where the
 * equations' right-hand side jumps). */
static double horizontal_speed(const ch_appell_hamel *p, const double *eta)
{
    const double u = hypot(eta[0], eta[1]);
    if (!(u > 0.0) || !isfinite(u))
        return 0.0;
    if (eta[0] * p->direction[0] + eta[1] * p->direction[1] < 0.0)
        return 0.0;
    return u;
}

static int ah_hamel_operators(void *ctx, double t, const double *x, const double *eta,
                              double *F, double *F0)
{
    const ch_appell_hamel *p = ctx;
    (void)t, (void)x, (void)F0;
    const double u = horizontal_speed(p, eta);
    if (u == 0.0)
        return 1;
    const double Fv[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0,
                          p->slope * eta[0] / u, p->slope * eta[1] / u, 1.0};
    memcpy(F, Fv, sizeof Fv);
    return 0;
}

static int ah_velocity(void *ctx, double t, const double *x, const double *eta, double *dx)
{
    const ch_appell_hamel *p = ctx;
    (void)t, (void)x;
    const double u = horizontal_speed(p, eta);
    if (u == 0.0)
        return 1;
    dx[0] = eta[0];
    dx[1] = eta[1];
    dx[2] = eta[2] + p->slope * u;
    return 0;
}

/* H* = |y|^2 / 2 m (1 + a^2) + m g z; X_s H* = (a eta_s / u) dH* /dz = m g a eta_s / u. */
static int ah_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                          double *eta, double *XH)
{
    const ch_appell_hamel *p = ctx;
    (void)t;
    const double mu = p->mass * (1.0 + p->slope * p->slope);
    eta[0] = y[0] / mu;
    eta[1] = y[1] / mu;
    const double u = horizontal_speed(p, eta);
    if (u == 0.0)
        return 1;
    *H = 0.5 * (y[0] * eta[0] + y[1] * eta[1]) + p->mass * p->gravity * x[2];
    XH[0] = p->mass * p->gravity * p->slope * eta[0] / u;
    XH[1] = p->mass * p->gravity * p->slope * eta[1] / u;
    return 0;
}

/* Only y3 = m a u is constrained (j = 3). */
static int ah_constrained_momenta(void *ctx, double t, const double *x, const double *y,
                                  double *yc)
{
    const ch_appell_hamel *p = ctx;
    double H, eta[2], XH[2];
    if (ah_hamiltonian(ctx, t, x, y, &H, eta, XH))
        return 1;
    yc[0] = p->mass * p->slope * horizontal_speed(p, eta);
    return 0;
}

/* W0 = 0 and V[(s*3 + 2)*2 + p] = -a (delta_sp/u - eta_s eta_p/u^3): see the top. */
static int ah_voronets(void *ctx, double t, const double *x, const double *eta, double *W0,
                       double *V)
{
    const ch_appell_hamel *p = ctx;
    (void)t, (void)x;
    const double u = horizontal_speed(p, eta);
    if (u == 0.0)
        return 1;
    memset(W0, 0, sizeof(double) * 6);
    memset(V, 0, sizeof(double) * 12);
    for (int s = 0; s < 2; s++)
        for (int q = 0; q < 2; q++)
            V[(s * 3 + 2) * 2 + q] =
                -p->slope * ((s == q ? 1.0 : 0.0) / u - eta[s] * eta[q] / (u * u * u));
    return 0;
}

/* eta = y / m (1 + a^2): deta/dt = dy/dt / m (1 + a^2), nothing from x or t. */
static int ah_eta_rate(void *ctx, double t, const double *x, const double *y, const double *dx,
                       double *G, double *g)
{
    const ch_appell_hamel *p = ctx;
    (void)t, (void)x, (void)y, (void)dx;
    const double mu = p->mass * (1.0 + p->slope * p->slope);
    G[0] = G[3] = 1.0 / mu;
    G[1] = G[2] = 0.0;
    g[0] = g[1] = 0.0;
    return 0;
}

/* L* = m (eta_1^2 + eta_2^2 + (eta_3 + a u)^2) / 2 - m g z. */
static int ah_lagrangian(void *ctx, double t, const double *x, const double *eta, double *L)
{
    const ch_appell_hamel *p = ctx;
    (void)t;
    const double vz = eta[2] + p->slope * hypot(eta[0], eta[1]);
    *L = 0.5 * p->mass * (eta[0] * eta[0] + eta[1] * eta[1] + vz * vz) -
         p->mass * p->gravity * x[2];
    return 0;
}

/* (3.19)-(3.20): eta = (x', y', z' - a |(x', y')|). */
static int ah_quasi_velocities(void *ctx, double t, const double *x, const double *xdot,
                               double *eta)
{
    const ch_appell_hamel *p = ctx;
    (void)t, (void)x;
    eta[0] = xdot[0];
    eta[1] = xdot[1];
    eta[2] = xdot[2] - p->slope * hypot(xdot[0], xdot[1]);
    return 0;
}

static int ah_invariants(void *ctx, double t, const double *x, const double *y, double *values)
{
    ch_appell_hamel *p = ctx;
    double H, eta[3], XH[2], dx[3];
    if (ah_hamiltonian(ctx, t, x, y, &H, eta, XH))
        return 1;
    eta[2] = 0.0;
    if (ah_velocity(ctx, t, x, eta, dx))
        return 1;
    double f[3];
    ah_quasi_velocities(ctx, t, x, dx, f);
    values[CH_AH_ENERGY] = H;
    values[CH_AH_CONSTRAINT] = f[2];
    (void)p;
    return 0;
}

ch_status ch_appell_hamel_init(ch_appell_hamel *p, double mass, double slope, double gravity,
                               ch_error *err)
{
    if (!p)
        return ch_error_set(err, CH_ENULL, "Appell-Hamel particle is NULL");
    if (!(mass > 0.0) || !isfinite(mass))
        return ch_error_set_at(err, CH_EINVAL, "particle.mass",
                               "mass must be positive and finite, got %g", mass);
    if (!isfinite(slope) || !isfinite(1.0 + slope * slope))
        return ch_error_set_at(err, CH_EINVAL, "particle.slope",
                               "slope must be finite, got %g", slope);
    if (!(gravity >= 0.0) || !isfinite(gravity))
        return ch_error_set_at(err, CH_EINVAL, "particle.g",
                               "g must be finite and not negative, got %g", gravity);
    *p = (ch_appell_hamel){.mass = mass, .slope = slope, .gravity = gravity};
    p->hamel = (ch_hamel){.n_quasi = 3,
                          .operators = ah_hamel_operators,
                          .voronets = ah_voronets,
                          .eta_rate = ah_eta_rate,
                          .velocity = ah_velocity,
                          .constrained_momenta = ah_constrained_momenta,
                          .lagrangian = ah_lagrangian,
                          .quasi_velocities = ah_quasi_velocities};
    p->system = (ch_system){.name = "appell_hamel",
                            .n = 3,
                            .k = 2,
                            .ctx = p,
                            .hamiltonian = ah_hamiltonian,
                            .n_invariants = CH_AH_N_INVARIANTS,
                            .invariant_names = ah_invariant_names,
                            .invariants = ah_invariants,
                            .hamel = &p->hamel};
    return CH_OK;
}

void ch_appell_hamel_state(ch_appell_hamel *p, const double position[3], double vx, double vy,
                           double *x, double *y)
{
    const double mu = p->mass * (1.0 + p->slope * p->slope), u = hypot(vx, vy);
    p->direction[0] = u > 0.0 ? vx / u : 0.0;
    p->direction[1] = u > 0.0 ? vy / u : 0.0;
    memcpy(x, position, sizeof(double) * 3);
    y[0] = mu * vx;
    y[1] = mu * vy;
}

void ch_appell_hamel_velocity(const ch_appell_hamel *p, const double *y, double *vx,
                              double *vy)
{
    const double mu = p->mass * (1.0 + p->slope * p->slope);
    *vx = y[0] / mu;
    *vy = y[1] / mu;
}

void ch_appell_hamel_exact(const ch_appell_hamel *p, const double position0[3], double vx0,
                           double vy0, double t, double position[3], double *vx, double *vy)
{
    const double a = p->slope, b = a * p->gravity / (1.0 + a * a);
    const double u0 = hypot(vx0, vy0), u = u0 - b * t;
    const double travelled = u0 * t - 0.5 * b * t * t; /* int u dt */
    const double ex = u0 > 0.0 ? vx0 / u0 : 0.0, ey = u0 > 0.0 ? vy0 / u0 : 0.0;
    position[0] = position0[0] + ex * travelled;
    position[1] = position0[1] + ey * travelled;
    position[2] = position0[2] + a * travelled;
    *vx = ex * u;
    *vy = ey * u;
}

double ch_appell_hamel_stop_time(const ch_appell_hamel *p, double vx0, double vy0)
{
    const double ag = p->slope * p->gravity;
    if (!(ag > 0.0))
        return INFINITY;
    return hypot(vx0, vy0) * (1.0 + p->slope * p->slope) / ag;
}
