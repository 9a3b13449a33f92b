/* The model registry and the generic path from a scene to a built model: key checking,
 * overrides, [integrator], then the model's own build. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "models.h"
#include "scene_text.h"

#define CH_MODEL_POINTER(m) &m,
static const ch_model *const registry[] = {CH_MODEL_LIST(CH_MODEL_POINTER)};
#undef CH_MODEL_POINTER
enum { N_MODELS = (int)(sizeof registry / sizeof registry[0]) };

/* What every model's scene may hold besides its own keys. */
static const ch_model_key common_keys[] = {
    {"model", "type", "the model's name (default rigid_body)"},
    {"integrator", "method", "a method's name (`chetayev methods`); default rk4"},
    {"integrator", "step", "step size h > 0; default 0.01"},
    {"integrator", "duration", "T >= 0, the run covers [t0, t0 + T]; default 10"},
    {"integrator", "output_every", "write every N-th step (whole N >= 1); default 10"},
    {NULL, NULL, NULL}};

const ch_model *ch_model_find(const char *name)
{
    if (!name)
        return NULL;
    for (int i = 0; i < N_MODELS; i++)
        if (!strcmp(registry[i]->name, name))
            return registry[i];
    return NULL;
}

int ch_model_count(void) { return N_MODELS; }

const ch_model *ch_model_at(int i) { return i >= 0 && i < N_MODELS ? registry[i] : NULL; }

static const ch_model_key *find_key(const ch_model_key *keys, const char *section,
                                    const char *key)
{
    for (const ch_model_key *k = keys; k && k->section; k++)
        if (!strcmp(k->section, section) && (!key || !key[0] || !strcmp(k->key, key)))
            return k;
    return NULL;
}

static int model_has(const ch_model *m, const char *section, const char *key)
{
    if (find_key(common_keys, section, key) || find_key(m->keys, section, key))
        return 1;
    for (const ch_model_key *const *t = m->key_tables; t && *t; t++)
        if (find_key(*t, section, key))
            return 1;
    return 0;
}

static int known_section(const ch_model *m, const char *section)
{
    return model_has(m, section, NULL);
}

static int known_key(const ch_model *m, const char *section, const char *key)
{
    return model_has(m, section, key);
}

/* A model's name in a scene: unknown ones list what there is. */
static const ch_model *scene_model(const ch_scene_text *scene, ch_error *err)
{
    const char *name = ch_scene_text_model(scene);
    const ch_model *m = ch_model_find(name);
    if (!m) {
        char list[160] = "";
        for (int i = 0; i < N_MODELS; i++)
            snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "",
                     registry[i]->name);
        ch_scene_text_fail(scene, err, CH_EINVAL, "model", "type",
                           "unknown model '%s' (known: %s)", name, list);
    }
    return m;
}

ch_status ch_model_check_keys(const ch_model *m, const ch_scene_text *scene, ch_error *err)
{
    const int n = ch_scene_text_count(scene);
    for (int i = 0; i < n; i++) {
        const char *section, *key;
        int line;
        ch_scene_text_entry(scene, i, &section, &key, &line);
        if (!known_section(m, section)) {
            if (!key[0] || !ch_scene_text_has(scene, section, NULL))
                return ch_scene_text_fail(scene, err, CH_EPARSE, section, "",
                                          "unknown section (not one of the %s model's)",
                                          m->name);
            continue; /* reported at its header */
        }
        if (key[0] && !known_key(m, section, key))
            return ch_scene_text_fail(scene, err, CH_EPARSE, section, key, "unknown key");
    }
    for (const char *const *r = m->required_sections; r && *r; r++)
        if (!ch_scene_text_has(scene, *r, NULL)) {
            return ch_error_set_at(err, CH_EPARSE, *r, "%s: missing section [%s]",
                                   ch_scene_text_name(scene), *r);
        }
    return CH_OK;
}

