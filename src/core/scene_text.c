/* Scene text: INI read with inih into a list of (section, key, value, line), before any model
 * interprets it. inih reports the line of a rejected key but not the line of every key, and
 * calls no handler for a section without keys, so a first pass over the text records where
 * each section and key stands: every message then names file:line. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <ini.h>

#include "chetayev/model.h"
#include "internal.h"
#include "scene_text.h"

#define NAME_LEN 48

typedef struct scene_entry {
    char section[NAME_LEN];
    char key[NAME_LEN]; /* "" for the section header itself */
    char *value;        /* NULL for a header (and, while parsing, a key not yet read) */
    int line;           /* 0 for an override */
} scene_entry;

struct ch_scene_text {
    char name[256];
    scene_entry *entries;
    int n, cap;
};

/* Copies [begin, end) without surrounding blanks, cut to len - 1; returns the uncut length. */
static size_t trim_copy(char *dst, size_t len, const char *begin, const char *end)
{
    while (begin < end && isspace((unsigned char)*begin))
        begin++;
    while (end > begin && isspace((unsigned char)end[-1]))
        end--;
    size_t n = (size_t)(end - begin), whole = n;
    if (n >= len)
        n = len - 1;
    memcpy(dst, begin, n);
    dst[n] = '\0';
    return whole;
}

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = ch_alloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

static scene_entry *push(ch_scene_text *s, const char *section, const char *key, int line)
{
    if (s->n == s->cap) {
        int cap = s->cap ? 2 * s->cap : 32;
        scene_entry *e = ch_alloc((size_t)cap * sizeof *e);
        if (!e)
            return NULL;
        if (s->n)
            memcpy(e, s->entries, (size_t)s->n * sizeof *e);
        ch_free(s->entries);
        s->entries = e;
        s->cap = cap;
    }
    scene_entry *e = &s->entries[s->n++];
    memset(e, 0, sizeof *e);
    snprintf(e->section, sizeof e->section, "%s", section);
    snprintf(e->key, sizeof e->key, "%s", key ? key : "");
    e->line = line;
    return e;
}

static scene_entry *find(const ch_scene_text *s, const char *section, const char *key)
{
    if (!s || !section)
        return NULL;
    for (int i = 0; i < s->n; i++)
        if (!strcmp(s->entries[i].section, section) &&
            !strcmp(s->entries[i].key, key ? key : ""))
            return &s->entries[i];
    return NULL;
}

/* A section or key name the entries cannot hold whole: cut, it would be matched to no line and
 * reported as an override. No model's name is this long. */
static ch_status long_name(const ch_scene_text *s, int line, const char *what, const char *cut,
                           ch_error *err)
{
    return ch_error_set(err, CH_EPARSE, "%s:%d: %s name '%s...' longer than %d characters",
                        s->name, line, what, cut, NAME_LEN - 1);
}

/* First pass: the line of each section header and each key (inih's syntax: ';' and '#'
 * start comment lines, '=' or ':' separates a key, '[' opens a section, a UTF-8 byte-order
 * mark before the first line is skipped). A line longer than inih's buffer is refused here:
 * inih would read its rest as a further line (a stray key, a continuation of the value or a
 * malformed line, and every later line number one off). An indented line is refused too:
 * inih reads it as the continuation of the previous value. */
static ch_status scan_lines(ch_scene_text *s, const char *text, ch_error *err)
{
    char section[NAME_LEN] = "";
    int line = 0;
    const char *p = text;
    if (!strncmp(p, "\xef\xbb\xbf", 3))
        p += 3;
    while (*p) {
        const char *eol = strchr(p, '\n');
        if (!eol)
            eol = p + strlen(p);
        line++;
        if (eol - p > CH_SCENE_MAX_LINE)
            return ch_error_set(err, CH_EPARSE,
                                "%s:%d: line longer than %d characters (%ld); split the value "
                                "or shorten the comment",
                                s->name, line, CH_SCENE_MAX_LINE, (long)(eol - p));
        const char *b = p;
        while (b < eol && isspace((unsigned char)*b))
            b++;
        if (b > p && b < eol && *b != ';' && *b != '#')
            return ch_error_set(err, CH_EPARSE,
                                "%s:%d: indented line (continuation lines are not part of the "
                                "scene format: remove the indentation)",
                                s->name, line);
        if (b < eol && *b == '[') {
            const char *close = memchr(b, ']', (size_t)(eol - b));
            if (close) {
                if (trim_copy(section, sizeof section, b + 1, close) >= sizeof section)
                    return long_name(s, line, "section", section, err);
                if (!push(s, section, "", line))
                    return CH_ENOMEM;
            }
        } else if (b < eol && *b != ';' && *b != '#' && b == p) {
            const char *sep = b;
            while (sep < eol && *sep != '=' && *sep != ':')
                sep++;
            if (sep < eol) {
                char key[NAME_LEN];
                if (trim_copy(key, sizeof key, b, sep) >= sizeof key)
                    return long_name(s, line, "key", key, err);
                if (!push(s, section, key, line))
                    return CH_ENOMEM;
            }
        }
        p = *eol ? eol + 1 : eol;
    }
    return CH_OK;
}

