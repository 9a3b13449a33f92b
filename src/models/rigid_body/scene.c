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
#include "rb_effect.h"
#include "rb_model.h"
#include "scene_text.h"

/* The body's own keys and the start; each effect's keys are in its file. */
const ch_model_key ch_rb_scene_keys[] = {
    {"body", "inertia", "principal moments A B C about the fixed point (required)"},
    {"body", "mass", "M >= 0; default 1"},
    {"body", "center_of_mass", "r_c = x0 y0 z0 in body axes; default 0 0 0"},
    {"body", "allow_nonphysical_inertia", "true: skip A + B >= C (and cyclic); default false"},
    {"initial", "quaternion", "attitude lambda0 (normalised on load); default 1 0 0 0"},
    {"initial", "angular_velocity", "body rates relative to the frame; default 0 0 0"},
    {NULL, NULL, NULL}};

#define CH_RB_EFFECT_KEYS(name) ch_rb_effect_##name##_keys,
const ch_model_key *const ch_rb_effect_key_tables[] = {CH_RB_EFFECT_LIST(CH_RB_EFFECT_KEYS) NULL};
#undef CH_RB_EFFECT_KEYS

#define CH_RB_EFFECT_POINTER(name) &ch_rb_effect_##name,
static const ch_rb_effect *const effects[] = {CH_RB_EFFECT_LIST(CH_RB_EFFECT_POINTER)};
#undef CH_RB_EFFECT_POINTER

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
    ch_status st = ch_scene_text_numbers(t, "body", "inertia", 3, b->inertia, err);
    if (!st)
        st = ch_scene_text_numbers(t, "body", "mass", 1, &b->mass, err);
    if (!st)
        st = ch_scene_text_numbers(t, "body", "center_of_mass", 3, b->center_of_mass, err);
    if (!st)
        st = ch_scene_text_bool(t, "body", "allow_nonphysical_inertia",
                                &b->allow_nonphysical_inertia, err);
    if (!st && !ch_scene_text_has(t, "body", "inertia"))
        st = ch_scene_text_fail(t, err, CH_EPARSE, "body", "", "missing key 'inertia'");
    /* each effect reads its own keys and checks which of them go together */
    for (size_t e = 0; e < sizeof effects / sizeof effects[0] && !st; e++)
        if (effects[e]->read)
            st = effects[e]->read(t, &sc, err);
    if (!st)
        st = ch_scene_text_numbers(t, "initial", "quaternion", 4, sc.quaternion, err);
    if (!st)
        st = ch_scene_text_numbers(t, "initial", "angular_velocity", 3, sc.angular_velocity, err);
    ch_run_settings run;
    if (!st)
        st = ch_scene_text_run_settings(t, &run, err);
    if (st)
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
