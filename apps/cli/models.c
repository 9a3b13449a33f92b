/* `chetayev models [NAME]`: the registered models, or one model's scene keys, from the model
 * descriptors (the program knows no model by name). */
#include <stdio.h>
#include <string.h>

#include "chetayev/chetayev.h"
#include "cli.h"

/* One key a line, the docs in one column whatever the section's length. */
static void print_keys(const ch_model_key *k)
{
    for (; k && k->section; k++) {
        char name[128];
        snprintf(name, sizeof name, "[%s] %s", k->section, k->key);
        printf("  %-40s %s\n", name, k->doc);
    }
}

int ch_cli_models(int argc, char **argv)
{
    if (argc > 1) {
        fprintf(stderr, "chetayev models: takes at most one model name\n");
        return 2;
    }
    if (argc == 0) {
        for (int i = 0; i < ch_model_count(); i++)
            printf("%-20s %s\n", ch_model_at(i)->name, ch_model_at(i)->summary);
        return 0;
    }
    const ch_model *m = ch_model_find(argv[0]);
    if (!m) {
        fprintf(stderr, "chetayev: unknown model '%s' (`chetayev models` lists them)\n", argv[0]);
        return 1;
    }
    printf("model:    %s\nsummary:  %s\nrequired:", m->name, m->summary);
    for (const char *const *r = m->required_sections; r && *r; r++)
        printf(" [%s]", *r);
    printf("\nkeys ([model] type and [integrator] are every model's):\n");
    print_keys(m->keys);
    for (const ch_model_key *const *t = m->key_tables; t && *t; t++)
        print_keys(*t);
    printf("reference solution: %s\n", m->reference ? "for some instances (see its page)" : "none");
    return 0;
}
