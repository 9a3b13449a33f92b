/* `chetayev section SCENE --plane COLUMN=VALUE[:up|down|both] [--vary ...]`: Poincare sections
 * of one or many starts (the cells of a grid), located on each step's Hermite dense output
 * (events.h): a CSV of the crossings (cell, varied values, t, the row's columns there) in cell
 * order, a CSV of the cells' status, and a gnuplot scatter plot of two columns. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sweep_cells.h"

typedef struct section_ctx {
    sw_grid grid; /* first: the grid's callbacks take this context as theirs */
    int column;
    double level;
    long max_crossings;
} section_ctx;

/* A cell's crossings: rows of 1 + n_columns doubles (t, then the columns). */
typedef struct section_acc {
    long n, cap;
    double *rows;
    int overflow, row_failed;
} section_acc;

/* A member's block: its instance and the section, the event's ctx for this member. */
typedef struct member_event {
    ch_model_instance inst;
    const section_ctx *c;
} member_event;

/* The section's g: the plane column minus its level, on the member's own instance. */

static double g_plane(void *ctx, double t, const double *x, const double *y)
{
    const member_event *me = ctx;
    double row[SW_MAX_COLUMNS];
    if (sw_row(&me->inst, t, x, y, row))
        return NAN;
    return row[me->c->column] - me->c->level;
}

static int on_crossing(void *ctx, long cell, const ch_member *m, void *accp,
                       const ch_crossing *cr)
{
    (void)cell;
    const section_ctx *c = ctx;
    section_acc *acc = accp;
    const int w = 1 + c->grid.n_columns;
    if (acc->n >= c->max_crossings) {
        acc->overflow = 1;
        return 0;
    }
    if (acc->n == acc->cap) {
        long cap = acc->cap ? 2 * acc->cap : 64;
        double *p = realloc(acc->rows, sizeof(double) * (size_t)(cap * w));
        if (!p)
            return 1;
        acc->rows = p;
        acc->cap = cap;
    }
    double *row = acc->rows + acc->n * w;
    row[0] = cr->t;
    const member_event *me = m->model;
    if (sw_row(&me->inst, cr->t, cr->x, cr->y, row + 1)) {
        acc->row_failed = 1;
        return 1;
    }
    acc->n++;
    return 0;
}

/* The grid's member, moved into a block that also serves as the member's event ctx. */
static ch_status build(void *ctx, long cell, ch_member *m, ch_error *err)
{
    section_ctx *c = ctx;
    member_event *me = calloc(1, sizeof *me);
    if (!me) {
        snprintf(err->message, sizeof err->message, "out of memory");
        return err->status = CH_ENOMEM;
    }
    ch_member tmp;
    memset(&tmp, 0, sizeof tmp);
    ch_status st = sw_grid_build(&c->grid, cell, &tmp, err);
    if (st) {
        free(me);
        return st;
    }
    /* move the instance into the member's block: its system points into inst->data, which
     * does not move, so the copy stays valid */
    me->inst = *(ch_model_instance *)tmp.model;
    free(tmp.model);
    me->c = c;
    *m = tmp;
    m->model = me;
    m->event_ctx = me;
    m->sys = me->inst.system;
    return CH_OK;
}

static void release(void *ctx, long cell, ch_member *m)
{
    (void)ctx, (void)cell;
    member_event *me = m->model;
    if (me) {
        ch_model_instance_free(&me->inst);
        free(me);
    }
    m->model = NULL;
}

static void collect(void *ctx, long cell, const ch_member_result *r, void *accp, sw_cell *out)
{
    (void)cell;
    const section_ctx *c = ctx;
    section_acc *acc = accp;
    out->status = r->status;
    out->steps = r->steps;
    snprintf(out->message, sizeof out->message, "%s%s", r->message,
             acc->overflow ? (r->message[0] ? "; crossings cut at --max-crossings"
                                            : "crossings cut at --max-crossings")
                           : "");
    out->n_values = 1;
    out->values[0] = (double)acc->n;
    out->n_extra = acc->n * (1 + c->grid.n_columns);
    out->extra = acc->rows;
    acc->rows = NULL; /* now the cell's */
}

static void acc_free(void *ctx, void *accp)
{
    (void)ctx;
    section_acc *acc = accp;
    free(acc->rows);
}

