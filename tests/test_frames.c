/* Moving frames and relative motion (seed sec. 2): the rotating frame against the inertial
 * motion seen from it, constant w0 against gravity, the gauge theorem, the Jacobi integral,
 * the statements of `chetayev check` against measured drifts, effect call counts, the shipped
 * scenes with every method, and the frame sections' validation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chetayev/pieces.h"
#include "testutil.h"

/* The asymmetric heavy top with an off-axis centre of mass (no symmetry at all). */
static const ch_rigid_body_params general_top = {{1.3, 1.7, 2.2}, 2.0, {0.3, -0.2, 0.5}, 1, 1.0,
                                                 0};

static void build(ch_rigid_body *rb, const ch_rigid_body_params *p, const ch_rb_frames *f)
{
    ch_error err = {0, ""};
    ch_status st = ch_rigid_body_init_in_frame(rb, p, f, &err);
    if (st)
        print_error("%s\n", err.message);
    assert_int_equal(st, CH_OK);
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static ch_stepper *stepper(const char *name, const ch_rigid_body *rb)
{
    ch_stepper *s = NULL;
    ch_error err = {0, ""};
    ch_status st = ch_stepper_create_by_name(name, &rb->system, &s, &err);
    if (st)
        print_error("%s\n", err.message);
    assert_int_equal(st, CH_OK);
    return s;
}

/* Advances (x, y) from t0 to t1 with step h; a stepper continuing from the state it returned
 * last does not re-validate it, so a method drifting off |lambda| = 1 may go on. */
static void advance(ch_stepper *s, double t0, double t1, double h, double x[4], double y[3])
{
    double t = t0;
    ch_status st = ch_integrate(s, &t, t1, h, x, y, NULL);
    if (st)
        print_error("%s\n", ch_stepper_message(s));
    assert_int_equal(st, CH_OK);
}

/* The method `name` from (t0, x, y) to t1 with step h, in place. */
static void integrate(const char *name, const ch_rigid_body *rb, double t0, double t1, double h,
                      double x[4], double y[3])
{
    ch_stepper *s = stepper(name, rb);
    advance(s, t0, t1, h, x, y);
    ch_stepper_destroy(s);
}

static void initial_state(double q[4], double omega[3])
{
    const double axis[3] = {0.4, -0.7, 0.2};
    ch_quat_from_axis_angle(axis, 0.9, q);
    omega[0] = 0.8;
    omega[1] = -0.5;
    omega[2] = 1.1;
}

/* ---- the rotating frame against the inertial motion ---------------------------------- */

/* Largest difference between the relative motion and the inertial one seen from the frame,
 * lambda_rel = frame(t)^-1 (x) lambda_abs and y_rel = y_abs (y is the absolute angular
 * momentum in body axes), sampled at 10 times over [0, T]. */
static double frame_discrepancy(const ch_rb_frames *f, double T, double h)
{
    ch_rigid_body rel, abs_;
    build(&rel, &general_top, f);
    build(&abs_, &general_top, NULL);
    double q[4], w[3], xr[4], yr[3], xa[4], ya[3], wb[3];
    initial_state(q, w);
    assert_int_equal(ch_rigid_body_state(&abs_, q, w, xa, ya, NULL), CH_OK);
    /* the same absolute motion: omega_rel(0) = omega_abs - omega_b(0) */
    ch_quat_rotate_inverse(q, f->rotating.omega, wb);
    double wr[3] = {w[0] - wb[0], w[1] - wb[1], w[2] - wb[2]};
    assert_int_equal(ch_rigid_body_state(&rel, q, wr, xr, yr, NULL), CH_OK);
    CH_ASSERT_SMALL(ch_test_max_diff(3, yr, ya), 1e-15); /* I (omega_rel + omega_b): rounding */
    double worst = 0.0;
    ch_stepper *sr = stepper("rk4", &rel), *sa = stepper("rk4", &abs_);
    for (int i = 1; i <= 10; i++) {
        double t0 = T * (i - 1) / 10, t1 = T * i / 10, fq[4], seen[4];
        advance(sr, t0, t1, h, xr, yr);
        advance(sa, t0, t1, h, xa, ya);
        ch_rigid_body_frame_attitude(&rel, t1, fq);
        ch_quat_conj(fq, fq);
        ch_quat_mul(fq, xa, seen);
        double d = fmax(ch_test_max_diff(4, xr, seen), ch_test_max_diff(3, yr, ya));
        worst = fmax(worst, d);
    }
    ch_stepper_destroy(sr);
    ch_stepper_destroy(sa);
    return worst;
}

/* Both runs are rk4 discretisations of one motion in two descriptions: they differ by O(h^4),
 * falling at order 4 with h down to round-off, and by less than 1e-10 at h = 1e-3. */
static void frame_agreement(const ch_rb_frames *f, const char *label)
{
    double h[4] = {0.02, 0.01, 0.005, 0.0025}, err[4];
    for (int i = 0; i < 4; i++)
        err[i] = frame_discrepancy(f, 2.0, h[i]);
    double fine = frame_discrepancy(f, 2.0, 1e-3);
    print_message("rotating frame (%s): discrepancy %.2e %.2e %.2e %.2e, at h = 1e-3 %.2e\n",
                  label, err[0], err[1], err[2], err[3], fine);
    /* points below 1e-13 are the round-off of 2000 steps */
    CH_ASSERT_ORDER(ch_test_order_slope(4, h, err, 1e-13), 4.0);
    CH_ASSERT_LE(fine, 1e-10); /* the bound at the fine step */
}

/* The case: a frame turning steadily about the vertical, O fixed. */
static void rotating_frame_about_vertical_is_inertial_motion_seen_from_it(void **state)
{
    (void)state;
    ch_rb_frames f = {{1, {0.0, 0.0, 0.7}, {0, 0, 0}}, {0}};
    frame_agreement(&f, "vertical");
}

/* A tilted axis and an angular acceleration: gravity turns in the frame, and
 * lambda_rel = exp(-(omega t + alpha t^2 / 2)) (x) lambda_abs. */
static void accelerated_tilted_frame_is_inertial_motion_seen_from_it(void **state)
{
    (void)state;
    ch_rb_frames f = {{1, {0.3, -0.4, 0.6}, {0.15, -0.2, 0.3}}, {0}};
    frame_agreement(&f, "tilted, accelerated");
}

/* ---- constant w0 against gravity ------------------------------------------------------ */

/* Gravity g plus a constant w0 is gravity of size |g zeta + w0| along the unit vector u of
 * g zeta + w0 ("g - w0" as fields): in inertial axes turned by P (P zeta = u) it is the plain
 * heavy top, lambda = P (x) lambda'. */
static void constant_w0_is_gravity_g_minus_w0(void **state)
{
    (void)state;
    const double cases[2][3] = {{0.0, 0.0, 3.0}, {1.5, -2.0, 3.0}};
    for (int c = 0; c < 2; c++) {
        ch_rigid_body_params p = general_top;
        p.g = 9.81;
        ch_rb_frames f = {{0}, {1, {cases[c][0], cases[c][1], cases[c][2]}, 0, 0, {0}, 0, {0}}};
        double field[3] = {cases[c][0], cases[c][1], p.g + cases[c][2]};
        double G = sqrt(field[0] * field[0] + field[1] * field[1] + field[2] * field[2]);
        /* P turns zeta onto u = field / G: axis zeta x u, angle acos(u3) */
        double zeta[3] = {0, 0, 1}, ax[3], P[4], Pc[4];
        cross(zeta, field, ax);
        ch_quat_from_axis_angle(ax, acos(field[2] / G), P);
        ch_quat_conj(P, Pc);
        ch_rigid_body acc, grav;
        build(&acc, &p, &f);
        ch_rigid_body_params pg = p;
        pg.g = G;
        build(&grav, &pg, NULL);
        double q[4], w[3], xa[4], ya[3], xg[4], yg[3];
        initial_state(q, w);
        assert_int_equal(ch_rigid_body_state(&acc, q, w, xa, ya, NULL), CH_OK);
        ch_quat_mul(Pc, q, xg);
        memcpy(yg, ya, sizeof yg);
        integrate("rk4", &acc, 0.0, 2.0, 1e-3, xa, ya);
        integrate("rk4", &grav, 0.0, 2.0, 1e-3, xg, yg);
        double back[4];
        ch_quat_mul(P, xg, back);
        double d = fmax(ch_test_max_diff(4, xa, back), ch_test_max_diff(3, ya, yg));
        print_message("w0 = (%g %g %g): |trajectory difference| %.2e\n", cases[c][0],
                      cases[c][1], cases[c][2], d);
        /* the two H* agree to rounding (1e-16 relative); 2000 steps and a growth of the
         * perturbations by e^(Lipschitz T) of order 10 keep the difference below 1e-12 */
        CH_ASSERT_LE(d, 1e-12);
    }
}

/* ---- the gauge theorem ----------------------------------------------------------------- */

/* The gauge's X f = M r_c x v0_b with v0(t) = v0(0) + int w0, written out independently. */
static void gauge_shift(const ch_rigid_body_params *p, const ch_rb_frames *f, double t,
                        const double x[4], double Xf[3])
{
    const ch_rb_accelerating_frame *a = &f->accelerating;
    double n = sqrt(a->axis[0] * a->axis[0] + a->axis[1] * a->axis[1] + a->axis[2] * a->axis[2]);
    double v0[3], att[4], fq[4], vb[3], m[3];
    for (int i = 0; i < 3; i++) {
        v0[i] = a->velocity[i] + a->acceleration[i] * t +
                a->amplitude / a->frequency * sin(a->frequency * t) * a->axis[i] / n;
        m[i] = p->mass * p->center_of_mass[i];
    }
    const double *w = f->rotating.omega, *al = f->rotating.angular_acceleration;
    double th[3] = {w[0] * t + 0.5 * al[0] * t * t, w[1] * t + 0.5 * al[1] * t * t,
                    w[2] * t + 0.5 * al[2] * t * t};
    ch_quat_exp(th, fq);
    ch_quat_mul(fq, x, att);
    ch_quat_rotate_inverse(att, v0, vb);
    cross(m, vb, Xf);
}

/* Largest |x_gauge - x|, |eta_gauge - eta| and |y_gauge - y - X f| over [0, T]. */
static void gauge_discrepancy(double h, double *dx, double *dy)
{
    ch_rb_frames plain = {{1, {0.2, 0.1, 0.5}, {0.02, 0.01, 0.05}},
                          {1, {0.4, -0.3, 2.0}, 5.0, 7.0, {0.2, 0.1, 1.0}, 0, {0.5, -1.0, 0.3}}};
    ch_rb_frames gauged = plain;
    gauged.accelerating.gauge = 1;
    ch_rigid_body a, b;
    build(&a, &general_top, &plain);
    build(&b, &general_top, &gauged);
    assert_int_equal(b.n_effects, a.n_effects + 1);
    assert_string_equal(ch_rigid_body_effect_name(&b, 0), "gauge");
    double q[4], w[3], xa[4], ya[3], xb[4], yb[3], Xf[3];
    initial_state(q, w);
    assert_int_equal(ch_rigid_body_state(&a, q, w, xa, ya, NULL), CH_OK);
    assert_int_equal(ch_rigid_body_state(&b, q, w, xb, yb, NULL), CH_OK);
    *dx = *dy = 0.0;
    ch_stepper *sa = stepper("rk4", &a), *sb = stepper("rk4", &b);
    for (int i = 0; i <= 10; i++) {
        double t1 = 0.1 * i, ea[3], eb[3];
        if (i > 0) {
            advance(sa, 0.1 * (i - 1), t1, h, xa, ya);
            advance(sb, 0.1 * (i - 1), t1, h, xb, yb);
        }
        ch_rigid_body_omega(&a, t1, xa, ya, ea);
        ch_rigid_body_omega(&b, t1, xb, yb, eb);
        gauge_shift(&general_top, &gauged, t1, xb, Xf);
        double shifted[3] = {yb[0] - Xf[0], yb[1] - Xf[1], yb[2] - Xf[2]};
        *dx = fmax(*dx, fmax(ch_test_max_diff(4, xa, xb), ch_test_max_diff(3, ea, eb)));
        *dy = fmax(*dy, ch_test_max_diff(3, ya, shifted));
        if (i == 0)
            CH_ASSERT_LE(*dx + *dy, 1e-15); /* y(0) = I (omega + omega_b) + X f: rounding */
    }
    ch_stepper_destroy(sa);
    ch_stepper_destroy(sb);
}

static void gauge_changes_momenta_not_motion(void **state)
{
    (void)state;
    double h[3] = {2e-3, 1e-3, 5e-4}, ex[3], ey[3];
    for (int i = 0; i < 3; i++)
        gauge_discrepancy(h[i], &ex[i], &ey[i]);
    print_message("gauge: |x, eta difference| %.2e %.2e %.2e; |y - y' - X f| %.2e %.2e %.2e\n",
                  ex[0], ex[1], ex[2], ey[0], ey[1], ey[2]);
    /* two rk4 discretisations of one motion in different momenta: O(h^4) apart */
    /* points below 1e-14 are the round-off of 2000 steps */
    CH_ASSERT_ORDER(ch_test_order_slope(3, h, ex, 1e-14), 4.0);
    CH_ASSERT_LE(ex[2], 1e-12); /* the bound */
    CH_ASSERT_LE(ey[2], 1e-12); /* the momenta differ by exactly X f */
}

/* ---- the Jacobi integral --------------------------------------------------------------- */

/* In a frame turning steadily about the vertical, H* = E - omega (y . gamma): the inertial
 * energy minus the frame's rate times the area integral, both absolute integrals. */
static void jacobi_integral_is_energy_minus_omega_area(void **state)
{
    (void)state;
    const double wz = 0.7;
    ch_rb_frames f = {{1, {0.0, 0.0, wz}, {0, 0, 0}}, {0}};
    ch_rigid_body rel, abs_;
    build(&rel, &general_top, &f);
    build(&abs_, &general_top, NULL);
    ch_test_seed(11);
    for (int trial = 0; trial < 20; trial++) {
        double x[4], y[3], t = ch_test_uniform(0.0, 5.0), fq[4], xa[4], ir[8], ia[8];
        ch_test_random_quaternion(x);
        for (int i = 0; i < 3; i++)
            y[i] = ch_test_uniform(-2.0, 2.0);
        ch_rigid_body_frame_attitude(&rel, t, fq);
        ch_quat_mul(fq, x, xa);
        ch_system_invariants(&rel.system, t, x, y, ir);
        ch_system_invariants(&abs_.system, t, xa, y, ia);
        /* terms of size ~5 summed in another order: a few ulps */
        CH_ASSERT_NEAR(ir[CH_RB_ENERGY], ia[CH_RB_ENERGY] - wz * ia[CH_RB_AREA], 1e-14);
        CH_ASSERT_NEAR(ir[CH_RB_AREA], ia[CH_RB_AREA], 1e-14);
    }
}

/* Largest |I(t) - I(0)| of invariant `inv` along the method's trajectory over [0, T]. */
static double invariant_deviation(const char *method, const ch_rigid_body *rb, const double x0[4],
                                  const double y0[3], int inv, double T, double h, int samples)
{
    double x[4], y[3], v0[8], v[8], worst = 0.0;
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    ch_system_invariants(&rb->system, 0.0, x, y, v0);
    ch_stepper *s = stepper(method, rb);
    for (int i = 1; i <= samples; i++) {
        advance(s, T * (i - 1) / samples, T * i / samples, h, x, y);
        ch_system_invariants(&rb->system, T * i / samples, x, y, v);
        worst = fmax(worst, fabs(v[inv] - v0[inv]));
    }
    ch_stepper_destroy(s);
    return worst;
}

/* Largest |I(t) - I(0)| of invariant `inv` over t in [0, 10] and over [90, 100] (sampled
 * every 0.1, h = 0.01): a linear drift makes the second ten times the first. */
static void windows_of_deviation(const char *method, const ch_rigid_body *rb, const double x0[4],
                                 const double y0[3], int inv, double *early, double *late)
{
    double x[4], y[3], v0[8], v[8];
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    ch_system_invariants(&rb->system, 0.0, x, y, v0);
    ch_stepper *s = stepper(method, rb);
    *early = *late = 0.0;
    for (int i = 1; i <= 1000; i++) {
        advance(s, 0.1 * (i - 1), 0.1 * i, 0.01, x, y);
        ch_system_invariants(&rb->system, 0.1 * i, x, y, v);
        double d = fabs(v[inv] - v0[inv]);
        if (i <= 100)
            *early = fmax(*early, d);
        if (i > 900)
            *late = fmax(*late, d);
    }
    ch_stepper_destroy(s);
}

/* The Jacobi integral of steadily rotating frames (about the vertical with gravity, about a
 * tilted axis for the free body): rk4's error in it falls as h^4, so the exact flow keeps it;
 * every symplectic or symmetric method in the registry that takes the system keeps it
 * bounded. */
static void jacobi_integral_kept_in_steady_rotation(void **state)
{
    (void)state;
    ch_rigid_body_params free_body = general_top;
    free_body.gravity = 0;
    const ch_rigid_body_params *bodies[2] = {&general_top, &free_body};
    const ch_rb_frames frames[2] = {{{1, {0.0, 0.0, 0.7}, {0, 0, 0}}, {0}},
                                    {{1, {0.5, -0.3, 0.4}, {0, 0, 0}}, {0}}};
    for (int c = 0; c < 2; c++) {
        ch_rigid_body rb;
        build(&rb, bodies[c], &frames[c]);
        assert_int_equal(ch_rigid_body_invariant_kept(&rb, CH_RB_ENERGY, NULL, 0), CH_RB_KEPT);
        double q[4], w[3], x[4], y[3], h[3] = {0.02, 0.01, 0.005}, dev[3];
        initial_state(q, w);
        assert_int_equal(ch_rigid_body_state(&rb, q, w, x, y, NULL), CH_OK);
        for (int i = 0; i < 3; i++)
            dev[i] = invariant_deviation("rk4", &rb, x, y, CH_RB_ENERGY, 5.0, h[i], 5);
        print_message("Jacobi integral, rk4: %.2e %.2e %.2e\n", dev[0], dev[1], dev[2]);
        /* a kept invariant: rk4's error in it is its global error, O(h^4) */
        CH_ASSERT_ORDER(ch_test_order_slope(3, h, dev, 1e-13), 4.0);
        for (int m = 0; m < ch_method_count(); m++) {
            const ch_method *me = ch_method_at(m);
            ch_stepper *probe = NULL;
            if (!(me->flags & (CH_METHOD_SYMPLECTIC | CH_METHOD_SYMMETRIC)) ||
                ch_stepper_create(me, &rb.system, &probe, NULL) != CH_OK)
                continue; /* neither, or refuses this system (CH_EUNSUPPORTED) */
            ch_stepper_destroy(probe);
            double early, late, v0[8];
            windows_of_deviation(me->name, &rb, x, y, CH_RB_ENERGY, &early, &late);
            ch_system_invariants(&rb.system, 0.0, x, y, v0);
            /* round-off over N = 10^4 steps of `stages` flows each (docs/design.md sec. 6.3),
             * at the scale 1 + |E|: a random walk, 4 sqrt(N) (2 eps sqrt(stages) + solver
             * tolerance 1e-15 of an implicit method), for a method that does not apply the
             * frame's flow itself; a splitting applies the exact flow of the steady frame
             * rotation, the same rotation every step, so its rounding repeats and adds
             * coherently, one ulp per stage and step: N eps stages (as test_hard's long rod;
             * measured: the yoshida6 compositions reach 1.5e-11 after 10^4 steps, ten times
             * their first window, within 1.5e-11 + 3 x their first window) */
            const double N = 1e4, scale = 1.0 + fabs(v0[CH_RB_ENERGY]);
            double tol = (me->flags & CH_METHOD_EXPLICIT) ? 0.0 : 1e-15;
            const double s_ = (double)me->stages;
            double roundoff = (me->needs & CH_NEED_PIECES)
                                  ? N * 2.2e-16 * s_
                                  : 4.0 * sqrt(N) * (2.0 * 2.2e-16 * sqrt(s_) + tol);
            roundoff *= scale;
            print_message("Jacobi integral, %s: %.2e over [0, 10], %.2e over [90, 100] "
                          "(round-off allowance %.1e)\n",
                          me->name, early, late, roundoff);
            /* bounded, not drifting: a linear drift would make the ratio 10 */
            CH_ASSERT_LE(late, 3.0 * early + roundoff);
        }
    }
}

/* ---- what `chetayev check` says against what the motion does --------------------------- */

typedef struct claim_case {
    const char *name;
    ch_rigid_body_params body;
    ch_rb_frames frames;
} claim_case;

/* Every invariant claimed kept has an rk4 error falling as h^4 (or at round-off); every one
 * claimed not kept changes by far more than that and does not shrink with h. */
static void check_invariant_claims(const char *name, const ch_rigid_body *rb, const double x[4],
                                   const double y[3], double T, double h)
{
    for (int i = 0; i < rb->system.n_invariants; i++) {
        char why[512];
        ch_rb_keeping k = ch_rigid_body_invariant_kept(rb, i, why, sizeof why);
        assert_true(strlen(why) > 10); /* every statement has a reason */
        double d1 = invariant_deviation("rk4", rb, x, y, i, T, h, 4);
        double d2 = invariant_deviation("rk4", rb, x, y, i, T, h / 2, 4);
        double v[8];
        ch_system_invariants(&rb->system, 0.0, x, y, v);
        double scale = 1.0 + fabs(v[i]);
        if (getenv("CH_FRAMES_VERBOSE"))
            print_message("%-34s %-17s %-8s %.2e %.2e\n", name, rb->invariant_names[i],
                          k == CH_RB_KEPT ? "kept" : "not", d1, d2);
        if (k == CH_RB_KEPT) {
            /* rk4's error halving h falls by 16 (ratio >= 2^3.7 = 13); below 1e-12 of the
             * invariant's size it is the round-off of a few thousand steps */
            if (!(d2 <= 1e-12 * scale || d2 * 13.0 <= d1)) {
                print_error("%s: %s claimed kept (%s) but rk4 deviations %.3e, %.3e\n", name,
                            rb->invariant_names[i], why, d1, d2);
                fail();
            }
        } else {
            /* a changing quantity: well above rk4's error and not converging to zero */
            if (!(d2 > 1e-6 * scale && d2 > 0.5 * d1)) {
                print_error("%s: %s claimed not kept (%s) but rk4 deviations %.3e, %.3e\n",
                            name, rb->invariant_names[i], why, d1, d2);
                fail();
            }
        }
    }
}

static void check_claims_hold_for_constructed_scenes(void **state)
{
    (void)state;
    const ch_rigid_body_params top = general_top;
    ch_rigid_body_params kova = {{2.0, 2.0, 1.0}, 1.0, {0.6, 0.2, 0.0}, 1, 1.5, 0};
    ch_rigid_body_params lagr = {{1.0, 1.0, 0.6}, 1.0, {0.0, 0.0, 0.4}, 1, 2.0, 0};
    const claim_case cases[] = {
        {"gravity only", top, {{0}, {0}}},
        {"vertical steady frame", top, {{1, {0, 0, 0.7}, {0}}, {0}}},
        {"tilted steady frame", top, {{1, {0.3, 0, 0.6}, {0}}, {0}}},
        {"accelerated frame", top, {{1, {0, 0, 0.7}, {0, 0, 0.2}}, {0}}},
        {"vertical w0", top, {{0}, {1, {0, 0, 2.0}, 0, 0, {0}, 0, {0}}}},
        {"horizontal w0", top, {{0}, {1, {1.0, 0.5, 0}, 0, 0, {0}, 0, {0}}}},
        {"harmonic vertical w0", top, {{0}, {1, {0}, 3.0, 4.0, {0, 0, 1}, 0, {0}}}},
        {"w0 off the frame axis", top,
         {{1, {0, 0, 0.7}, {0}}, {1, {0.5, 0, 0}, 0, 0, {0}, 0, {0}}}},
        {"gauge, w0 = 0", top, {{0}, {1, {0}, 0, 0, {0}, 1, {0.2, 0.4, 1.0}}}},
        {"gauge, vertical w0 and v0", top, {{0}, {1, {0, 0, 1.0}, 0, 0, {0}, 1, {0, 0, 2.0}}}},
        {"Kovalevskaya in a rotating frame", kova, {{1, {0, 0, 0.4}, {0}}, {0}}},
        {"Kovalevskaya with vertical w0", kova, {{0}, {1, {0, 0, 0.7}, 0, 0, {0}, 0, {0}}}},
        {"Lagrange, everything", lagr,
         {{1, {0.2, 0, 0.5}, {0.04, 0, 0.1}}, {1, {0.3, 0.1, 1}, 2, 3, {1, 0, 1}, 1, {1, 0, 0}}}},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ch_rigid_body rb;
        build(&rb, &cases[c].body, &cases[c].frames);
        double q[4], w[3], x[4], y[3];
        initial_state(q, w);
        assert_int_equal(ch_rigid_body_state(&rb, q, w, x, y, NULL), CH_OK);
        check_invariant_claims(cases[c].name, &rb, x, y, 2.0, 0.04);
    }
}

/* ---- only the scene's effects are evaluated -------------------------------------------- */

static const char *const effect_names[] = {"gravity", "rotating_frame", "accelerating_frame",
                                           "gauge"};

static void effect_calls_are_zero_for_absent_effects(void **state)
{
    (void)state;
    const char *bodies = "[body]\ninertia = 1.3 1.7 2.2\nmass = 2\ncenter_of_mass = 0.3 -0.2 0.5\n";
    const char *sections[] = {
        "",
        "[gravity]\ng = 9.81\n",
        "[rotating_frame]\nomega = 0 0 1\n",
        "[accelerating_frame]\nacceleration = 0 0 1\n",
        "[gravity]\n[rotating_frame]\nomega = 0 1 1\n[accelerating_frame]\namplitude = 1\n"
        "frequency = 2\ngauge = true\n"};
    const int present[][4] = {{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0},
                              {1, 1, 1, 1}};
    for (int c = 0; c < 5; c++) {
        char text[512];
        snprintf(text, sizeof text, "%s%s", bodies, sections[c]);
        ch_scene sc;
        ch_error err = {0, ""};
        assert_int_equal(ch_scene_parse(text, "calls.ini", &sc, &err), CH_OK);
        ch_rigid_body rb;
        double x[4], y[3];
        assert_int_equal(ch_scene_model(&sc, &rb, x, y, &err), CH_OK);
        ch_rigid_body_count_effects(&rb, 1);
        ch_stepper *s = NULL;
        assert_int_equal(ch_stepper_create_by_name("rk4", &rb.system, &s, NULL), CH_OK);
        double t = 0.0;
        assert_int_equal(ch_integrate(s, &t, 0.5, 0.01, x, y, NULL), CH_OK);
        unsigned long evals = ch_stepper_counters(s)->hamiltonian_evals;
        assert_true(evals == 200); /* 50 steps of 4 stages */
        double inv[8];
        ch_system_invariants(&rb.system, t, x, y, inv); /* one more evaluation of each */
        for (int e = 0; e < 4; e++) {
            unsigned long calls = ch_rigid_body_effect_calls(&rb, effect_names[e]);
            assert_true(calls == (present[c][e] ? evals + 1 : 0));
        }
        int n = 0;
        for (int e = 0; e < 4; e++)
            n += present[c][e];
        assert_int_equal(rb.n_effects, n);
        ch_stepper_destroy(s);
        /* the mechanical split, where there is one, evaluates the same effects */
        if (rb.system.mechanical) {
            double V, XV[3];
            rb.system.mechanical->potential(rb.system.ctx, t, x, &V, XV);
            for (int e = 0; e < 4; e++)
                assert_true(ch_rigid_body_effect_calls(&rb, effect_names[e]) ==
                            (present[c][e] ? evals + 2 : 0));
        }
    }
}

/* No effect sections: the model is the free body, bit for bit, with every method. */
static void scene_without_effects_is_the_free_body(void **state)
{
    (void)state;
    char text[256];
    snprintf(text, sizeof text,
             "[body]\ninertia = 2 1 %.17g\nmass = 1\nallow_nonphysical_inertia = true\n",
             2.0 / 3.0);
    ch_scene sc;
    assert_int_equal(ch_scene_parse(text, "free.ini", &sc, NULL), CH_OK);
    ch_rigid_body a, b;
    double xa[4], ya[3], xb[4], yb[3];
    assert_int_equal(ch_scene_model(&sc, &a, xa, ya, NULL), CH_OK);
    ch_test_free_body(&b, xb, yb);
    assert_int_equal(a.n_effects, 0);
    assert_non_null(a.system.mechanical); /* a free body has the (trivial) split */
    memcpy(xa, xb, sizeof xa);
    memcpy(ya, yb, sizeof ya);
    for (int m = 0; m < ch_method_count(); m++) {
        const ch_method *me = ch_method_at(m);
        ch_stepper *probe = NULL;
        if (ch_stepper_create(me, &a.system, &probe, NULL) != CH_OK)
            continue; /* refused with CH_EUNSUPPORTED: shipped_scenes_run_with_every_method */
        ch_stepper_destroy(probe);
        double x1[4], y1[3], x2[4], y2[3];
        memcpy(x1, xa, sizeof x1);
        memcpy(y1, ya, sizeof y1);
        memcpy(x2, xb, sizeof x2);
        memcpy(y2, yb, sizeof y2);
        integrate(me->name, &a, 0.0, 1.0, 0.01, x1, y1);
        integrate(me->name, &b, 0.0, 1.0, 0.01, x2, y2);
        assert_memory_equal(x1, x2, sizeof x1);
        assert_memory_equal(y1, y2, sizeof y1);
    }
}

/* ---- the model's formulas and capabilities -------------------------------------------- */

/* ch_system_check on every combination of frames, at t = 0 and later: the effects' eta and
 * X_s H* agree with finite differences of their H*. */
static void system_check_passes_for_every_frame_combination(void **state)
{
    (void)state;
    for (int mask = 0; mask < 16; mask++) {
        ch_rigid_body_params p = general_top;
        p.gravity = mask & 1;
        ch_rb_frames f = {{(mask >> 1) & 1, {0.3, -0.4, 0.6}, {0.15, -0.2, 0.3}},
                          {(mask >> 2) & 1, {0.4, -0.3, 2.0}, 5.0, 7.0, {0.2, 0.1, 1.0},
                           (mask >> 3) & 1, {0.5, -1.0, 0.3}}};
        if ((mask & 8) && !(mask & 4))
            continue; /* the gauge belongs to the accelerating frame */
        ch_rigid_body rb;
        build(&rb, &p, &f);
        double q[4], w[3], x[4], y[3];
        initial_state(q, w);
        assert_int_equal(ch_rigid_body_state(&rb, q, w, x, y, NULL), CH_OK);
        double back[3];
        ch_rigid_body_omega(&rb, 0.0, x, y, back);
        CH_ASSERT_SMALL(ch_test_max_diff(3, back, w), 1e-14); /* eta(y(omega)) = omega */
        const double times[2] = {0.0, 0.9};
        for (int i = 0; i < 2; i++) {
            ch_check_report r;
            assert_int_equal(ch_system_check(&rb.system, times[i], x, y, &r, NULL), CH_OK);
            /* central differences of step 1e-5: truncation ~1e-10 of the terms' size */
            double tol = 1e-8 * (1.0 + r.scale);
            CH_ASSERT_LE(r.eta, tol);
            CH_ASSERT_LE(r.XH, tol);
        }
        /* the mechanical split exactly when no term depends on y */
        int y_terms = (mask & 2) || (mask & 8);
        assert_int_equal(rb.system.mechanical == NULL, y_terms);
        if (rb.system.mechanical) {
            double V, XV[3], H, eta[3], XH[3];
            rb.system.mechanical->potential(rb.system.ctx, 0.9, x, &V, XV);
            rb.system.hamiltonian(rb.system.ctx, 0.9, x, y, &H, eta, XH);
            double T = 0.5 * (y[0] * y[0] / p.inertia[0] + y[1] * y[1] / p.inertia[1] +
                              y[2] * y[2] / p.inertia[2]);
            CH_ASSERT_NEAR(T + V, H, 1e-13 * (1.0 + fabs(H))); /* same terms, rounding */
            CH_ASSERT_SMALL(ch_test_max_diff(3, XV, XH), 1e-13 * (1.0 + fabs(H)));
        }
    }
}

/* A method that needs the mechanical split refuses a rotating frame, saying why. */
static void methods_needing_the_split_say_so(void **state)
{
    (void)state;
    ch_rb_frames f = {{1, {0, 0, 1}, {0}}, {0}};
    ch_rigid_body rb;
    build(&rb, &general_top, &f);
    ch_method needy = *ch_method_find("rk4");
    needy.name = "needs-split";
    needy.needs = CH_NEED_MECHANICAL;
    ch_error err = {0, ""};
    assert_int_equal(ch_method_supports(&needy, &rb.system, &err), CH_EUNSUPPORTED);
    assert_non_null(strstr(err.message, "mechanical split"));
    assert_non_null(strstr(err.message, "rotating frame"));
    for (int m = 0; m < ch_method_count(); m++) {
        const ch_method *me = ch_method_at(m);
        if (me->needs & CH_NEED_MECHANICAL) {
            ch_stepper *s = NULL;
            assert_int_equal(ch_stepper_create(me, &rb.system, &s, &err), CH_EUNSUPPORTED);
            assert_null(s);
            assert_true(strlen(err.message) > 0);
        }
    }
}

/* ---- the rotating frame's exact piece ------------------------------------------------- */

/* The piece -y . omega_b as a system of its own: the rotating-frame model minus the same body
 * in the inertial frame (both free), so the piece's vector field comes from the model's
 * callbacks, which ch_system_check has validated. */
typedef struct piece_ctx {
    ch_rigid_body *framed, *inertial;
} piece_ctx;

static int piece_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                             double *eta, double *XH)
{
    piece_ctx *c = ctx;
    double H0, eta0[3], XH0[3];
    c->framed->system.hamiltonian(c->framed->system.ctx, t, x, y, H, eta, XH);
    c->inertial->system.hamiltonian(c->inertial->system.ctx, t, x, y, &H0, eta0, XH0);
    *H -= H0;
    for (int i = 0; i < 3; i++) {
        eta[i] -= eta0[i];
        XH[i] -= XH0[i];
    }
    return 0;
}

