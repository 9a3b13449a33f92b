/* Models: one kind of mechanical system described for everything above the core (scenes, the
 * program's run and check, the bench, the test suites), so that none of them knows a model by
 * name. Documentation: docs/api.md ("Models") and docs/models/.
 *
 * Three layers of data, kept apart:
 *  - ch_scene_text: a scene file as text (sections, keys, values, lines), before any model has
 *    read it; overrides SECTION.KEY=VALUE are applied to it.
 *  - ch_model: the immutable descriptor of one kind of system (a registry lists them by name,
 *    like the methods): its scene keys, how it builds a system and a start from a scene, its CSV
 *    columns, what it knows about its invariants, an optional reference solution.
 *  - ch_model_instance: one built system with its initial state and integrator settings. Its
 *    system and data are read-only after ch_model_build: any number of steppers (threads,
 *    ensemble members) may run on one instance at once. */
#ifndef CHETAYEV_MODEL_H
#define CHETAYEV_MODEL_H

#include <stddef.h>

#include "chetayev/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#include "chetayev/api_begin.h"

/* Largest number of CSV columns after t that a model may write. */
#define CH_MODEL_MAX_COLUMNS 32

/* ---- scene text --------------------------------------------------------------------------- */

/* Longest scene line, in characters before its '\n' (a '\r' counts): inih reads at most
 * INI_MAX_LINE - 2 = 198 at once, and a longer line is refused (CH_EPARSE at file:line) rather
 * than read in pieces. */
#define CH_SCENE_MAX_LINE 198

/* A scene as text: INI sections and keys with their values and lines (inih's syntax). */
typedef struct ch_scene_text ch_scene_text;

/* Reads scene text; `name` stands for the file name in messages (NULL: "<scene>"). Rejects
 * malformed lines, lines longer than CH_SCENE_MAX_LINE, keys outside a section and keys given
 * twice, at file:line. A UTF-8 byte-order mark at the start is skipped. */
ch_status ch_scene_text_parse(const char *text, const char *name, ch_scene_text **out,
                              ch_error *err);

/* Reads a scene file (ch_scene_text_parse of its contents; a directory or an unreadable file is
 * CH_EIO naming the path). */
ch_status ch_scene_text_load(const char *path, ch_scene_text **out, ch_error *err);

/* A deep copy (for sweeps: one copy per cell, each with its own overrides). */
ch_status ch_scene_text_copy(const ch_scene_text *scene, ch_scene_text **out, ch_error *err);

/* Frees scene text (NULL is allowed). */
void ch_scene_text_free(ch_scene_text *scene);

/* The name messages use for this scene (the path, or the name given to parse). */
const char *ch_scene_text_name(const ch_scene_text *scene);

/* The scene's model name: [model] type, or "rigid_body" when the scene has no [model]. */
const char *ch_scene_text_model(const ch_scene_text *scene);

/* Non-zero when [section] is present (key NULL) or when it holds key. */
int ch_scene_text_has(const ch_scene_text *scene, const char *section, const char *key);

/* The value text of section.key, or NULL when absent. */
const char *ch_scene_text_value(const ch_scene_text *scene, const char *section,
                                const char *key);

/* The line of section.key (of the [section] header when key is NULL or absent); 0 when the
 * section is absent or the value came from an override. */
int ch_scene_text_line(const ch_scene_text *scene, const char *section, const char *key);

/* Reads exactly `count` finite numbers (separated by blanks or commas) from section.key into
 * out; leaves out unchanged and returns CH_OK when the key is absent. A bad value is CH_EPARSE
 * "file:line: [section] key: 'v' is not N finite numbers" with err->field = "section.key". */
ch_status ch_scene_text_numbers(const ch_scene_text *scene, const char *section,
                                const char *key, int count, double *out, ch_error *err);

/* Reads true/false (yes/no, 1/0) from section.key into *out; absent: unchanged, CH_OK. */
ch_status ch_scene_text_bool(const ch_scene_text *scene, const char *section, const char *key,
                             int *out, ch_error *err);

/* Sets err to "file:line: [section] key: reason" (the reason formatted as printf) with
 * err->field = "section.key" (key "" or NULL: the section) and returns status. */
