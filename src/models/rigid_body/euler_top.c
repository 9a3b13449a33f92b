/* The exact free rigid body (Euler top): body momenta by Jacobi elliptic functions and the
 * attitude by the elliptic integral of the third kind in Carlson's form.
 *
 * References:
 *  - E. Celledoni, F. Fasso, N. Safstrom, A. Zanna, "The exact computation of the free rigid
 *    body motion and its use in splitting methods", SIAM J. Sci. Comput. 30 (2008) 2084-2112:
 *    the attitude as (rotation about the fixed angular momentum by an angle psi(t)) composed with
 *    a rotation built from the body momentum, psi from Pi(n; phi | m) computed with Carlson's
 *    R_F and R_J.
 *  - L. D. Landau, E. M. Lifshitz, Mechanics, sec. 37: the Jacobi-function solution of Euler's
 *    equations and dpsi/dt = M (a_x M_x^2 + a_y M_y^2) / (M_x^2 + M_y^2) for Euler angles whose
 *    body pole is a principal axis.
 *  - B. C. Carlson, Numer. Algorithms 10 (1995) 13-26 (the integrals, see src/core/elliptic.c).
 *
 * Derivation used here. Relabel the principal axes by a proper signed permutation v = T y so
 * that v_z is the axis the momentum circulates about (v_z never vanishes; v_z > 0), v_x the
 * middle axis and v_y the other extreme axis, and v_y(0) >= 0. With a_i = 1/I_i,
 *   p = (a_x - a_y)/(a_z - a_y),  q = (a_z - a_x)/(a_z - a_y)  (p + q = 1, both in (0, 1)),
 * Euler's equations v' = v x (a v) are solved by
 *   v_z = alpha dn(u), v_x = beta sn(u), v_y = gamma cn(u),  u = w t + u0,
 *   alpha^2 = v_z^2 + p v_x^2, gamma^2 = v_y^2 + q v_x^2, beta = gamma / sqrt(q),
 *   m = p gamma^2 / (q alpha^2), 1 - m = (q v_z^2 - p v_y^2) / (q alpha^2),
 *   w = (a_z - a_y) sqrt(q) alpha,  u0 = F(phi0 | m),  sin phi0 = v_x / beta, cos phi0 = v_y/gamma,
 * each amplitude a sum of non-negative terms (only 1 - m carries the separatrix' cancellation).
 * The attitude is R(t) = S Rz(psi) Rx(theta) Rz(phi) T with Euler angles (z-x-z) whose body pole
 * is the circulation axis, cos theta = v_z / G, tan phi = v_x / v_y, and S a constant rotation
 * taking e_z to the fixed angular momentum direction. Landau-Lifshitz' psi' becomes
 *   psi' = a_z G - G (a_z - a_y) / (1 + (p/q) sn^2 u),
 * whose integral is the third-kind integral with characteristic n = -p/q < 0 (no poles):
 *   psi(t) - psi(0) = a_y G t + (G p / (3 alpha)) [W(u) - W(u0)],
 *   W(u) = 2j R_J(0, q mc, q, 1) + sn^3 R_J(q cn^2, q dn^2, q, q + p sn^2),
 * with u = 2jK + r, |r| <= K, sn, cn, dn taken at r (Pi's quasi-periodicity; the R_J arguments
 * are scaled by q, R_J being homogeneous of degree -3/2). Then
 *   lambda(t) = lambda(0) (x) T^-1 [ conj(Q(0)) (x) qz(psi(t) - psi(0)) (x) Q(t) ] T,
 *   Q = qx(theta) (x) qz(phi),
 * with phi unwrapped (phi = j pi + atan(v_x / v_y) on the reduced r) so that the quaternion is
 * the continuous lift of the kinematics lambda' = 1/2 lambda (x) (0, omega).
 * When p > q (|n| = p/q > 1, up to 1/q for nearly symmetric bodies) the Euler pole is the other
 * extreme axis y instead, which v never reaches either (v_z != 0): with (A, B, C) = (z, x, y),
 *   psi' = a_y G + G (a_z - a_y) / (1 + nu sn^2 u),  nu = gamma^2 / alpha^2 = m q / p < 1,
 *   psi(t) - psi(0) = a_z G t - (G nu / (3 sqrt(q) alpha)) [W(u) - W(u0)],
 *   W(u) = 2j R_J(0, mc, 1, 1 + nu) + sn^3 R_J(cn^2, dn^2, 1, 1 + nu sn^2),
 * and phi = atan2(v_z, v_x) stays in (0, pi). The two characteristics multiply to m <= 1, and
 * the smaller keeps the third-kind part a correction instead of a term that nearly cancels
 * F (W(u) - W(u0) would otherwise lose digits as 1/sqrt(q)).
 * Bodies with two equal moments (and spheres, and steady rotations about a principal axis) are
 * the regular precession lambda(t) = lambda(0) (x) rot(y0/G, a_perp G t) (x) rot(e_s, c t),
 * c = (a_s - a_perp) y_s, y(t) = rot(e_s, -c t) y0.
 */
