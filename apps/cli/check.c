/* `chetayev check SCENE`: reads a scene of any model, builds it through the model descriptor,
 * runs ch_system_check on it, prints what the model says about itself (for the rigid body: its
 * effects, their terms of H*, its capabilities) and which invariants it keeps and why. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chetayev/chetayev.h"
#include "cli.h"
#include "scene_path.h"

/* The verdict is the library's (ch_system_check: CH_ECHECK above CH_CHECK_TOLERANCE x the
 * size of the compared quantities); this prints its figures. */
static int report_line(double t, const ch_check_report *r, int ok)
{
    printf("  t = %-8.4g commutators %.2e  eta %.2e  X_s H* %.2e  exp_action %.2e  "
           "operator_action %.2e  (tolerance %.2g)  %s\n",
           t, r->commutator, r->eta, r->XH, r->exp_action, r->operator_action, r->tolerance,
           ok ? "ok" : "MISMATCH");
    if (r->commutator_0 >= 0.0)
        printf("  %-10s [X_0, X_s] against c_0s^m %.2e\n", "", r->commutator_0);
    /* declared first integrals (ch_system.first_integrals): their rate along the flow */
    if (r->first_integrals >= 0.0)
        printf("  %-10s declared first integrals: rate along the flow %.2e\n", "",
               r->first_integrals);
    /* a non-holonomic system's own checks (docs/hamel.md); -1: not checked */
    if (r->constrained_momenta >= 0.0 || r->chetayev >= 0.0 || r->quasi_inverse >= 0.0) {
        const double tol = r->tolerance;
        const int nh_ok = r->free_operators <= tol && r->constrained_momenta <= tol &&
                          r->chetayev <= tol && r->quasi_inverse <= tol;
        printf("  %-10s momenta dL*/deta %.2e  Chetayev (3.21) %.2e  quasi-velocities (3.3) "
               "%.2e  free operators %.2e  %s\n",
               "", r->constrained_momenta, r->chetayev, r->quasi_inverse, r->free_operators,
               nh_ok ? "ok" : "MISMATCH");
        ok = ok && nh_ok;
    }
    return ok;
}

static void print_line(void *ctx, const char *line)
{
    (void)ctx;
    printf("%s\n", line);
}

/* A stepper is created for each method: beyond the declared capabilities, a method may find
 * at creation that the system lacks something it needs (and says what). */
static void print_methods(const ch_system *sys)
{
    printf("methods:\n");
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        ch_error e = {0, ""};
        ch_stepper *s = NULL;
        ch_status st = ch_stepper_create(m, sys, &s, &e);
        if (st == CH_OK)
            printf("  %-28s supported\n", m->name);
        else
            printf("  %-28s not supported: %s\n", m->name, e.message);
        ch_stepper_destroy(s);
    }
}

int ch_cli_check(int argc, char **argv)
{
    if (argc != 1 || argv[0][0] == '-') {
        fprintf(stderr, "usage: chetayev check SCENE\n");
        return 2;
    }
    const char *path = argv[0];
    ch_error err = {0, "", ""};
    ch_model_instance inst;
    if (ch_model_load(path = ch_cli_scene_path(path), NULL, 0, &inst, &err)) {
        fprintf(stderr, "chetayev: %s\n", err.message);
        return 1;
    }
    const ch_system *sys = inst.system;
    const double *x = inst.x0, *y = inst.y0;
    printf("scene: %s%s\n", path, inst.notice[0] ? " (see the note on stderr)" : "");
    if (inst.notice[0])
        fprintf(stderr, "chetayev: %s\n", inst.notice);
    printf("model: %s: %s (n = %d, k = %d)\n", inst.model->name, sys->name, sys->n, sys->k);
    ch_model_describe(&inst, print_line, NULL);

    /* The start, an arbitrary interior time and the end: terms may depend on t. */
    const double T = inst.run.duration, t0 = inst.t0;
    const double times[3] = {t0, t0 + 0.37 * T, t0 + T};
    int ok = 1;
    printf("self-check (ch_system_check at the initial state; tolerance %.0e x the size of the "
           "compared quantities):\n",
           CH_CHECK_TOLERANCE);
    for (int i = 0; i < 3; i++) {
        if (i > 0 && times[i] == times[i - 1])
            continue;
        ch_check_report r;
        /* CH_ECHECK is the library's verdict (the report is filled); anything else: no check */
        ch_status cs = ch_system_check(sys, times[i], x, y, &r, &err);
        if (cs && cs != CH_ECHECK) {
            fprintf(stderr, "chetayev: %s: self-check failed: %s\n", path, err.message);
            ch_model_instance_free(&inst);
            return 1;
        }
        ok &= report_line(times[i], &r, cs == CH_OK);
        if (cs)
            printf("  %s\n", err.message);
    }

    double inv[CH_MAX_N];
    if (sys->n_invariants > CH_MAX_N || ch_system_invariants(sys, t0, x, y, inv)) {
        fprintf(stderr, "chetayev: %s: the invariants could not be evaluated\n", path);
        ch_model_instance_free(&inst);
        return 1;
    }
    printf("invariants (value at t = %g; kept = conserved by the exact motion):\n", t0);
    for (int i = 0; i < sys->n_invariants; i++) {
        char why[512];
        ch_model_keeping k = ch_model_invariant_kept(&inst, i, why, sizeof why);
        printf("  %-17s %-+12.6g %-9s %s\n", sys->invariant_names[i], inv[i],
               k == CH_MODEL_KEPT ? "kept" : "NOT KEPT", why);
    }
    print_methods(sys);
    printf("result: %s\n", ok ? "the model's derivatives and operators are consistent"
                              : "MISMATCH in the self-check (see above)");
    ch_model_instance_free(&inst);
    return ok ? 0 : 1;
}
