/* Elliptic functions and the exact free rigid body (Euler top).
 * Parameter convention: m = k^2 in [0, 1]. Plain C, no external library. */
#ifndef CHETAYEV_ELLIPTIC_H
#define CHETAYEV_ELLIPTIC_H

#include "chetayev/status.h"

#ifdef __cplusplus
extern "C" {
#endif
#include "chetayev/api_begin.h"

/* Jacobi elliptic functions sn, cn, dn of (u | m), 0 <= m <= 1, to round-off. */
void ch_jacobi_sncndn(double u, double m, double *sn, double *cn, double *dn);

/* As ch_jacobi_sncndn with the parameter given as mc = 1 - m, so that m within round-off of 1
 * (mc tiny, dn as small as sqrt(mc)) keeps full relative accuracy. */
void ch_jacobi_sncndn_mc(double u, double mc, double *sn, double *cn, double *dn);

/* Complete elliptic integral of the first kind K(m) (infinite at m = 1). */
double ch_elliptic_k(double m);

/* Carlson's symmetric integrals R_F(x, y, z), R_D(x, y, z), R_J(x, y, z, p); R_J for p < 0 is
 * the Cauchy principal value. */
double ch_carlson_rf(double x, double y, double z);
double ch_carlson_rd(double x, double y, double z);
double ch_carlson_rj(double x, double y, double z, double p);

/* Carlson's elementary R_C(x, y) = R_F(x, y, y); the Cauchy principal value for y < 0. */
double ch_carlson_rc(double x, double y);

/* Incomplete integrals of the first and third kinds, F(phi | m) and
 * Pi(n; phi | m) = int_0^phi dtheta / ((1 - n sin^2) sqrt(1 - m sin^2)), any real phi. */
double ch_elliptic_f(double phi, double m);
double ch_elliptic_pi(double n, double phi, double m);

/* Closed-form momenta of the free rigid body y' = y x (Iinv y) (body angular momentum
 * y = I omega, principal moments inertia[3]) at time t from y0: Jacobi functions in both
 * circulation cases, the separatrix (hyperbolic functions) and symmetric bodies. */
ch_status ch_euler_top_momenta(const double inertia[3], const double y0[3], double t,
                               double y[3]);

/* The exact flow of the free rigid body for time t: attitude quaternion lambda (body to fixed,
 * lambda' = 1/2 lambda (x) (0, omega)) and body momenta y, in place (Celledoni, Fasso,
 * Safstrom, Zanna 2008: the attitude via the elliptic integral of the third kind). */
ch_status ch_euler_top_flow(const double inertia[3], double t, double lambda[4], double y[3]);

#include "chetayev/api_end.h"
#ifdef __cplusplus
}
#endif
#endif
