/* Ensembles: many independent integrations (members) of one method with one step: different
 * initial states and/or model parameters, each member with its own system, stepper and
 * workspace, an optional per-member observer, event (Poincare section) and chaos indicator.
 *
 * Members share no mutable state: ch_ensemble_run_member may be called for different members
 * from different threads or processes at once, and a member's result depends only on its index
 * (never on which thread ran it or in which order), so an ensemble is bit-identical for any
 * number of threads and ranks. The library has no reduction across members: a caller that
 * wants one does it over the per-member results, in member order.
 *
 * The chaos indicator is MEGNO (Cincotta & Simo 2000, Astron. Astrophys. Suppl. 147, 205):
 *     Y(t) = (2 / t) int_0^t s (d/ds ln |delta(s)|) ds,   <Y>(t) = (1 / t) int_0^t Y(s) ds,
 * delta the tangent vector. <Y> -> 2 for quasi-periodic motion, Y ~ lambda t for chaotic motion
 * with largest Lyapunov exponent lambda (and <Y> ~ lambda t / 2). The tangent vector is a
 * shadow trajectory at distance d0, renormalised back to d0 after every step (Benettin et al.
 * 1980), integrated by the same method: generic for any system and method. Its error against
 * the variational equations is O(d0) relative (the neglected second-order terms) plus
 * O(eps / d0) per step (rounding of the difference). The rounding part accumulates over a long
 * regular orbit, whose tangent vector grows only linearly: the default d0 = 1e-7 keeps both
 * small (MEGNO changes by less than 2e-4 relative from d0 = 1e-6 to 1e-7 on the Lagrange and the
 * chaotic top, tests/test_megno.c, while d0 = 1e-9 moves the Lagrange top's <Y> by 3%). */
#ifndef CHETAYEV_ENSEMBLE_H
#define CHETAYEV_ENSEMBLE_H

#include "chetayev/events.h"
#include "chetayev/method.h"

#ifdef __cplusplus
extern "C" {
#endif

#include "chetayev/api_begin.h"

/* One member as its builder made it: the system (owned by the builder, through model), the
 * start time and state. */
typedef struct ch_member {
    const ch_system *sys;
    double t0;
    double x[CH_MAX_N];
    double y[CH_MAX_K];
    void *model; /* the builder's storage for this member, handed back to release */
    /* When set, the ensemble's event function is called with this ctx for this member (an
     * event that reads the member's own model); NULL: the event's own ctx. */
    void *event_ctx;
} ch_member;

/* MEGNO along one member. */
typedef struct ch_megno {
    double Y;         /* Y(t) at the end */
    double mean_Y;    /* <Y>(t) at the end */
    double log_growth; /* ln of the tangent vector's total growth, sum of the per-step logs */
    double lyapunov;  /* log_growth / (t - t0): the finite-time largest Lyapunov exponent */
} ch_megno;

/* The result of one member. */
typedef struct ch_member_result {
    int status;           /* ch_status of the member (CH_OK or the failure) */
    char message[256];    /* what failed ("" on success) */
    unsigned long steps;  /* accepted steps */
    double t;             /* time reached (the end, or the last good state's on failure) */
    int n, k;             /* dimensions of x and y */
    double x[CH_MAX_N];   /* state at t */
    double y[CH_MAX_K];
    long crossings;       /* event crossings located */
    int has_megno;
    ch_megno megno;
} ch_member_result;

/* The ensemble. `acc` below is the caller's per-member storage (a pointer the caller passes to
 * ch_ensemble_run_member): observers reduce into it, so reductions are per member. */
typedef struct ch_ensemble {
    long count;              /* members 0 .. count - 1 */
    const ch_method *method; /* one method for all */
    double step;             /* h > 0 */
    double duration;         /* each member runs from its t0 to t0 + duration */
    /* Builds member i into m (system, t0, state); required. */
    ch_status (*build)(void *ctx, long member, ch_member *m, ch_error *err);
    /* Frees what build made (may be NULL); called after every successful build. */
    void (*release)(void *ctx, long member, ch_member *m);
    /* Optional: called at t0 and after every step; non-zero stops the member (CH_ECALLBACK). */
    int (*observe)(void *ctx, long member, const ch_member *m, void *acc, double t,
                   const double *x, const double *y);
    /* Optional section: every crossing is located and handed to on_crossing (non-zero
     * stops the member with CH_ECALLBACK). */
    const ch_event *event;
    int (*on_crossing)(void *ctx, long member, const ch_member *m, void *acc,
                       const ch_crossing *c);
    /* Non-zero: compute MEGNO with a shadow trajectory at distance megno_d0 (0: 1e-7). */
    int megno;
    double megno_d0;
    void *ctx;
} ch_ensemble;

/* Checks an ensemble description (count >= 0, method, build, finite step > 0 and duration
 * >= 0, d0 in (0, 1e-2]); CH_ENULL / CH_EINVAL / CH_ESTEP naming the field. */
ch_status ch_ensemble_validate(const ch_ensemble *e, ch_error *err);

/* Runs member i (0 <= i < count) into r: build, stepper, integration with observer, event and
 * MEGNO, release. Thread-safe for different members (and for the same member into different
 * results). Returns r->status; a failed member is a result (status, message), not a crash. */
ch_status ch_ensemble_run_member(const ch_ensemble *e, long member, void *acc,
                                 ch_member_result *r);

/* Runs members first .. first + count - 1 one after the other into results[0 .. count - 1],
 * with accs[j] (may be NULL) as member first + j's storage. Returns CH_OK when the ensemble is
 * valid (members' failures are in their results). */
ch_status ch_ensemble_run(const ch_ensemble *e, long first, long count,
                          ch_member_result *results, void *const *accs, ch_error *err);

#include "chetayev/api_end.h"

#ifdef __cplusplus
}
#endif
#endif