typedef struct parse_state {
    ch_scene_text *s;
    ch_error *err;
    ch_status status;
} parse_state;

static int handler(void *user, const char *section, const char *key, const char *value)
{
    parse_state *ps = user;
    if (ps->status)
        return 0;
    ch_scene_text *s = ps->s;
    scene_entry *e = find(s, section, key);
    if (e && e->value) {
        ps->status = ch_scene_text_fail(s, ps->err, CH_EPARSE, section, key, "given twice");
        return 0;
    }
    if (!e && !(e = push(s, section, key, 0))) {
        ps->status = ch_error_set(ps->err, CH_ENOMEM, "%s: out of memory", s->name);
        return 0;
    }
    if (!(e->value = dup_string(value))) {
        ps->status = ch_error_set(ps->err, CH_ENOMEM, "%s: out of memory", s->name);
        return 0;
    }
    return 1;
}

void ch_scene_text_free(ch_scene_text *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->n; i++)
        ch_free(s->entries[i].value);
    ch_free(s->entries);
    ch_free(s);
}

ch_status ch_scene_text_parse(const char *text, const char *name, ch_scene_text **out,
                              ch_error *err)
{
    if (!text || !out)
        return ch_error_set(err, CH_ENULL, "scene text or output is NULL");
    *out = NULL;
    if (!name)
        name = "<scene>";
    ch_scene_text *s = ch_calloc(1, sizeof *s);
    if (!s)
        return ch_error_set(err, CH_ENOMEM, "out of memory reading %s", name);
    snprintf(s->name, sizeof s->name, "%s", name);
    ch_status scanned = scan_lines(s, text, err);
    if (scanned) {
        ch_scene_text_free(s);
        return scanned == CH_ENOMEM
                   ? ch_error_set(err, CH_ENOMEM, "out of memory reading %s", name)
                   : scanned;
    }
    parse_state ps = {s, err, CH_OK};
    int rc = ini_parse_string(text, handler, &ps);
    if (!ps.status && rc > 0)
        ps.status = ch_error_set(err, CH_EPARSE,
                                 "%s:%d: malformed line (expected [section] or key = value)",
                                 name, rc);
    /* keys the first pass saw that inih did not read (it is the authority on syntax) */
    int kept = 0;
    for (int i = 0; i < s->n; i++) {
        if (s->entries[i].key[0] && !s->entries[i].value)
            continue;
        s->entries[kept++] = s->entries[i];
    }
    s->n = kept;
    for (int i = 0; i < s->n && !ps.status; i++)
        if (s->entries[i].section[0] == '\0')
            ps.status = ch_error_set(err, CH_EPARSE, "%s:%d: key '%s' outside any section",
                                     name, s->entries[i].line, s->entries[i].key);
    if (ps.status) {
        ch_scene_text_free(s);
        return ps.status;
    }
    *out = s;
    return CH_OK;
}