static int parse_plane(section_ctx *c, const char *spec, int *direction)
{
    char buf[160];
    snprintf(buf, sizeof buf, "%s", spec);
    char *eq = strchr(buf, '='), *colon = strrchr(buf, ':');
    *direction = 1;
    if (colon && (!eq || colon > eq)) {
        *colon = '\0';
        const char *d = colon + 1;
        if (!strcmp(d, "up"))
            *direction = 1;
        else if (!strcmp(d, "down"))
            *direction = -1;
        else if (!strcmp(d, "both"))
            *direction = 0;
        else {
            fprintf(stderr, "chetayev section: --plane %s: direction must be up, down or both\n",
                    spec);
            return 0;
        }
    }
    c->level = 0.0;
    if (eq) {
        *eq = '\0';
        char *end;
        c->level = strtod(eq + 1, &end);
        if (end == eq + 1 || *end || !isfinite(c->level)) {
            fprintf(stderr, "chetayev section: --plane %s: '%s' is not a finite number\n", spec,
                    eq + 1);
            return 0;
        }
    }
    c->column = -1;
    for (int i = 0; i < c->grid.n_columns; i++)
        if (!strcmp(c->grid.columns[i], buf))
            c->column = i;
    if (c->column < 0) {
        fprintf(stderr, "chetayev section: --plane %s: the scene's model has no column '%s' (it "
                        "has:",
                spec, buf);
        for (int i = 0; i < c->grid.n_columns; i++)
            fprintf(stderr, " %s", c->grid.columns[i]);
        fprintf(stderr, ")\n");
        return 0;
    }
    return 1;
}

static int plot_columns(const section_ctx *c, const char *spec, int *a, int *b)
{
    char buf[160];
    snprintf(buf, sizeof buf, "%s", spec);
    char *comma = strchr(buf, ',');
    if (!comma) {
        fprintf(stderr, "chetayev section: --plot %s: expected COLUMN,COLUMN\n", spec);
        return 0;
    }
    *comma = '\0';
    *a = *b = -1;
    for (int i = 0; i < c->grid.n_columns; i++) {
        if (!strcmp(c->grid.columns[i], buf))
            *a = i;
        if (!strcmp(c->grid.columns[i], comma + 1))
            *b = i;
    }
    if (*a < 0 || *b < 0) {
        fprintf(stderr, "chetayev section: --plot %s: no column '%s'\n", spec,
                *a < 0 ? buf : comma + 1);
        return 0;
    }
    return 1;
}

static void scatter(const section_ctx *c, const char *dir, int a, int b)
{
    char path[4096];
    FILE *f = sw_open_out(dir, "section.gp", path, sizeof path);
    if (!f)
        return;
    const int base = 1 + c->grid.o->n_axes + 1; /* cell, values, t */
    fprintf(f,
            "set terminal svg size 640,600 dynamic\nset output 'section.svg'\n"
            "set datafile separator ','\nset xlabel '%s' noenhanced\nset ylabel '%s' noenhanced\n"
            "set title '%s: section %s = %g' noenhanced\nunset key\nunset colorbox\n"
            "set palette rgb 33,13,10\n"
            "plot 'section.csv' skip 1 using %d:%d:1 with points pt 7 ps 0.15 palette\n",
            c->grid.columns[a], c->grid.columns[b], c->grid.o->scene,
            c->grid.columns[c->column], c->level, base + 1 + a, base + 1 + b);
    fclose(f);
    sw_gnuplot("section", dir, "section.gp");
}

