/* The hard-case suite's engine (see hard.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hard.h"

const char *hard_current = "";

hard_body *hard_body_from(const ch_scene *sc)
{
    hard_body *b = test_calloc(1, sizeof *b);
    assert_non_null(b);
    b->scene = *sc;
    ch_error err = {0, ""};
    /* the scene's model: body, effects and moving frames */
    ch_status st = ch_scene_model(sc, &b->rb, b->x0, b->y0, &err);
    if (st)
        print_error("model: %s\n", err.message);
    assert_int_equal(st, CH_OK);
    assert_int_equal(ch_system_invariants(&b->rb.system, 0.0, b->x0, b->y0, b->inv0), CH_OK);
    return b;
}

hard_body *hard_body_load(const char *name)
{
    const char *dir = getenv("CH_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/hard/%s", dir ? dir : ".", name);
    /* through the model descriptor, as the program reads a scene; the body's own view of it
     * (its scene) for the cases that read rigid-body parameters */
    ch_model_instance inst;
    ch_scene sc;
    ch_error err = {0, "", ""};
    ch_status st = ch_model_load(path, NULL, 0, &inst, &err);
    if (!st)
        st = ch_scene_from_model(&inst, &sc, &err);
    if (st)
        print_error("%s\n", err.message);
    assert_int_equal(st, CH_OK);
    hard_body *b = hard_body_from(&sc);
    /* the rebuilt body starts where the descriptor's instance does */
    assert_memory_equal(b->x0, inst.x0, sizeof b->x0);
    assert_memory_equal(b->y0, inst.y0, sizeof b->y0);
    ch_model_instance_free(&inst);
    return b;
}

hard_body *hard_body_default(void)
{
    ch_model_instance inst; /* the program's built-in default */
    ch_scene sc;
    ch_error err = {0, "", ""};
    ch_status st = ch_model_default(NULL, &inst, &err);
    if (!st)
        st = ch_scene_from_model(&inst, &sc, &err);
    if (st)
        print_error("%s\n", err.message);
    assert_int_equal(st, CH_OK);
    ch_model_instance_free(&inst);
    return hard_body_from(&sc);
}

void hard_body_free(hard_body *b) { test_free(b); }

int hard_symplectic(const ch_method *m) { return (m->flags & CH_METHOD_SYMPLECTIC) != 0; }
int hard_group(const ch_method *m) { return (m->flags & CH_METHOD_GROUP) != 0; }
int hard_keeps_norm(const ch_method *m)
{
    return (m->flags & (CH_METHOD_GROUP | CH_METHOD_QUADRATIC | CH_METHOD_PROJECTION)) != 0;
}
int hard_keeps_area(const ch_method *m) { return (m->flags & CH_METHOD_MOMENTUM) != 0; }
int hard_keeps_energy(const ch_method *m)
{
    return (m->flags & (CH_METHOD_SYMPLECTIC | CH_METHOD_QUADRATIC)) != 0;
}
int hard_structure_preserving(const ch_method *m)
{
    return (m->flags & (CH_METHOD_GROUP | CH_METHOD_SYMPLECTIC | CH_METHOD_QUADRATIC)) != 0;
}

ch_status hard_integrate_from(const ch_method *m, hard_body *b, double t0, const double *x0,
                              const double *y0, double h, long n, hard_hook hook, void *ctx,
                              hard_run *out)
{
    memset(out, 0, sizeof *out);
    hard_current = m->name;
    ch_error err = {0, ""};
    if (ch_method_supports(m, &b->rb.system, &err) != CH_OK) {
        out->status = CH_EUNSUPPORTED;
        snprintf(out->message, sizeof out->message, "%s", err.message);
        return CH_EUNSUPPORTED;
    }
    ch_stepper *s = NULL;
    ch_status st = ch_stepper_create(m, &b->rb.system, &s, &err);
    if (st == CH_EUNSUPPORTED) {
        /* a method may decline at creation what the capability flags cannot say */
        out->status = CH_EUNSUPPORTED;
        snprintf(out->message, sizeof out->message, "%s", err.message);
        return CH_EUNSUPPORTED;
    }
    if (st)
        print_error("%s: %s\n", m->name, err.message);
    assert_int_equal(st, CH_OK);
    double t = t0, x[4], y[3];
    memcpy(x, x0, sizeof x);
    memcpy(y, y0, sizeof y);
    for (long i = 1; i <= n; i++) {
        const double tb = t;
        double xb[4], yb[3];
        memcpy(xb, x, sizeof x);
        memcpy(yb, y, sizeof y);
        st = ch_step(s, &t, h, x, y);
        if (st) {
            /* the documented fallbacks of a step that cannot be taken */
            if (st != CH_ENONFINITE && st != CH_ENOCONV)
                print_error("%s step %ld: %s: %s\n", m->name, i, ch_status_string(st),
                            ch_stepper_message(s));
            assert_true(st == CH_ENONFINITE || st == CH_ENOCONV);
            /* nothing lost: the state is bit for bit the one before the step */
            assert_memory_equal(&tb, &t, sizeof t);
            assert_memory_equal(xb, x, sizeof x);
            assert_memory_equal(yb, y, sizeof y);
            assert_true(ch_stepper_message(s)[0] != '\0');
            out->failed_at = i;
            snprintf(out->message, sizeof out->message, "%s", ch_stepper_message(s));
            break;
        }
        /* never NaN or Inf in a returned state */
        for (int j = 0; j < 4; j++)
            assert_true(isfinite(x[j]));
        for (int j = 0; j < 3; j++)
            assert_true(isfinite(y[j]));
        out->steps = i;
        if (hook && hook(ctx, i, t, x, y))
            break;
    }
    const ch_counters *c = ch_stepper_counters(s);
    out->ops = c->steps ? (double)c->exp_evals / (double)c->steps : 0.0;
    if (out->ops < m->stages)
        out->ops = m->stages;
    out->status = st;
    out->t = t;
    memcpy(out->x, x, sizeof x);
    memcpy(out->y, y, sizeof y);
    ch_stepper_destroy(s);
    return st;
}