static const ch_piece *find_piece(const ch_system *sys, const char *name)
{
    for (int p = 0; p < sys->n_pieces; p++)
        if (sys->pieces[p].name && !strcmp(sys->pieces[p].name, name))
            return &sys->pieces[p];
    return NULL;
}

/* The frame piece's flow is the exact flow of -y . omega_b: it matches rk4 on the piece's own
 * equations over a long time, and it is a one-parameter group. */
static void frame_piece_is_the_exact_flow(void **state)
{
    (void)state;
    ch_rigid_body_params p = general_top;
    p.gravity = 0;
    ch_rb_frames f = {{1, {0.3, -0.4, 0.6}, {0}}, {0}};
    ch_rigid_body framed, inertial;
    build(&framed, &p, &f);
    build(&inertial, &p, NULL);
    const ch_piece *pc = find_piece(&framed.system, "frame");
    assert_non_null(pc);
    assert_int_equal(pc->kind, CH_PIECE_OTHER);
    assert_null(find_piece(&inertial.system, "frame")); /* only where the frame is */
    ch_rb_frames gauged = {f.rotating, {1, {0, 0, 1}, 0, 0, {0}, 1, {0}}};
    ch_rigid_body g;
    build(&g, &p, &gauged);
    assert_int_equal(g.system.n_pieces, 0); /* with the gauge no term separates from y */
    piece_ctx ctx = {&framed, &inertial};
    ch_system piece = framed.system;
    piece.name = "the frame piece";
    piece.ctx = &ctx;
    piece.hamiltonian = piece_hamiltonian;
    piece.mechanical = NULL;
    piece.n_pieces = 0;
    piece.pieces = NULL;
    piece.n_invariants = 0;
    piece.invariants = NULL;
    double q[4], w[3], x[4], y[3];
    initial_state(q, w);
    assert_int_equal(ch_rigid_body_state(&framed, q, w, x, y, NULL), CH_OK);
    const double T = 1.3;
    double xe[4], ye[3], xr[4], yr[3];
    memcpy(xe, x, sizeof xe);
    memcpy(ye, y, sizeof ye);
    memcpy(xr, x, sizeof xr);
    memcpy(yr, y, sizeof yr);
    assert_int_equal(pc->flow(framed.system.ctx, pc, 0.0, T, xe, ye), 0);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create_by_name("rk4", &piece, &s, NULL), CH_OK);
    double t = 0.0;
    assert_int_equal(ch_integrate(s, &t, T, 1e-3, xr, yr, NULL), CH_OK);
    ch_stepper_destroy(s);
    double d = fmax(ch_test_max_diff(4, xe, xr), ch_test_max_diff(3, ye, yr));
    print_message("frame piece: exact flow against rk4 (h = 1e-3, T = 1.3): %.2e\n", d);
    /* rk4 at h = 1e-3 on a rotation of rate |omega| = 0.78: error ~ (h |omega|)^4 T / 120 */
    CH_ASSERT_LE(d, 1e-13);
    assert_memory_equal(ye, y, sizeof ye); /* y does not move at all */
    /* a one-parameter group: phi_a o phi_b = phi_(a+b), to rounding */
    double x2[4], y2[3];
    memcpy(x2, x, sizeof x2);
    memcpy(y2, y, sizeof y2);
    pc->flow(framed.system.ctx, pc, 0.0, 0.4, x2, y2);
    pc->flow(framed.system.ctx, pc, 0.0, T - 0.4, x2, y2);
    CH_ASSERT_SMALL(ch_test_max_diff(4, x2, xe), 1e-15);
}

