/* Jacobi elliptic functions and Legendre/Carlson elliptic integrals, real arguments.
 *
 * References:
 *  - B. C. Carlson, "Numerical computation of real or complex elliptic integrals",
 *    Numerical Algorithms 10 (1995) 13-26: the duplication algorithms for R_F, R_C, R_D, R_J,
 *    their stopping rules and truncated series (sec. 2), and the Cauchy principal value of
 *    R_J for p < 0 reduced to a positive p (sec. 2, the relation between R_J(.., p) and
 *    R_J(.., q)); its sec. 3 test values are used by tests/test_elliptic.c.
 *  - NIST DLMF sec. 22.7 (descending Landen/Gauss transformation of sn, cn, dn), 19.25 (Legendre
 *    integrals in Carlson's forms), 19.6 (special values).
 *
 * Parameter convention: m = k^2. The Jacobi functions are evaluated by the descending Gauss
 * transformation carried in a form whose every step adds and multiplies positive quantities
 * only, so that sn, cn and dn keep full relative accuracy even when m is within round-off of 1
 * (dn then as small as sqrt(1 - m)); m = 1 exactly is tanh/sech.
 */
#include "chetayev/elliptic.h"

#include <math.h>

/* pi split for argument reduction: PI_HI = fl(pi), PI_LO = fl(pi - PI_HI). */
#define CH_PI_HI 3.141592653589793
#define CH_PI_LO 1.2246467991473532e-16

/* Carlson's tolerance r: the relative truncation error of each duplication series is below
 * about r; a value under eps/2 makes the series error invisible in double precision. */
#define CARLSON_R 1.0e-17

/* Duplications never needed beyond this many for finite positive arguments of any magnitude
 * (each one divides the spread of the arguments by at least 4 once they are comparable). */
#define CARLSON_MAX_ITER 200

/* Gauss-transformation levels: the parameter squares at each level, so even the least
 * subnormal mc needs fewer than 20. */
#define JACOBI_MAX_LEVELS 40

/* Below this parameter, sn(z | m) = sin z and cn = cos z to far better than round-off
 * (the first correction is of order m z / 4). */
#define JACOBI_M_BASE 1.0e-24

static double max4(double a, double b, double c, double d)
{
    double m = a;
    if (b > m)
        m = b;
    if (c > m)
        m = c;
    if (d > m)
        m = d;
    return m;
}

/* Carlson's factors Q / max|A0 - x| for r = CARLSON_R: (3r)^(-1/6) for R_F, (r/4)^(-1/6) for
 * R_D and R_J, (3r)^(-1/8) for R_C (a few more digits than they need). */
#define RF_QFAC 567.3004449747444
#define RJ_QFAC 858.3742189325567
#define RC_QFAC 116.24113535263815

/* R_C(x, y) for x >= 0, y > 0 by duplication (Carlson 1995, sec. 2). */
static double rc_positive(double x, double y)
{
    double y0 = y;
    double a0 = (x + 2.0 * y) / 3.0;
    double a = a0;
    double q = RC_QFAC * fabs(a0 - x);
    double f = 1.0;
    for (int it = 0; it < CARLSON_MAX_ITER && f * q >= fabs(a); it++) {
        double lam = 2.0 * sqrt(x) * sqrt(y) + y;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        a = 0.25 * (a + lam);
        f *= 0.25;
    }
    /* s = (y0 - A0) / (4^M A_M) from the original difference: no cancellation in y_M - A_M. */
    double s = f * (y0 - a0) / a;
    double s2 = s * s;
    double poly = 1.0 + s2 * (3.0 / 10.0 + s * (1.0 / 7.0 + s * (3.0 / 8.0 + s * (9.0 / 22.0 +
                  s * (159.0 / 208.0 + s * (9.0 / 8.0))))));
    return poly / sqrt(a);
}

double ch_carlson_rc(double x, double y)
{
    if (isnan(x) || isnan(y) || x < 0.0 || y == 0.0)
        return NAN;
    if (isinf(x) || isinf(y))
        return 0.0;
    if (y > 0.0)
        return rc_positive(x, y);
    /* Cauchy principal value (Carlson 1995, sec. 2): R_C(x, y) = sqrt(x/(x-y)) R_C(x-y, -y). */
    if (x == 0.0)
        return 0.0;
    return sqrt(x / (x - y)) * rc_positive(x - y, -y);
}

/* R_C(1, w) with w = 1 + e > 0, given both e (accurate in absolute terms, from Carlson's
 * 4^(-3m) delta / d_m^2) and w (accurate in relative terms): for e near -1 the difference
 * 1 - sqrt(-e) is taken from w, otherwise the library atan/atanh keep full relative accuracy. */
