/* `chetayev run [SCENE]`: integrate any model's scene and write its CSV (t and the model's
 * columns). Input that cannot give a sensible run is refused before it starts, naming the flag
 * or key: a step count beyond the driver's range, an output larger than --max-output. A run
 * written to --out goes to a temporary file in the same directory, renamed on success, so a
 * failed run leaves no partial file behind. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "chetayev/chetayev.h"
#include "cli.h"

/* The driver's largest step count (ch_integrate refuses more, src/core/stepper.c). */
#define RUN_MAX_STEPS 9.0e15
/* Default cap on the CSV written, in MB: a run beyond it is usually a mistyped duration. */
#define RUN_DEFAULT_MAX_MB 200.0
#define RUN_MAX_OVERRIDES 64

typedef struct csv_out {
    FILE *f;
    const ch_model_instance *inst;
    int failed; /* a row could not be formed or written: the observer stopped the run */
} csv_out;

static int write_row(void *ctx, double t, const double *x, const double *y)
{
    csv_out *o = ctx;
    double v[CH_MODEL_MAX_COLUMNS];
    if (ch_model_row(o->inst, t, x, y, v))
        return o->failed = 1;
    fprintf(o->f, "%.17g", t);
    for (int i = 0; i < o->inst->n_columns; i++)
        fprintf(o->f, ",%.17g", v[i]);
    fputc('\n', o->f);
    if (ferror(o->f))
        o->failed = 1;
    return o->failed;
}

/* A row as "%.17g" of every column: at most 24 characters a value and a separator. */
static double estimated_bytes(const ch_model_instance *inst, double rows)
{
    return rows * 25.0 * (double)(inst->n_columns + 1);
}

typedef struct run_options {
    const char *scene, *out, *method;
    double step, duration, every, max_mb;
    const char *overrides[RUN_MAX_OVERRIDES];
    int n_overrides;
} run_options;

static int parse_options(int argc, char **argv, run_options *o)
{
    memset(o, 0, sizeof *o);
    o->step = o->duration = o->every = NAN;
    o->max_mb = RUN_DEFAULT_MAX_MB;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        double *num = !strcmp(a, "--step")         ? &o->step
                      : !strcmp(a, "--duration")   ? &o->duration
                      : !strcmp(a, "--every")      ? &o->every
                      : !strcmp(a, "--max-output") ? &o->max_mb
                                                   : NULL;
        if (num && v) {
            if (!ch_cli_parse_double(a, v, num))
                return 0;
            i++;
        } else if (!strcmp(a, "--method") && v) {
            o->method = argv[++i];
        } else if (!strcmp(a, "--out") && v) {
            o->out = argv[++i];
        } else if (!strcmp(a, "--set") && v) {
            if (o->n_overrides == RUN_MAX_OVERRIDES) {
                fprintf(stderr, "chetayev run: more than %d --set\n", RUN_MAX_OVERRIDES);
                return 0;
            }
            o->overrides[o->n_overrides++] = argv[++i];
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "chetayev run: unknown option or missing value: %s\n", a);
            return 0;
        } else if (!o->scene) {
            o->scene = a;
        } else {
            fprintf(stderr, "chetayev run: more than one scene given (%s)\n", a);
            return 0;
        }
    }
    return 1;
}

/* The flags over the scene's [integrator]; 0 (with a message) for a bad value. */
static int apply_flags(const run_options *o, ch_run_settings *run)
{
    if (o->method)
        snprintf(run->method, sizeof run->method, "%s", o->method);
    if (!isnan(o->step)) {
        if (!(o->step > 0.0)) {
            fprintf(stderr, "chetayev: --step must be positive, got %g\n", o->step);
            return 0;
        }
        run->step = o->step;
    }
    if (!isnan(o->duration)) {
        if (!(o->duration >= 0.0)) {
            fprintf(stderr, "chetayev: --duration must not be negative, got %g\n", o->duration);
            return 0;
        }
        run->duration = o->duration;
    }
    if (!isnan(o->every)) {
        if (!(o->every >= 1.0) || o->every != floor(o->every) || o->every > 1e15) {
            fprintf(stderr, "chetayev: --every needs a whole number >= 1, got %g\n", o->every);
            return 0;
        }
        run->output_every = (long)o->every;
    }
    if (!(o->max_mb > 0.0)) {
        fprintf(stderr, "chetayev: --max-output needs a positive size in MB, got %g\n",
                o->max_mb);
        return 0;
    }
    return 1;
}

/* Refuses, before the first step, a run the driver cannot count or whose CSV would exceed
 * the cap; says which value is the cause and how to change it. */