/* A Strang splitting over the rotating frame's pieces (frame, V, T1..T3, body axes in their
 * literal order): second order against the inertial motion seen from the frame, and a
 * bounded Jacobi integral. */
static void splitting_with_the_frame_piece(void **state)
{
    (void)state;
    ch_rb_frames f = {{1, {0.0, 0.0, 0.7}, {0, 0, 0}}, {0}};
    ch_rigid_body rb;
    build(&rb, &general_top, &f);
    assert_non_null(find_piece(&rb.system, "frame"));
    assert_non_null(find_piece(&rb.system, "V"));
    assert_non_null(find_piece(&rb.system, "T2"));
    static const ch_splitting_spec spec = {CH_SPLIT_AXES, CH_SPLIT_STRANG, CH_AXES_LITERAL, 3,
                                           {0, 1, 2}};
    ch_method strang;
    assert_int_equal(ch_splitting_method_init(&strang, "strang-literal", "Strang, axes 1 2 3",
                                              &spec, NULL),
                     CH_OK);
    ch_rigid_body abs_;
    build(&abs_, &general_top, NULL);
    double q[4], w[3], wb[3], x0[4], y0[3], xa[4], ya[3];
    initial_state(q, w);
    assert_int_equal(ch_rigid_body_state(&abs_, q, w, xa, ya, NULL), CH_OK);
    integrate("rk4", &abs_, 0.0, 2.0, 1e-3, xa, ya); /* reference: rk4 error ~1e-14 */
    double fq[4], seen[4];
    ch_rigid_body_frame_attitude(&rb, 2.0, fq);
    ch_quat_conj(fq, fq);
    ch_quat_mul(fq, xa, seen);
    ch_quat_rotate_inverse(q, f.rotating.omega, wb);
    double wr[3] = {w[0] - wb[0], w[1] - wb[1], w[2] - wb[2]};
    assert_int_equal(ch_rigid_body_state(&rb, q, wr, x0, y0, NULL), CH_OK);
    /* the literal-order Strang, then the registered axis splittings, whose default axis order
     * comes from the axis pieces' moments here (a rotating frame has no mechanical split) */
    const ch_method *const methods[4] = {&strang, ch_method_find("split-lie"),
                                         ch_method_find("split-axes"),
                                         ch_method_find("split-axes-yoshida4")};
    for (int m = 0; m < 4; m++) {
        assert_non_null(methods[m]);
        double h[4] = {0.04, 0.02, 0.01, 0.005}, err[4];
        for (int i = 0; i < 4; i++) {
            double xs[4], ys[3];
            memcpy(xs, x0, sizeof xs);
            memcpy(ys, y0, sizeof ys);
            ch_stepper *st = NULL;
            assert_int_equal(ch_stepper_create(methods[m], &rb.system, &st, NULL), CH_OK);
            advance(st, 0.0, 2.0, h[i], xs, ys);
            ch_stepper_destroy(st);
            err[i] = fmax(ch_test_max_diff(4, xs, seen), ch_test_max_diff(3, ys, ya));
        }
        double slope = ch_test_order_slope(4, h, err, 1e-12); /* above the reference's error */
        print_message("%s with the frame piece: errors %.2e %.2e %.2e %.2e, slope %.2f\n",
                      methods[m]->name, err[0], err[1], err[2], err[3], slope);
        CH_ASSERT_ORDER(slope, methods[m]->order); /* docs/design.md sec. 6.2 */
    }
    double early = 0.0, late = 0.0, x[4], y[3], v0[8], v[8];
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    ch_system_invariants(&rb.system, 0.0, x, y, v0);
    ch_stepper *s = NULL;
    assert_int_equal(ch_stepper_create(&strang, &rb.system, &s, NULL), CH_OK);
    for (int i = 1; i <= 100; i++) {
        advance(s, i - 1.0, (double)i, 0.01, x, y);
        ch_system_invariants(&rb.system, (double)i, x, y, v);
        late = fmax(late, fabs(v[CH_RB_ENERGY] - v0[CH_RB_ENERGY]));
        if (i <= 10)
            early = late;
    }
    ch_stepper_destroy(s);
    print_message("Strang with the frame piece: Jacobi integral %.2e over T = 10, %.2e over "
                  "T = 100\n",
                  early, late);
    /* bounded, not drifting: a linear drift would make the ratio 10 */
    CH_ASSERT_LE(late, 3.0 * early + 1e-12);
}

