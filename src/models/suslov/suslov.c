/* The Suslov problem in Hamel's quasi-velocities (Suslov, Theoretical Mechanics, 1946;
 * Fedorov, Maciejewski & Przybylska, Nonlinearity 22 (2009); Rumyantsev 1998, sec. 3): the
 * full basis is the rigid body's X_s lambda = 1/2 lambda (x) e_s (seed 1.3, 1.4) with the
 * Lie algebra c_12^3 = c_23^1 = c_31^2 = 1 over N = 3; the constraint eta_3 = omega_3 = 0
 * leaves k = 2 free, and the metric (the inertia tensor) gives the constrained momentum
 * y_3 = I_31 omega_1 + I_32 omega_2, through which the reduced equations (3.17)
 * dy_1 = -omega_2 y_3, dy_2 = omega_1 y_3 keep the body's tensor coupling. */
#include <math.h>
#include <string.h>

#include "chetayev/suslov.h"
#include "internal.h"

static const char *const suslov_invariant_names[CH_SUSLOV_N_INVARIANTS] = {
    "energy", "omega3", "norm_error"};

/* epsilon_rsm: c_rs^m of the quaternion operators (the seed's convention) */
static const double so3[27] = {[(0 * 3 + 1) * 3 + 2] = 1.0,  [(1 * 3 + 2) * 3 + 0] = 1.0,
                               [(2 * 3 + 0) * 3 + 1] = 1.0,  [(1 * 3 + 0) * 3 + 2] = -1.0,
                               [(2 * 3 + 1) * 3 + 0] = -1.0, [(0 * 3 + 2) * 3 + 1] = -1.0};

/* F[i*3 + s] = (1/2 lambda (x) (0, e_s))_i */
static void full_operators(const double *l, double *F)
{
    const double Fv[12] = {-l[1], -l[2], -l[3], l[0], -l[3], l[2],
                           l[3],  l[0],  -l[1], -l[2], l[1], l[0]};
    for (int i = 0; i < 12; i++)
        F[i] = 0.5 * Fv[i];
}

static int suslov_hamel_operators(void *ctx, double t, const double *x, const double *eta,
                                  double *F, double *F0)
{
    (void)ctx, (void)t, (void)eta, (void)F0;
    full_operators(x, F);
    return 0;
}

static int suslov_operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx, (void)t, (void)F0;
    double Ff[12];
    full_operators(x, Ff);
    for (int i = 0; i < 4; i++)
        F[i * 2] = Ff[i * 3], F[i * 2 + 1] = Ff[i * 3 + 1];
    return 0;
}

static int suslov_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                              double *eta, double *XH)
{
    const ch_suslov *s = ctx;
    (void)t, (void)x;
    const double *K = s->free_inverse;
    eta[0] = K[0] * y[0] + K[1] * y[1];
    eta[1] = K[2] * y[0] + K[3] * y[1];
    *H = 0.5 * (y[0] * eta[0] + y[1] * eta[1]);
    XH[0] = XH[1] = 0.0;
    return 0;
}

static int suslov_metric(void *ctx, double t, const double *x, double *M)
{
    const ch_suslov *s = ctx;
    (void)t, (void)x;
    memcpy(M, s->inertia, sizeof s->inertia);
    return 0;
}

static int suslov_lagrangian(void *ctx, double t, const double *x, const double *eta, double *L)
{
    const ch_suslov *s = ctx;
    (void)t, (void)x;
    double v = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            v += eta[i] * s->inertia[i * 3 + j] * eta[j];
    *L = 0.5 * v;
    return 0;
}

