/* Every Butcher tableau in ch_tableaux_all against the rooted-tree order conditions
 * (Butcher 1963; Hairer, Norsett, Wanner, Solving ODEs I, sec. II.2, Theorem 2.13):
 * sum_i b_i Phi_i(t) = 1 / gamma(t) for every rooted tree t with |t| <= p, and some tree of
 * order p + 1 violates it (the stated order is not understated). Implicit tables are also
 * checked through the simplifying conditions B(p), C(eta), D(zeta) (Butcher 1964; Hairer,
 * Wanner, Solving ODEs II, sec. IV.5, Theorem 5.1), and the Gauss tables for symmetry and
 * for Cooper's condition b_i a_ij + b_j a_ji = b_i b_j (quadratic invariants). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tableaux.h"
#include "testutil.h"

/* Rooted trees up to this order (cumulative count 486). */
#define MAX_ORDER 9
#define MAX_TREES 512
#define MAX_STAGES 16

/* Coefficients are rounded to double. Each elementary weight comes from the recursion
 * Phi(t) = sum_i b_i prod_children (A Phi)_i: |t| <= 9 levels of sums over s stages, each
 * adding about s eps max|a_ij| relative. Cooper-Verner (s = 11, max |a_ij| = 7.6): 9 x 11 x
 * 7.6 x 2.2e-16 = 1.7e-13 in the worst case; measured at most 1.8e-16 there (order 8), and the
 * sums of signed terms cancel far below the worst case; 1e-13 is 500x the measured defect and
 * a violated condition is 1e-8 or more (below). */
#define ORDER_TOL 1e-13
/* A violated condition of order p + 1 differs from 1/gamma by far more than round-off. */
#define VIOLATION 1e-8

typedef struct tree {
    int order;
    double gamma;
    int n_children;
    int children[MAX_ORDER];
} tree;

typedef struct forest {
    int count;
    int per_order[MAX_ORDER + 1];
    tree t[MAX_TREES];
} forest;

/* Trees of order n: a root over a multiset of smaller trees, listed as non-increasing indices
 * so that every multiset appears once. Trees are created in order of size. */
static void grow(forest *f, int remaining, int max_index, tree *cur, int order)
{
    if (remaining == 0) {
        assert_true(f->count < MAX_TREES);
        tree *t = &f->t[f->count++];
        *t = *cur;
        t->order = order;
        t->gamma = order;
        for (int c = 0; c < t->n_children; c++)
            t->gamma *= f->t[t->children[c]].gamma;
        f->per_order[order]++;
        return;
    }
    for (int idx = max_index; idx >= 0; idx--) {
        if (f->t[idx].order > remaining)
            continue;
        cur->children[cur->n_children++] = idx;
        grow(f, remaining - f->t[idx].order, idx, cur, order);
        cur->n_children--;
    }
}

static forest *make_forest(int max_order)
{
    forest *f = calloc(1, sizeof *f);
    assert_non_null(f);
    tree root = {1, 1.0, 0, {0}};
    f->t[f->count++] = root;
    f->per_order[1] = 1;
    for (int n = 2; n <= max_order; n++) {
        int existing = f->count;
        tree cur = {0, 0.0, 0, {0}};
        grow(f, n - 1, existing - 1, &cur, n);
    }
    return f;
}

/* Largest |sum_i b_i Phi_i(t) - 1/gamma(t)| over the trees of each order 1..max_order
 * (err[order]); Phi(t)_i = prod over children c of (A Phi(c))_i. */
static void order_defects(const forest *f, const ch_butcher *tab, int max_order, double *err)
{
    const int s = tab->stages;
    static double phi[MAX_TREES][MAX_STAGES], aphi[MAX_TREES][MAX_STAGES];
    for (int o = 0; o <= max_order; o++)
        err[o] = 0.0;
    for (int i = 0; i < f->count && f->t[i].order <= max_order; i++) {
        const tree *t = &f->t[i];
        for (int r = 0; r < s; r++) {
            double v = 1.0;
            for (int c = 0; c < t->n_children; c++)
                v *= aphi[t->children[c]][r];
            phi[i][r] = v;
        }
        double w = 0.0;
        for (int r = 0; r < s; r++) {
            double a = 0.0;
            for (int q = 0; q < s; q++)
                a += tab->a[r * s + q] * phi[i][q];
            aphi[i][r] = a;
            w += tab->b[r] * phi[i][r];
        }
        double d = fabs(w - 1.0 / t->gamma);
        if (!(d <= err[t->order]))
            err[t->order] = d;
    }
}