ch_status ch_model_override(ch_scene_text *scene, const char *assignment, ch_error *err)
{
    if (!scene || !assignment)
        return ch_error_set(err, CH_ENULL, "scene or override is NULL");
    const char *eq = strchr(assignment, '=');
    const char *dot = strchr(assignment, '.');
    if (!eq || !dot || dot > eq || dot == assignment || eq == dot + 1)
        return ch_error_set(err, CH_EINVAL, "override '%s' is not SECTION.KEY=VALUE",
                            assignment);
    char section[48], key[48];
    size_t ls = (size_t)(dot - assignment), lk = (size_t)(eq - dot - 1);
    if (ls >= sizeof section || lk >= sizeof key)
        return ch_error_set(err, CH_EINVAL, "override '%s': section or key too long",
                            assignment);
    memcpy(section, assignment, ls);
    section[ls] = '\0';
    memcpy(key, dot + 1, lk);
    key[lk] = '\0';
    const char *value = eq + 1;
    if (!strcmp(section, "model") && !strcmp(key, "type")) {
        if (!ch_model_find(value))
            return ch_error_set(err, CH_EINVAL, "override %s: no model '%s'", assignment,
                                value);
    } else {
        const ch_model *m = scene_model(scene, err);
        if (!m)
            return err ? err->status : CH_EINVAL;
        char field[100];
        snprintf(field, sizeof field, "%s.%s", section, key);
        if (!known_section(m, section))
            return ch_error_set_at(err, CH_EINVAL, section,
                                   "override %s: the %s model has no section [%s]", assignment,
                                   m->name, section);
        if (!known_key(m, section, key))
            return ch_error_set_at(err, CH_EINVAL, field,
                                   "override %s: [%s] of the %s model has no key '%s'",
                                   assignment, section, m->name, key);
    }
    return ch_scene_text_put(scene, section, key, value, err);
}

/* A start whose CSV row is not finite (values each in range whose energy overflows, e.g. an
 * angular velocity of 1e200) would fail at the first step with no word of the scene: refuse it
 * here, naming the column. */
static ch_status start_in_range(const ch_scene_text *scene, const ch_model_instance *inst,
                                ch_error *err)
{
    double values[CH_MODEL_MAX_COLUMNS];
    if (ch_model_row(inst, inst->t0, inst->x0, inst->y0, values))
        return ch_error_set(err, CH_ECALLBACK, "%s: the %s model's row failed at the start",
                            ch_scene_text_name(scene), inst->model->name);
    for (int i = 0; i < inst->n_columns; i++)
        if (!isfinite(values[i]))
            return ch_error_set(err, CH_ENONFINITE,
                                "%s: at the start %s = %g: a scene value is out of range",
                                ch_scene_text_name(scene), inst->columns[i], values[i]);
    return CH_OK;
}

ch_status ch_model_build(const ch_scene_text *scene, ch_model_instance *inst, ch_error *err)
{
    if (!scene || !inst)
        return ch_error_set(err, CH_ENULL, "scene or instance is NULL");
    memset(inst, 0, sizeof *inst);
    const ch_model *m = scene_model(scene, err);
    if (!m)
        return err ? err->status : CH_EINVAL;
    ch_status st = ch_model_check_keys(m, scene, err);
    if (!st)
        st = ch_scene_text_run_settings(scene, &inst->run, err);
    if (st)
        return st;
    ch_run_settings run = inst->run;
    inst->model = m;
    st = m->build(scene, inst, err);
    if (!st)
        st = start_in_range(scene, inst, err);
    if (st) {
        if (inst->data && m->destroy)
            m->destroy(inst->data);
        memset(inst, 0, sizeof *inst);
        return st;
    }
    inst->model = m;
    inst->run = run;
    return CH_OK;
}

