/* Stepper creation runs ch_system_check's measures at a generic probe state, which is on the
 * system's constraints only when it has a `project`. A system whose callback refuses a state
 * off its manifold (here a heavy top whose H* fails when |lambda|^2 - 1 > 1e-2, wider than
 * the check's own 1e-3 perturbations) is then refused as a callback failure (CH_ECALLBACK,
 * naming `project` as the remedy), not as a method the system does not support; with its
 * projection the same system is accepted. */
#include <math.h>
#include <string.h>

#include "testutil.h"

static ch_hamiltonian_fn inner_hamiltonian;

static int strict_hamiltonian(void *ctx, double t, const double *x, const double *y, double *H,
                              double *eta, double *XH)
{
    const double r = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 1.0;
    if (!(fabs(r) <= 1e-2))
        return 1;
    return inner_hamiltonian(ctx, t, x, y, H, eta, XH);
}

static void off_manifold_probe(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    inner_hamiltonian = rb.system.hamiltonian;
    ch_system sys = rb.system;
    sys.hamiltonian = strict_hamiltonian;
    assert_non_null(sys.project);
    ch_stepper *st = NULL;
    ch_error err;
    /* with its projection: the probe is on the sphere, the check runs */
    assert_int_equal(ch_stepper_create_by_name("rkmk4", &sys, &st, &err), CH_OK);
    ch_stepper_destroy(st);
    st = NULL;
    sys.project = NULL;
    memset(&err, 0, sizeof err);
    assert_int_equal(ch_stepper_create_by_name("rkmk4", &sys, &st, &err), CH_ECALLBACK);
    assert_null(st);
    assert_int_equal(err.status, CH_ECALLBACK);
    assert_non_null(strstr(err.message, "rkmk4"));
    assert_non_null(strstr(err.message, "project"));
    /* a method without numerical needs does not probe */
    assert_int_equal(ch_stepper_create_by_name("rk4", &sys, &st, &err), CH_OK);
    ch_stepper_destroy(st);
}

static int failing_project(void *ctx, double *x)
{
    (void)ctx, (void)x;
    return 1;
}

/* A projection that fails at the probe is the projection's failure too. */
static void failing_projection(void **state)
{
    (void)state;
    ch_rigid_body rb;
    double x[4], y[3];
    ch_test_heavy_top(&rb, x, y);
    ch_system sys = rb.system;
    sys.project = failing_project;
    ch_stepper *st = NULL;
    ch_error err;
    assert_int_equal(ch_stepper_create_by_name("cf4", &sys, &st, &err), CH_ECALLBACK);
    assert_null(st);
    assert_non_null(strstr(err.message, "projection failed"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(off_manifold_probe),
        cmocka_unit_test(failing_projection),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
