/* The registered methods' classes, pinned (issue 15): each method's order, stages, flags and
 * needs as a table. Which assertions a method gets elsewhere depends on its flags (hard.h and
 * the loops over the registry), so a dropped flag would silently drop that method's invariant
 * checks; here it fails by name. A method registered without a row here fails too, naming it:
 * whoever adds a method adds its row, stating what it promises. */
#include <stdio.h>
#include <string.h>

#include "testutil.h"

enum {
    F_EXPLICIT = CH_METHOD_EXPLICIT,
    F_SYMMETRIC = CH_METHOD_SYMMETRIC,
    F_SYMPLECTIC = CH_METHOD_SYMPLECTIC,
    F_GROUP = CH_METHOD_GROUP,
    F_QUADRATIC = CH_METHOD_QUADRATIC,
    F_PROJECTION = CH_METHOD_PROJECTION,
    F_MOMENTUM = CH_METHOD_MOMENTUM,
    F_COMPOSITION = CH_METHOD_COMPOSITION,
    F_ENERGY = CH_METHOD_ENERGY,
    N_EXP_ACTION = CH_NEED_EXP_ACTION,
    N_CONSTANT_STRUCTURE = CH_NEED_CONSTANT_STRUCTURE,
    N_MECHANICAL = CH_NEED_MECHANICAL,
    N_PIECES = CH_NEED_PIECES,
    N_CONSTRAINTS = CH_NEED_CONSTRAINTS,
    N_PROJECTION = CH_NEED_PROJECTION,
    N_LIE_ALGEBRA = CH_NEED_LIE_ALGEBRA,
    N_EXP_FLOW = CH_NEED_EXP_FLOW,
    N_HAMEL_LAGRANGIAN = CH_NEED_HAMEL_LAGRANGIAN,
    N_FIRST_INTEGRALS = CH_NEED_FIRST_INTEGRALS
};

/* Shorthands for the classes that repeat. */
#define SPLIT (F_EXPLICIT | F_SYMMETRIC | F_SYMPLECTIC | F_GROUP | F_MOMENTUM)
#define LGVI (F_SYMMETRIC | F_SYMPLECTIC | F_GROUP | F_MOMENTUM)
#define LGVI_NEEDS (N_EXP_ACTION | N_CONSTANT_STRUCTURE | N_MECHANICAL | N_LIE_ALGEBRA | N_EXP_FLOW)
#define GAUSS (F_SYMMETRIC | F_QUADRATIC)
#define RKMK (F_EXPLICIT | F_GROUP)
#define RKMK_NEEDS (N_EXP_ACTION | N_CONSTANT_STRUCTURE | N_LIE_ALGEBRA | N_EXP_FLOW)
/* the splittings rely on exact piece flows only, not on a commutator identity */
#define SPLIT_NEEDS (N_PIECES | N_EXP_FLOW)

typedef struct row {
    const char *name;
    int order, stages;
    unsigned flags, needs;
} row;

