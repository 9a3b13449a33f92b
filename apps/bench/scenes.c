/* The scenes the bench runs (see scenes.h): the model, its start, the invariants the monitor
 * reads, and what the hand-written formula and the exact solution can do for it. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenes.h"

static int invariant_index(const ch_system *sys, const char *name)
{
    for (int i = 0; i < sys->n_invariants; i++)
        if (sys->invariant_names && sys->invariant_names[i] &&
            !strcmp(sys->invariant_names[i], name))
            return i;
    return -1;
}

#define MAX_INVARIANTS 32

/* Finishes a scene whose rb, x0 and y0 are set: what the hand formula covers, invariants. */
static int scene_finish(bench_scene *sc, char *msg, size_t len)
{
    const ch_system *sys = sc->system = &sc->rb->system;
    if (sys->n_invariants > MAX_INVARIANTS) {
        snprintf(msg, len, "%d invariants, more than the %d the bench reads", sys->n_invariants,
                 MAX_INVARIANTS);
        return -1;
    }
    sc->hand_ok = bench_body_from_model(sc->rb, &sc->body) == 0;
    sc->free_body = ch_rigid_body_effect_name(sc->rb, 0) == NULL;
    sc->ie = invariant_index(sys, "energy");
    sc->ia = invariant_index(sys, "area");
    sc->in = invariant_index(sys, "norm_error");
    double v[MAX_INVARIANTS];
    if (ch_system_invariants(sys, 0.0, sc->x0, sc->y0, v)) {
        snprintf(msg, len, "the invariants callback failed");
        return -1;
    }
    sc->inv0[0] = sc->ie >= 0 ? v[sc->ie] : NAN;
    sc->inv0[1] = sc->ia >= 0 ? v[sc->ia] : NAN;
    sc->inv0[2] = sc->in >= 0 ? v[sc->in] : NAN;
    return 0;
}

static int scene_from(bench_scene *sc, const ch_scene *s, char *msg, size_t len)
{
    ch_error err = {0, ""};
    sc->rb = malloc(sizeof *sc->rb);
    if (!sc->rb) {
        snprintf(msg, len, "out of memory");
        return -1;
    }
    if (ch_rigid_body_init(sc->rb, &s->body, &err) ||
        ch_rigid_body_state(sc->rb, s->quaternion, s->angular_velocity, sc->x0, sc->y0, &err)) {
        snprintf(msg, len, "%.*s", (int)(len ? len - 1 : 0), err.message);
        return -1;
    }
    return scene_finish(sc, msg, len);
}

int bench_scene_heavy_top(bench_scene *sc, char *msg, size_t len)
{
    ch_scene s;
    ch_scene_default(&s);
    snprintf(sc->name, sizeof sc->name, "heavy-top");
    snprintf(sc->title, sizeof sc->title,
             "default asymmetric heavy top: I = (1, 2, 3), r_c = (0, 0, 1), Mg = 1, "
             "lambda0 = 0.5 rad about x, y0 = (1, 1, 1)");
    return scene_from(sc, &s, msg, len);
}

int bench_scene_free_body(bench_scene *sc, char *msg, size_t len)
{
    ch_scene s;
    ch_scene_default(&s);
    s.body.inertia[0] = 2.0;
    s.body.inertia[1] = 1.0;
    s.body.inertia[2] = 2.0 / 3.0;
    s.body.gravity = 0;
    s.body.center_of_mass[2] = 0.0;
    /* 1 + 2/3 < 2: Hairer-Lubich-Wanner's test body breaks the triangle inequality */
    s.body.allow_nonphysical_inertia = 1;
    const double q[4] = {1.0, 0.0, 0.0, 0.0};
    memcpy(s.quaternion, q, sizeof q);
    s.angular_velocity[0] = cos(1.1) / s.body.inertia[0];
    s.angular_velocity[1] = 0.0;
    s.angular_velocity[2] = sin(1.1) / s.body.inertia[2];
    snprintf(sc->name, sizeof sc->name, "free-body");
    snprintf(sc->title, sizeof sc->title,
             "free body: I = (2, 1, 2/3), lambda0 = identity, y0 = (cos 1.1, 0, sin 1.1)");
    if (scene_from(sc, &s, msg, len))
        return -1;
    /* y0 exactly as specified, not via omega = y0 / I and back */
    sc->y0[0] = cos(1.1);
    sc->y0[1] = 0.0;
    sc->y0[2] = sin(1.1);
    return scene_finish(sc, msg, len);
}

int bench_scene_file(bench_scene *sc, const char *path, char *msg, size_t len)
{
    ch_scene s;
    ch_error err = {0, ""};
    if (ch_scene_load(path, &s, &err)) {
        snprintf(msg, len, "%.*s", (int)(len ? len - 1 : 0), err.message);
        return -1;
    }
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(sc->name, sizeof sc->name, "%s", base);
    char *dot = strrchr(sc->name, '.');
    if (dot && dot != sc->name)
        *dot = '\0';
    const double *I = s.body.inertia, *r = s.body.center_of_mass;
    snprintf(sc->title, sizeof sc->title,
             "scene file %s: I = (%g, %g, %g), r_c = (%g, %g, %g), M = %g, %s", base, I[0], I[1],
             I[2], r[0], r[1], r[2], s.body.mass, s.body.gravity ? "gravity" : "no gravity");
    if (s.normalised)
        fprintf(stderr, "chetayev bench: %s: quaternion had norm %.17g; normalised on load\n",
                path, s.normalisation);
    return scene_from(sc, &s, msg, len);
}