/* ---- the shipped scenes ---------------------------------------------------------------- */

static const char *const shipped[] = {"heavy_top.ini", "free_body.ini", "lagrange_top.ini",
                                      "gyroscope_rotating_platform.ini",
                                      "accelerating_support.ini", "vibrating_support.ini"};
enum { N_SHIPPED = sizeof shipped / sizeof shipped[0] };

static void load_shipped(const char *name, ch_scene *sc)
{
    const char *dir = getenv("CH_SOURCE_DIR");
    assert_non_null(dir);
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/%s", dir, name);
    ch_error err = {0, ""};
    ch_status st = ch_scene_load(path, sc, &err);
    if (st)
        print_error("%s\n", err.message);
    assert_int_equal(st, CH_OK);
    assert_false(sc->normalised);
}

/* Every shipped scene runs with every method that supports it (up to 400 of its steps each);
 * the others refuse with CH_EUNSUPPORTED and a message. */
static void shipped_scenes_run_with_every_method(void **state)
{
    (void)state;
    for (int i = 0; i < N_SHIPPED; i++) {
        ch_scene sc;
        load_shipped(shipped[i], &sc);
        ch_rigid_body rb;
        double x0[4], y0[3];
        assert_int_equal(ch_scene_model(&sc, &rb, x0, y0, NULL), CH_OK);
        for (int m = 0; m < ch_method_count(); m++) {
            const ch_method *me = ch_method_at(m);
            ch_stepper *s = NULL;
            ch_error err = {0, ""};
            ch_status st = ch_stepper_create(me, &rb.system, &s, &err);
            /* refused: by the declared capabilities, or at creation by what the method
             * finds missing (e.g. a splitting without the pieces it composes) */
            if (st == CH_EUNSUPPORTED || ch_method_supports(me, &rb.system, NULL) != CH_OK) {
                assert_int_equal(st, CH_EUNSUPPORTED);
                assert_null(s);
                assert_true(strlen(err.message) > 0);
                continue;
            }
            if (st)
                print_error("%s with %s: %s\n", shipped[i], me->name, err.message);
            assert_int_equal(st, CH_OK);
            double x[4], y[3], t = 0.0;
            memcpy(x, x0, sizeof x);
            memcpy(y, y0, sizeof y);
            double T = fmin(sc.duration, 400 * sc.step);
            st = ch_integrate(s, &t, T, sc.step, x, y, NULL);
            if (st)
                print_error("%s with %s: %s\n", shipped[i], me->name, ch_stepper_message(s));
            assert_int_equal(st, CH_OK);
            assert_true(t == T);
            ch_stepper_destroy(s);
        }
    }
}

