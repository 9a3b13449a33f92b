/* Scene files: INI read with inih. inih reports the line of a rejected key but not the line
 * of every key, and calls no handler for a section without keys, so a first pass over the
 * text records where each section and key stands: every message then names file:line. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "chetayev/method.h"
#include "chetayev/quaternion.h"
#include "chetayev/scene.h"
#include "internal.h"

#define SCENE_MAX_ENTRIES 128
#define SCENE_NAME_LEN 48

/* The sections of a scene (DESIGN.md sec. 5). */
enum {
    SEC_BODY,
    SEC_GRAVITY,
    SEC_ROTATING,
    SEC_ACCELERATING,
    SEC_INITIAL,
    SEC_INTEGRATOR,
    SEC_COUNT
};
static const char *const section_names[SEC_COUNT] = {
    "body", "gravity", "rotating_frame", "accelerating_frame", "initial", "integrator"};

/* Where a section or key stands in the text. */
typedef struct scene_entry {
    char section[SCENE_NAME_LEN];
    char key[SCENE_NAME_LEN]; /* "" for the section header itself */
    int line;
    int used; /* set by the handler: a key seen twice is an error */
} scene_entry;

typedef struct scene_parse {
    ch_scene *scene;
    const char *name;
    ch_error *err;
    ch_status status;
    scene_entry entries[SCENE_MAX_ENTRIES];
    int n_entries;
    int section_seen[SEC_COUNT];
} scene_parse;

static int section_index(const char *s)
{
    for (int i = 0; i < SEC_COUNT; i++)
        if (strcmp(s, section_names[i]) == 0)
            return i;
    return -1;
}

static void trim_copy(char *dst, size_t len, const char *begin, const char *end)
{
    while (begin < end && isspace((unsigned char)*begin))
        begin++;
    while (end > begin && isspace((unsigned char)end[-1]))
        end--;
    size_t n = (size_t)(end - begin);
    if (n >= len)
        n = len - 1;
    memcpy(dst, begin, n);
    dst[n] = '\0';
}

/* First pass: the line of each section header and each key (inih's syntax: ';' and '#'
 * start comment lines, '=' or ':' separates a key, '[' opens a section). Also rejects, naming
 * the line, what inih would misread: a line longer than its buffer (the rest would be read as
 * a line of its own), an indented line (read as the continuation of the previous value), and
 * more entries than this table holds (duplicates past it would go unseen). A UTF-8 byte-order
 * mark at the start is skipped, as inih skips it. */