#include "chetayev/elliptic.h"
#include "chetayev/quaternion.h"

#include <math.h>
#include <stddef.h>

#define CH_PI 3.14159265358979323846

/* What the motion from one initial momentum is, computed once per call. */
typedef struct motion {
    int regular; /* 1: regular precession (symmetric body or steady rotation) */
    double g;    /* |y| */
    /* regular precession */
    int axis_s;       /* symmetry axis index, or -1 (sphere / steady rotation) */
    double spin;      /* c: body rate about e_s */
    double prec;      /* a_perp G: rate about y0/G */
    double yhat0[3];  /* y0 / G */
    double y0[3];
    /* elliptic case: v = T y with v[k] = sgn[k] y[idx[k]], k = x, y, z */
    int idx[3];
    double sgn[3];
    double p, q, sq, alpha, beta, gamma, m, mc, w, u0, kk;
    int pole_y;       /* Euler pole: 0 the circulation axis z, 1 the other extreme axis y */
    int ec[3];        /* Euler axes (A, B, C = pole) as indices into v = (v_x, v_y, v_z) */
    double rate;      /* psi' = rate + cpsi d/dt W */
    double cpsi, sig, tau, w0, rjc; /* W = s^3 R_J(sig c^2, sig d^2, sig, sig + tau s^2) */
    double q0conj[4]; /* conj(qx(theta0) (x) qz(phi0)) */
} motion;

/* Rotation by angle about a unit axis. */
static void qaxis(const double axis[3], double angle, double out[4])
{
    double s = sin(0.5 * angle);
    out[0] = cos(0.5 * angle);
    out[1] = s * axis[0];
    out[2] = s * axis[1];
    out[3] = s * axis[2];
}

/* qx(theta) from the pole component vc = G cos theta and rho = G sin theta >= 0: the half-angle
 * cosine and sine from sums only (no 1 - |cos theta|), for either sign of vc. */
static void qx_of(double vc, double rho, double out[4])
{
    double g = sqrt(vc * vc + rho * rho);
    double t = sqrt(2.0 * g * (g + fabs(vc)));
    double big = 1.0, small = 0.0;
    if (t > 0.0) {
        big = t / (2.0 * g);
        small = rho / t;
    }
    out[0] = vc >= 0.0 ? big : small;
    out[1] = vc >= 0.0 ? small : big;
    out[2] = 0.0;
    out[3] = 0.0;
}

static int finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static int check_inertia(const double inertia[3])
{
    for (int i = 0; i < 3; i++)
        if (!(inertia[i] > 0.0) || !isfinite(inertia[i]))
            return 0;
    return 1;
}

/* The regular precession of a body whose moments about the axes other than s are equal
 * (s = -1: all equal, or a steady rotation: no spin term). */
static void setup_regular(motion *mo, const double inertia[3], const double y[3], int s,
                          double iperp)
{
    mo->regular = 1;
    mo->axis_s = s;
    mo->prec = mo->g / iperp;
    /* c = (a_s - a_perp) y_s = (I_perp - I_s) y_s / (I_s I_perp) */
    mo->spin = s >= 0 ? (iperp - inertia[s]) / (inertia[s] * iperp) * y[s] : 0.0;
    for (int i = 0; i < 3; i++) {
        mo->yhat0[i] = y[i] / mo->g;
        mo->y0[i] = y[i];
    }
}

/* The third-kind part sn^3 R_J(sig cn^2, sig dn^2, sig, sig + tau sn^2) of W at one phase
 * |r| <= K given by its sn, cn, dn. */
static double third_kind(const motion *mo, double s, double c, double d)
{
    if (s == 0.0)
        return 0.0;
    double sg = mo->sig;
    return s * s * s * ch_carlson_rj(sg * c * c, sg * d * d, sg, sg + mo->tau * s * s);
}

