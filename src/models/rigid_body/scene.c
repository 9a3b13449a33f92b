/* The rigid body's scene sections (docs/scenes.md): the keys it reads, the rules between keys,
 * and ch_scene, the rigid-body scene of the public API (ch_scene_parse and ch_scene_load are
 * thin wrappers over scene text and this reader). Value checks are the library's own
 * (ch_rigid_body_init_in_frame names the key in ch_error.field); only the rules about which
 * keys go together live here. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chetayev/quaternion.h"
#include "chetayev/scene.h"
#include "internal.h"
#include "models.h"
#include "rb_model.h"
#include "scene_text.h"

const ch_model_key ch_rb_scene_keys[] = {
    {"body", "inertia", "principal moments A B C about the fixed point (required)"},
    {"body", "mass", "M >= 0; default 1"},
    {"body", "center_of_mass", "r_c = x0 y0 z0 in body axes; default 0 0 0"},
    {"body", "allow_nonphysical_inertia", "true: skip A + B >= C (and cyclic); default false"},
    {"gravity", "g", "the section enables gravity along -zeta; g default 9.81"},
    {"rotating_frame", "omega", "the frame's angular velocity at t = 0 (required)"},
    {"rotating_frame", "angular_acceleration", "along omega; default 0 0 0"},
    {"accelerating_frame", "acceleration", "constant part of w0 (inertial axes)"},
    {"accelerating_frame", "amplitude", "harmonic part a cos(Omega t) of w0"},
    {"accelerating_frame", "frequency", "Omega > 0 with amplitude"},
    {"accelerating_frame", "axis", "direction of the harmonic part; default 0 0 1"},
    {"accelerating_frame", "gauge", "true: add df/dt, f = M r_c . v0, to L*; default false"},
    {"accelerating_frame", "velocity", "v0(0) with gauge = true; default 0 0 0"},
    {"initial", "quaternion", "attitude lambda0 (normalised on load); default 1 0 0 0"},
    {"initial", "angular_velocity", "body rates relative to the frame; default 0 0 0"},
    {NULL, NULL, NULL}};

void ch_scene_default(ch_scene *sc)
{
    memset(sc, 0, sizeof *sc);
    sc->body.inertia[0] = 1.0;
    sc->body.inertia[1] = 2.0;
    sc->body.inertia[2] = 3.0;
    sc->body.mass = 1.0;
    sc->body.center_of_mass[2] = 1.0;
    sc->body.gravity = 1;
    sc->body.g = 1.0;
    const double xaxis[3] = {1.0, 0.0, 0.0};
    ch_quat_from_axis_angle(xaxis, 0.5, sc->quaternion);
    /* y0 = (1, 1, 1) with I = (1, 2, 3) */
    sc->angular_velocity[0] = 1.0;
    sc->angular_velocity[1] = 0.5;
    sc->angular_velocity[2] = 1.0 / 3.0;
    sc->normalisation = 1.0;
    snprintf(sc->method, sizeof sc->method, "rk4");
    sc->step = 0.01;
    sc->duration = 10.0;
    sc->output_every = 10;
}

/* Defaults a file starts from: what is not written takes these values. */
static void scene_file_defaults(ch_scene *sc)
{
    memset(sc, 0, sizeof *sc);
    sc->body.mass = 1.0;
    sc->body.g = 9.81;
    sc->frames.accelerating.axis[2] = 1.0; /* harmonic w0 along the vertical unless told */
    sc->quaternion[0] = 1.0;
    sc->normalisation = 1.0;
}