static ch_status apply(ch_scene_text *scene, const char *const *overrides, int n,
                       ch_model_instance *inst, ch_error *err)
{
    ch_status st = CH_OK;
    if (n < 0)
        st = ch_error_set(err, CH_EINVAL, "n_overrides = %d is negative", n);
    else if (n > 0 && !overrides)
        st = ch_error_set(err, CH_ENULL, "overrides is NULL with n_overrides = %d", n);
    for (int i = 0; i < n && !st; i++)
        st = ch_model_override(scene, overrides[i], err);
    if (!st)
        st = ch_model_build(scene, inst, err);
    ch_scene_text_free(scene);
    return st;
}

ch_status ch_model_load(const char *path, const char *const *overrides, int n_overrides,
                        ch_model_instance *inst, ch_error *err)
{
    if (!inst)
        return ch_error_set(err, CH_ENULL, "instance is NULL");
    memset(inst, 0, sizeof *inst);
    ch_scene_text *scene;
    ch_status st = ch_scene_text_load(path, &scene, err);
    return st ? st : apply(scene, overrides, n_overrides, inst, err);
}

ch_status ch_model_parse(const char *text, const char *name, const char *const *overrides,
                         int n_overrides, ch_model_instance *inst, ch_error *err)
{
    if (!inst)
        return ch_error_set(err, CH_ENULL, "instance is NULL");
    memset(inst, 0, sizeof *inst);
    ch_scene_text *scene;
    ch_status st = ch_scene_text_parse(text, name, &scene, err);
    return st ? st : apply(scene, overrides, n_overrides, inst, err);
}

ch_status ch_model_default(const char *name, ch_model_instance *inst, ch_error *err)
{
    if (!inst)
        return ch_error_set(err, CH_ENULL, "instance is NULL");
    memset(inst, 0, sizeof *inst);
    const ch_model *m = name ? ch_model_find(name) : registry[0];
    if (!m)
        return ch_error_set(err, CH_EINVAL, "no model '%s'", name);
    if (!m->build_default)
        return ch_error_set(err, CH_EUNSUPPORTED, "the %s model has no built-in example",
                            m->name);
    inst->model = m;
    ch_status st = m->build_default(inst, err);
    if (st) {
        if (inst->data && m->destroy)
            m->destroy(inst->data);
        memset(inst, 0, sizeof *inst);
        return st;
    }
    inst->model = m;
    return CH_OK;
}

void ch_model_instance_free(ch_model_instance *inst)
{
    if (!inst)
        return;
    if (inst->model && inst->data && inst->model->destroy)
        inst->model->destroy(inst->data);
    memset(inst, 0, sizeof *inst);
}

ch_status ch_model_row(const ch_model_instance *inst, double t, const double *x,
                       const double *y, double *values)
{
    if (!inst || !inst->model || !x || !y || !values)
        return CH_ENULL;
    return inst->model->row(inst->data, t, x, y, values) ? CH_ECALLBACK : CH_OK;
}

ch_model_keeping ch_model_invariant_kept(const ch_model_instance *inst, int i, char *why,
                                         size_t len)
{
    if (why && len)
        why[0] = '\0';
    if (!inst || !inst->model || !inst->model->invariant_kept)
        return CH_MODEL_NOT_KEPT;
    return inst->model->invariant_kept(inst->data, i, why, len);
}

void ch_model_describe(const ch_model_instance *inst, ch_model_print_fn print, void *ctx)
{
    if (inst && inst->model && inst->model->describe && print)
        inst->model->describe(inst->data, print, ctx);
}

ch_status ch_model_reference(const ch_model_instance *inst, double t, double *x, double *y)
{
    if (!inst || !inst->model || !x || !y)
        return CH_ENULL;
    if (!inst->model->reference || inst->model->reference(inst->data, t, x, y))
        return CH_EUNSUPPORTED;
    return CH_OK;
}

ch_status ch_model_hand_rhs(const ch_model_instance *inst, double t, const double *s,
                            double *ds)
{
    if (!inst || !inst->model || !s || !ds)
        return CH_ENULL;
    if (!inst->model->hand_rhs || inst->model->hand_rhs(inst->data, t, s, ds))
        return CH_EUNSUPPORTED;
    return CH_OK;
}