int ch_cli_section(int argc, char **argv)
{
    sw_mpi_init(&argc, &argv);
    const int rank = sw_mpi_rank();
    int rc = 2;
    static section_ctx c;
    memset(&c, 0, sizeof c);
    sw_options o = {0};
    o.step = o.duration = o.energy = o.progress = NAN;
    const char *plane = NULL, *plot = NULL;
    double max_crossings = 100000;
    for (int i = 0; i < argc; i++) {
        int r = sw_parse_common("section", argc, argv, &i, &o);
        if (r < 0)
            goto out;
        if (r)
            continue;
        if (!strcmp(argv[i], "--plane") && i + 1 < argc) {
            plane = argv[++i];
        } else if (!strcmp(argv[i], "--plot") && i + 1 < argc) {
            plot = argv[++i];
        } else if (!strcmp(argv[i], "--max-crossings") && i + 1 < argc) {
            if (!ch_cli_parse_double("--max-crossings", argv[++i], &max_crossings))
                goto out;
            if (!(max_crossings >= 1) || max_crossings > 1e9) {
                fprintf(stderr, "chetayev section: --max-crossings must be 1..1e9\n");
                goto out;
            }
        } else if (!sw_parse_positional("section", argv[i], &o)) {
            goto out;
        }
    }
    if (!o.scene || !plane) {
        if (rank == 0)
            fprintf(stderr,
                    "chetayev section: %s\nusage: chetayev section SCENE --plane "
                    "COLUMN[=VALUE][:up|down|both] [--vary SECTION.KEY=LO:HI:N ...]\n"
                    "       [--plot COLUMN,COLUMN] [--energy E] [--method NAME] [--step H]\n"
                    "       [--duration T] [--threads N] [--out DIR] [--max-crossings N]\n"
                    "       [--progress SECONDS]\n",
                    o.scene ? "--plane is required" : "a SCENE is required");
        goto out;
    }
    if (!sw_grid_prepare("section", &o, &c.grid))
        goto out;
    c.max_crossings = (long)max_crossings;
    int direction, pa = -1, pb = -1;
    if (!parse_plane(&c, plane, &direction) || (plot && !plot_columns(&c, plot, &pa, &pb)))
        goto free_grid;
    ch_event ev = {g_plane, NULL, direction};
    ch_ensemble e = {.count = c.grid.count, .method = c.grid.method, .step = c.grid.step,
                     .duration = c.grid.duration, .build = build, .release = release,
                     .event = &ev, .on_crossing = on_crossing, .ctx = &c};
    sw_cell *cells = calloc((size_t)c.grid.count, sizeof *cells);
    if (!cells) {
        fprintf(stderr, "chetayev section: out of memory for %ld cells\n", c.grid.count);
        goto free_grid;
    }
    sw_runner run = {&e, sizeof(section_acc), NULL, collect, acc_free, &c, o.threads,
                     "section", isnan(o.progress) ? 3.0 : o.progress};
    sw_summary sum;
    rc = 1;
    if (sw_run(&run, cells, &sum)) {
        fprintf(stderr, "chetayev section: gathering the results failed\n");
        goto free_cells;
    }
    rc = 0;
    if (rank == 0) {
        char path[4096];
        FILE *f = o.out ? sw_open_out(o.out, "section.csv", path, sizeof path) : stdout;
        FILE *cf = o.out ? sw_open_out(o.out, "cells.csv", path, sizeof path) : NULL;
        if (!f || (o.out && !cf)) {
            rc = 1;
            goto free_cells;
        }
        fprintf(f, "cell,");
        if (cf)
            fprintf(cf, "cell,");
        for (int j = 0; j < o.n_axes; j++) {
            fprintf(f, "%s,", o.axes[j].name);
            if (cf)
                fprintf(cf, "%s,", o.axes[j].name);
        }
        fprintf(f, "t");
        for (int i = 0; i < c.grid.n_columns; i++)
            fprintf(f, ",%s", c.grid.columns[i]);
        fprintf(f, "\n");
        if (cf)
            fprintf(cf, "status,steps,crossings,message\n");
        const int w = 1 + c.grid.n_columns;
        for (long i = 0; i < c.grid.count; i++) {
            const sw_cell *s = &cells[i];
            for (long r = 0; r < s->n_extra / w; r++) {
                fprintf(f, "%ld,", i);
                sw_grid_write_values(f, &c.grid, i);
                for (int k = 0; k < w; k++)
                    fprintf(f, k ? ",%.17g" : "%.17g", s->extra[r * w + k]);
                fprintf(f, "\n");
            }
            if (cf) {
                fprintf(cf, "%ld,", i);
                sw_grid_write_values(cf, &c.grid, i);
                fprintf(cf, "%s,%lu,%.0f,", s->status ? ch_status_string(s->status) : "ok",
                        s->steps, s->values[0]);
                sw_csv_text(cf, s->message);
                fprintf(cf, "\n");
            }
            if (s->status)
                fprintf(stderr, "chetayev section: cell %ld failed: %s\n", i, s->message);
        }
        if (ferror(f) || (f != stdout && fclose(f)) || (cf && fclose(cf))) {
            fprintf(stderr, "chetayev section: write error\n");
            rc = 1;
        }
        sw_report("section", o.out, &sum);
        if (o.out) {
            if (plot && sw_have_gnuplot())
                scatter(&c, o.out, pa, pb);
        }
    }
free_cells:
    for (long i = 0; i < c.grid.count; i++)
        free(cells[i].extra);
    free(cells);
free_grid:
    sw_grid_free(&c.grid);
out:
    sw_mpi_finalize();
    return rc;
}