/* Which keys go together in the frame sections, each reported at the line of the key. */
static ch_status check_frame_keys(const ch_scene_text *t, const ch_rb_frames *f, ch_error *err)
{
    static const char *const rot = "rotating_frame", *const acc = "accelerating_frame";
    if (f->rotating.enabled && !ch_scene_text_has(t, rot, "omega"))
        return ch_scene_text_fail(t, err, CH_EPARSE, rot, "", "missing key 'omega'");
    if (!f->accelerating.enabled)
        return CH_OK;
    const int amplitude = ch_scene_text_has(t, acc, "amplitude");
    if (!amplitude && !ch_scene_text_has(t, acc, "acceleration"))
        return ch_scene_text_fail(t, err, CH_EPARSE, acc, "",
                                  "needs 'acceleration' (constant w0) or 'amplitude' and "
                                  "'frequency' (harmonic w0)");
    if (amplitude && !ch_scene_text_has(t, acc, "frequency"))
        return ch_scene_text_fail(t, err, CH_EPARSE, acc, "amplitude",
                                  "needs 'frequency' as well");
    if (!amplitude && ch_scene_text_has(t, acc, "frequency"))
        return ch_scene_text_fail(t, err, CH_EPARSE, acc, "frequency",
                                  "is only used with 'amplitude'");
    if (!amplitude && ch_scene_text_has(t, acc, "axis"))
        return ch_scene_text_fail(t, err, CH_EPARSE, acc, "axis",
                                  "is only used with 'amplitude'");
    if (!f->accelerating.gauge && ch_scene_text_has(t, acc, "velocity"))
        return ch_scene_text_fail(t, err, CH_EPARSE, acc, "velocity",
                                  "is only used with gauge = true");
    return CH_OK;
}

/* The attitude as written, normalised: far from unit size q is first divided by its largest
 * component, so that |q|^2 neither overflows (components of 1e300) nor underflows (1e-200). */
static ch_status normalise_quaternion(const ch_scene_text *t, ch_scene *sc, ch_error *err)
{
    double big = 0.0;
    for (int i = 0; i < 4; i++)
        big = fabs(sc->quaternion[i]) > big ? fabs(sc->quaternion[i]) : big;
    if (!(big > 0.0))
        return ch_scene_text_fail(t, err, CH_EZEROQUAT, "initial", "quaternion",
                                  "the quaternion is zero");
    const double n2 = ch_quat_norm2(sc->quaternion);
    const int scaled = !(n2 > 1e-280 && n2 < 1e280);
    double q[4];
    for (int i = 0; i < 4; i++)
        q[i] = scaled ? sc->quaternion[i] / big : sc->quaternion[i];
    const double nrm = sqrt(ch_quat_norm2(q));
    sc->normalisation = scaled ? big * nrm : nrm;
    /* always rescaled; reported when it was not unit to the library's 1e-12 */
    sc->normalised = fabs(n2 - 1.0) > 1e-12;
    for (int i = 0; i < 4; i++)
        sc->quaternion[i] = q[i] / nrm;
    return CH_OK;
}