ch_status ch_scene_text_load(const char *path, ch_scene_text **out, ch_error *err)
{
    if (!path || !out)
        return ch_error_set(err, CH_ENULL, "scene path or output is NULL");
    *out = NULL;
    struct stat sb;
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
        return ch_error_set(err, CH_EIO, "%s: is a directory, not a scene file", path);
    FILE *f = fopen(path, "rb");
    if (!f)
        return ch_error_set(err, CH_EIO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 4096, len = 0;
    char *buf = ch_alloc(cap);
    ch_status st = buf ? CH_OK : CH_ENOMEM;
    while (!st) {
        if (len + 1 >= cap) {
            if (cap > (1u << 24)) {
                st = ch_error_set(err, CH_EIO, "%s: larger than 16 MiB", path);
                break;
            }
            char *nb = ch_alloc(cap * 2);
            if (!nb) {
                st = CH_ENOMEM;
                break;
            }
            memcpy(nb, buf, len);
            ch_free(buf);
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - 1 - len, f);
        len += got;
        if (got == 0) {
            if (ferror(f))
                st = ch_error_set(err, CH_EIO, "%s: read error: %s", path, strerror(errno));
            break;
        }
    }
    fclose(f);
    if (st == CH_ENOMEM)
        ch_error_set(err, CH_ENOMEM, "%s: out of memory", path);
    if (!st) {
        buf[len] = '\0';
        if (strlen(buf) != len)
            st = ch_error_set(err, CH_EPARSE, "%s: contains a NUL byte", path);
        else
            st = ch_scene_text_parse(buf, path, out, err);
    }
    ch_free(buf);
    return st;
}

ch_status ch_scene_text_copy(const ch_scene_text *src, ch_scene_text **out, ch_error *err)
{
    if (!src || !out)
        return ch_error_set(err, CH_ENULL, "scene or output is NULL");
    *out = NULL;
    ch_scene_text *s = ch_calloc(1, sizeof *s);
    if (!s)
        return ch_error_set(err, CH_ENOMEM, "out of memory copying %s", src->name);
    memcpy(s->name, src->name, sizeof s->name);
    for (int i = 0; i < src->n; i++) {
        const scene_entry *e = &src->entries[i];
        scene_entry *d = push(s, e->section, e->key, e->line);
        if (!d || (e->value && !(d->value = dup_string(e->value)))) {
            ch_scene_text_free(s);
            return ch_error_set(err, CH_ENOMEM, "out of memory copying %s", src->name);
        }
    }
    *out = s;
    return CH_OK;
}

ch_status ch_scene_text_put(ch_scene_text *s, const char *section, const char *key,
                            const char *value, ch_error *err)
{
    char *v = dup_string(value);
    if (!v)
        return ch_error_set(err, CH_ENOMEM, "out of memory");
    if (!find(s, section, NULL) && !push(s, section, "", 0)) {
        ch_free(v);
        return ch_error_set(err, CH_ENOMEM, "out of memory");
    }
    scene_entry *e = find(s, section, key);
    if (!e && !(e = push(s, section, key, 0))) {
        ch_free(v);
        return ch_error_set(err, CH_ENOMEM, "out of memory");
    }
    ch_free(e->value);
    e->value = v;
    e->line = 0;
    return CH_OK;
}

int ch_scene_text_count(const ch_scene_text *s) { return s ? s->n : 0; }

void ch_scene_text_entry(const ch_scene_text *s, int i, const char **section, const char **key,
                         int *line)
{
    *section = s->entries[i].section;
    *key = s->entries[i].key;
    *line = s->entries[i].line;
}

const char *ch_scene_text_name(const ch_scene_text *s) { return s ? s->name : ""; }

const char *ch_scene_text_model(const ch_scene_text *s)
{
    const char *v = ch_scene_text_value(s, "model", "type");
    return v ? v : "rigid_body";
}

int ch_scene_text_has(const ch_scene_text *s, const char *section, const char *key)
{
    return find(s, section, key) != NULL;
}

const char *ch_scene_text_value(const ch_scene_text *s, const char *section, const char *key)
{
    const scene_entry *e = key && key[0] ? find(s, section, key) : NULL;
    return e ? e->value : NULL;
}

int ch_scene_text_line(const ch_scene_text *s, const char *section, const char *key)
{
    const scene_entry *e = key && key[0] ? find(s, section, key) : NULL;
    if (!e)
        e = find(s, section, "");
    return e ? e->line : 0;
}

static ch_status vfail(const ch_scene_text *s, ch_error *err, ch_status st, const char *section,
                       const char *key, const char *fmt, va_list ap)
{
    char reason[224];
    vsnprintf(reason, sizeof reason, fmt, ap);
    const int line = ch_scene_text_line(s, section, key);
    const char *name = ch_scene_text_name(s);
    char where[300];
    if (line > 0)
        snprintf(where, sizeof where, "%s:%d", name, line);
    else if (key && key[0] && ch_scene_text_value(s, section, key))
        snprintf(where, sizeof where, "%s (override %s.%s)", name, section, key);
    else
        snprintf(where, sizeof where, "%s", name);
    if (key && key[0])
        ch_error_set(err, st, "%s: [%s] %s: %s", where, section, key, reason);
    else
        ch_error_set(err, st, "%s: [%s]: %s", where, section, reason);
    if (err)
        snprintf(err->field, sizeof err->field, "%s%s%s", section, key && key[0] ? "." : "",
                 key ? key : "");
    return st;
}

ch_status ch_scene_text_fail(const ch_scene_text *s, ch_error *err, ch_status st,
                             const char *section, const char *key, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(s, err, st, section, key, fmt, ap);
    va_end(ap);
    return st;
}

ch_status ch_scene_text_locate(const ch_scene_text *s, ch_error *err)
{
    if (!err)
        return CH_EINVAL;
    ch_status st = err->status;
    char message[sizeof err->message];
    memcpy(message, err->message, sizeof message);
    const char *dot = strchr(err->field, '.');
    if (err->field[0]) {
        char section[sizeof err->field];
        char key[sizeof err->field] = "";
        if (dot) {
            trim_copy(section, sizeof section, err->field, dot);
            trim_copy(key, sizeof key, dot + 1, dot + strlen(dot));
        } else {
            trim_copy(section, sizeof section, err->field, err->field + strlen(err->field));
        }
        return ch_scene_text_fail(s, err, st, section, key, "%s", message);
    }
    ch_error_set(err, st, "%s: %s", ch_scene_text_name(s), message);
    return st;
}

/* Exactly `count` finite numbers separated by blanks or commas. */
static int parse_numbers(const char *value, int count, double *out)
{
    const char *p = value;
    for (int i = 0; i < count; i++) {
        while (isspace((unsigned char)*p) || *p == ',')
            p++;
        if (!*p)
            return 0;
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(v))
            return 0;
        out[i] = v;
        p = end;
    }
    while (isspace((unsigned char)*p) || *p == ',')
        p++;
    return *p == '\0';
}