static int suslov_constraints(void *ctx, const double *x, double *r)
{
    (void)ctx;
    r[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 1.0;
    return 0;
}

static int suslov_project(void *ctx, double *x)
{
    (void)ctx;
    const double n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
    if (!(n > 0.0) || !isfinite(n))
        return 1;
    for (int i = 0; i < 4; i++)
        x[i] /= n;
    return 0;
}

/* omega_3 of the velocity the reduced equations move lambda with, r of seed 1.2 over |lambda|^2
 * (zero by construction; the column shows it). */
static int suslov_invariants(void *ctx, double t, const double *x, const double *y,
                             double *values)
{
    ch_suslov *s = ctx;
    double H, eta[2], XH[2], dx[4], dy[2];
    suslov_hamiltonian(ctx, t, x, y, &H, eta, XH);
    if (ch_system_rhs(&s->system, t, x, y, dx, dy))
        return 1;
    const double n2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
    values[CH_SUSLOV_ENERGY] = H;
    values[CH_SUSLOV_OMEGA3] =
        2.0 * (x[0] * dx[3] - x[3] * dx[0] + x[2] * dx[1] - x[1] * dx[2]) / n2; /* seed 1.2 */
    values[CH_SUSLOV_NORM] = n2 - 1.0;
    return 0;
}

ch_status ch_suslov_init(ch_suslov *s, const double inertia[9], ch_error *err)
{
    if (!s || !inertia)
        return ch_error_set(err, CH_ENULL, "Suslov body or inertia is NULL");
    const double *I = inertia;
    for (int i = 0; i < 9; i++)
        if (!isfinite(I[i]))
            return ch_error_set_at(err, CH_EINVAL, "suslov.inertia", "inertia not finite");
    if (I[1] != I[3] || I[2] != I[6] || I[5] != I[7])
        return ch_error_set_at(err, CH_EINVAL, "suslov.inertia", "inertia not symmetric");
    /* positive definite: leading principal minors */
    const double m1 = I[0], m2 = I[0] * I[4] - I[1] * I[3];
    const double m3 = I[0] * (I[4] * I[8] - I[5] * I[7]) - I[1] * (I[3] * I[8] - I[5] * I[6]) +
                      I[2] * (I[3] * I[7] - I[4] * I[6]);
    if (!(m1 > 0.0 && m2 > 0.0 && m3 > 0.0))
        return ch_error_set_at(err, CH_EINVAL, "suslov.inertia",
                               "inertia must be positive definite");
    memset(s, 0, sizeof *s);
    memcpy(s->inertia, inertia, sizeof s->inertia);
    s->free_inverse[0] = I[4] / m2, s->free_inverse[1] = -I[1] / m2;
    s->free_inverse[2] = -I[3] / m2, s->free_inverse[3] = I[0] / m2;
    s->hamel = (ch_hamel){.n_quasi = 3,
                          .operators = suslov_hamel_operators,
                          .structure_constants = so3,
                          .metric = suslov_metric,
                          .lagrangian = suslov_lagrangian};
    s->system = (ch_system){.name = "suslov",
                            .n = 4,
                            .k = 2,
                            .ctx = s,
                            .operators = suslov_operators,
                            .hamiltonian = suslov_hamiltonian,
                            .n_constraints = 1,
                            .constraints = suslov_constraints,
                            .project = suslov_project,
                            .n_invariants = CH_SUSLOV_N_INVARIANTS,
                            .invariant_names = suslov_invariant_names,
                            .invariants = suslov_invariants,
                            .hamel = &s->hamel};
    return CH_OK;
}

void ch_suslov_state(const ch_suslov *s, const double quaternion[4], double w1, double w2,
                     double *x, double *y)
{
    memcpy(x, quaternion, sizeof(double) * 4);
    y[0] = s->inertia[0] * w1 + s->inertia[1] * w2;
    y[1] = s->inertia[3] * w1 + s->inertia[4] * w2;
}

void ch_suslov_omega(const ch_suslov *s, const double *y, double *w1, double *w2)
{
    *w1 = s->free_inverse[0] * y[0] + s->free_inverse[1] * y[1];
    *w2 = s->free_inverse[2] * y[0] + s->free_inverse[3] * y[1];
}

ch_status ch_suslov_exact(const ch_suslov *s, double w1, double w2, double t, double *w1_t,
                          double *w2_t)
{
    const double *I = s->inertia;
    if (I[0] != I[4] || I[1] != 0.0)
        return CH_EINVAL;
    /* psi = phi - phi0 with phi0 = atan2(I_23, I_13): psi' = k cos psi, k = r c / A, solved by
     * psi = gd(k t + C) (gd u = atan(sinh u), whose derivative is sech u = cos gd u); a start
     * with cos psi < 0 is the same motion shifted by pi and run backwards */
    const double r = hypot(w1, w2), c = hypot(I[2], I[5]), k = r * c / I[0];
    const double phi0 = atan2(I[5], I[2]);
    double psi = atan2(w2, w1) - phi0;
    psi = atan2(sin(psi), cos(psi)); /* into (-pi, pi] */
    double shift = 0.0, sign = 1.0;
    if (cos(psi) < 0.0) {
        const double pi = 3.14159265358979323846;
        shift = psi > 0.0 ? pi : -pi;
        psi -= shift;
        sign = -1.0;
    }
    double psi_t = psi;
    if (cos(psi) > 0.0 && k > 0.0)
        psi_t = atan(sinh(sign * k * t + asinh(tan(psi))));
    const double phi = phi0 + shift + psi_t;
    *w1_t = r * cos(phi);
    *w2_t = r * sin(phi);
    return CH_OK;
}
