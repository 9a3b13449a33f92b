/* The one LU of the core (ch_lu_factor / ch_lu_apply, and ch_lu_solve built on them): a matrix
 * that pivots at more than one column, where applying each interchange together with its
 * column's elimination (the former copy in the Gauss methods) pairs multipliers with the wrong
 * rows; factor-then-apply equals the one-pass solve bit for bit. */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "testutil.h"

static void pivots_at_every_column(void **state)
{
    (void)state;
    /* rows chosen so that partial pivoting swaps at columns 0 and 1 */
    const double A0[16] = {1, 2, 0, 1, 4, 1, 3, 0, 2, 8, 1, 1, 0, 1, 1, 5};
    const double xs[4] = {1.0, -2.0, 3.0, 0.5};
    double b0[4];
    for (int i = 0; i < 4; i++) {
        b0[i] = 0.0;
        for (int j = 0; j < 4; j++)
            b0[i] += A0[i * 4 + j] * xs[j];
    }
    double A[16], b[4], A2[16], b2[4];
    int piv[4];
    memcpy(A, A0, sizeof A);
    memcpy(b, b0, sizeof b);
    assert_int_equal(ch_lu_factor(4, A, piv), 0);
    int swaps = 0;
    for (int i = 0; i < 4; i++)
        swaps += piv[i] != i;
    assert_true(swaps >= 2);
    ch_lu_apply(4, A, piv, b);
    /* 4 x 4 with entries up to 8 and condition ~ 1e2: a few ulps of the solution */
    for (int i = 0; i < 4; i++)
        CH_ASSERT_NEAR(b[i], xs[i], 1e-13);
    memcpy(A2, A0, sizeof A2);
    memcpy(b2, b0, sizeof b2);
    assert_int_equal(ch_lu_solve(4, A2, b2), 0);
    assert_memory_equal(b, b2, sizeof b);
    /* the factors serve a second right-hand side */
    double c[4] = {1, 0, 0, 0};
    ch_lu_apply(4, A, piv, c);
    double r[4] = {0, 0, 0, 0};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            r[i] += A0[i * 4 + j] * c[j];
    CH_ASSERT_NEAR(r[0], 1.0, 1e-14);
    for (int i = 1; i < 4; i++)
        CH_ASSERT_SMALL(r[i], 1e-14);
}

static void singular_is_refused(void **state)
{
    (void)state;
    double S[9] = {1, 2, 3, 2, 4, 6, 0, 1, 1};
    int piv[3];
    assert_int_equal(ch_lu_factor(3, S, piv), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pivots_at_every_column),
        cmocka_unit_test(singular_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