static int feasible(const run_options *o, const ch_model_instance *inst)
{
    const ch_run_settings *r = &inst->run;
    const char *dur = !isnan(o->duration) ? "--duration" : "[integrator] duration";
    const char *stp = !isnan(o->step) ? "--step" : "[integrator] step";
    const double steps = ceil(r->duration / r->step);
    if (!(steps <= RUN_MAX_STEPS)) {
        fprintf(stderr,
                "chetayev: %s %g with %s %g is %.3g steps, more than the %.3g the driver can "
                "count: shorten %s or lengthen %s\n",
                dur, r->duration, stp, r->step, steps, RUN_MAX_STEPS, dur, stp);
        return 0;
    }
    const double rows = floor(steps / (double)r->output_every) + 2.0;
    const double mb = estimated_bytes(inst, rows) / 1e6;
    if (mb > o->max_mb) {
        fprintf(stderr,
                "chetayev: the CSV would be about %.3g MB (%.3g rows of %d columns from %s %g, "
                "%s %g, every %ld), more than the limit of %g MB: raise it with --max-output "
                "MB, write fewer rows with --every N, or shorten %s\n",
                mb, rows, inst->n_columns + 1, dur, r->duration, stp, r->step, r->output_every,
                o->max_mb, dur);
        return 0;
    }
    return 1;
}

/* A temporary file beside path (same directory: rename is atomic), with the mode a plain
 * fopen would give. */
static FILE *open_temporary(const char *path, char *tmp, size_t len)
{
    struct stat sb;
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)) {
        fprintf(stderr, "chetayev: --out %s is a directory; give a file name\n", path);
        return NULL;
    }
    if ((size_t)snprintf(tmp, len, "%s.tmp.XXXXXX", path) >= len) {
        fprintf(stderr, "chetayev: --out %s: path too long\n", path);
        return NULL;
    }
    int fd = mkstemp(tmp);
    if (fd < 0) {
        fprintf(stderr, "chetayev: cannot write %s: %s\n", path, strerror(errno));
        return NULL;
    }
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    FILE *f = fdopen(fd, "w");
    if (!f) {
        fprintf(stderr, "chetayev: cannot write %s: %s\n", path, strerror(errno));
        close(fd);
        unlink(tmp);
    }
    return f;
}

static int build(const run_options *o, ch_model_instance *inst)
{
    ch_error err = {0, "", ""};
    if (!o->scene && o->n_overrides) {
        fprintf(stderr, "chetayev: --set needs a scene file\n");
        return 0;
    }
    ch_status st = o->scene ? ch_model_load(o->scene, o->overrides, o->n_overrides, inst, &err)
                            : ch_model_default(NULL, inst, &err);
    if (st) {
        fprintf(stderr, "chetayev: %s\n", err.message);
        return 0;
    }
    if (inst->notice[0])
        fprintf(stderr, "chetayev: %s\n", inst->notice);
    return 1;
}

int ch_cli_run(int argc, char **argv)
{
    run_options o;
    if (!parse_options(argc, argv, &o))
        return 2;
    ch_model_instance inst;
    if (!build(&o, &inst))
        return 1;
    if (!apply_flags(&o, &inst.run) || !feasible(&o, &inst)) {
        ch_model_instance_free(&inst);
        return 2;
    }
    ch_error err = {0, "", ""};
    ch_stepper *st = NULL;
    if (ch_stepper_create_by_name(inst.run.method, inst.system, &st, &err)) {
        fprintf(stderr, "chetayev: %s%s%s\n", o.scene ? o.scene : "", o.scene ? ": " : "",
                err.message);
        ch_model_instance_free(&inst);
        return 1;
    }
    int rc = 1;
    char tmp[4096] = "";
    FILE *f = o.out ? open_temporary(o.out, tmp, sizeof tmp) : stdout;
    if (f) {
        fprintf(f, "t");
        for (int i = 0; i < inst.n_columns; i++)
            fprintf(f, ",%s", inst.columns[i]);
        fputc('\n', f);
        csv_out out = {f, &inst, 0};
        ch_observer obs = {write_row, &out, inst.run.output_every};
        double t = inst.t0, x[CH_MAX_N], y[CH_MAX_K];
        memcpy(x, inst.x0, sizeof x);
        memcpy(y, inst.y0, sizeof y);
        ch_status s = ch_integrate(st, &t, inst.t0 + inst.run.duration, inst.run.step, x, y,
                                   &obs);
        if (s)
            fprintf(stderr, "chetayev: %s: %s\n", ch_status_string(s), ch_stepper_message(st));
        else if (out.failed || ferror(f))
            fprintf(stderr, "chetayev: %s at t = %.17g%s%s\n",
                    ferror(f) ? "write error" : "the model could not evaluate a row", t,
                    o.out ? " on " : "", o.out ? o.out : "");
        else
            rc = 0;
        if (f != stdout) {
            if (fclose(f) && rc == 0) {
                fprintf(stderr, "chetayev: cannot close %s: %s\n", o.out, strerror(errno));
                rc = 1;
            }
            if (rc == 0 && rename(tmp, o.out)) {
                fprintf(stderr, "chetayev: cannot rename to %s: %s\n", o.out, strerror(errno));
                rc = 1;
            }
            if (rc != 0)
                unlink(tmp);
        }
    }
    ch_stepper_destroy(st);
    ch_model_instance_free(&inst);
    return rc;
}