/* Sign of the permutation (i0, i1, i2) of (0, 1, 2). */
static double perm_sign(int i0, int i1)
{
    return (i1 - i0 + 3) % 3 == 1 ? 1.0 : -1.0;
}

static void setup(motion *mo, const double inertia[3], const double y[3], int attitude)
{
    mo->g = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
    /* Sort the axes by inertia (ascending): s0 <= s1 <= s2. */
    int s0 = 0, s1 = 1, s2 = 2, t;
    if (inertia[s0] > inertia[s1]) {
        t = s0;
        s0 = s1;
        s1 = t;
    }
    if (inertia[s1] > inertia[s2]) {
        t = s1;
        s1 = s2;
        s2 = t;
    }
    if (inertia[s0] > inertia[s1]) {
        t = s0;
        s0 = s1;
        s1 = t;
    }
    double i0 = inertia[s0], i1 = inertia[s1], i2 = inertia[s2];
    int nzero = (y[0] == 0.0) + (y[1] == 0.0) + (y[2] == 0.0);
    if (i0 == i2) {
        setup_regular(mo, inertia, y, -1, i0);
        return;
    }
    if (i0 == i1) {
        setup_regular(mo, inertia, y, s2, i0);
        return;
    }
    if (i1 == i2) {
        setup_regular(mo, inertia, y, s0, i1);
        return;
    }
    if (nzero == 2) {
        /* Steady rotation about a principal axis: y0/G is that axis. */
        int k = y[0] != 0.0 ? 0 : (y[1] != 0.0 ? 1 : 2);
        setup_regular(mo, inertia, y, -1, inertia[k]);
        return;
    }
    mo->regular = 0;
    /* p1, q1 for the circulation about the axis of least inertia, written with differences of
     * moments (exact for exactly given moments) rather than of their reciprocals. */
    double p1 = (i2 - i1) * i0 / ((i2 - i0) * i1);
    double q1 = (i1 - i0) * i2 / ((i2 - i0) * i1);
    double e = q1 * y[s0] * y[s0] - p1 * y[s2] * y[s2];
    int iz, iy;
    double p, q, num;
    if (e >= 0.0) {
        iz = s0;
        iy = s2;
        p = p1;
        q = q1;
        num = e;
    } else {
        iz = s2;
        iy = s0;
        p = q1;
        q = p1;
        num = -e;
    }
    int ix = s1;
    double sx = perm_sign(ix, iy), sy = 1.0, sz = 1.0;
    double vx = sx * y[ix], vy = y[iy], vz = y[iz];
    /* Pairs of sign flips keep T proper: v_z > 0 (the circulating component) and v_y(0) >= 0
     * (so that |phi0| <= pi/2, u0 in [-K, K], and cn > 0 on the separatrix). */
    if (vz < 0.0) {
        sz = -sz;
        sx = -sx;
        vz = -vz;
        vx = -vx;
    }
    if (vy < 0.0) {
        sy = -sy;
        sx = -sx;
        vy = -vy;
        vx = -vx;
    }
    mo->idx[0] = ix;
    mo->idx[1] = iy;
    mo->idx[2] = iz;
    mo->sgn[0] = sx;
    mo->sgn[1] = sy;
    mo->sgn[2] = sz;
    mo->p = p;
    mo->q = q;
    mo->sq = sqrt(q);
    double alpha2 = vz * vz + p * vx * vx;
    double gamma2 = vy * vy + q * vx * vx;
    mo->alpha = sqrt(alpha2);
    mo->gamma = sqrt(gamma2);
    mo->beta = mo->gamma / mo->sq;
    double m = p * gamma2 / (q * alpha2);
    double mc = num / (q * alpha2);
    /* Take the smaller of m, 1 - m from its own formula, the other by difference. */
    if (m > 0.5)
        m = 1.0 - mc;
    else
        mc = 1.0 - m;
    mo->m = m;
    mo->mc = mc;
    double iyv = inertia[iy], izv = inertia[iz];
    /* a_z - a_y = (I_y - I_z) / (I_y I_z) */
    double azy = (iyv - izv) / (iyv * izv);
    mo->w = azy * mo->sq * mo->alpha;
    mo->kk = mc > 0.0 ? ch_carlson_rf(0.0, mc, 1.0) : INFINITY;
    double sn0 = mo->sq * vx / mo->gamma;
    double cn0 = vy / mo->gamma;
    double dn0 = vz / mo->alpha;
    /* u0 = F(phi0 | m) = sin phi0 R_F(cos^2 phi0, dn0^2, 1), |phi0| <= pi/2, with dn0^2 taken
     * from the data rather than as 1 - m sin^2 phi0 (which cancels near the separatrix). */
    mo->u0 = sn0 * ch_carlson_rf(cn0 * cn0, dn0 * dn0, 1.0);
    if (!attitude)
        return;
    /* The Euler pole with the smaller characteristic (see the top of the file). */
    double v0[3] = {vx, vy, vz};
    mo->pole_y = p > q;
    if (!mo->pole_y) {
        mo->ec[0] = 0;
        mo->ec[1] = 1;
        mo->ec[2] = 2;
        mo->rate = mo->g / iyv;
        mo->cpsi = mo->g * p / (3.0 * mo->alpha);
        mo->sig = q;
        mo->tau = p;
    } else {
        mo->ec[0] = 2;
        mo->ec[1] = 0;
        mo->ec[2] = 1;
        mo->rate = mo->g / izv;
        double nu = gamma2 / alpha2;
        mo->cpsi = -mo->g * nu / (3.0 * mo->sq * mo->alpha);
        mo->sig = 1.0;
        mo->tau = nu;
    }
    mo->w0 = third_kind(mo, sn0, cn0, dn0);
    mo->rjc = mc > 0.0 ? ch_carlson_rj(0.0, mo->sig * mc, mo->sig, mo->sig + mo->tau) : 0.0;
    double ea = v0[mo->ec[0]], eb = v0[mo->ec[1]], ecv = v0[mo->ec[2]];
    double qx0[4], qz0[4], q0[4];
    qx_of(ecv, sqrt(ea * ea + eb * eb), qx0);
    double phi0 = atan2(ea, eb);
    qz0[0] = cos(0.5 * phi0);
    qz0[1] = 0.0;
    qz0[2] = 0.0;
    qz0[3] = sin(0.5 * phi0);
    ch_quat_mul(qx0, qz0, q0);
    mo->q0conj[0] = q0[0];
    mo->q0conj[1] = -q0[1];
    mo->q0conj[2] = -q0[2];
    mo->q0conj[3] = -q0[3];
}