ch_status hard_integrate(const ch_method *m, hard_body *b, double h, long n, hard_hook hook,
                         void *ctx, hard_run *out)
{
    return hard_integrate_from(m, b, 0.0, b->x0, b->y0, h, n, hook, ctx, out);
}

double hard_rel(double v, double v0, double floor)
{
    double s = fabs(v0) > floor ? fabs(v0) : floor;
    return fabs(v - v0) / s;
}

double hard_max_abs(const double *v, long from, long to)
{
    double m = 0.0;
    for (long i = from; i < to; i++)
        if (!(fabs(v[i]) <= m))
            m = fabs(v[i]);
    return m;
}

void hard_trend(const double *t, const double *e, long n, int blocks, double *change,
                double *change_stderr)
{
    double bt[256], be[256];
    assert_true(blocks >= 3 && blocks <= 256 && n >= blocks);
    for (int k = 0; k < blocks; k++) {
        long a = n * k / blocks, z = n * (k + 1) / blocks;
        double st = 0.0, se = 0.0;
        for (long i = a; i < z; i++) {
            st += t[i];
            se += e[i];
        }
        bt[k] = st / (double)(z - a);
        be[k] = se / (double)(z - a);
    }
    double slope, serr;
    ch_test_linear_fit(blocks, bt, be, &slope, &serr);
    double span = t[n - 1] - t[0];
    *change = slope * span;
    *change_stderr = serr * span;
}

/* ---- the outcome table ----------------------------------------------------------------- */

typedef struct report_case {
    char header[64];
    char paragraph[1024];
    int used;
} report_case;

static report_case cases[HARD_MAX_CASES];
static char cells[HARD_MAX_CASES][HARD_MAX_METHODS][HARD_CELL];

void hard_report_case(int id, const char *header, const char *paragraph)
{
    assert_true(id >= 0 && id < HARD_MAX_CASES);
    snprintf(cases[id].header, sizeof cases[id].header, "%s", header);
    snprintf(cases[id].paragraph, sizeof cases[id].paragraph, "%s", paragraph);
    cases[id].used = 1;
}

void hard_report_set(int id, const ch_method *m, const char *fmt, ...)
{
    int row = -1;
    for (int i = 0; i < ch_method_count() && i < HARD_MAX_METHODS; i++)
        if (ch_method_at(i) == m)
            row = i;
    assert_true(id >= 0 && id < HARD_MAX_CASES && row >= 0);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cells[id][row], HARD_CELL, fmt, ap);
    va_end(ap);
    print_message("  %-24s %-14s %s\n", m->name, cases[id].header, cells[id][row]);
}

static const char *class_text(const ch_method *m, char *buf, size_t len)
{
    snprintf(buf, len, "%s%s%s%s%s", (m->flags & CH_METHOD_SYMPLECTIC) ? "S" : "",
             (m->flags & CH_METHOD_QUADRATIC) ? "Q" : "", (m->flags & CH_METHOD_GROUP) ? "G" : "",
             (m->flags & CH_METHOD_MOMENTUM) ? "M" : "",
             (m->flags & CH_METHOD_PROJECTION) ? "P" : "");
    if (!buf[0])
        snprintf(buf, len, "-");
    return buf;
}

int hard_report_write(const char *path, const char *preamble)
{
    /* a case no test filled in (e.g. one that needs a model not built) has no column */
    for (int c = 0; c < HARD_MAX_CASES; c++) {
        int any = 0;
        for (int i = 0; i < HARD_MAX_METHODS; i++)
            any |= cells[c][i][0] != '\0';
        cases[c].used &= any;
    }
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "%s\n", preamble);
    for (int c = 0; c < HARD_MAX_CASES; c++)
        if (cases[c].used)
            fprintf(f, "- **%s** — %s\n", cases[c].header, cases[c].paragraph);
    fprintf(f, "\n| method | order | class |");
    for (int c = 0; c < HARD_MAX_CASES; c++)
        if (cases[c].used)
            fprintf(f, " %s |", cases[c].header);
    fprintf(f, "\n| --- | ---: | --- |");
    for (int c = 0; c < HARD_MAX_CASES; c++)
        if (cases[c].used)
            fprintf(f, " --- |");
    fprintf(f, "\n");
    for (int i = 0; i < ch_method_count() && i < HARD_MAX_METHODS; i++) {
        const ch_method *m = ch_method_at(i);
        char cls[16];
        fprintf(f, "| `%s` | %d | %s |", m->name, m->order, class_text(m, cls, sizeof cls));
        for (int c = 0; c < HARD_MAX_CASES; c++)
            if (cases[c].used)
                fprintf(f, " %s |", cells[c][i][0] ? cells[c][i] : "not run");
        fprintf(f, "\n");
    }
    return fclose(f) ? -1 : 0;
}