static ch_status scan_lines(scene_parse *p, const char *text)
{
    char section[SCENE_NAME_LEN] = "";
    int line = 0;
    const char *s = text;
    if ((unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF)
        s += 3;
    while (*s) {
        const char *eol = strchr(s, '\n');
        if (!eol)
            eol = s + strlen(s);
        line++;
        /* inih reads at most INI_MAX_LINE - 1 bytes with the newline */
        if (eol - s > INI_MAX_LINE - 2)
            return ch_error_set(p->err, CH_EPARSE, "%s:%d: line longer than %d characters",
                                p->name, line, INI_MAX_LINE - 2);
        const char *b = s;
        while (b < eol && isspace((unsigned char)*b))
            b++;
        if (b > s && b < eol && *b != ';' && *b != '#')
            return ch_error_set(p->err, CH_EPARSE,
                                "%s:%d: indented line (continuation lines are not part of the "
                                "scene format: remove the indentation)",
                                p->name, line);
        if (b < eol && *b != ';' && *b != '#' && p->n_entries == SCENE_MAX_ENTRIES)
            return ch_error_set(p->err, CH_EPARSE, "%s:%d: more than %d section headers and keys",
                                p->name, line, SCENE_MAX_ENTRIES);
        if (b < eol && *b == '[') {
            const char *close = memchr(b, ']', (size_t)(eol - b));
            if (close) {
                trim_copy(section, sizeof section, b + 1, close);
                if (p->n_entries < SCENE_MAX_ENTRIES) {
                    scene_entry *e = &p->entries[p->n_entries++];
                    memcpy(e->section, section, sizeof section);
                    e->key[0] = '\0';
                    e->line = line;
                }
            }
        } else if (b < eol && *b != ';' && *b != '#' && b == s) {
            const char *sep = b;
            while (sep < eol && *sep != '=' && *sep != ':')
                sep++;
            if (sep < eol && p->n_entries < SCENE_MAX_ENTRIES) {
                scene_entry *e = &p->entries[p->n_entries++];
                memcpy(e->section, section, sizeof section);
                trim_copy(e->key, sizeof e->key, b, sep);
                e->line = line;
            }
        }
        s = *eol ? eol + 1 : eol;
    }
    return CH_OK;
}

static scene_entry *find_entry(scene_parse *p, const char *section, const char *key)
{
    for (int i = 0; i < p->n_entries; i++)
        if (strcmp(p->entries[i].section, section) == 0 && strcmp(p->entries[i].key, key) == 0)
            return &p->entries[i];
    return NULL;
}

static int entry_line(scene_parse *p, const char *section, const char *key)
{
    scene_entry *e = find_entry(p, section, key);
    if (!e)
        e = find_entry(p, section, "");
    return e ? e->line : 0;
}

/* Records the first error only: "file:line: [section] key: reason". */
static int fail(scene_parse *p, ch_status st, const char *section, const char *key,
                const char *fmt, const char *detail)
{
    if (p->status)
        return 0;
    char reason[160];
    snprintf(reason, sizeof reason, fmt, detail ? detail : "");
    int line = entry_line(p, section, key);
    if (key && key[0])
        ch_error_set(p->err, st, "%s:%d: [%s] %s: %s", p->name, line, section, key, reason);
    else
        ch_error_set(p->err, st, "%s:%d: [%s]: %s", p->name, line, section, reason);
    p->status = st;
    return 0;
}

/* Exactly `count` finite numbers separated by blanks or commas. */
static int parse_numbers(const char *value, int count, double *out)
{
    const char *s = value;
    for (int i = 0; i < count; i++) {
        while (isspace((unsigned char)*s) || *s == ',')
            s++;
        if (!*s)
            return 0;
        char *end;
        errno = 0;
        double v = strtod(s, &end);
        if (end == s || errno == ERANGE || !isfinite(v))
            return 0;
        out[i] = v;
        s = end;
    }
    while (isspace((unsigned char)*s) || *s == ',')
        s++;
    return *s == '\0';
}

/* true/false (also yes/no, 1/0); -1 for anything else. */
static int parse_bool(const char *v)
{
    if (!strcmp(v, "true") || !strcmp(v, "yes") || !strcmp(v, "1"))
        return 1;
    if (!strcmp(v, "false") || !strcmp(v, "no") || !strcmp(v, "0"))
        return 0;
    return -1;
}

static int handler(void *user, const char *section, const char *key, const char *value)
{
    scene_parse *p = user;
    ch_scene *sc = p->scene;
    if (p->status)
        return 0;
    int sec = section_index(section);
    if (sec < 0)
        return 1; /* reported once per section after parsing, with its header line */
    scene_entry *e = find_entry(p, section, key);
    if (e) {
        if (e->used)
            return fail(p, CH_EPARSE, section, key, "given twice%s", "");
        e->used = 1;
    }
#define NUMBERS(cnt, dst)                                                                     \
    do {                                                                                      \
        if (!parse_numbers(value, (cnt), (dst)))                                             \
            return fail(p, CH_EPARSE, section, key,                                          \
                        (cnt) == 1 ? "'%s' is not a finite number"                          \
                                   : "'%s' is not " #cnt " finite numbers",                   \
                        value);                                                               \
        return 1;                                                                             \
    } while (0)
    switch (sec) {
    case SEC_BODY:
        if (!strcmp(key, "inertia"))
            NUMBERS(3, sc->body.inertia);
        if (!strcmp(key, "mass"))
            NUMBERS(1, &sc->body.mass);
        if (!strcmp(key, "center_of_mass"))
            NUMBERS(3, sc->body.center_of_mass);
        if (!strcmp(key, "allow_nonphysical_inertia")) {
            int b = parse_bool(value);
            if (b < 0)
                return fail(p, CH_EPARSE, section, key, "'%s' is not true or false", value);
            sc->body.allow_nonphysical_inertia = b;
            return 1;
        }
        break;
    case SEC_GRAVITY:
        if (!strcmp(key, "g"))
            NUMBERS(1, &sc->body.g);
        break;
    case SEC_ROTATING:
        if (!strcmp(key, "omega"))
            NUMBERS(3, sc->frames.rotating.omega);
        if (!strcmp(key, "angular_acceleration"))
            NUMBERS(3, sc->frames.rotating.angular_acceleration);
        break;
    case SEC_ACCELERATING:
        if (!strcmp(key, "acceleration"))
            NUMBERS(3, sc->frames.accelerating.acceleration);
        if (!strcmp(key, "amplitude"))
            NUMBERS(1, &sc->frames.accelerating.amplitude);
        if (!strcmp(key, "frequency"))
            NUMBERS(1, &sc->frames.accelerating.frequency);
        if (!strcmp(key, "axis"))
            NUMBERS(3, sc->frames.accelerating.axis);
        if (!strcmp(key, "velocity"))
            NUMBERS(3, sc->frames.accelerating.velocity);
        if (!strcmp(key, "gauge")) {
            int b = parse_bool(value);
            if (b < 0)
                return fail(p, CH_EPARSE, section, key, "'%s' is not true or false", value);
            sc->frames.accelerating.gauge = b;
            return 1;
        }
        break;
    case SEC_INITIAL:
        if (!strcmp(key, "quaternion"))
            NUMBERS(4, sc->quaternion);
        if (!strcmp(key, "angular_velocity"))
            NUMBERS(3, sc->angular_velocity);
        break;
    case SEC_INTEGRATOR:
        if (!strcmp(key, "method")) {
            if (!ch_method_find(value))
                return fail(p, CH_ENOMETHOD, section, key,
                            "unknown method '%s' (`chetayev methods` lists them)", value);
            snprintf(sc->method, sizeof sc->method, "%s", value);
            return 1;
        }
        if (!strcmp(key, "step"))
            NUMBERS(1, &sc->step);
        if (!strcmp(key, "duration"))
            NUMBERS(1, &sc->duration);
        if (!strcmp(key, "output_every")) {
            double v;
            if (!parse_numbers(value, 1, &v) || v < 1 || v > 1e15 || v != floor(v))
                return fail(p, CH_EPARSE, section, key, "'%s' is not a whole number >= 1",
                            value);
            sc->output_every = (long)v;
            return 1;
        }
        break;
    default:
        break;
    }
#undef NUMBERS
    return fail(p, CH_EPARSE, section, key, "unknown key%s", "");
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* The frame sections' rules, each reported at the line of the key concerned. */
static void check_frames(scene_parse *p, const ch_rb_frames *f)
{
    static const char *const rot = "rotating_frame", *const acc = "accelerating_frame";
    if (f->rotating.enabled) {
        const double *w = f->rotating.omega, *al = f->rotating.angular_acceleration;
        double c[3] = {w[1] * al[2] - w[2] * al[1], w[2] * al[0] - w[0] * al[2],
                       w[0] * al[1] - w[1] * al[0]};
        if (!find_entry(p, rot, "omega"))
            fail(p, CH_EPARSE, rot, "", "missing key 'omega'%s", "");
        else if (norm3(w) == 0.0 && norm3(al) == 0.0)
            fail(p, CH_EINVAL, rot, "omega",
                 "omega and angular_acceleration are both zero: the frame does not turn "
                 "(leave the section out for an inertial frame)%s",
                 "");
        /* the slack 1e-12 admits parallel vectors written to about 15 digits */
        else if (norm3(c) > 1e-12 * norm3(w) * norm3(al))
            fail(p, CH_EINVAL, rot, "angular_acceleration",
                 "not along omega: the frame turns about a fixed axis%s", "");
    }
    if (f->accelerating.enabled) {
        const ch_rb_accelerating_frame *a = &f->accelerating;
        const int amplitude = find_entry(p, acc, "amplitude") != NULL;
        if (!amplitude && !find_entry(p, acc, "acceleration"))
            fail(p, CH_EPARSE, acc, "",
                 "needs 'acceleration' (constant w0) or 'amplitude' and 'frequency' "
                 "(harmonic w0)%s",
                 "");
        else if (amplitude && !find_entry(p, acc, "frequency"))
            fail(p, CH_EPARSE, acc, "amplitude", "needs 'frequency' as well%s", "");
        else if (!amplitude && find_entry(p, acc, "frequency"))
            fail(p, CH_EPARSE, acc, "frequency", "is only used with 'amplitude'%s", "");
        else if (!amplitude && find_entry(p, acc, "axis"))
            fail(p, CH_EPARSE, acc, "axis", "is only used with 'amplitude'%s", "");
        else if (amplitude && !(a->frequency > 0.0))
            fail(p, CH_EINVAL, acc, "frequency", "must be positive (rad per unit time)%s", "");
        else if (amplitude && norm3(a->axis) == 0.0)
            fail(p, CH_EINVAL, acc, "axis", "is the zero vector%s", "");
        else if (!a->gauge && find_entry(p, acc, "velocity"))
            fail(p, CH_EPARSE, acc, "velocity", "is only used with gauge = true%s", "");
    }
}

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
    snprintf(sc->method, sizeof sc->method, "rk4");
    sc->step = 0.01;
    sc->duration = 10.0;
    sc->output_every = 10;
}

ch_status ch_scene_parse(const char *text, const char *name, ch_scene *out, ch_error *err)
{
    if (!text || !out)
        return ch_error_set(err, CH_ENULL, "scene text or output is NULL");
    if (!name)
        name = "<scene>";
    scene_parse *p = ch_calloc(1, sizeof *p);
    if (!p)
        return ch_error_set(err, CH_ENOMEM, "out of memory reading %s", name);
    ch_scene sc;
    scene_file_defaults(&sc);
    p->scene = &sc;
    p->name = name;
    p->err = err;
    p->status = scan_lines(p, text);

    int rc = p->status ? 0 : ini_parse_string(text, handler, p);
    if (!p->status && rc > 0) {
        ch_error_set(err, CH_EPARSE, "%s:%d: malformed line (expected [section] or key = value)",
                     name, rc);
        p->status = CH_EPARSE;
    }
    /* Sections: unknown ones are errors, never ignored. */
    for (int i = 0; i < p->n_entries && !p->status; i++) {
        scene_entry *e = &p->entries[i];
        if (e->key[0] == '\0') {
            if (section_index(e->section) < 0) {
                fail(p, CH_EPARSE, e->section, "", "unknown section%s", "");
            } else {
                p->section_seen[section_index(e->section)] = 1;
            }
        } else if (e->section[0] == '\0') {
            ch_error_set(err, CH_EPARSE, "%s:%d: key '%s' outside any section", name, e->line,
                         e->key);
            p->status = CH_EPARSE;
        }
    }
    if (!p->status && !p->section_seen[SEC_BODY]) {
        ch_error_set(err, CH_EPARSE, "%s: missing section [body]", name);
        p->status = CH_EPARSE;
    }
    if (!p->status && !find_entry(p, "body", "inertia"))
        fail(p, CH_EPARSE, "body", "", "missing key 'inertia'%s", "");
    sc.body.gravity = p->section_seen[SEC_GRAVITY];
    sc.frames.rotating.enabled = p->section_seen[SEC_ROTATING];
    sc.frames.accelerating.enabled = p->section_seen[SEC_ACCELERATING];
    if (!p->status)
        check_frames(p, &sc.frames);

    /* Semantic checks, each at the line of its key. */
    if (!p->status) {
        ch_rigid_body_params bp = sc.body;
        ch_error e2;
        ch_status st = CH_OK;
        for (int i = 0; i < 3 && !st; i++)
            if (!(bp.inertia[i] > 0.0))
                st = CH_EINERTIA;
        if (!st) {
            ch_rigid_body *rb = ch_alloc(sizeof *rb);
            if (!rb)
                st = ch_error_set(&e2, CH_ENOMEM, "out of memory");
            else
                st = ch_rigid_body_init(rb, &bp, &e2);
            ch_free(rb);
        } else {
            ch_error_set(&e2, st, "moments of inertia must be positive");
        }
        if (st) {
            const char *key = st == CH_EINERTIA ? "inertia" : "mass";
            fail(p, st, "body", key, "%s", e2.message);
        }
    }
    if (!p->status) {
        /* far from unit size, q is first divided by its largest component, so that |q|^2
         * neither overflows (components of 1e300) nor underflows (1e-200) on the way */
        double big = 0.0;
        for (int i = 0; i < 4; i++)
            big = fabs(sc.quaternion[i]) > big ? fabs(sc.quaternion[i]) : big;
        if (!(big > 0.0)) {
            fail(p, CH_EZEROQUAT, "initial", "quaternion", "the quaternion is zero%s", "");
        } else {
            const double n2 = ch_quat_norm2(sc.quaternion);
            const int scaled = !(n2 > 1e-280 && n2 < 1e280);
            double q[4];
            for (int i = 0; i < 4; i++)
                q[i] = scaled ? sc.quaternion[i] / big : sc.quaternion[i];
            const double nrm = sqrt(ch_quat_norm2(q));
            sc.normalisation = scaled ? big * nrm : nrm;
            /* always rescaled; reported when it was not unit to the library's 1e-12 */
            sc.normalised = fabs(n2 - 1.0) > 1e-12;
            for (int i = 0; i < 4; i++)
                sc.quaternion[i] = q[i] / nrm;
        }
    }
    if (!p->status && !(sc.step > 0.0))
        fail(p, CH_ESTEP, "integrator", "step", "step must be positive%s", "");
    if (!p->status && !(sc.duration >= 0.0))
        fail(p, CH_EPARSE, "integrator", "duration", "duration must not be negative%s", "");

    ch_status st = p->status;
    ch_free(p);
    if (st)
        return st;
    *out = sc;
    return CH_OK;
}

ch_status ch_scene_load(const char *path, ch_scene *scene, ch_error *err)
{
    if (!path || !scene)
        return ch_error_set(err, CH_ENULL, "scene path or output is NULL");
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
                st = ch_error_set(err, CH_EIO, "%s: read error", path);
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
            st = ch_scene_parse(buf, path, scene, err);
    }
    ch_free(buf);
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
