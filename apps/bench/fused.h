/* Hand-fused straight-line kernels of the heavy top: the per-step floor that the library's
 * generic path is measured against (issue 7). Both advance s = (lambda, y) in place. */
#ifndef CH_BENCH_FUSED_H
#define CH_BENCH_FUSED_H

#include "heavy_top.h"

/* Evaluations of the right-hand side (or of the potential's gradient) per step. */
#define BENCH_FUSED_RK4_EVALS 4
#define BENCH_FUSED_STRANG_EVALS 2

/* One classical RK4 step (Kutta 1901) of size h on bench_rhs. */
void bench_fused_rk4_step(const bench_body *b, double h, double *s);

/* One axis-split Strang step (Strang 1968; the rigid-body splitting of Touma and Wisdom 1994,
 * McLachlan 1993, Fasso 2003): V(h/2) Ta(h/2) Tb(h/2) Tc(h) Tb(h/2) Ta(h/2) V(h/2), where
 * T_s = y_s^2 / 2 I_s is an exact rotation about body axis s, (a, b, c) = b->axis_order and V
 * the gravity kick (absent for a free body): the sequence of the library's split-axes. */
void bench_fused_strang_step(const bench_body *b, double h, double *s);

#endif
