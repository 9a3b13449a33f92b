/* MEGNO on its two reference cases (Cincotta & Simo 2000): a Lagrange top (integrable, its
 * motion quasi-periodic, <Y> -> 2) and a chaotic heavy top, whose MEGNO slope Y(t) / t must
 * agree with the largest Lyapunov exponent of a two-trajectory estimate. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

typedef struct top_spec {
    ch_rigid_body_params params;
    double quaternion[4];
    double omega[3];
    double perturb; /* added to y[0]: the second trajectory of a two-trajectory estimate */
} top_spec;

typedef struct top_member {
    ch_rigid_body rb;
} top_member;

static top_member members[2];

static ch_status build(void *ctx, long i, ch_member *m, ch_error *err)
{
    const top_spec *s = ctx;
    ch_status st = ch_rigid_body_init(&members[i].rb, &s->params, err);
    if (st)
        return st;
    m->sys = &members[i].rb.system;
    m->t0 = 0.0;
    st = ch_rigid_body_state(&members[i].rb, s->quaternion, s->omega, m->x, m->y, err);
    if (i == 1)
        m->y[0] += s->perturb;
    return st;
}

/* The Lagrange top of scenes/lagrange_top.ini. */
static const top_spec lagrange = {{{2, 2, 1}, 1, {0, 0, 0.5}, 1, 9.81, 0},
                                  {0.98877107793604228, 0.14943813247359922, 0, 0},
                                  {0, 0, 20},
                                  0.0};
/* The chaotic top of scenes/hard/chaotic_top.ini. */
static const top_spec chaotic = {{{1, 1.5, 2}, 1, {1, 1, 0}, 1, 1, 0},
                                 {0.7316888688738209, 0.6816387600233341, 0, 0},
                                 {0.5, 1, 0.5},
                                 1e-12};

static ch_megno megno_d0(const top_spec *s, const char *method, double h, double T, double d0)
{
    ch_ensemble e = {.count = 1, .method = ch_method_find(method), .step = h, .duration = T,
                     .build = build, .megno = 1, .megno_d0 = d0, .ctx = (void *)s};
    ch_member_result r;
    ch_status st = ch_ensemble_run_member(&e, 0, NULL, &r);
    if (st)
        print_error("%s\n", r.message);
    assert_int_equal(st, CH_OK);
    assert_true(r.has_megno);
    return r.megno;
}

static ch_megno megno_of(const top_spec *s, const char *method, double h, double T)
{
    return megno_d0(s, method, h, T, 0.0);
}

/* Quasi-periodic motion: |delta| grows linearly, so <Y> -> 2 from below like (ln t)^2 / t
 * (Cincotta & Simo 2000, sec. 3). Each doubling of T must bring <Y> closer to 2 and stay
 * below 2 + 0.05 (a regular orbit never exceeds 2 by more than its oscillation, which <Y>
 * averages out); by T = 1600 within 0.1 of 2 ((ln 1600)^2 / 1600 = 0.034 times the fit's
 * constant 1.6 from T = 100, doubled for margin on the constant). rk8 keeps the orbit's
 * tangent dynamics: a method error that made the orbit drift would show as <Y> > 2. */
static void lagrange_top_megno_tends_to_two(void **state)
{
    (void)state;
    const double T[4] = {200, 400, 800, 1600};
    double prev = INFINITY;
    for (int i = 0; i < 4; i++) {
        ch_megno m = megno_of(&lagrange, "rk8", 0.005, T[i]);
        print_message("Lagrange top T = %g: Y = %.4f <Y> = %.4f ln|delta|/t = %.5f\n", T[i],
                      m.Y, m.mean_Y, m.lyapunov);
        double dev = fabs(m.mean_Y - 2.0);
        CH_ASSERT_LE(dev, prev);
        CH_ASSERT_LE(m.mean_Y, 2.05);
        prev = dev;
        if (i == 3)
            CH_ASSERT_LE(dev, 0.1);
    }
}

/* Two trajectories of the chaotic top 1e-12 apart: states every 10 steps. */
typedef struct samples {
    int n;
    double t[2048];
    double z[2048][7];
} samples;

static int record(void *ctx, long member, const ch_member *m, void *acc, double t,
                  const double *x, const double *y)
{
    (void)ctx, (void)member, (void)m;
    samples *s = acc;
    if (s->n < 2048 && (s->n == 0 || t >= s->t[s->n - 1] + 0.1 - 1e-9)) {
        s->t[s->n] = t;
        memcpy(s->z[s->n], x, 4 * sizeof(double));
        memcpy(s->z[s->n] + 4, y, 3 * sizeof(double));
        s->n++;
    }
    return 0;
}

/* Chaos: the two-trajectory estimate fits ln|delta(t)| = c + lambda t + f(t) by least squares
 * over [0, T] (delta0 = 1e-12, still below 1e-2 at T: linear regime). MEGNO's definition gives
 * exactly Y(T) = lambda T + 2 f(T) - (2 / T) int_0^T f for a tangent vector whose log grows so,
 * hence |Y(T) / T - lambda| <= (2 |f(T)| + (2 / T) int_0^T |f|) / T: that is the tolerance,
 * computed from the pair's own residuals (the shadow's log growth and
 * the pair's separation are the same quantity up to a constant once aligned). The exponent
 * must be positive beyond that tolerance, and <Y> well above the regular value 2. */