static double rc_one(double e, double w)
{
    if (e > 0.0) {
        double s = sqrt(e);
        return atan(s) / s;
    }
    if (e < 0.0) {
        double s = sqrt(-e);
        if (s < 0.5)
            return atanh(s) / s;
        /* atanh s = 1/2 log((1+s)/(1-s)) and 1 - s = w / (1 + s). */
        return log((1.0 + s) / sqrt(w)) / s;
    }
    return 1.0;
}

double ch_carlson_rf(double x, double y, double z)
{
    if (isnan(x) || isnan(y) || isnan(z) || x < 0.0 || y < 0.0 || z < 0.0)
        return NAN;
    if (isinf(x) || isinf(y) || isinf(z))
        return 0.0;
    if ((x == 0.0) + (y == 0.0) + (z == 0.0) >= 2)
        return INFINITY;
    double x0 = x, y0 = y;
    double a0 = (x + y + z) / 3.0;
    double a = a0;
    double q = RF_QFAC * max4(fabs(a0 - x), fabs(a0 - y), fabs(a0 - z), 0.0);
    double f = 1.0;
    for (int it = 0; it < CARLSON_MAX_ITER && f * q >= fabs(a); it++) {
        double sx = sqrt(x), sy = sqrt(y), sz = sqrt(z);
        double lam = sx * (sy + sz) + sy * sz;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
        a = 0.25 * (a + lam);
        f *= 0.25;
    }
    /* The original differences scaled by 4^-M: no cancellation in x_M - A_M. */
    double xx = f * (a0 - x0) / a;
    double yy = f * (a0 - y0) / a;
    double zz = -(xx + yy);
    double e2 = xx * yy - zz * zz;
    double e3 = xx * yy * zz;
    double poly = 1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0;
    return poly / sqrt(a);
}

double ch_carlson_rd(double x, double y, double z)
{
    if (isnan(x) || isnan(y) || isnan(z) || x < 0.0 || y < 0.0 || z < 0.0)
        return NAN;
    if (z == 0.0 || (x == 0.0 && y == 0.0))
        return INFINITY;
    if (isinf(x) || isinf(y) || isinf(z))
        return 0.0;
    double x0 = x, y0 = y;
    double a0 = (x + y + 3.0 * z) / 5.0;
    double a = a0;
    double q = RJ_QFAC * max4(fabs(a0 - x), fabs(a0 - y), fabs(a0 - z), 0.0);
    double f = 1.0;
    double sum = 0.0;
    for (int it = 0; it < CARLSON_MAX_ITER && f * q >= fabs(a); it++) {
        double sx = sqrt(x), sy = sqrt(y), sz = sqrt(z);
        double lam = sx * (sy + sz) + sy * sz;
        sum += f / (sz * (z + lam));
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
        a = 0.25 * (a + lam);
        f *= 0.25;
    }
    double xx = f * (a0 - x0) / a;
    double yy = f * (a0 - y0) / a;
    double zz = -(xx + yy) / 3.0;
    double xy = xx * yy, z2 = zz * zz;
    double e2 = xy - 6.0 * z2;
    double e3 = (3.0 * xy - 8.0 * z2) * zz;
    double e4 = 3.0 * (xy - z2) * z2;
    double e5 = xy * z2 * zz;
    double poly = 1.0 - 3.0 * e2 / 14.0 + e3 / 6.0 + 9.0 * e2 * e2 / 88.0 - 3.0 * e4 / 22.0 -
                  9.0 * e2 * e3 / 52.0 + 3.0 * e5 / 26.0;
    return f * poly / (a * sqrt(a)) + 3.0 * sum;
}

/* R_J(x, y, z, p) for x, y, z >= 0 (at most one zero) and p > 0 by duplication. */
static double rj_positive(double x, double y, double z, double p)
{
    double x0 = x, y0 = y, z0 = z;
    double a0 = (x + y + z + 2.0 * p) / 5.0;
    double a = a0;
    double delta = (p - x) * (p - y) * (p - z);
    double q = RJ_QFAC * max4(fabs(a0 - x), fabs(a0 - y), fabs(a0 - z), fabs(a0 - p));
    double f = 1.0;
    double sum = 0.0;
    for (int it = 0; it < CARLSON_MAX_ITER && f * q >= fabs(a); it++) {
        double sx = sqrt(x), sy = sqrt(y), sz = sqrt(z), sp = sqrt(p);
        double lam = sx * (sy + sz) + sy * sz;
        double d = (sp + sx) * (sp + sy) * (sp + sz);
        /* e_m = 4^(-3m) delta / d_m^2 > -1, so R_C(1, 1 + e_m) is elementary; in exact
         * arithmetic 1 + e_m = 2 sqrt(p_m) (p_m + lambda_m) / d_m, a form free of the
         * cancellation that 1 + e_m suffers when p is much smaller than x, y, z. */
        double e = f * f * f * delta / (d * d);
        double w = 2.0 * sp * (p + lam) / d;
        sum += f * rc_one(e, w) / d;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
        p = 0.25 * (p + lam);
        a = 0.25 * (a + lam);
        f *= 0.25;
    }
    double xx = f * (a0 - x0) / a;
    double yy = f * (a0 - y0) / a;
    double zz = f * (a0 - z0) / a;
    double pp = -0.5 * (xx + yy + zz);
    double xyz = xx * yy * zz;
    double p2 = pp * pp;
    double e2 = xx * yy + xx * zz + yy * zz - 3.0 * p2;
    double e3 = xyz + 2.0 * e2 * pp + 4.0 * p2 * pp;
    double e4 = (2.0 * xyz + e2 * pp + 3.0 * p2 * pp) * pp;
    double e5 = xyz * p2;
    double poly = 1.0 - 3.0 * e2 / 14.0 + e3 / 6.0 + 9.0 * e2 * e2 / 88.0 - 3.0 * e4 / 22.0 -
                  9.0 * e2 * e3 / 52.0 + 3.0 * e5 / 26.0;
    return f * poly / (a * sqrt(a)) + 6.0 * sum;
}