ch_status ch_scene_text_fail(const ch_scene_text *scene, ch_error *err, ch_status status,
                             const char *section, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* Rewrites a library error whose err->field is "section.key" into
 * "file:line: [section] key: <message>" and returns err->status; an error without a field is
 * prefixed with the scene's name only. */
ch_status ch_scene_text_locate(const ch_scene_text *scene, ch_error *err);

/* ---- the descriptor ------------------------------------------------------------------------ */

/* The integrator settings every scene has ([integrator]: method, step, duration,
 * output_every; defaults rk4, 0.01, 10, 10). */
typedef struct ch_run_settings {
    char method[64];
    double step;
    double duration;
    long output_every;
} ch_run_settings;

/* One scene key a model reads (sections [model] and [integrator] are every model's). */
typedef struct ch_model_key {
    const char *section;
    const char *key;
    const char *doc; /* one line: what it is, its unit and its default */
} ch_model_key;

/* Whether the exact motion of an instance keeps an invariant. */
typedef enum ch_model_keeping {
    CH_MODEL_NOT_KEPT = 0,
    CH_MODEL_KEPT = 1
} ch_model_keeping;

/* Receives one line of text (no newline) from ch_model_describe. */
typedef void (*ch_model_print_fn)(void *ctx, const char *line);

typedef struct ch_model_instance ch_model_instance;

/* The immutable description of one kind of system. */
typedef struct ch_model {
    const char *name;    /* as in [model] type = name */
    const char *summary; /* one line */
    const ch_model_key *keys; /* the scene keys it reads, ended by an entry with section NULL */
    /* Sections the model needs (a scene without one is an error), ended by NULL; may be NULL. */
    const char *const *required_sections;
    /* Builds inst->data, inst->system, the start (t0, x0, y0), the CSV columns and an optional
     * notice from a scene whose keys ch_model_build has already checked against `keys`. Errors
     * name file:line: [section] key (ch_scene_text_fail / ch_scene_text_locate). */
    ch_status (*build)(const ch_scene_text *scene, ch_model_instance *inst, ch_error *err);
    void (*destroy)(void *data);
    /* The CSV values after t (inst->n_columns of them) at a state; non-zero on failure. */
    int (*row)(const void *data, double t, const double *x, const double *y, double *values);
    /* Whether invariant i (index into system->invariant_names) is kept, and why (may be NULL). */
    ch_model_keeping (*invariant_kept)(const void *data, int i, char *why, size_t len);
    /* What `chetayev check` prints about the instance beyond the generic part (its terms of
     * H*, its capabilities and why), one line per call. */
    void (*describe)(const void *data, ch_model_print_fn print, void *ctx);
    /* Optional (NULL: none): the exact solution from the instance's start at time t, for the
     * bench's errors; non-zero when this instance has none (e.g. a rigid body with gravity). */
    int (*reference)(const void *data, double t, double *x, double *y);
    /* Optional (NULL: none): the right-hand side written out by hand on the flat state
     * s = (x, y) (n + k values), the one function the bench's peers and fused kernels call; it
     * must agree with ch_system_rhs. Non-zero when this instance has none. */
    int (*hand_rhs)(const void *data, double t, const double *s, double *ds);
    /* Optional (NULL: none): builds the model's built-in example without a scene (what
     * `chetayev run` integrates when given no scene), as build does. */
    ch_status (*build_default)(ch_model_instance *inst, ch_error *err);
    /* Bytes at an instance's data: all of it stays bit-identical while steppers run (tests
     * compare it before and after). */
    size_t data_size;
    /* Optional (NULL: none): further key tables, each ended like `keys`, the list ended by
     * NULL, for a model assembled from parts (the rigid body's effects own their keys). */
    const ch_model_key *const *key_tables;
} ch_model;

/* One built system with its start. Filled by ch_model_build, released by
 * ch_model_instance_free; read-only in between. */
struct ch_model_instance {
    const ch_model *model;
    const ch_system *system; /* points into data */
    double t0;
    double x0[CH_MAX_N];
    double y0[CH_MAX_K];
    ch_run_settings run;
    int n_columns; /* CSV columns after t */
    const char *columns[CH_MODEL_MAX_COLUMNS];
    char notice[256]; /* a remark for the user about the scene as read, or "" */
    void *data;       /* the model's own (heap, through the library's allocator) */
};

/* The model of this name, or NULL. */
const ch_model *ch_model_find(const char *name);

/* Number of registered models, and the i-th (NULL out of range), in registry order. */
int ch_model_count(void);
const ch_model *ch_model_at(int i);

/* Applies an override "SECTION.KEY=VALUE" to a scene (replacing or adding the key). The key
 * must be one the scene's model reads, or [integrator]'s, or model.type: anything else is
 * CH_EINVAL naming it. Changing model.type re-checks nothing already set. */
ch_status ch_model_override(ch_scene_text *scene, const char *assignment, ch_error *err);

/* Builds the scene's model: checks every section and key against the model's (unknown ones are
 * errors at file:line), reads [integrator], then the model's build, and refuses a start whose
 * CSV row is not finite (CH_ENONFINITE naming the column, e.g. an energy that overflows). On
 * failure inst holds nothing to free. */
ch_status ch_model_build(const ch_scene_text *scene, ch_model_instance *inst, ch_error *err);

/* ch_scene_text_load, the overrides in order, ch_model_build. overrides may be NULL only with
 * n_overrides = 0 (otherwise CH_ENULL; a negative count is CH_EINVAL). */
ch_status ch_model_load(const char *path, const char *const *overrides, int n_overrides,
                        ch_model_instance *inst, ch_error *err);

/* ch_scene_text_parse, the overrides in order, ch_model_build (overrides as ch_model_load). */
ch_status ch_model_parse(const char *text, const char *name, const char *const *overrides,
                         int n_overrides, ch_model_instance *inst, ch_error *err);

/* Builds the built-in example of the model of this name (NULL: the first registered model,
 * the rigid body's heavy top of ch_scene_default); CH_EUNSUPPORTED when it has none. */
ch_status ch_model_default(const char *name, ch_model_instance *inst, ch_error *err);

/* Releases what ch_model_build made (a zeroed or freed instance is allowed). */
void ch_model_instance_free(ch_model_instance *inst);

/* The CSV values after t at a state (inst->n_columns values). */
ch_status ch_model_row(const ch_model_instance *inst, double t, const double *x,
                       const double *y, double *values);

/* Whether the exact motion keeps invariant i, with the reason in why (len bytes, may be NULL). */
ch_model_keeping ch_model_invariant_kept(const ch_model_instance *inst, int i, char *why,
                                         size_t len);

/* The model's own lines for `chetayev check` (nothing when it has none). */
void ch_model_describe(const ch_model_instance *inst, ch_model_print_fn print, void *ctx);

/* The exact solution at time t from the start (CH_EUNSUPPORTED when the instance has none). */
ch_status ch_model_reference(const ch_model_instance *inst, double t, double *x, double *y);

/* The hand-written right-hand side on s = (x, y) (CH_EUNSUPPORTED when there is none). */
ch_status ch_model_hand_rhs(const ch_model_instance *inst, double t, const double *s,
                            double *ds);

#include "chetayev/api_end.h"

#ifdef __cplusplus
}
#endif
#endif