ch_status ch_rb_scene_read(const ch_scene_text *t, ch_scene *out, ch_error *err)
{
    ch_scene sc;
    scene_file_defaults(&sc);
    ch_rigid_body_params *b = &sc.body;
    ch_rb_rotating_frame *r = &sc.frames.rotating;
    ch_rb_accelerating_frame *a = &sc.frames.accelerating;
    const struct {
        const char *section, *key;
        int count;
        double *dst;
    } numbers[] = {{"body", "inertia", 3, b->inertia},
                   {"body", "mass", 1, &b->mass},
                   {"body", "center_of_mass", 3, b->center_of_mass},
                   {"gravity", "g", 1, &b->g},
                   {"rotating_frame", "omega", 3, r->omega},
                   {"rotating_frame", "angular_acceleration", 3, r->angular_acceleration},
                   {"accelerating_frame", "acceleration", 3, a->acceleration},
                   {"accelerating_frame", "amplitude", 1, &a->amplitude},
                   {"accelerating_frame", "frequency", 1, &a->frequency},
                   {"accelerating_frame", "axis", 3, a->axis},
                   {"accelerating_frame", "velocity", 3, a->velocity},
                   {"initial", "quaternion", 4, sc.quaternion},
                   {"initial", "angular_velocity", 3, sc.angular_velocity}};
    ch_status st = CH_OK;
    /* in file order, so that the first bad line is the one reported */
    const int n = ch_scene_text_count(t);
    for (int e = 0; e < n && !st; e++) {
        const char *section, *key;
        int line;
        ch_scene_text_entry(t, e, &section, &key, &line);
        for (size_t i = 0; i < sizeof numbers / sizeof numbers[0] && !st; i++)
            if (!strcmp(section, numbers[i].section) && !strcmp(key, numbers[i].key))
                st = ch_scene_text_numbers(t, section, key, numbers[i].count, numbers[i].dst,
                                           err);
        if (!st && !strcmp(section, "body") && !strcmp(key, "allow_nonphysical_inertia"))
            st = ch_scene_text_bool(t, section, key, &b->allow_nonphysical_inertia, err);
        if (!st && !strcmp(section, "accelerating_frame") && !strcmp(key, "gauge"))
            st = ch_scene_text_bool(t, section, key, &a->gauge, err);
    }
    ch_run_settings run;
    if (!st)
        st = ch_scene_text_run_settings(t, &run, err);
    if (st)
        return st;
    if (!ch_scene_text_has(t, "body", "inertia"))
        return ch_scene_text_fail(t, err, CH_EPARSE, "body", "", "missing key 'inertia'");
    b->gravity = ch_scene_text_has(t, "gravity", NULL);
    r->enabled = ch_scene_text_has(t, "rotating_frame", NULL);
    a->enabled = ch_scene_text_has(t, "accelerating_frame", NULL);
    if ((st = check_frame_keys(t, &sc.frames, err)))
        return st;
    /* the library's checks of the values, each naming its key */
    ch_rigid_body *rb = ch_alloc(sizeof *rb);
    if (!rb)
        return ch_error_set(err, CH_ENOMEM, "%s: out of memory", ch_scene_text_name(t));
    st = ch_rigid_body_init_in_frame(rb, &sc.body, &sc.frames, err);
    ch_free(rb);
    if (st)
        return ch_scene_text_locate(t, err);
    if ((st = normalise_quaternion(t, &sc, err)))
        return st;
    snprintf(sc.method, sizeof sc.method, "%s", run.method);
    sc.step = run.step;
    sc.duration = run.duration;
    sc.output_every = run.output_every;
    *out = sc;
    return CH_OK;
}

/* A scene text as the rigid body's ch_scene: its keys checked, then read. */
static ch_status scene_from_text(const ch_scene_text *t, ch_scene *out, ch_error *err)
{
    if (strcmp(ch_scene_text_model(t), ch_model_rigid_body.name) != 0)
        return ch_scene_text_fail(t, err, CH_EINVAL, "model", "type",
                                  "'%s' is not a rigid body: read it with ch_model_load",
                                  ch_scene_text_model(t));
    ch_status st = ch_model_check_keys(&ch_model_rigid_body, t, err);
    return st ? st : ch_rb_scene_read(t, out, err);
}

ch_status ch_scene_parse(const char *text, const char *name, ch_scene *out, ch_error *err)
{
    if (!text || !out)
        return ch_error_set(err, CH_ENULL, "scene text or output is NULL");
    ch_scene_text *t;
    ch_status st = ch_scene_text_parse(text, name, &t, err);
    if (st)
        return st;
    st = scene_from_text(t, out, err);
    ch_scene_text_free(t);
    return st;
}

ch_status ch_scene_load(const char *path, ch_scene *scene, ch_error *err)
{
    if (!path || !scene)
        return ch_error_set(err, CH_ENULL, "scene path or output is NULL");
    ch_scene_text *t;
    ch_status st = ch_scene_text_load(path, &t, err);
    if (st)
        return st;
    st = scene_from_text(t, scene, err);
    ch_scene_text_free(t);
    return st;
}

ch_status ch_scene_model(const ch_scene *scene, ch_rigid_body *rb, double x[4], double y[3],
                         ch_error *err)
{
    if (!scene || !rb || !x || !y)
        return ch_error_set(err, CH_ENULL, "scene, model or state is NULL");
    ch_status st = ch_rigid_body_init_in_frame(rb, &scene->body, &scene->frames, err);
    if (!st)
        st = ch_rigid_body_state(rb, scene->quaternion, scene->angular_velocity, x, y, err);
    return st;
}
