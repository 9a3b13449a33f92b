/* A user-defined system: the spherical pendulum written from scratch as a ch_system, checked
 * with ch_system_check and integrated with rk4 and with a splitting built from generic pieces.
 *
 * x is a unit vector in R^3, so(3) acts on it by X_s x = x (x) e_s ([X_r, X_s] = eps_rsm X_m),
 * y are the momenta, H* = |y|^2 / (2 m l^2) + m g l x_3. Kept: H*, y . x and |x|^2 = 1. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <chetayev/chetayev.h>

typedef struct pendulum {
    double m, l, g, inertia[9], inverse_inertia[9];
    ch_mechanical mechanical;
    ch_piece_set pieces;
} pendulum;

static const double so3[27] = {0, 0, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0, 0,
                               0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0, 0};

/* F[i*3 + s] = (x (x) e_s)_i */
static int operators(void *ctx, double t, const double *x, double *F, double *F0)
{
    (void)ctx, (void)t, (void)F0;
    const double f[9] = {0, -x[2], x[1], x[2], 0, -x[0], -x[1], x[0], 0};
    memcpy(F, f, sizeof f);
    return 0;
}

/* V = m g l x_3 and X_s V = m g l (x (x) e_s)_3 */
static int potential(void *ctx, double t, const double *x, double *V, double *XV)
{
    (void)t;
    const pendulum *p = ctx;
    const double w = p->m * p->g * p->l;
    *V = w * x[2];
    XV[0] = -w * x[1], XV[1] = w * x[0], XV[2] = 0.0;
    return 0;
}

static int hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                       double *eta, double *XH)
{
    const pendulum *p = ctx;
    const double J = p->m * p->l * p->l;
    double V;
    potential(ctx, t, x, &V, XH);
    *H = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) / (2 * J) + V;
    for (int s = 0; s < 3; s++)
        eta[s] = y[s] / J;
    return 0;
}

/* The flow of x' = x (x) xi for unit time: a turn by -|xi| about xi (Rodrigues' formula). */
static int exp_action(void *ctx, const double *xi, const double *x, double *out)
{
    (void)ctx;
    const double th = sqrt(xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
    const double v[3] = {x[0], x[1], x[2]};
    if (th == 0.0) {
        memcpy(out, v, sizeof v);
        return 0;
    }
    const double n[3] = {xi[0] / th, xi[1] / th, xi[2] / th}, c = cos(th), s = -sin(th);
    const double nv = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
    const double nx[3] = {n[1] * v[2] - n[2] * v[1], n[2] * v[0] - n[0] * v[2],
                          n[0] * v[1] - n[1] * v[0]};
    for (int i = 0; i < 3; i++)
        out[i] = v[i] * c + nx[i] * s + n[i] * nv * (1 - c);
    return 0;
}

static int constraints(void *ctx, const double *x, double *r)
{
    (void)ctx;
    r[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - 1;
    return 0;
}

static int invariants(void *ctx, double t, const double *x, const double *y, double *v)
{
    double eta[3], XH[3];
    hamiltonian(ctx, t, x, y, &v[0], eta, XH);
    v[1] = y[0] * x[0] + y[1] * x[1] + y[2] * x[2];
    return 0;
}

static const char *const invariant_names[2] = {"energy", "y.x"};
static const char *const constraint_names[1] = {"|x|^2 - 1"};

int main(void)
{
    pendulum p = {.m = 1.5, .l = 0.8, .g = 9.81};
    const double J = p.m * p.l * p.l;
    for (int i = 0; i < 3; i++)
        p.inertia[4 * i] = J, p.inverse_inertia[4 * i] = 1 / J;
    p.mechanical = (ch_mechanical){p.inertia, p.inverse_inertia, potential};
    ch_system sys = {.name = "spherical pendulum", .n = 3, .k = 3, .ctx = &p,
                     .operators = operators, .structure_constants = so3,
                     .hamiltonian = hamiltonian, .exp_action = exp_action,
                     .mechanical = &p.mechanical, .n_constraints = 1,
                     .constraints = constraints, .constraint_names = constraint_names,
                     .n_invariants = 2, .invariant_names = invariant_names,
                     .invariants = invariants};
    ch_error err;
    /* the generic kick and axis rotations: splitting methods for free */
    if (ch_piece_set_attach(&p.pieces, &sys, &err)) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    const double x0[3] = {0.6, 0.0, -0.8}, y0[3] = {0.1, 0.7, 0.2};
    ch_check_report r;
    if (ch_system_check(&sys, 0.0, x0, y0, &r, &err)) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    printf("ch_system_check: commutators %.1e, X_s H* %.1e, exp action %.1e (tolerance %.1e)\n",
           r.commutator, r.XH, r.exp_action, r.tolerance);
    const char *const methods[2] = {"rk4", "split-axes-kahanli8"};
    int bad = 0;
    for (int i = 0; i < 2; i++) {
        double x[3], y[3], inv0[2], inv[2], t = 0.0, res;
        memcpy(x, x0, sizeof x);
        memcpy(y, y0, sizeof y);
        ch_stepper *st = NULL;
        if (ch_stepper_create_by_name(methods[i], &sys, &st, &err)) {
            fprintf(stderr, "%s\n", err.message);
            return 1;
        }
        ch_system_invariants(&sys, t, x, y, inv0);
        ch_status s = ch_integrate(st, &t, 10.0, 0.01, x, y, NULL);
        ch_system_invariants(&sys, t, x, y, inv);
        constraints(&p, x, &res);
        printf("%-20s t = %g  %s  energy error %.2e  y.x error %.2e  |x|^2 - 1 = %.2e\n",
               methods[i], t, ch_status_string(s), inv[0] - inv0[0], inv[1] - inv0[1], res);
        /* rk4 errs by ~1e-7 at h = 0.01 over T = 10; a wrong formula errs at order one */
        bad |= s != CH_OK || !(fabs(inv[0] - inv0[0]) < 1e-5);
        ch_stepper_destroy(st);
    }
    return bad;
}