double ch_carlson_rj(double x, double y, double z, double p)
{
    if (isnan(x) || isnan(y) || isnan(z) || isnan(p) || x < 0.0 || y < 0.0 || z < 0.0)
        return NAN;
    if ((x == 0.0) + (y == 0.0) + (z == 0.0) >= 2)
        return INFINITY;
    if (p == 0.0)
        return INFINITY;
    if (isinf(x) || isinf(y) || isinf(z) || isinf(p))
        return 0.0;
    if (p > 0.0)
        return rj_positive(x, y, z, p);
    /* Cauchy principal value for p < 0: with x <= y <= z and
     * q = y + (z - y)(y - x)/(y - p) > 0 (Carlson 1995, sec. 2),
     * (y - p) R_J(x,y,z,p) = (q - y) R_J(x,y,z,q) - 3 R_F(x,y,z) + 3 R_C(xz/y, pq/y). */
    double t;
    if (x > y) {
        t = x;
        x = y;
        y = t;
    }
    if (y > z) {
        t = y;
        y = z;
        z = t;
    }
    if (x > y) {
        t = x;
        x = y;
        y = t;
    }
    double qv = y + (z - y) * (y - x) / (y - p);
    double rcv = ch_carlson_rc(x * z / y, p * qv / y);
    return ((qv - y) * rj_positive(x, y, z, qv) - 3.0 * ch_carlson_rf(x, y, z) + 3.0 * rcv) /
           (y - p);
}

double ch_elliptic_k(double m)
{
    if (isnan(m) || m > 1.0)
        return NAN;
    if (m == 1.0)
        return INFINITY;
    /* K(m) = R_F(0, 1 - m, 1) (DLMF 19.25.1); 1 - m is exact for m >= 1/2. */
    return ch_carlson_rf(0.0, 1.0 - m, 1.0);
}

/* phi = j pi + r with |r| <= pi/2; the two-part pi and the fused step keep r accurate to an
 * ulp of r for any representable phi with |j| < 2^53. */
static double reduce_pi(double phi, double *j)
{
    double jj = nearbyint(phi / CH_PI_HI);
    double r = fma(-jj, CH_PI_HI, phi) - jj * CH_PI_LO;
    /* phi / pi rounded can land one period off at the boundaries; fold back. */
    if (r > 0.5 * CH_PI_HI) {
        jj += 1.0;
        r = fma(-jj, CH_PI_HI, phi) - jj * CH_PI_LO;
    } else if (r < -0.5 * CH_PI_HI) {
        jj -= 1.0;
        r = fma(-jj, CH_PI_HI, phi) - jj * CH_PI_LO;
    }
    *j = jj;
    return r;
}

double ch_elliptic_f(double phi, double m)
{
    if (isnan(phi) || isnan(m) || m > 1.0)
        return NAN;
    if (isinf(phi))
        return phi;
    double j;
    double r = reduce_pi(phi, &j);
    double s = sin(r), c = cos(r);
    double mc = 1.0 - m;
    double c2 = c * c;
    /* 1 - m sin^2 = cos^2 + (1 - m) sin^2: no cancellation near m = 1, phi = pi/2. */
    double d2 = m > 0.5 ? c2 + mc * s * s : 1.0 - m * s * s;
    double f = s * ch_carlson_rf(c2, d2, 1.0);
    if (j != 0.0)
        f += 2.0 * j * ch_elliptic_k(m);
    return f;
}

