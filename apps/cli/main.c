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
            "  run [SCENE]     integrate a scene of any model (built-in default heavy top\n"
            "                  without SCENE) and write CSV: t and the model's columns\n"
            "      --method NAME  --step H  --duration T  --every N  --out FILE\n"
            "      --set SECTION.KEY=VALUE (a scene key, repeatable)  --max-output MB (200)\n"
            "  methods [NAME]  list the methods (name, order, stages, properties), or one method\n"
            "                  in full: what it preserves, what it needs, its reference\n"
            "  models [NAME]   list the models ([model] type = NAME), or one model's scene keys\n"
            "  check SCENE     build a scene's model, self-check it, list its effects and\n"
            "                  which invariants it keeps\n"
            "  bench [SCENE...] [--long] [--smoke] [--out DIR] [--progress S] [--no-builtin]\n"
            "        [--markdown FILE] [--note TEXT]\n"
            "                  work-precision and invariant drift of every method and the peers\n"
            "  sweep SCENE --vary SECTION.KEY=LO:HI:N [--vary ...] [--measure NAME ...]\n"
            "                  a grid of scenes on all cores and MPI ranks, a CSV row per cell\n"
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
                 {CH_NEED_PROJECTION, "projection onto the constraints"},
                 {CH_NEED_HAMEL_LAGRANGIAN,
                  "a Hamel system's mechanical Lagrangian (metric, square basis, "
                  "lagrangian_gradient)"}};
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
        printf("non-holonomic systems: %s\n",
               m->needs & CH_NEED_HAMEL_LAGRANGIAN
                   ? "taken (the discrete Lagrange-d'Alembert principle, docs/methods-dla.md)"
               : ch_method_takes_nonholonomic(m)
                   ? "taken (the reduced Hamel equations, docs/hamel.md)"
                   : "refused (relies on a Lie-algebra action or exact flows)");
        printf("reference:  %s\n", m->reference);
        return 0;
    }
    printf("%-28s %5s %6s  %-56s %s\n", "name", "order", "stages", "properties", "summary");
    for (int i = 0; i < ch_method_count(); i++) {
        const ch_method *m = ch_method_at(i);
        char flags[160];
        ch_method_flags_string(m->flags, flags, sizeof flags);
        printf("%-28s %5d %6d  %-56s %s\n", m->name, m->order, m->stages, flags, m->summary);
    }
    return 0;
}

static const ch_cli_command commands[] = {
    {"run", ch_cli_run},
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