static void chaotic_top_megno_slope_is_the_exponent(void **state)
{
    (void)state;
    const double T = 150.0, h = 0.01;
    static samples s[2];
    memset(s, 0, sizeof s);
    void *accs[2] = {&s[0], &s[1]};
    ch_member_result r[2];
    ch_ensemble e = {.count = 2, .method = ch_method_find("rk8"), .step = h, .duration = T,
                     .build = build, .observe = record, .ctx = (void *)&chaotic};
    ch_error err;
    assert_int_equal(ch_ensemble_run(&e, 0, 2, r, accs, &err), CH_OK);
    assert_int_equal(r[0].status, CH_OK);
    assert_int_equal(r[1].status, CH_OK);
    assert_int_equal(s[0].n, s[1].n);
    int n = s[0].n;
    static double lt[2048], ld[2048];
    double dmax = 0.0;
    for (int i = 0; i < n; i++) {
        double d = 0.0;
        for (int j = 0; j < 7; j++)
            d += (s[1].z[i][j] - s[0].z[i][j]) * (s[1].z[i][j] - s[0].z[i][j]);
        lt[i] = s[0].t[i];
        ld[i] = 0.5 * log(d);
        dmax = fmax(dmax, sqrt(d));
    }
    CH_ASSERT_LE(dmax, 1e-2);
    double lambda, se;
    ch_test_linear_fit(n, lt, ld, &lambda, &se);
    double mean_t = 0.0, mean_l = 0.0, int_f = 0.0, f_prev = 0.0, f = 0.0;
    for (int i = 0; i < n; i++)
        mean_t += lt[i] / n, mean_l += ld[i] / n;
    for (int i = 0; i < n; i++) {
        f = fabs(ld[i] - (mean_l + lambda * (lt[i] - mean_t)));
        if (i > 0)
            int_f += 0.5 * (f + f_prev) * (lt[i] - lt[i - 1]);
        f_prev = f;
    }
    /* f(T) is the last sample's residual: the samples end at T */
    CH_ASSERT_NEAR(lt[n - 1], T, 1e-9);
    const double tol = (2.0 * f + 2.0 * int_f / T) / T;
    ch_megno m = megno_of(&chaotic, "rk8", h, T);
    print_message("chaotic top T = %g: two-trajectory lambda = %.4f (tolerance %.4f), "
                  "MEGNO Y / T = %.4f, <Y> = %.3f\n",
                  T, lambda, tol, m.Y / T, m.mean_Y);
    CH_ASSERT_LE(tol, lambda);
    CH_ASSERT_NEAR(m.Y / T, lambda, tol);
    /* <Y> ~ lambda T / 2 = 7: at least twice the regular orbits' limit 2 */
    CH_ASSERT_LE(4.0, m.mean_Y);
}

/* The shadow's error, measured: MEGNO with d0 = 1e-6 against the default 1e-7 on both reference
 * cases. Renormalised every step, the shadow's linearisation error is O(d0) relative per step
 * and does not compound, so the two agree far inside 1e-3 relative; rounding (eps / d0 per step)
 * would not: d0 = 1e-9 moves the Lagrange top's <Y> by 3%, and a shadow left unrenormalised
 * leaves the linear regime of the chaotic top within T. */
static void shadow_error_is_small(void **state)
{
    (void)state;
    const top_spec *cases[2] = {&lagrange, &chaotic};
    const double T[2] = {400, 150}, h[2] = {0.005, 0.01};
    for (int i = 0; i < 2; i++) {
        ch_megno a = megno_d0(cases[i], "rk8", h[i], T[i], 1e-6);
        ch_megno b = megno_of(cases[i], "rk8", h[i], T[i]);
        print_message("%s: <Y> = %.6f (d0 = 1e-6), %.6f (1e-7)\n", i ? "chaotic" : "Lagrange",
                      a.mean_Y, b.mean_Y);
        CH_ASSERT_NEAR(a.mean_Y, b.mean_Y, 1e-3 * fabs(b.mean_Y));
        CH_ASSERT_NEAR(a.Y, b.Y, 1e-3 * fabs(b.Y));
    }
}

/* Bad descriptions are refused with the field named; a member's failure is its result. */
static void bad_ensembles(void **state)
{
    (void)state;
    ch_error err = {0, ""};
    ch_ensemble e = {.count = 1, .method = ch_method_find("rk4"), .step = 0.01,
                     .duration = 1.0, .build = build, .ctx = (void *)&lagrange};
    ch_ensemble bad = e;
    bad.step = 0.0;
    assert_int_equal(ch_ensemble_validate(&bad, &err), CH_ESTEP);
    bad = e;
    bad.method = NULL;
    assert_int_equal(ch_ensemble_validate(&bad, &err), CH_ENULL);
    assert_non_null(strstr(err.message, "method"));
    bad = e;
    bad.megno = 1;
    bad.megno_d0 = 0.5;
    assert_int_equal(ch_ensemble_validate(&bad, &err), CH_EINVAL);
    assert_non_null(strstr(err.message, "megno_d0"));
    ch_member_result r;
    assert_int_equal(ch_ensemble_run_member(&e, 3, NULL, &r), CH_EINVAL);
    assert_int_equal(r.status, CH_EINVAL);
    top_spec broken = lagrange;
    broken.params.inertia[0] = -1.0;
    e.ctx = &broken;
    assert_int_equal(ch_ensemble_run_member(&e, 0, NULL, &r), CH_EINERTIA);
    assert_non_null(strstr(r.message, "inertia"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bad_ensembles),
        cmocka_unit_test(shadow_error_is_small),
        cmocka_unit_test(chaotic_top_megno_slope_is_the_exponent),
        cmocka_unit_test(lagrange_top_megno_tends_to_two),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
