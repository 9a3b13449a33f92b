/* Private: piece sequences shared by the splitting methods (splitting.c) and the composition
 * meta-method (composition.c), which flattens a composition of splittings into one sequence
 * and fuses adjacent flows of the same piece. */
#ifndef CH_SPLITTING_H
#define CH_SPLITTING_H

#include "chetayev/pieces.h"
#include "internal.h"

/* Properties of a symmetric splitting base, for composition lines in registry.h. */
#define CH_SPLIT_STRANG_FLAGS                                                                  \
    (CH_METHOD_EXPLICIT | CH_METHOD_SYMMETRIC | CH_METHOD_SYMPLECTIC | CH_METHOD_GROUP |       \
     CH_METHOD_MOMENTUM)
/* A splitting's order rests only on each piece's flow being exact; the generic axis pieces
 * (ch_piece_set_attach) move x by the exp action, so where the system has one it is checked to
 * be the operators' flow. The commutators are not used: no CH_NEED_LIE_ALGEBRA. */
#define CH_SPLIT_NEEDS (CH_NEED_PIECES | CH_NEED_EXP_FLOW)

/* Most pieces of a system a splitting uses in its outer group. */
#define CH_SPLIT_MAX_OUTER 8

/* One exact flow: piece `piece` of sys->pieces for time a h, started at the clock
 * t + time h; the flow advances the clock by clock h (only the kinetic part carries it). */
typedef struct ch_split_stage {
    int piece;
    double a;
    double clock;
    double time;
} ch_split_stage;

/* One flow of a sequence resolved against the system it runs on (once, at its first run):
 * the piece, which of its functions runs it, and the stage's coefficients, so that a flow in
 * the step costs one indirect call and no look-up. */
typedef struct ch_split_flow {
    const ch_piece *piece;
    /* the increment form when the runner sums increments and the piece has one in use
     * (increment_flow while flow is increment_of), else NULL */
    int (*increment)(const ch_system *sys, const ch_piece *piece, double t, double h, double *x,
                     double *y, double *dx, double *dy);
    /* else the in-place flow: system_flow when the piece has one, else flow with the ctx */
    int (*system_flow)(const ch_system *sys, const ch_piece *piece, double t, double h,
                       double *x, double *y);
    int (*flow)(void *ctx, const ch_piece *piece, double t, double h, double *x, double *y);
    double a, time;
} ch_split_flow;

/* The runner's compensated sum (Kahan, incremental form: Sofroniou & Spaletta, Optim.
 * Methods Softw. 20 (2005) 597; Hairer, Lubich & Wanner GNI sec. VIII.5): the flows advance
 * the running state in place (what the next flow sees) and sum their increments into d
 * (n + k); the step's result is start + (d + comp), one rounding of the state per step instead
 * of one per flow, with the rounding error of that addition kept in comp and carried to the
 * next step when it starts from this step's result (last). Two of comp and last: the carried
 * ones at index cur, the step's own at 1 - cur until the step is kept (cur flips). */
typedef struct ch_split_work {
    int owned; /* last[cur] and comp[cur] belong to the state this sequence returned last */
    int cur;
    double d[CH_MAX_N + CH_MAX_K], comp[2][CH_MAX_N + CH_MAX_K];
    double last[2][CH_MAX_N + CH_MAX_K];
    /* the flows resolved for system `bound` (cap of them), and how many are kicks */
    const ch_system *bound;
    ch_split_flow *flow;
    int kicks;
} ch_split_work;

/* A sequence of flows with room for cap of them. */
typedef struct ch_split_seq {
    int n, cap;
    ch_split_stage *stage;
    ch_split_work *work; /* mutable across runs of a const sequence */
    int plain;           /* the flows in place, no compensated sum (ch_splitting_spec.plain) */
} ch_split_seq;

/* The partition a spec selects from a system's pieces: the outer group (potential and other
 * pieces, in catalogue order) and the kinetic group (axis pieces in the spec's order, or the
 * one exact kinetic piece). */
typedef struct ch_split_plan {
    ch_split_scheme scheme;
    int n_outer;
    int outer[CH_SPLIT_MAX_OUTER];
    int n_kinetic;
    int kinetic[CH_MAX_K];
} ch_split_plan;

/* Resolves spec against sys; on failure writes the reason to msg and returns CH_EUNSUPPORTED
 * (missing pieces) or CH_EINVAL (a bad axis order). */
ch_status ch_split_plan_build(const ch_splitting_spec *spec, const ch_system *sys,
                              ch_split_plan *plan, char *msg, size_t len);

/* Flows one step of the plan adds to a sequence (before fusion). */
int ch_split_plan_length(const ch_split_plan *plan);

/* Allocates room for cap flows. */
ch_status ch_split_seq_alloc(ch_split_seq *seq, int cap);
void ch_split_seq_free(ch_split_seq *seq);

/* Appends a flow (a == 0 is skipped). CH_EDIM when the sequence is full. */
ch_status ch_split_seq_push(ch_split_seq *seq, int piece, double a, double clock);

/* Appends one step of the plan's splitting scaled by w (a base step of size w h). */
ch_status ch_split_seq_append_step(ch_split_seq *seq, const ch_split_plan *plan, double w);

/* Fuses adjacent flows of the same piece (first-same-as-last), drops zero flows and sets each
 * flow's start time from the clocks before it. */
void ch_split_seq_finish(ch_split_seq *seq);

/* Runs the sequence for a step h from (t, x, y) into (xn, yn), counting each flow (kicks as
 * Hamiltonian evaluations, the others as exp evaluations). Pieces with an increment form are
 * summed compensated (ch_split_work); the others run in place on the running state. A failed
 * or non-finite step keeps the carried compensation as it was. */
ch_status ch_split_seq_run(ch_stepper *st, const ch_split_seq *seq, double t, double h,
                           const double *x, const double *y, double *xn, double *yn);

/* Forgets the carried compensation term (a stepper's reset). */
void ch_split_seq_reset(const ch_split_seq *seq);

/* The spec of a splitting method, or NULL when m is not one. */
const ch_splitting_spec *ch_splitting_spec_of(const ch_method *m);

#endif