/* The order the tree conditions give: the largest p with every defect up to p below tol. */
static int tree_order(const forest *f, const ch_butcher *tab, int max_order)
{
    double err[MAX_ORDER + 1];
    order_defects(f, tab, max_order, err);
    int p = 0;
    while (p < max_order && err[p + 1] <= ORDER_TOL)
        p++;
    return p;
}

static void test_tree_counts(void **state)
{
    (void)state;
    /* Cayley's numbers of rooted trees (OEIS A000081). */
    static const int expected[MAX_ORDER + 1] = {0, 1, 1, 2, 4, 9, 20, 48, 115, 286};
    forest *f = make_forest(MAX_ORDER);
    for (int o = 1; o <= MAX_ORDER; o++)
        assert_int_equal(f->per_order[o], expected[o]);
    free(f);
}

static void test_every_table_has_its_order(void **state)
{
    (void)state;
    forest *f = make_forest(MAX_ORDER);
    for (int i = 0; ch_tableaux_all[i]; i++) {
        const ch_butcher *tab = ch_tableaux_all[i];
        assert_true(tab->stages >= 1 && tab->stages <= MAX_STAGES);
        assert_true(tab->order >= 1 && tab->order < MAX_ORDER);
        double err[MAX_ORDER + 1];
        order_defects(f, tab, tab->order + 1, err);
        for (int o = 1; o <= tab->order; o++) {
            print_message("%-10s order %d: max defect %.3e\n", tab->name, o, err[o]);
            CH_ASSERT_LE(err[o], ORDER_TOL);
        }
        print_message("%-10s order %d: max defect %.3e (must be violated)\n", tab->name,
                      tab->order + 1, err[tab->order + 1]);
        CH_ASSERT_LE(VIOLATION, err[tab->order + 1]);
    }
    free(f);
}

/* Row sums c_i = sum_j a_ij, weights summing to 1, and the explicit_ flag true to the table. */
static void test_consistency(void **state)
{
    (void)state;
    for (int i = 0; ch_tableaux_all[i]; i++) {
        const ch_butcher *tab = ch_tableaux_all[i];
        const int s = tab->stages;
        double bsum = 0.0, bsize = 1.0;
        int lower = 1;
        for (int r = 0; r < s; r++) {
            double row = 0.0, size = 1.0;
            for (int q = 0; q < s; q++) {
                row += tab->a[r * s + q];
                size += fabs(tab->a[r * s + q]);
                if (q >= r && tab->a[r * s + q] != 0.0)
                    lower = 0;
            }
            /* each entry is rounded once and the sum s times: a few ulps of sum |a_rq| (up to
             * 21 in Cooper-Verner's last row, whose entries of size 7 cancel to c = 1) */
            CH_ASSERT_NEAR(row, tab->c[r], 4.0 * DBL_EPSILON * size);
            bsum += tab->b[r];
            bsize += fabs(tab->b[r]);
        }
        /* as the rows: a few ulps of sum |b_r| (13.6 for DOP853, whose b reach 5.8) */
        CH_ASSERT_NEAR(bsum, 1.0, 4.0 * DBL_EPSILON * bsize);
        assert_int_equal(!!tab->explicit_, lower);
    }
}

/* Largest q <= s with C(q): sum_j a_ij c_j^(k-1) = c_i^k / k for k <= q, and likewise D(r):
 * sum_i b_i c_i^(k-1) a_ij = b_j (1 - c_j^k) / k; B(p): sum_i b_i c_i^(k-1) = 1/k. */
static int simplifying_B(const ch_butcher *t, int kmax)
{
    int p = 0;
    for (int k = 1; k <= kmax; k++) {
        double v = 0.0;
        for (int i = 0; i < t->stages; i++)
            v += t->b[i] * pow(t->c[i], k - 1);
        if (!(fabs(v - 1.0 / k) <= ORDER_TOL))
            break;
        p = k;
    }
    return p;
}

static int simplifying_C(const ch_butcher *t)
{
    const int s = t->stages;
    int q = 0;
    for (int k = 1; k <= s; k++) {
        for (int i = 0; i < s; i++) {
            double v = 0.0;
            for (int j = 0; j < s; j++)
                v += t->a[i * s + j] * pow(t->c[j], k - 1);
            if (!(fabs(v - pow(t->c[i], k) / k) <= ORDER_TOL))
                return q;
        }
        q = k;
    }
    return q;
}

