/* The one list of registered methods. X(descriptor) for each, in the order `chetayev methods`
 * shows them; the lookup by name, the program's listing and the test loops come from here. */
#ifndef CH_REGISTRY_H
#define CH_REGISTRY_H

#include "chetayev/method.h"

#define CH_METHOD_LIST(X)                                                                      \
    X(ch_method_euler)                                                                         \
    X(ch_method_rk4)                                                                           \
    X(ch_method_rk4_normalize)                                                                 \
    X(ch_method_rk8)                                                                           \
    X(ch_method_dop853)                                                                        \
    X(ch_method_rkmk1)                                                                         \
    X(ch_method_rkmk2)                                                                         \
    X(ch_method_rkmk3)                                                                         \
    X(ch_method_rkmk4)                                                                         \
    X(ch_method_cf3)                                                                           \
    X(ch_method_cf4)                                                                           \
    X(ch_method_lgvi)                                                                          \
    X(ch_method_lgvi_generic)                                                                  \
    X(ch_method_gauss2)                                                                        \
    X(ch_method_gauss4)                                                                        \
    X(ch_method_gauss6)                                                                        \
    X(ch_method_gauss8)                                                                        \
    X(ch_method_gauss10)                                                                       \
    X(ch_method_gauss12)                                                                       \
    X(ch_method_gauss14)                                                                       \
    X(ch_method_gauss16)                                                                       \
    X(ch_method_gauss2_newton)                                                                 \
    X(ch_method_gauss4_newton)                                                                 \
    X(ch_method_gauss6_newton)                                                                 \
    X(ch_method_split_lie)                                                                     \
    X(ch_method_split_axes)                                                                    \
    X(ch_method_split_exact)                                                                   \
    X(ch_method_rdla)                                                                          \
    X(ch_method_split_sym)                                                                     \
    X(ch_method_dg_gonzalez)                                                                   \
    X(ch_method_split_axes_plain)                                                              \
    CH_COMPOSITION_LIST(X, CH_COMPOSITION_ENTRY)                                               \
    X(ch_method_split_axes_project)                                                            \
    X(ch_method_split_axes_sproject)                                                           \
    X(ch_method_split_sym_yoshida4_project)                                                    \
    X(ch_method_split_sym_yoshida4_sproject)

/* Compositions of a symmetric second-order base with a table (src/methods/composition.h), one
 * line each: C(X, base descriptor, "base name", table, base flags, base needs) defines the
 * descriptor <base>_<table> named "<base name>-<table>" (docs/methods-splitting.md). The flags
 * and needs must be the base's (tests/test_splitting.c checks). E.g. for lgvi:
 *     C(X, ch_method_lgvi, "lgvi", yoshida4, <lgvi's flags>, <lgvi's needs>) */
#define CH_COMPOSITION_LIST(X, C)                                                              \
    C(X, ch_method_split_axes, "split-axes", yoshida4, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)  \
    C(X, ch_method_split_axes, "split-axes", suzuki4, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)   \
    C(X, ch_method_split_axes, "split-axes", mclachlan4, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)\
    C(X, ch_method_split_axes, "split-axes", yoshida6, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)  \
    C(X, ch_method_split_axes, "split-axes", kahanli6, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)  \
    C(X, ch_method_split_axes, "split-axes", kahanli8, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)  \
    C(X, ch_method_split_exact, "split-exact", yoshida4, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)\
    C(X, ch_method_split_exact, "split-exact", suzuki4, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS) \
    C(X, ch_method_split_exact, "split-exact", mclachlan4, CH_SPLIT_STRANG_FLAGS,              \
      CH_SPLIT_NEEDS)                                                                          \
    C(X, ch_method_split_exact, "split-exact", yoshida6, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)\
    C(X, ch_method_split_exact, "split-exact", kahanli6, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)\
    C(X, ch_method_split_exact, "split-exact", kahanli8, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)\
    C(X, ch_method_split_exact, "split-exact", bm6, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)     \
    C(X, ch_method_split_exact, "split-exact", bm10, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)    \
    C(X, ch_method_split_exact, "split-exact", srkn6b, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)  \
    C(X, ch_method_split_exact, "split-exact", srkn11b, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS) \
    C(X, ch_method_split_exact, "split-exact", aba864, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)  \
    C(X, ch_method_split_exact, "split-exact", aba1064, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS) \
    C(X, ch_method_split_exact, "split-exact", bce17, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)   \
    C(X, ch_method_split_sym, "split-sym", yoshida4, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)    \
    C(X, ch_method_split_sym, "split-sym", kahanli6, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)    \
    C(X, ch_method_split_sym, "split-sym", kahanli8, CH_SPLIT_STRANG_FLAGS, CH_SPLIT_NEEDS)    \
    C(X, ch_method_lgvi, "lgvi", yoshida4, CH_LGVI_FLAGS, CH_LGVI_NEEDS)                      \
    C(X, ch_method_lgvi, "lgvi", suzuki4, CH_LGVI_FLAGS, CH_LGVI_NEEDS)                       \
    C(X, ch_method_lgvi, "lgvi", yoshida6, CH_LGVI_FLAGS, CH_LGVI_NEEDS)                      \
    C(X, ch_method_lgvi, "lgvi", kahanli8, CH_LGVI_FLAGS, CH_LGVI_NEEDS)                      \
    C(X, ch_method_gauss2, "gauss2", yoshida4, CH_GAUSS_FLAGS, CH_GAUSS_NEEDS)                \
    C(X, ch_method_gauss2, "gauss2", kahanli6, CH_GAUSS_FLAGS, CH_GAUSS_NEEDS)                \
    C(X, ch_method_rdla, "rdla", yoshida4, CH_METHOD_SYMMETRIC, CH_NEED_HAMEL_LAGRANGIAN)     \
    C(X, ch_method_rdla, "rdla", yoshida6, CH_METHOD_SYMMETRIC, CH_NEED_HAMEL_LAGRANGIAN)     \
    C(X, ch_method_dg_gonzalez, "dg-gonzalez", yoshida4, CH_METHOD_SYMMETRIC, 0u)             \
    C(X, ch_method_dg_gonzalez, "dg-gonzalez", kahanli6, CH_METHOD_SYMMETRIC, 0u)

/* A composition line as an entry of CH_METHOD_LIST. */
#define CH_COMPOSITION_ENTRY(X, base, base_name, tab, base_flags, base_needs) X(base##_##tab)

#define CH_DECLARE_METHOD(m) extern const ch_method m;
CH_METHOD_LIST(CH_DECLARE_METHOD)
#undef CH_DECLARE_METHOD

#endif