/* What the shipped scenes' comments say: their effects, and check's statements hold. */
static void shipped_scenes_keep_what_check_says(void **state)
{
    (void)state;
    const char *effects[N_SHIPPED] = {"gravity", "", "gravity", "gravity,rotating_frame",
                                      "gravity,accelerating_frame",
                                      "gravity,accelerating_frame"};
    for (int i = 0; i < N_SHIPPED; i++) {
        ch_scene sc;
        load_shipped(shipped[i], &sc);
        ch_rigid_body rb;
        double x[4], y[3];
        assert_int_equal(ch_scene_model(&sc, &rb, x, y, NULL), CH_OK);
        char list[128] = "";
        for (int e = 0; ch_rigid_body_effect_name(&rb, e); e++)
            snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", e ? "," : "",
                     ch_rigid_body_effect_name(&rb, e));
        assert_string_equal(list, effects[i]);
        /* over one time unit at 4 and 2 times the scene's step: rk4's error above round-off */
        check_invariant_claims(shipped[i], &rb, x, y, 1.0, 4.0 * sc.step);
    }
}

/* Largest tilt of the body's z axis from the vertical over the scene's duration (rk4). */
static double max_tilt(const ch_rigid_body *rb, const ch_scene *sc)
{
    double x[4], y[3], g[3], worst = 0.0;
    assert_int_equal(ch_rigid_body_state(rb, sc->quaternion, sc->angular_velocity, x, y, NULL),
                     CH_OK);
    int n = 100;
    ch_stepper *s = stepper("rk4", rb);
    for (int i = 1; i <= n; i++) {
        advance(s, sc->duration * (i - 1) / n, sc->duration * i / n, sc->step, x, y);
        ch_quat_vertical(x, g);
        worst = fmax(worst, acos(fmin(1.0, g[2] / ch_quat_norm2(x))));
    }
    ch_stepper_destroy(s);
    return worst;
}