static int simplifying_D(const ch_butcher *t)
{
    const int s = t->stages;
    int r = 0;
    for (int k = 1; k <= s; k++) {
        for (int j = 0; j < s; j++) {
            double v = 0.0;
            for (int i = 0; i < s; i++)
                v += t->b[i] * pow(t->c[i], k - 1) * t->a[i * s + j];
            if (!(fabs(v - t->b[j] * (1.0 - pow(t->c[j], k)) / k) <= ORDER_TOL))
                return r;
        }
        r = k;
    }
    return r;
}

/* Butcher's theorem: B(p), C(eta), D(zeta) with p <= eta + zeta + 1 and p <= 2 eta + 2 give
 * order p. Every implicit table must reach its stated order this way. */
static void test_implicit_simplifying(void **state)
{
    (void)state;
    int checked = 0;
    for (int i = 0; ch_tableaux_all[i]; i++) {
        const ch_butcher *tab = ch_tableaux_all[i];
        if (tab->explicit_)
            continue;
        int p = simplifying_B(tab, 2 * tab->stages);
        int eta = simplifying_C(tab), zeta = simplifying_D(tab);
        int implied = p;
        if (implied > eta + zeta + 1)
            implied = eta + zeta + 1;
        if (implied > 2 * eta + 2)
            implied = 2 * eta + 2;
        print_message("%-10s B(%d) C(%d) D(%d): order %d\n", tab->name, p, eta, zeta, implied);
        assert_true(implied >= tab->order);
        checked++;
    }
    assert_true(checked >= 3);
}

static const ch_butcher *const gauss_tables[] = {&ch_tableau_gauss2, &ch_tableau_gauss4,
                                                 &ch_tableau_gauss6};

/* Gauss: s stages, order 2s, B(2s) C(s) D(s), symmetric (c_i + c_{s+1-i} = 1, b symmetric,
 * a_ij + a_{s+1-i, s+1-j} = b_j) and Cooper's condition. */
static void test_gauss_properties(void **state)
{
    (void)state;
    for (int g = 0; g < 3; g++) {
        const ch_butcher *t = gauss_tables[g];
        const int s = t->stages;
        assert_int_equal(s, g + 1);
        assert_int_equal(t->order, 2 * s);
        assert_int_equal(simplifying_B(t, 2 * s), 2 * s);
        assert_int_equal(simplifying_C(t), s);
        assert_int_equal(simplifying_D(t), s);
        for (int i = 0; i < s; i++) {
            const int im = s - 1 - i;
            CH_ASSERT_NEAR(t->c[i] + t->c[im], 1.0, 4e-16); /* one rounding each */
            CH_ASSERT_NEAR(t->b[i], t->b[im], 0.0);         /* written as the same literal */
            for (int j = 0; j < s; j++) {
                const int jm = s - 1 - j;
                CH_ASSERT_NEAR(t->a[i * s + j] + t->a[im * s + jm], t->b[j], 4e-16);
                double m = t->b[i] * t->a[i * s + j] + t->b[j] * t->a[j * s + i] -
                           t->b[i] * t->b[j];
                CH_ASSERT_SMALL(m, 4e-16); /* three products of O(1) entries */
            }
        }
    }
}

/* The checker can fail: gauss4 with one entry moved by 1e-6 is only of order 1 by trees
 * (its row sum no longer matches c), and C(2) is lost. */
static void test_checker_detects_perturbation(void **state)
{
    (void)state;
    double a[4];
    memcpy(a, ch_tableau_gauss4.a, sizeof a);
    a[1] += 1e-6;
    ch_butcher bad = ch_tableau_gauss4;
    bad.a = a;
    forest *f = make_forest(6);
    assert_int_equal(tree_order(f, &ch_tableau_gauss4, 6), 4);
    assert_true(tree_order(f, &bad, 6) < 4);
    assert_true(simplifying_C(&bad) < 2);
    free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tree_counts),
        cmocka_unit_test(test_every_table_has_its_order),
        cmocka_unit_test(test_consistency),
        cmocka_unit_test(test_implicit_simplifying),
        cmocka_unit_test(test_gauss_properties),
        cmocka_unit_test(test_checker_detects_perturbation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
