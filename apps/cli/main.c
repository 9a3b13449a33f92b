/* The `chetayev` program: run a scene, list methods (and the subcommands later issues add).
 * The library never prints; this program does, and turns statuses into exit codes. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chetayev/chetayev.h"
#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: chetayev COMMAND [options]\n"
            "\n"
            "commands:\n"
            "  run [SCENE]     integrate a scene (built-in default heavy top without SCENE) and\n"
            "                  write CSV: t,lambda0..3,p,q,r,energy,area,norm_error\n"
            "      --method NAME  --step H  --duration T  --every N  --out FILE\n"
            "  methods [NAME]  list the methods (name, order, stages, properties), or one method\n"
            "                  in full: what it preserves, what it needs, its reference\n"
            "  check SCENE     build a scene's model, self-check it, list its effects and\n"
            "                  which invariants it keeps\n"
            "  bench [SCENE...] [--long] [--smoke] [--out DIR]\n"
            "                  work-precision and invariant drift of every method and the peers\n"
            "  sweep SCENE --vary SECTION.KEY=LO:HI:N [--vary ...] [--measure NAME ...]\n"
            "                  a grid of scenes on all cores (and MPI ranks): one CSV row per cell\n"
            "  section SCENE --plane COLUMN=VALUE [--vary ...] [--plot COLUMN,COLUMN]\n"
            "                  Poincare sections: the crossings of a plane, CSV and scatter plot\n"
            "  --help          this text\n"
            "  --version       the version\n");
}

int ch_cli_parse_double(const char *flag, const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = s ? strtod(s, &end) : 0.0;
    if (!s || end == s || *end || errno == ERANGE || !isfinite(v)) {
        fprintf(stderr, "chetayev: %s needs a finite number, got '%s'\n", flag, s ? s : "");
        return 0;
    }
    *out = v;
    return 1;
}

typedef struct csv_out {
    FILE *f;
    const ch_rigid_body *rb;
} csv_out;

static int write_row(void *ctx, double t, const double *x, const double *y)
{
    csv_out *o = ctx;
    double inv[CH_RB_MAX_INVARIANTS], omega[3];
    ch_system_invariants(&o->rb->system, t, x, y, inv);
    ch_rigid_body_omega(o->rb, t, x, y, omega);
    fprintf(o->f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, x[0],
            x[1], x[2], x[3], omega[0], omega[1], omega[2], inv[CH_RB_ENERGY], inv[CH_RB_AREA],
            inv[CH_RB_NORM]);
    return ferror(o->f) ? 1 : 0;
}

static int cmd_run(int argc, char **argv)
{
    const char *scene_path = NULL, *out_path = NULL, *method = NULL;
    double step = NAN, duration = NAN, every = NAN;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--method") && v) {
            method = v;
            i++;
        } else if (!strcmp(a, "--out") && v) {
            out_path = v;
            i++;
        } else if (!strcmp(a, "--step") && v) {
            if (!ch_cli_parse_double(a, v, &step))
                return 2;
            i++;
        } else if (!strcmp(a, "--duration") && v) {
            if (!ch_cli_parse_double(a, v, &duration))
                return 2;
            i++;
        } else if (!strcmp(a, "--every") && v) {
            if (!ch_cli_parse_double(a, v, &every))
                return 2;
            i++;
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "chetayev run: unknown option or missing value: %s\n", a);
            return 2;
        } else if (!scene_path) {
            scene_path = a;
        } else {
            fprintf(stderr, "chetayev run: more than one scene given (%s)\n", a);
            return 2;
        }
    }
    ch_scene sc;
    ch_error err = {0, ""};
    if (scene_path) {
        if (ch_scene_load(scene_path, &sc, &err)) {
            fprintf(stderr, "chetayev: %s\n", err.message);
            return 1;
        }
        if (sc.normalised)
            fprintf(stderr, "chetayev: %s: quaternion had norm %.17g; normalised on load\n",
                    scene_path, sc.normalisation);
    } else {
        ch_scene_default(&sc);
    }
    if (method)
        snprintf(sc.method, sizeof sc.method, "%s", method);
    if (!isnan(step)) {
        if (!(step > 0.0)) {
            fprintf(stderr, "chetayev: --step must be positive, got %g\n", step);
            return 2;
        }
        sc.step = step;
    }
    if (!isnan(duration)) {
        if (!(duration >= 0.0)) {
            fprintf(stderr, "chetayev: --duration must not be negative, got %g\n", duration);
            return 2;
        }
        sc.duration = duration;
    }
    if (!isnan(every)) {
        if (!(every >= 1.0) || every != floor(every) || every > 1e15) {
            fprintf(stderr, "chetayev: --every needs a whole number >= 1, got %g\n", every);
            return 2;
        }
        sc.output_every = (long)every;
    }

    ch_rigid_body *rb = malloc(sizeof *rb);
    if (!rb) {
        fprintf(stderr, "chetayev: out of memory\n");
        return 1;
    }
    double x[4], y[3];
    ch_stepper *st = NULL;
    int rc = 1;
    if (ch_rigid_body_init_in_frame(rb, &sc.body, &sc.frames, &err) ||
        ch_rigid_body_state(rb, sc.quaternion, sc.angular_velocity, x, y, &err) ||
        ch_stepper_create_by_name(sc.method, &rb->system, &st, &err)) {
        fprintf(stderr, "chetayev: %s%s%s\n", scene_path ? scene_path : "", scene_path ? ": " : "",
                err.message);
        free(rb);
        return 1;
    }
    FILE *f = stdout;
    if (out_path && !(f = fopen(out_path, "w"))) {
        fprintf(stderr, "chetayev: cannot write %s: %s\n", out_path, strerror(errno));
        goto done;
    }
    fprintf(f, "t,lambda0,lambda1,lambda2,lambda3,p,q,r,energy,area,norm_error\n");
    csv_out o = {f, rb};
    ch_observer obs = {write_row, &o, sc.output_every};
    double t = 0.0;
    ch_status s = ch_integrate(st, &t, sc.duration, sc.step, x, y, &obs);
    if (s) {
        fprintf(stderr, "chetayev: %s: %s\n", ch_status_string(s), ch_stepper_message(st));
    } else if (ferror(f)) {
        fprintf(stderr, "chetayev: write error\n");
    } else {
        rc = 0;
    }
    if (f != stdout && fclose(f) && rc == 0) {
        fprintf(stderr, "chetayev: cannot close %s\n", out_path);
        rc = 1;
    }
done:
    ch_stepper_destroy(st);
    free(rb);
    return rc;
}

static void print_needs(unsigned needs)
{
    static const struct {
        unsigned bit;
        const char *name;
    } names[] = {{CH_NEED_EXP_ACTION, "exp action"},
                 {CH_NEED_CONSTANT_STRUCTURE, "constant structure coefficients"},
                 {CH_NEED_MECHANICAL, "mechanical split"},
                 {CH_NEED_PIECES, "Hamiltonian pieces with exact flows"},
                 {CH_NEED_CONSTRAINTS, "constraint residuals"},
                 {CH_NEED_PROJECTION, "projection onto the constraints"}};
    int any = 0;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (needs & names[i].bit)
            printf("%s%s", any++ ? ", " : "", names[i].name);
    printf("%s\n", any ? "" : "nothing beyond the Chetayev equations");
}

static int cmd_methods(int argc, char **argv)
{
    if (argc > 1) {
        fprintf(stderr, "chetayev methods: takes at most one method name\n");
        return 2;
    }
    if (argc == 1) {
        const ch_method *m = ch_method_find(argv[0]);
        if (!m) {
            fprintf(stderr, "chetayev: unknown method '%s'\n", argv[0]);
            return 1;
        }
        char flags[160];
        printf("name:       %s\nsummary:    %s\norder:      %d\nstages:     %d\n", m->name,
               m->summary, m->order, m->stages);
        printf("properties: %s\nneeds:      ", ch_method_flags_string(m->flags, flags,
                                                                     sizeof flags));
        print_needs(m->needs);
        printf("reference:  %s\n", m->reference);
        return 0;
    }
    printf("%-24s %5s %6s  %-56s %s\n", "name", "order", "stages", "properties", "summary");
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        char flags[160];
        ch_method_flags_string(m->flags, flags, sizeof flags);
        printf("%-24s %5d %6d  %-56s %s\n", m->name, m->order, m->stages, flags, m->summary);
    }
    return 0;
}

static const ch_cli_command commands[] = {
    {"run", cmd_run},
    {"methods", cmd_methods},
    CH_CLI_EXTRA_COMMANDS};

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("chetayev %s\n", CHETAYEV_VERSION);
        return 0;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (commands[i].name && !strcmp(argv[1], commands[i].name))
            return commands[i].fn(argc - 2, argv + 2);
    fprintf(stderr, "chetayev: unknown command '%s' (try --help)\n", argv[1]);
    return 2;
}