double ch_elliptic_pi(double n, double phi, double m)
{
    if (isnan(n) || isnan(phi) || isnan(m) || m > 1.0)
        return NAN;
    if (isinf(phi))
        return n < 1.0 ? phi : NAN;
    double j;
    double r = reduce_pi(phi, &j);
    double s = sin(r), c = cos(r);
    double mc = 1.0 - m;
    double c2 = c * c, s2 = s * s;
    double d2 = m > 0.5 ? c2 + mc * s2 : 1.0 - m * s2;
    /* 1 - n sin^2 likewise as cos^2 + (1 - n) sin^2 when n is near 1. */
    double pv = n > 0.5 ? c2 + (1.0 - n) * s2 : 1.0 - n * s2;
    double v = s * ch_carlson_rf(c2, d2, 1.0);
    if (n != 0.0 && s != 0.0)
        v += n / 3.0 * s * s2 * ch_carlson_rj(c2, d2, 1.0, pv);
    if (j != 0.0) {
        /* Pi(n; phi + pi | m) = Pi(n; phi | m) + 2 Pi(n | m), the complete integral
         * Pi(n | m) = R_F(0, 1-m, 1) + n/3 R_J(0, 1-m, 1, 1-n) (DLMF 19.25.2). */
        double full = ch_elliptic_k(m);
        if (n != 0.0)
            full += n / 3.0 * ch_carlson_rj(0.0, mc, 1.0, 1.0 - n);
        v += 2.0 * j * full;
    }
    return v;
}

/* sn, cn, dn of (u | m) with mc = 1 - m given separately (both in [0, 1]).
 * Descending Gauss transformation (DLMF 22.7.1, 22.7.2) with k1 = (1 - k')/(1 + k'):
 *   sn(z|k) = (1 + k1) s / (1 + k1 s^2),  cn(z|k) = c d / (1 + k1 s^2),
 * where (s, c, d) = (sn, cn, dn)(z / (1 + k1) | k1), and k1 = m / (1 + k')^2 avoids the
 * difference 1 - k'. At every level dn is formed as sqrt(cn^2 + k'^2 sn^2) and (sn, cn) is
 * renormalised, so that no quantity is a difference and the rounding errors of the levels add
 * instead of feeding each other (the recurrence dn(z|k) = (1 - k1 + k1 c^2)/(1 + k1 s^2) lets
 * an error in cn double into dn and back at every level, tens of ulps for m near 1). */
static void sncndn_core(double u, double m, double mc, double *sn, double *cn, double *dn)
{
    if (isnan(u) || !(m >= 0.0 && m <= 1.0) || !(mc >= 0.0 && mc <= 1.0)) {
        *sn = *cn = *dn = NAN;
        return;
    }
    if (mc == 0.0) {
        /* m = 1: sn = tanh, cn = dn = sech (DLMF 22.5.T2); sech overflows gracefully to 0. */
        double ch = cosh(u);
        *sn = tanh(u);
        *cn = 1.0 / ch;
        *dn = 1.0 / ch;
        return;
    }
    if (isinf(u)) {
        *sn = *cn = *dn = NAN;
        return;
    }
    if (m == 0.0) {
        *sn = sin(u);
        *cn = cos(u);
        *dn = 1.0;
        return;
    }
    /* kl[i]: modulus of level i + 1; kc2[i]: complementary parameter k'^2 of level i. */
    double kl[JACOBI_MAX_LEVELS], kc2[JACOBI_MAX_LEVELS + 1];
    double kp = sqrt(mc);
    double mm = m;
    double z = u;
    int nl = 0;
    kc2[0] = mc;
    while (mm > JACOBI_M_BASE && nl < JACOBI_MAX_LEVELS) {
        double opk = 1.0 + kp;
        double k1 = mm / (opk * opk);
        kl[nl] = k1;
        kc2[nl + 1] = 4.0 * kp / (opk * opk);
        kp = 2.0 * sqrt(kp) / opk;
        mm = k1 * k1;
        z /= 1.0 + k1;
        nl++;
    }
    double s = sin(z), c = cos(z);
    double d = sqrt(c * c + kc2[nl] * s * s);
    for (int i = nl - 1; i >= 0; i--) {
        double k = kl[i];
        double den = 1.0 + k * s * s;
        double sn1 = (1.0 + k) * s / den;
        double cn1 = c * d / den;
        double r = sqrt(sn1 * sn1 + cn1 * cn1);
        s = sn1 / r;
        c = cn1 / r;
        d = sqrt(c * c + kc2[i] * s * s);
    }
    *sn = s;
    *cn = c;
    *dn = d;
}

void ch_jacobi_sncndn(double u, double m, double *sn, double *cn, double *dn)
{
    sncndn_core(u, m, 1.0 - m, sn, cn, dn);
}

void ch_jacobi_sncndn_mc(double u, double mc, double *sn, double *cn, double *dn)
{
    sncndn_core(u, 1.0 - mc, mc, sn, cn, dn);
}