/* Kapitza: the vibration holds the inverted top up; without it, or with one below the
 * criterion w0_amp^2 / Omega^2 > 2 g A / (M l), the top falls. */
static void vibration_stabilises_the_inverted_top(void **state)
{
    (void)state;
    ch_scene sc;
    load_shipped("vibrating_support.ini", &sc);
    const ch_rb_accelerating_frame *a = &sc.frames.accelerating;
    const double A = sc.body.inertia[0], l = sc.body.center_of_mass[2], M = sc.body.mass;
    double ratio = a->amplitude * a->amplitude / (a->frequency * a->frequency);
    double need = 2.0 * sc.body.g * A / (M * l);
    assert_true(ratio > need);
    double theta0 = 2.0 * asin(sqrt(sc.quaternion[1] * sc.quaternion[1] +
                                    sc.quaternion[2] * sc.quaternion[2]));
    ch_rigid_body rb;
    build(&rb, &sc.body, &sc.frames);
    double held = max_tilt(&rb, &sc);
    ch_scene none = sc;
    none.frames.accelerating.enabled = 0;
    build(&rb, &none.body, &none.frames);
    double fallen = max_tilt(&rb, &none);
    ch_scene weak = sc;
    weak.frames.accelerating.amplitude = 0.5 * a->amplitude; /* ratio / 4 = 16 < 24.5 */
    assert_true(weak.frames.accelerating.amplitude * weak.frames.accelerating.amplitude /
                    (a->frequency * a->frequency) <
                need);
    build(&rb, &weak.body, &weak.frames);
    double weakly = max_tilt(&rb, &weak);
    print_message("Kapitza top: max tilt %.4f (vibrating), %.4f (still), %.4f (below the "
                  "criterion); start %.4f\n",
                  held, fallen, weakly, theta0);
    /* the averaged motion is a stable oscillation of amplitude theta0 about the upright (it
     * starts at rest), with a fast jitter of relative size M l w0_amp / (A Omega^2) = 0.064:
     * twice theta0 bounds it, while a falling top passes pi/2 */
    CH_ASSERT_LE(held, 2.0 * theta0);
    CH_ASSERT_LE(2.0 * atan(1.0), fallen);
    CH_ASSERT_LE(2.0 * atan(1.0), weakly);
}

