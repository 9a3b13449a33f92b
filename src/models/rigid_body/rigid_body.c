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
#include "quaternion_inline.h"
#include "rb_effect.h"

/* so(3): c_rs^m = epsilon_rsm, index (r*3 + s)*3 + m. */
static const double so3_structure[27] = {
    /* r=0 */ 0, 0, 0, /* s=1 */ 0, 0, 1, /* s=2 */ 0, -1, 0,
    /* r=1 */ 0, 0, -1, 0, 0, 0, 1, 0, 0,
    /* r=2 */ 0, 1, 0, -1, 0, 0, 0, 0, 0};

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

/* sum_s eta_s X_s lambda = 1/2 lambda (x) (0, eta), F eta's value (rb_effect.h). */
static int rb_operator_action(void *ctx, double t, const double *l, const double *e,
                              double *dx)
{
    (void)ctx;
    (void)t;
    ch_rb_operator_action(l, e, dx);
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

int ch_rb_potential(void *ctx, double t, const double *x, double *V, double *XV)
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

void ch_rb_evaluate(const ch_rigid_body *rb, unsigned long *calls, double t, const double *x,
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
    ch_rb_evaluate(rb, rb->count_effects ? rb->effect_calls : NULL, t, x, y, H, eta, XH);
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
    ch_quat_vertical_inline(x, g);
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

static int rb_exp_action(void *ctx, const double *xi, const double *x, double *x_out)
{
    (void)ctx;
    ch_quat_exp_action(xi, x, x_out);
    return 0;
}

static int rb_exp_action_increment(void *ctx, const double *xi, const double *x, double *dx)
{
    (void)ctx;
    ch_quat_exp_action_increment(xi, x, dx);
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

/* The gradients in y of the conserved momenta: the absolute angular momentum R(lambda) y has
 * the rows of R (e_i rotated into the body: R^T e_i), of which gravity leaves the vertical
 * one, gamma = R^T e_3, the area integral's. In a rotating frame R is the absolute attitude,
 * the frame's at t composed with lambda (as rb_invariants has it). */
static int rb_momenta(void *ctx, double t, const double *x, double *a)
{
    const ch_rigid_body *rb = ctx;
    double q[4] = {x[0], x[1], x[2], x[3]};
    if (rb->frames.rotating.enabled) {
        double attitude[4];
        ch_rigid_body_frame_attitude(rb, t, attitude);
        ch_quat_mul(attitude, x, q);
    }
    if (rb->first_integrals.n_momenta == 1) {
        ch_quat_vertical(q, a);
        return 0;
    }
    for (int i = 0; i < 3; i++) {
        const double e[3] = {i == 0, i == 1, i == 2};
        ch_quat_rotate_inverse(q, e, a + 3 * i);
    }
    return 0;
}

/* Equal moments up to the rounding of inputs written to about 15 digits. */
static int close_to(double a, double b) { return fabs(a - b) <= 1e-12 * (fabs(a) + fabs(b)); }

/* The effects a body may have, in evaluation order (rb_effect.h). */
#define CH_RB_EFFECT_POINTER(name) &ch_rb_effect_##name,
static const ch_rb_effect *const effects[] = {CH_RB_EFFECT_LIST(CH_RB_EFFECT_POINTER)};
#undef CH_RB_EFFECT_POINTER
#define N_EFFECTS (sizeof effects / sizeof effects[0])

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
    if (!isfinite(p->mass) || !isfinite(p->g) || !ch_rb_finite3(p->center_of_mass))
        return ch_error_set_at(err, CH_ENONFINITE,
                               !isfinite(p->mass) ? "body.mass"
                               : !isfinite(p->g)  ? "gravity.g"
                                                  : "body.center_of_mass",
                               "mass, g or centre of mass is not finite");
    if (p->mass < 0.0)
        return ch_error_set_at(err, CH_EINVAL, "body.mass", "mass = %g is negative", p->mass);
    if (!frames)
        frames = &inertial;
    for (size_t e = 0; e < N_EFFECTS; e++)
        if (effects[e]->check && effects[e]->enabled(p, frames)) {
            ch_status st = effects[e]->check(p, frames, err);
            if (st)
                return st;
        }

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
    for (size_t e = 0; e < N_EFFECTS; e++)
        if (effects[e]->enabled(p, frames)) {
            if (effects[e]->setup)
                effects[e]->setup(rb);
            rb->effects[rb->n_effects++] = effects[e];
        }

    const double *rc = p->center_of_mass;
    if (close_to(I[0], I[1]) && rc[0] == 0.0 && rc[1] == 0.0)
        rb->cases |= CH_RB_LAGRANGE;
    /* Kovalevskaya's integral in absolute variables (y and gamma are absolute, so a rotating
     * frame keeps it); a constant vertical w0 only changes g to g + w0_zeta. */
    int kova_field = !accelerating || (af->amplitude == 0.0 && !af->gauge &&
                                       af->acceleration[0] == 0.0 && af->acceleration[1] == 0.0);
    rb->kovalevskaya_g = p->g + (accelerating ? af->acceleration[2] : 0.0);
    if (p->gravity && kova_field && close_to(I[0], I[1]) && close_to(I[0], 2.0 * I[2]) && rc[2] == 0.0)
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
    rb->mechanical.potential = ch_rb_potential;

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
    s->exp_action_increment = rb_exp_action_increment;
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
    /* The declared first integrals are what the model keeps (rb_keeping.c): H*, and the area
     * (the absolute vertical momentum, also in a frame turning about the vertical) when it is
     * kept; a body without gravity or a moving origin keeps all three absolute components. A
     * projection must not move a kept momentum the splittings keep exactly, so every one the
     * model keeps is declared. */
    if (ch_rigid_body_invariant_kept(rb, CH_RB_ENERGY, NULL, 0) == CH_RB_KEPT &&
        !s->time_operator && !s->forces) {
        rb->first_integrals.energy = 1;
        if (ch_rigid_body_invariant_kept(rb, CH_RB_AREA, NULL, 0) == CH_RB_KEPT) {
            const int torque = p->gravity && p->mass != 0.0 && p->g != 0.0 &&
                               (rc[0] != 0.0 || rc[1] != 0.0 || rc[2] != 0.0);
            const int free_body = !torque && !accelerating;
            rb->first_integrals.n_momenta = free_body ? 3 : 1;
            rb->first_integrals.momenta = rb_momenta;
        }
        rb->first_integrals.system = s;
        s->first_integrals = &rb->first_integrals;
    }
    /* the written-out right-hand side covers the free body and gravity alone; with a frame or
     * a gauge the model leaves the generic path in charge */
    if (rb->n_effects == 0 || s->hamiltonian == rb_hamiltonian_gravity) {
        s->rhs = rb->n_effects ? ch_rb_fused_rhs_gravity : ch_rb_fused_rhs_free;
        s->rhs_system = s;
    }
    /* The frame piece is exact on its own; with the gauge no term of H* separates from y. */
    const int frame_piece = rotating && !(accelerating && af->gauge);
    if (frame_piece) {
        rb->pieces[s->n_pieces] = (ch_piece){"frame", CH_PIECE_OTHER, -1, ch_rb_piece_frame};
        s->pieces = rb->pieces;
        s->n_pieces++;
    }
    if (s->mechanical || frame_piece) {
        rb->piece_system = *s;
        rb->piece_system.mechanical = &rb->mechanical;
        rb->piece_system.n_pieces = 0;
        rb->piece_system.pieces = NULL;
    }
    ch_rb_attach_pieces(rb);
    ch_rb_attach_symmetric_pieces(rb);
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
        ch_rb_evaluate(rb, NULL, 0.0, x, zero, &H, eta0, XH);
    for (int i = 0; i < 3; i++)
        y[i] = rb->params.inertia[i] * (omega[i] - eta0[i]);
    return CH_OK;
}

void ch_rigid_body_omega(const ch_rigid_body *rb, double t, const double x[4], const double y[3],
                         double omega[3])
{
    double H, XH[3];
    ch_rb_evaluate(rb, NULL, t, x, y, &H, omega, XH);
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

