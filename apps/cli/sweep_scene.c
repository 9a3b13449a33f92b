/* The sweep's one adapter to scene reading: the base scene's text, each cell's overrides
 * (ch_model_override; a vector component SECTION.KEY[i] rewrites that component of the
 * scene's value), the optional scaling of the start to a given energy, and the rows with the
 * derived columns that sections and measures may use. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep.h"

struct sw_scene {
    ch_scene_text *text;
};

ch_status sw_scene_load(const char *path, sw_scene **out, ch_error *err)
{
    *out = NULL;
    sw_scene *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err->message, sizeof err->message, "out of memory");
        return err->status = CH_ENOMEM;
    }
    ch_status st = ch_scene_text_load(path, &s->text, err);
    if (st) {
        free(s);
        return st;
    }
    *out = s;
    return CH_OK;
}

void sw_scene_free(sw_scene *s)
{
    if (!s)
        return;
    ch_scene_text_free(s->text);
    free(s);
}

static ch_status fail(ch_error *err, ch_status st, const char *fmt, const char *a,
                      const char *b)
{
    err->status = st;
    snprintf(err->message, sizeof err->message, fmt, a, b);
    return st;
}

/* The override text for one axis at one value: a whole value, or the scene's vector value
 * with one component replaced. */
static ch_status assignment(const ch_scene_text *text, const sw_axis *a, double v, char *out,
                            size_t len, ch_error *err)
{
    if (a->component < 0) {
        snprintf(out, len, "%s.%s=%.17g", a->section, a->key, v);
        return CH_OK;
    }
    const char *old = ch_scene_text_value(text, a->section, a->key);
    if (!old)
        return fail(err, CH_EINVAL,
                    "--vary %s: the scene does not set %s, so its other components are unknown "
                    "(write the key in the scene)",
                    a->name, a->key);
    double c[16];
    int n = 0;
    const char *p = old;
    while (*p && n < 16) {
        char *end;
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        if (!*p)
            break;
        c[n] = strtod(p, &end);
        if (end == p)
            return fail(err, CH_EINVAL, "--vary %s: the scene's value '%s' is not numbers",
                        a->name, old);
        n++;
        p = end;
    }
    if (a->component >= n) {
        char count[16];
        snprintf(count, sizeof count, "%d", n);
        return fail(err, CH_EINVAL, "--vary %s: the value has only %s components", a->name,
                    count);
    }
    c[a->component] = v;
    size_t used = (size_t)snprintf(out, len, "%s.%s=", a->section, a->key);
    for (int i = 0; i < n && used < len; i++)
        used += (size_t)snprintf(out + used, len - used, i ? " %.17g" : "%.17g", c[i]);
    return CH_OK;
}

/* Scales y0 so that H*(t0, x0, y0) = energy: H* = T + V with T quadratic in y. */
static ch_status scale_to_energy(ch_model_instance *inst, double energy, ch_error *err)
{
    const ch_system *sys = inst->system;
    const ch_mechanical *mech = sys->mechanical;
    if (!mech || !mech->potential)
        return fail(err, CH_EUNSUPPORTED,
                    "--energy: the model (%s%s) has no mechanical split H* = T(y) + V(x), so "
                    "its start cannot be scaled to an energy",
                    sys->name ? sys->name : "", "");
    double V, XV[CH_MAX_K];
    if (mech->potential(sys->ctx, inst->t0, inst->x0, &V, XV))
        return fail(err, CH_ECALLBACK, "--energy: the potential failed%s%s", "", "");
    double T = 0.0;
    const int k = sys->k;
    for (int r = 0; r < k; r++)
        for (int s = 0; s < k; s++)
            T += 0.5 * inst->y0[r] * mech->inverse_inertia[r * k + s] * inst->y0[s];
    if (!(energy >= V) || !(T > 0.0)) {
        char e[64], v[64];
        snprintf(e, sizeof e, "%.6g", energy);
        snprintf(v, sizeof v, "%.6g", V);
        return fail(err, CH_EINVAL,
                    "--energy %s is below the potential energy %s of the start (or the start "
                    "has no motion to scale)",
                    e, v);
    }
    const double scale = sqrt((energy - V) / T);
    for (int s = 0; s < k; s++)
        inst->y0[s] *= scale;
    return CH_OK;
}