/* Regular precession at time t: momenta, and the body-frame attitude increment dq
 * (lambda(t) = lambda(0) (x) dq) when dq is non-NULL. */
static void eval_regular(const motion *mo, double t, double y[3], double dq[4])
{
    double c = mo->spin;
    for (int i = 0; i < 3; i++)
        y[i] = mo->y0[i];
    if (mo->axis_s >= 0 && c != 0.0) {
        /* y' = c (y x e_s): (y_k1, y_k2) turn by -c t, (k1, k2, s) cyclic. */
        int k1 = (mo->axis_s + 1) % 3, k2 = (mo->axis_s + 2) % 3;
        double cs = cos(c * t), sn = sin(c * t);
        y[k1] = mo->y0[k1] * cs + mo->y0[k2] * sn;
        y[k2] = -mo->y0[k1] * sn + mo->y0[k2] * cs;
    }
    if (!dq)
        return;
    double a[4], b[4] = {1.0, 0.0, 0.0, 0.0};
    qaxis(mo->yhat0, mo->prec * t, a);
    if (mo->axis_s >= 0) {
        double e[3] = {0.0, 0.0, 0.0};
        e[mo->axis_s] = 1.0;
        qaxis(e, c * t, b);
    }
    ch_quat_mul(a, b, dq);
}