ch_status ch_scene_text_numbers(const ch_scene_text *s, const char *section, const char *key,
                                int count, double *out, ch_error *err)
{
    const char *v = ch_scene_text_value(s, section, key);
    if (!v)
        return CH_OK;
    double tmp[CH_MAX_N];
    if (count < 1 || count > CH_MAX_N)
        return ch_error_set(err, CH_EDIM, "count %d out of range", count);
    if (!parse_numbers(v, count, tmp)) {
        if (count == 1)
            return ch_scene_text_fail(s, err, CH_EPARSE, section, key,
                                      "'%s' is not a finite number", v);
        return ch_scene_text_fail(s, err, CH_EPARSE, section, key,
                                  "'%s' is not %d finite numbers", v, count);
    }
    memcpy(out, tmp, (size_t)count * sizeof *out);
    return CH_OK;
}

ch_status ch_scene_text_bool(const ch_scene_text *s, const char *section, const char *key,
                             int *out, ch_error *err)
{
    const char *v = ch_scene_text_value(s, section, key);
    if (!v)
        return CH_OK;
    if (!strcmp(v, "true") || !strcmp(v, "yes") || !strcmp(v, "1"))
        *out = 1;
    else if (!strcmp(v, "false") || !strcmp(v, "no") || !strcmp(v, "0"))
        *out = 0;
    else
        return ch_scene_text_fail(s, err, CH_EPARSE, section, key, "'%s' is not true or false",
                                  v);
    return CH_OK;
}

ch_status ch_scene_text_run_settings(const ch_scene_text *s, ch_run_settings *run,
                                     ch_error *err)
{
    static const char *const sec = "integrator";
    memset(run, 0, sizeof *run);
    snprintf(run->method, sizeof run->method, "rk4");
    run->step = 0.01;
    run->duration = 10.0;
    run->output_every = 10;
    const char *m = ch_scene_text_value(s, sec, "method");
    if (m) {
        if (!ch_method_find(m))
            return ch_scene_text_fail(s, err, CH_ENOMETHOD, sec, "method",
                                      "unknown method '%s' (`chetayev methods` lists them)", m);
        snprintf(run->method, sizeof run->method, "%s", m);
    }
    ch_status st = ch_scene_text_numbers(s, sec, "step", 1, &run->step, err);
    if (!st)
        st = ch_scene_text_numbers(s, sec, "duration", 1, &run->duration, err);
    if (st)
        return st;
    const char *ev = ch_scene_text_value(s, sec, "output_every");
    if (ev) {
        double v;
        if (!parse_numbers(ev, 1, &v) || v < 1 || v > 1e15 || v != floor(v))
            return ch_scene_text_fail(s, err, CH_EPARSE, sec, "output_every",
                                      "'%s' is not a whole number >= 1", ev);
        run->output_every = (long)v;
    }
    if (!(run->step > 0.0))
        return ch_scene_text_fail(s, err, CH_ESTEP, sec, "step", "step must be positive");
    if (!(run->duration >= 0.0))
        return ch_scene_text_fail(s, err, CH_EPARSE, sec, "duration",
                                  "duration must not be negative");
    return CH_OK;
}