/* ---- bad frame sections ----------------------------------------------------------------- */

static void expect_error(const char *text, ch_status st, const char *frag1, const char *frag2)
{
    ch_scene sc;
    memset(&sc, 0x5a, sizeof sc);
    ch_scene before = sc;
    ch_error err = {0, ""};
    assert_int_equal(ch_scene_parse(text, "bad.ini", &sc, &err), st);
    if (!strstr(err.message, frag1) || (frag2 && !strstr(err.message, frag2))) {
        print_error("message '%s' lacks '%s' / '%s'\n", err.message, frag1, frag2 ? frag2 : "");
        fail();
    }
    assert_memory_equal(&sc, &before, sizeof sc); /* a rejected scene leaves the output alone */
}

#define BODY "[body]\ninertia = 1 2 3\n"

static void bad_rotating_frame_sections(void **state)
{
    (void)state;
    expect_error(BODY "[rotating_frame]\n", CH_EPARSE, "bad.ini:3: [rotating_frame]",
                 "missing key 'omega'");
    expect_error(BODY "[rotating_frame]\nomega = 1 2\n", CH_EPARSE,
                 "bad.ini:4: [rotating_frame] omega", "3 finite");
    expect_error(BODY "[rotating_frame]\nomega = 0 0 inf\n", CH_EPARSE,
                 "bad.ini:4: [rotating_frame] omega", NULL);
    expect_error(BODY "[rotating_frame]\nomega = 0 0 0\n", CH_EINVAL,
                 "bad.ini:4: [rotating_frame] omega", "does not turn");
    expect_error(BODY "[rotating_frame]\nomega = 0 0 1\nangular_acceleration = 1 0 0\n",
                 CH_EINVAL, "bad.ini:5: [rotating_frame] angular_acceleration", "not along");
    expect_error(BODY "[rotating_frame]\nomega = 0 0 1\nspin = 2\n", CH_EPARSE,
                 "bad.ini:5: [rotating_frame] spin", "unknown key");
    expect_error(BODY "[rotating_frame]\nomega = 0 0 1\nomega = 0 0 1\n", CH_EPARSE, "bad.ini:",
                 "twice");
    ch_scene sc;
    assert_int_equal(ch_scene_parse(BODY "[rotating_frame]\nomega = 0 0 0\n"
                                         "angular_acceleration = 0 0 0.5\n",
                                    "ok.ini", &sc, NULL),
                     CH_OK); /* a spin-up from rest */
    assert_true(sc.frames.rotating.enabled);
}