/* Elliptic case at time t (see the derivation at the top of the file). */
static void eval_elliptic(const motion *mo, double t, double y[3], double dq[4])
{
    double u = mo->w * t + mo->u0;
    double j = 0.0, r = u;
    if (isfinite(mo->kk)) {
        j = nearbyint(u / (2.0 * mo->kk));
        r = u - 2.0 * j * mo->kk;
    }
    double s, c, d;
    ch_jacobi_sncndn_mc(r, mo->mc, &s, &c, &d);
    /* sn and cn change sign over each 2K (their period is 4K), dn does not. */
    double odd = fmod(j, 2.0) != 0.0 ? -1.0 : 1.0;
    double v[3] = {odd * mo->beta * s, odd * mo->gamma * c, mo->alpha * d};
    for (int k = 0; k < 3; k++)
        y[mo->idx[k]] = mo->sgn[k] * v[k];
    if (!dq)
        return;
    double wv = third_kind(mo, s, c, d);
    if (j != 0.0)
        wv += 2.0 * j * mo->rjc;
    double dpsi = mo->rate * t + mo->cpsi * (wv - mo->w0);
    double ea = v[mo->ec[0]], eb = v[mo->ec[1]], ecv = v[mo->ec[2]];
    /* phi = atan2(e_A, e_B) as a continuous function of t. About z, e_B = v_y = gamma cn turns
     * through zero: unwrap on the reduced phase, where cn(r) >= 0 up to round-off (hence |c|).
     * About y, e_A = v_z > 0 keeps phi in (0, pi). */
    double phi = mo->pole_y ? atan2(ea, eb) : j * CH_PI + atan2(s, mo->sq * fabs(c));
    double qz[4] = {cos(0.5 * dpsi), 0.0, 0.0, sin(0.5 * dpsi)};
    double qx[4], qf[4] = {cos(0.5 * phi), 0.0, 0.0, sin(0.5 * phi)};
    qx_of(ecv, sqrt(ea * ea + eb * eb), qx);
    double a[4], b[4];
    ch_quat_mul(mo->q0conj, qz, a);
    ch_quat_mul(a, qx, b);
    ch_quat_mul(b, qf, a);
    /* Back to body axes: Euler axis k is v[ec[k]] = sgn[ec[k]] y[idx[ec[k]]]. */
    dq[0] = a[0];
    for (int k = 0; k < 3; k++)
        dq[1 + mo->idx[mo->ec[k]]] = mo->sgn[mo->ec[k]] * a[1 + k];
}

/* A power of two near max |y_i| (y non-zero). The motion is homogeneous,
 * y(t; y0) = s yhat(s t; y0 / s) with the same attitude, so working with y0 / s keeps squares
 * of the momenta clear of overflow and underflow; powers of two make the scaling exact. */
static double momentum_scale(const double y[3])
{
    double a = fmax(fabs(y[0]), fmax(fabs(y[1]), fabs(y[2])));
    int e;
    frexp(a, &e);
    return ldexp(1.0, e);
}

/* The motion from momentum y after time t: new momenta yn and, if dq is non-NULL, the attitude
 * increment dq (lambda(t) = lambda(0) (x) dq). y is non-zero and finite, t finite. */
static void evolve(const double inertia[3], const double y[3], double t, double yn[3],
                   double dq[4])
{
    double sc = momentum_scale(y), ys[3] = {y[0] / sc, y[1] / sc, y[2] / sc};
    motion mo;
    setup(&mo, inertia, ys, dq != NULL);
    if (mo.regular)
        eval_regular(&mo, t * sc, yn, dq);
    else
        eval_elliptic(&mo, t * sc, yn, dq);
    for (int i = 0; i < 3; i++)
        yn[i] *= sc;
}

ch_status ch_euler_top_momenta(const double inertia[3], const double y0[3], double t,
                               double y[3])
{
    if (!inertia || !y0 || !y)
        return CH_ENULL;
    if (!check_inertia(inertia))
        return CH_EINERTIA;
    if (!finite3(y0) || !isfinite(t))
        return CH_ENONFINITE;
    double out[3];
    if (t == 0.0 || (y0[0] == 0.0 && y0[1] == 0.0 && y0[2] == 0.0)) {
        for (int i = 0; i < 3; i++)
            y[i] = y0[i];
        return CH_OK;
    }
    evolve(inertia, y0, t, out, NULL);
    if (!finite3(out))
        return CH_ENONFINITE;
    for (int i = 0; i < 3; i++)
        y[i] = out[i];
    return CH_OK;
}

ch_status ch_euler_top_flow(const double inertia[3], double t, double lambda[4], double y[3])
{
    if (!inertia || !lambda || !y)
        return CH_ENULL;
    if (!check_inertia(inertia))
        return CH_EINERTIA;
    if (!finite3(y) || !isfinite(t) || !isfinite(lambda[0]) || !finite3(lambda + 1))
        return CH_ENONFINITE;
    if (t == 0.0 || (y[0] == 0.0 && y[1] == 0.0 && y[2] == 0.0))
        return CH_OK;
    double yn[3], dq[4], ln[4];
    evolve(inertia, y, t, yn, dq);
    ch_quat_mul(lambda, dq, ln);
    if (!finite3(yn) || !isfinite(ln[0]) || !finite3(ln + 1))
        return CH_ENONFINITE;
    for (int i = 0; i < 4; i++)
        lambda[i] = ln[i];
    for (int i = 0; i < 3; i++)
        y[i] = yn[i];
    return CH_OK;
}