static const row table[] = {
    {"euler", 1, 1, F_EXPLICIT, 0},
    {"rk4", 4, 4, F_EXPLICIT, 0},
    {"rk4-normalize", 4, 4, F_EXPLICIT | F_PROJECTION, N_PROJECTION},
    {"rk8", 8, 11, F_EXPLICIT, 0},
    {"dop853", 8, 12, F_EXPLICIT, 0},
    {"rkmk1", 1, 1, RKMK, RKMK_NEEDS},
    {"rkmk2", 2, 2, RKMK, RKMK_NEEDS},
    {"rkmk3", 3, 3, RKMK, RKMK_NEEDS},
    {"rkmk4", 4, 4, RKMK, RKMK_NEEDS},
    {"cf3", 3, 3, RKMK, RKMK_NEEDS},
    {"cf4", 4, 4, RKMK, RKMK_NEEDS},
    {"lgvi", 2, 1, LGVI, LGVI_NEEDS},
    {"lgvi-generic", 2, 1, LGVI, LGVI_NEEDS},
    {"gauss2", 2, 1, GAUSS, 0},
    {"gauss4", 4, 2, GAUSS, 0},
    {"gauss6", 6, 3, GAUSS, 0},
    {"gauss8", 8, 4, GAUSS, 0},
    {"gauss10", 10, 5, GAUSS, 0},
    {"gauss12", 12, 6, GAUSS, 0},
    {"gauss14", 14, 7, GAUSS, 0},
    {"gauss16", 16, 8, GAUSS, 0},
    {"gauss2-newton", 2, 1, GAUSS, 0},
    {"gauss4-newton", 4, 2, GAUSS, 0},
    {"gauss6-newton", 6, 3, GAUSS, 0},
    {"split-lie", 1, 4, F_EXPLICIT | F_SYMPLECTIC | F_GROUP | F_MOMENTUM, SPLIT_NEEDS},
    {"split-axes", 2, 7, SPLIT, SPLIT_NEEDS},
    {"split-exact", 2, 3, SPLIT, SPLIT_NEEDS},
    {"split-sym", 2, 5, SPLIT, SPLIT_NEEDS},
    {"split-axes-plain", 2, 7, SPLIT, SPLIT_NEEDS},
    {"split-axes-yoshida4", 4, 3, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-axes-suzuki4", 4, 5, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-axes-mclachlan4", 4, 5, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-axes-yoshida6", 6, 7, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-axes-kahanli6", 6, 9, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-axes-kahanli8", 8, 17, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-yoshida4", 4, 3, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-suzuki4", 4, 5, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-mclachlan4", 4, 5, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-yoshida6", 6, 7, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-kahanli6", 6, 9, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-kahanli8", 8, 17, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-bm6", 4, 6, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-bm10", 6, 10, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-srkn6b", 4, 6, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-srkn11b", 6, 11, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-aba864", 4, 8, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-aba1064", 4, 9, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-exact-bce17", 8, 17, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-sym-yoshida4", 4, 3, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-sym-kahanli6", 6, 9, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"split-sym-kahanli8", 8, 17, SPLIT | F_COMPOSITION, SPLIT_NEEDS},
    {"lgvi-yoshida4", 4, 3, LGVI | F_COMPOSITION, LGVI_NEEDS},
    {"lgvi-suzuki4", 4, 5, LGVI | F_COMPOSITION, LGVI_NEEDS},
    {"lgvi-yoshida6", 6, 7, LGVI | F_COMPOSITION, LGVI_NEEDS},
    {"lgvi-kahanli8", 8, 17, LGVI | F_COMPOSITION, LGVI_NEEDS},
    {"gauss2-yoshida4", 4, 3, GAUSS | F_COMPOSITION, 0},
    {"gauss2-kahanli6", 6, 9, GAUSS | F_COMPOSITION, 0},
    {"rdla", 2, 1, F_SYMMETRIC, N_HAMEL_LAGRANGIAN},
    {"rdla-yoshida4", 4, 3, F_SYMMETRIC | F_COMPOSITION, N_HAMEL_LAGRANGIAN},
    {"rdla-yoshida6", 6, 7, F_SYMMETRIC | F_COMPOSITION, N_HAMEL_LAGRANGIAN},
    {"dg-gonzalez", 2, 1, F_SYMMETRIC, 0},
    {"dg-gonzalez-yoshida4", 4, 3, F_SYMMETRIC | F_COMPOSITION, 0},
    {"dg-gonzalez-kahanli6", 6, 9, F_SYMMETRIC | F_COMPOSITION, 0},
    /* the projections keep the base's group action and momenta, and H*; the standard one
     * loses the base's symmetry (and, with it, symplecticity either way) */
    {"split-axes-project", 2, 1, F_GROUP | F_MOMENTUM | F_ENERGY, SPLIT_NEEDS | N_FIRST_INTEGRALS},
    {"split-axes-sproject", 2, 1, F_SYMMETRIC | F_GROUP | F_MOMENTUM | F_ENERGY,
     SPLIT_NEEDS | N_FIRST_INTEGRALS},
    {"split-sym-yoshida4-project", 4, 1, F_GROUP | F_MOMENTUM | F_ENERGY,
     SPLIT_NEEDS | N_FIRST_INTEGRALS},
    {"split-sym-yoshida4-sproject", 4, 1, F_SYMMETRIC | F_GROUP | F_MOMENTUM | F_ENERGY,
     SPLIT_NEEDS | N_FIRST_INTEGRALS},
};
enum { TABLE_ROWS = sizeof table / sizeof table[0] };

static const row *row_of(const char *name)
{
    for (int i = 0; i < TABLE_ROWS; i++)
        if (strcmp(table[i].name, name) == 0)
            return &table[i];
    return NULL;
}

/* Every registered method has a row, and agrees with it field by field. */
static void registered_methods_match_the_table(void **state)
{
    (void)state;
    int failures = 0;
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        const row *r = row_of(m->name);
        char want[200], got[200];
        if (!r) {
            printf("method '%s' is registered but has no row in tests/test_method_table.c: add "
                   "its order, stages, flags and needs there\n", m->name);
            failures++;
            continue;
        }
        if (m->order != r->order || m->stages != r->stages || m->flags != r->flags ||
            m->needs != r->needs) {
            printf("method '%s': registered order %d stages %d flags {%s} needs 0x%x; the "
                   "table says order %d stages %d flags {%s} needs 0x%x\n",
                   m->name, m->order, m->stages, ch_method_flags_string(m->flags, got, sizeof got),
                   m->needs, r->order, r->stages,
                   ch_method_flags_string(r->flags, want, sizeof want), r->needs);
            failures++;
        }
    }
    assert_int_equal(failures, 0);
}

/* Every row names a registered method: a method dropped from the registry fails by name. */
static void every_row_is_registered(void **state)
{
    (void)state;
    int failures = 0;
    for (int i = 0; i < TABLE_ROWS; i++)
        if (!ch_method_find(table[i].name)) {
            printf("'%s' is in tests/test_method_table.c but not registered\n", table[i].name);
            failures++;
        }
    assert_int_equal(failures, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(registered_methods_match_the_table),
                                       cmocka_unit_test(every_row_is_registered)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
