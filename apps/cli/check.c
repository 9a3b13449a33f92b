/* `chetayev check SCENE`: reads a scene, builds its model, runs ch_system_check on it and says
 * which effects act, what term each adds to H*, and which invariants the scene keeps and why. */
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
    return ok;
}

static void print_capabilities(const ch_rigid_body *rb)
{
    const ch_system *s = &rb->system;
    printf("capabilities:\n");
    printf("  exp_action       %s\n", s->exp_action ? "yes (closed form, lambda (x) exp(xi))"
                                                     : "no");
    printf("  operator_action  %s\n",
           s->operator_action ? "yes (1/2 lambda (x) (0, eta), in place of F eta)" : "no");
    if (s->mechanical) {
        printf("  mechanical split yes: H* = 1/2 y . Iinv y + V(t, x)\n");
    } else {
        const char *why = "";
        for (int i = 0; ch_rigid_body_effect_name(rb, i); i++) {
            const char *n = ch_rigid_body_effect_name(rb, i);
            if (!strcmp(n, "rotating_frame"))
                why = "the rotating frame's term -y . omega_b depends on y";
            else if (!strcmp(n, "gauge") && !why[0])
                why = "the gauge shifts y by X f inside the kinetic energy";
        }
        printf("  mechanical split no: %s\n", why);
    }
    printf("  pieces           %d with exact flows\n", s->n_pieces);
    for (int p = 0; p < s->n_pieces; p++)
        printf("    %s\n", s->pieces[p].name ? s->pieces[p].name : "(unnamed)");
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
            printf("  %-26s supported\n", m->name);
        else
            printf("  %-26s not supported: %s\n", m->name, e.message);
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
    ch_scene sc;
    ch_error err = {0, ""};
    if (ch_scene_load(path = ch_cli_scene_path(path), &sc, &err)) {
        fprintf(stderr, "chetayev: %s\n", err.message);
        return 1;
    }
    ch_rigid_body *rb = malloc(sizeof *rb);
    if (!rb) {
        fprintf(stderr, "chetayev: out of memory\n");
        return 1;
    }
    double x[4], y[3];
    if (ch_scene_model(&sc, rb, x, y, &err)) {
        fprintf(stderr, "chetayev: %s: %s\n", path, err.message);
        free(rb);
        return 1;
    }
    const ch_system *sys = &rb->system;
    printf("scene: %s%s\n", path, sc.normalised ? " (quaternion normalised on load)" : "");
    printf("model: %s (n = %d, k = %d)\n", sys->name, sys->n, sys->k);
    printf("effects: H* = 1/2 y . Iinv y, then each active effect adds its term\n");
    if (!ch_rigid_body_effect_name(rb, 0))
        printf("  (none: a free body)\n");
    for (int i = 0; ch_rigid_body_effect_name(rb, i); i++)
        printf("  %-19s %s\n", ch_rigid_body_effect_name(rb, i), ch_rigid_body_effect_term(rb, i));
    print_capabilities(rb);

    /* Times 0, an arbitrary interior time and the end: the frames' terms depend on t. */
    const double times[3] = {0.0, 0.37 * sc.duration, sc.duration};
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
            free(rb);
            return 1;
        }
        ok &= report_line(times[i], &r, cs == CH_OK);
        if (cs)
            printf("  %s\n", err.message);
    }

    double inv[CH_RB_MAX_INVARIANTS];
    ch_system_invariants(sys, 0.0, x, y, inv);
    printf("invariants (value at t = 0; kept = conserved by the exact motion):\n");
    for (int i = 0; i < sys->n_invariants; i++) {
        char why[512];
        ch_rb_keeping k = ch_rigid_body_invariant_kept(rb, i, why, sizeof why);
        printf("  %-17s %-+12.6g %-9s %s\n", sys->invariant_names[i], inv[i],
               k == CH_RB_KEPT ? "kept" : "NOT KEPT", why);
    }
    print_methods(sys);
    printf("result: %s\n", ok ? "the model's derivatives and operators are consistent"
                              : "MISMATCH in the self-check (see above)");
    free(rb);
    return ok ? 0 : 1;
}