ch_status sw_scene_build(const sw_scene *s, const sw_axis *axes, int n_axes,
                         const double *values, double energy, ch_model_instance *inst,
                         ch_error *err)
{
    memset(inst, 0, sizeof *inst);
    ch_scene_text *text;
    ch_status st = ch_scene_text_copy(s->text, &text, err);
    if (st)
        return st;
    for (int j = 0; j < n_axes && !st; j++) {
        char a[512];
        st = assignment(text, &axes[j], values[j], a, sizeof a, err);
        if (!st && (st = ch_model_override(text, a, err))) {
            char inner[sizeof err->message];
            memcpy(inner, err->message, sizeof inner);
            snprintf(err->message, sizeof err->message, "--vary %.60s: %.180s", axes[j].name,
                     inner);
        }
    }
    if (!st)
        st = ch_model_build(text, inst, err);
    ch_scene_text_free(text);
    if (!st && isfinite(energy) && (st = scale_to_energy(inst, energy, err)))
        ch_model_instance_free(inst);
    return st;
}

ch_status sw_scene_check_axis(const sw_scene *s, const sw_axis *a, ch_error *err)
{
    ch_scene_text *text;
    ch_status st = ch_scene_text_copy(s->text, &text, err);
    if (st)
        return st;
    char asg[512];
    st = assignment(text, a, a->lo, asg, sizeof asg, err);
    if (!st && (st = ch_model_override(text, asg, err))) {
        char inner[sizeof err->message];
        memcpy(inner, err->message, sizeof inner);
        snprintf(err->message, sizeof err->message, "--vary %.60s: %.180s", a->name, inner);
    }
    ch_scene_text_free(text);
    return st;
}

static int column(const ch_model_instance *inst, const char *name)
{
    for (int i = 0; i < inst->n_columns; i++)
        if (!strcmp(inst->columns[i], name))
            return i;
    return -1;
}

/* Where lambda0 stands, when lambda0..3 are consecutive columns (a unit quaternion). */
static int quaternion_column(const ch_model_instance *inst)
{
    int q = column(inst, "lambda0");
    if (q < 0 || q + 3 >= inst->n_columns || column(inst, "lambda1") != q + 1 ||
        column(inst, "lambda2") != q + 2 || column(inst, "lambda3") != q + 3)
        return -1;
    return q;
}

int sw_columns(const ch_model_instance *inst, const char **names)
{
    int n = inst->n_columns;
    for (int i = 0; i < n; i++)
        names[i] = inst->columns[i];
    if (quaternion_column(inst) >= 0 && n + 4 <= SW_MAX_COLUMNS) {
        names[n++] = "gamma1";
        names[n++] = "gamma2";
        names[n++] = "gamma3";
        names[n++] = "tilt";
    }
    return n;
}

int sw_row(const ch_model_instance *inst, double t, const double *x, const double *y,
           double *values)
{
    if (ch_model_row(inst, t, x, y, values))
        return 1;
    int q = quaternion_column(inst), n = inst->n_columns;
    if (q >= 0 && n + 4 <= SW_MAX_COLUMNS) {
        double l[4] = {values[q], values[q + 1], values[q + 2], values[q + 3]};
        const double norm = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2] + l[3] * l[3]);
        for (int i = 0; i < 4; i++)
            l[i] /= norm;
        ch_quat_vertical(l, values + n);
        /* the body's third axis against the upward vertical: gamma3 = cos(tilt) */
        values[n + 3] = acos(fmax(-1.0, fmin(1.0, values[n + 2])));
    }
    return 0;
}