static void bad_accelerating_frame_sections(void **state)
{
    (void)state;
    const char *acc = BODY "[accelerating_frame]\n";
    char t[256];
#define WITH(s) (snprintf(t, sizeof t, "%s%s", acc, s), t)
    expect_error(WITH(""), CH_EPARSE, "bad.ini:3: [accelerating_frame]", "needs 'acceleration'");
    expect_error(WITH("acceleration = 0 0\n"), CH_EPARSE,
                 "bad.ini:4: [accelerating_frame] acceleration", "3 finite");
    expect_error(WITH("amplitude = 2\n"), CH_EPARSE, "bad.ini:4: [accelerating_frame] amplitude",
                 "frequency");
    expect_error(WITH("acceleration = 0 0 1\nfrequency = 2\n"), CH_EPARSE,
                 "bad.ini:5: [accelerating_frame] frequency", "only used with 'amplitude'");
    expect_error(WITH("acceleration = 0 0 1\naxis = 1 0 0\n"), CH_EPARSE,
                 "bad.ini:5: [accelerating_frame] axis", "only used with 'amplitude'");
    expect_error(WITH("amplitude = 2\nfrequency = 0\n"), CH_EINVAL,
                 "bad.ini:5: [accelerating_frame] frequency", "positive");
    expect_error(WITH("amplitude = 2\nfrequency = -3\n"), CH_EINVAL,
                 "bad.ini:5: [accelerating_frame] frequency", "positive");
    expect_error(WITH("amplitude = 2\nfrequency = 3\naxis = 0 0 0\n"), CH_EINVAL,
                 "bad.ini:6: [accelerating_frame] axis", "zero");
    expect_error(WITH("acceleration = 0 0 1\ngauge = perhaps\n"), CH_EPARSE,
                 "bad.ini:5: [accelerating_frame] gauge", "true or false");
    expect_error(WITH("acceleration = 0 0 1\nvelocity = 1 0 0\n"), CH_EPARSE,
                 "bad.ini:5: [accelerating_frame] velocity", "gauge = true");
    expect_error(WITH("acceleration = 0 0 1\ngauge = false\nvelocity = 1 0 0\n"), CH_EPARSE,
                 "bad.ini:6: [accelerating_frame] velocity", "gauge = true");
    expect_error(WITH("acceleration = 0 0 nan\n"), CH_EPARSE,
                 "bad.ini:4: [accelerating_frame] acceleration", NULL);
    ch_scene sc;
    assert_int_equal(ch_scene_parse(WITH("amplitude = 2\nfrequency = 3\ngauge = true\n"
                                         "velocity = 0 0 1\n"),
                                    "ok.ini", &sc, NULL),
                     CH_OK);
    assert_true(sc.frames.accelerating.enabled && sc.frames.accelerating.gauge);
    assert_true(sc.frames.accelerating.axis[2] == 1.0); /* vertical unless told */
#undef WITH
}

/* The library's own checks, for callers that build frames without a scene. */
static void bad_frames_rejected_by_the_model(void **state)
{
    (void)state;
    const ch_rb_frames bad[] = {
        {{1, {0, 0, 0}, {0, 0, 0}}, {0}},
        {{1, {0, 0, 1}, {0, 1, 0}}, {0}},
        {{1, {0, 0, NAN}, {0}}, {0}},
        {{0}, {1, {0}, 1.0, 0.0, {0, 0, 1}, 0, {0}}},
        {{0}, {1, {0}, 1.0, 2.0, {0, 0, 0}, 0, {0}}},
        {{0}, {1, {0}, 1.0, 2.0, {0, 0, 1}, 1, {INFINITY, 0, 0}}},
    };
    const ch_status want[] = {CH_EINVAL, CH_EINVAL, CH_ENONFINITE,
                              CH_EINVAL, CH_EINVAL, CH_ENONFINITE};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ch_rigid_body rb;
        memset(&rb, 0x5a, sizeof rb);
        unsigned char before[sizeof rb];
        memcpy(before, &rb, sizeof rb);
        ch_error err = {0, ""};
        assert_int_equal(ch_rigid_body_init_in_frame(&rb, &general_top, &bad[i], &err), want[i]);
        assert_true(strstr(err.message, "frame") != NULL);
        assert_memory_equal(&rb, before, sizeof rb); /* a rejected model is left alone */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rotating_frame_about_vertical_is_inertial_motion_seen_from_it),
        cmocka_unit_test(accelerated_tilted_frame_is_inertial_motion_seen_from_it),
        cmocka_unit_test(constant_w0_is_gravity_g_minus_w0),
        cmocka_unit_test(gauge_changes_momenta_not_motion),
        cmocka_unit_test(jacobi_integral_is_energy_minus_omega_area),
        cmocka_unit_test(jacobi_integral_kept_in_steady_rotation),
        cmocka_unit_test(check_claims_hold_for_constructed_scenes),
        cmocka_unit_test(effect_calls_are_zero_for_absent_effects),
        cmocka_unit_test(scene_without_effects_is_the_free_body),
        cmocka_unit_test(system_check_passes_for_every_frame_combination),
        cmocka_unit_test(methods_needing_the_split_say_so),
        cmocka_unit_test(frame_piece_is_the_exact_flow),
        cmocka_unit_test(splitting_with_the_frame_piece),
        cmocka_unit_test(shipped_scenes_run_with_every_method),
        cmocka_unit_test(shipped_scenes_keep_what_check_says),
        cmocka_unit_test(vibration_stabilises_the_inverted_top),
        cmocka_unit_test(bad_rotating_frame_sections),
        cmocka_unit_test(bad_accelerating_frame_sections),
        cmocka_unit_test(bad_frames_rejected_by_the_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
