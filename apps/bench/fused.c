/* Hand-fused kernels of the heavy top (see fused.h). They are deliberately straight-line:
 * the right-hand side is inlined, the dimensions are constants and no callback, counter or
 * check stands between the stages, so that their cost per step is the floor for the formula.
 * Written once here for the benchmark only; the library's methods stay table-driven. */
#include "fused.h"

#include <math.h>
#include <stddef.h>

/* d = the RK4 increment from s for a step h. */
static inline void rk4_increment(const bench_body *b, double h, const double *s, double *d)
{
    double k1[7], k2[7], k3[7], k4[7], u[7];
    const double h2 = 0.5 * h, h6 = h / 6.0;
    bench_rhs(b, s, k1);
    for (int i = 0; i < 7; i++)
        u[i] = s[i] + h2 * k1[i];
    bench_rhs(b, u, k2);
    for (int i = 0; i < 7; i++)
        u[i] = s[i] + h2 * k2[i];
    bench_rhs(b, u, k3);
    for (int i = 0; i < 7; i++)
        u[i] = s[i] + h * k3[i];
    bench_rhs(b, u, k4);
    for (int i = 0; i < 7; i++)
        d[i] = h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

void bench_fused_rk4_step(const bench_body *b, double h, double *s)
{
    double d[7];
    rk4_increment(b, h, s, d);
    for (int i = 0; i < 7; i++)
        s[i] += d[i];
}

/* Exact flow of T_a = y_a^2 / 2 I_a for time tau: omega = (y_a / I_a) e_a is constant, y
 * rotates by -theta about e_a (y' = y x omega) and lambda <- lambda (x) exp(theta e_a / 2),
 * theta = tau y_a / I_a. With `a` a constant after inlining, the indices fold away. */
static inline void axis_flow(const bench_body *b, int a, double tau, double *s)
{
    double *l = s, *y = s + 4;
    const int p = (a + 1) % 3, q = (a + 2) % 3;
    const double half = 0.5 * tau * y[a] * b->inverse_inertia[a];
    const double c2 = cos(half), s2 = sin(half);
    const double c = 1.0 - 2.0 * s2 * s2, sn = 2.0 * s2 * c2;
    const double yp = y[p], yq = y[q];
    y[p] = c * yp + sn * yq;
    y[q] = c * yq - sn * yp;
    /* lambda (x) e_a = (-l_{a+1}, ..., l0 at a+1, l_{q+1} at p+1, -l_{p+1} at q+1) */
    const double l0 = l[0], la = l[a + 1], lp = l[p + 1], lq = l[q + 1];
    l[0] = c2 * l0 - s2 * la;
    l[a + 1] = c2 * la + s2 * l0;
    l[p + 1] = c2 * lp + s2 * lq;
    l[q + 1] = c2 * lq - s2 * lp;
}

/* Exact flow of V for time tau: y <- y - tau X V(lambda), lambda fixed. */
static inline void kick(const bench_body *b, double tau, double *s)
{
    double xv[3];
    bench_gravity_xv(b, s, xv);
    s[4] -= tau * xv[0];
    s[5] -= tau * xv[1];
    s[6] -= tau * xv[2];
}

/* The palindrome V/2, T_a/2, T_b/2, T_c, T_b/2, T_a/2, V/2 for constant axes a, b, c. */
static inline void strang(const bench_body *b, double h, double *s, int a0, int a1, int a2)
{
    const double h2 = 0.5 * h;
    if (b->gravity)
        kick(b, h2, s);
    axis_flow(b, a0, h2, s);
    axis_flow(b, a1, h2, s);
    axis_flow(b, a2, h, s);
    axis_flow(b, a1, h2, s);
    axis_flow(b, a0, h2, s);
    if (b->gravity)
        kick(b, h2, s);
}

/* One straight-line kernel per axis order, so that the indices are constants. */
#define STRANG_ORDER(a0, a1, a2)                                                               \
    static void strang_##a0##a1##a2(const bench_body *b, double h, double *s)                  \
    {                                                                                          \
        strang(b, h, s, a0, a1, a2);                                                           \
    }
STRANG_ORDER(0, 1, 2)
STRANG_ORDER(0, 2, 1)
STRANG_ORDER(1, 0, 2)
STRANG_ORDER(1, 2, 0)
STRANG_ORDER(2, 0, 1)
STRANG_ORDER(2, 1, 0)
#undef STRANG_ORDER

void bench_fused_strang_step(const bench_body *b, double h, double *s)
{
    /* indexed by 3 a0 + a1 (a2 follows) */
    static void (*const by_order[9])(const bench_body *, double, double *) = {
        NULL, strang_012, strang_021, strang_102, NULL, strang_120, strang_201, strang_210, NULL};
    by_order[3 * b->axis_order[0] + b->axis_order[1]](b, h, s);
}
