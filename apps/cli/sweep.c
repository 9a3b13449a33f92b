/* `chetayev sweep SCENE --vary SECTION.KEY=LO:HI:N ...`: the Cartesian grid of scenes, one CSV
 * row per cell in cell order (the varied values, status, steps, the drift of each invariant the
 * scene's exact motion keeps, the measures asked for), and a gnuplot heat map for two keys. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sweep_cells.h"

#define MAX_MEASURES 16

typedef enum measure_kind { M_MAX, M_MIN, M_MEGNO, M_FINAL } measure_kind;

typedef struct measure {
    measure_kind kind;
    int column; /* for M_MAX / M_MIN */
} measure;

typedef struct sweep_ctx {
    sw_grid grid;
    measure measures[MAX_MEASURES];
    int n_measures;
    int need_rows;
    int n_values; /* values per cell after status and steps */
} sweep_ctx;

/* Per cell: what the observer reduces into (this cell's only). */
typedef struct sweep_acc {
    int started;
    int inv_index[16]; /* the cell's invariant index of each of the grid's kept ones, or -1 */
    double inv0[16], inv_drift[16];
    double extreme[MAX_MEASURES];
    double final_row[SW_MAX_COLUMNS];
    int have_final;
} sweep_acc;

static int observe(void *ctx, long cell, const ch_member *m, void *accp, double t,
                   const double *x, const double *y)
{
    (void)cell;
    const sweep_ctx *c = ctx;
    const sw_grid *g = &c->grid;
    sweep_acc *acc = accp;
    const ch_model_instance *inst = m->model;
    const ch_system *sys = m->sys;
    double inv[CH_RB_MAX_INVARIANTS > 16 ? CH_RB_MAX_INVARIANTS : 16];
    if (sys->n_invariants > 0 && sys->n_invariants <= 16 &&
        ch_system_invariants(sys, t, x, y, inv))
        return 1;
    if (!acc->started) {
        for (int i = 0; i < g->n_invariants; i++) {
            acc->inv_index[i] = -1;
            for (int s = 0; s < sys->n_invariants && s < 16; s++)
                if (!strcmp(sys->invariant_names[s], g->invariants[i]))
                    acc->inv_index[i] = s;
            if (acc->inv_index[i] >= 0)
                acc->inv0[i] = inv[acc->inv_index[i]];
        }
    }
    for (int i = 0; i < g->n_invariants; i++)
        if (acc->inv_index[i] >= 0)
            acc->inv_drift[i] =
                fmax(acc->inv_drift[i], fabs(inv[acc->inv_index[i]] - acc->inv0[i]));
    const int final = t == m->t0 + g->duration;
    if (c->need_rows || final) {
        double row[SW_MAX_COLUMNS];
        if (sw_row(inst, t, x, y, row))
            return 1;
        for (int j = 0; j < c->n_measures; j++) {
            const measure *ms = &c->measures[j];
            if (ms->kind == M_MAX)
                acc->extreme[j] = acc->started ? fmax(acc->extreme[j], row[ms->column])
                                               : row[ms->column];
            else if (ms->kind == M_MIN)
                acc->extreme[j] = acc->started ? fmin(acc->extreme[j], row[ms->column])
                                               : row[ms->column];
        }
        if (final) {
            memcpy(acc->final_row, row, sizeof row);
            acc->have_final = 1;
        }
    }
    acc->started = 1;
    return 0;
}

static void put(sw_cell *out, double v)
{
    if (out->n_values < SW_MAX_VALUES)
        out->values[out->n_values++] = v;
}

static void collect(void *ctx, long cell, const ch_member_result *r, void *accp, sw_cell *out)
{
    (void)cell;
    const sweep_ctx *c = ctx;
    const sw_grid *g = &c->grid;
    const sweep_acc *acc = accp;
    out->status = r->status;
    out->steps = r->steps;
    snprintf(out->message, sizeof out->message, "%s", r->message);
    for (int i = 0; i < g->n_invariants; i++)
        put(out, acc->started && acc->inv_index[i] >= 0 ? acc->inv_drift[i] : NAN);
    for (int j = 0; j < c->n_measures; j++) {
        const measure *ms = &c->measures[j];
        if (ms->kind == M_MAX || ms->kind == M_MIN) {
            put(out, acc->started ? acc->extreme[j] : NAN);
        } else if (ms->kind == M_MEGNO) {
            put(out, r->has_megno && !r->status ? r->megno.Y : NAN);
            put(out, r->has_megno && !r->status ? r->megno.mean_Y : NAN);
            put(out, r->has_megno && !r->status ? r->megno.lyapunov : NAN);
        } else {
            put(out, acc->started ? r->t : NAN);
            for (int i = 0; i < g->n_columns; i++)
                put(out, acc->have_final ? acc->final_row[i] : NAN);
        }
    }
}

static int find_column(const sw_grid *g, const char *name)
{
    for (int i = 0; i < g->n_columns; i++)
        if (!strcmp(g->columns[i], name))
            return i;
    return -1;
}

/* max:COL, min:COL, max_tilt (max:tilt), megno, final. */
static int parse_measure(sweep_ctx *c, const char *name)
{
    const sw_grid *g = &c->grid;
    if (c->n_measures == MAX_MEASURES) {
        fprintf(stderr, "chetayev sweep: --measure: at most %d measures\n", MAX_MEASURES);
        return 0;
    }
    measure *m = &c->measures[c->n_measures];
    if (!strcmp(name, "max_tilt"))
        name = "max:tilt";
    if (!strncmp(name, "max:", 4) || !strncmp(name, "min:", 4)) {
        m->kind = name[1] == 'a' ? M_MAX : M_MIN;
        m->column = find_column(g, name + 4);
        if (m->column < 0) {
            fprintf(stderr, "chetayev sweep: --measure %s: the scene's model has no column '%s' "
                            "(it has:",
                    name, name + 4);
            for (int i = 0; i < g->n_columns; i++)
                fprintf(stderr, " %s", g->columns[i]);
            fprintf(stderr, ")\n");
            return 0;
        }
        c->need_rows = 1;
    } else if (!strcmp(name, "megno")) {
        m->kind = M_MEGNO;
    } else if (!strcmp(name, "final")) {
        m->kind = M_FINAL;
    } else {
        fprintf(stderr, "chetayev sweep: --measure %s: unknown (max:COLUMN, min:COLUMN, "
                        "max_tilt, megno, final)\n",
                name);
        return 0;
    }
    c->n_measures++;
    return 1;
}

static void write_header(FILE *f, const sweep_ctx *c)
{
    const sw_grid *g = &c->grid;
    for (int j = 0; j < g->o->n_axes; j++)
        fprintf(f, "%s,", g->o->axes[j].name);
    fprintf(f, "status,steps");
    for (int i = 0; i < g->n_invariants; i++)
        fprintf(f, ",drift_%s", g->invariants[i]);
    for (int j = 0; j < c->n_measures; j++) {
        const measure *m = &c->measures[j];
        if (m->kind == M_MAX || m->kind == M_MIN)
            fprintf(f, ",%s_%s", m->kind == M_MAX ? "max" : "min", g->columns[m->column]);
        else if (m->kind == M_MEGNO)
            fprintf(f, ",megno,mean_megno,lyapunov");
        else {
            fprintf(f, ",final_t");
            for (int i = 0; i < g->n_columns; i++)
                fprintf(f, ",final_%s", g->columns[i]);
        }
    }
    fprintf(f, ",message\n");
}

static void write_cell(FILE *f, const sweep_ctx *c, long cell, const sw_cell *s)
{
    sw_grid_write_values(f, &c->grid, cell);
    fprintf(f, "%s,%lu", s->status ? ch_status_string(s->status) : "ok", s->steps);
    for (int i = 0; i < s->n_values; i++) {
        if (isnan(s->values[i]))
            fputc(',', f);
        else
            fprintf(f, ",%.17g", s->values[i]);
    }
    fputc(',', f);
    sw_csv_text(f, s->message);
    fputc('\n', f);
}

/* The heat map of the first measure's first value over the two varied keys. */
static void heat_map(const sweep_ctx *c, const char *dir, const char *z)
{
    const sw_grid *g = &c->grid;
    char path[4096];
    FILE *f = sw_open_out(dir, "heatmap.gp", path, sizeof path);
    if (!f)
        return;
    /* column of z: after the axes, status, steps and the drifts */
    int zc = g->o->n_axes + 2 + g->n_invariants + 1;
    if (c->measures[0].kind == M_MEGNO) {
        zc++; /* <Y>, the averaged indicator, not Y itself */
        z = "mean_megno";
    }
    fprintf(f,
            "set terminal svg size 720,560 dynamic\nset output 'heatmap.svg'\n"
            "set datafile separator ','\nset xlabel '%s' noenhanced\nset ylabel '%s' noenhanced\n"
            "set cblabel '%s' noenhanced\nset title '%s' noenhanced\n"
            "set palette rgb 33,13,10\nunset key\n"
            "plot 'sweep.csv' skip 1 using 1:2:%d with image failsafe\n",
            g->o->axes[0].name, g->o->axes[1].name, z, g->o->scene, zc);
    fclose(f);
    sw_gnuplot("sweep", dir, "heatmap.gp");
}

static void usage(void)
{
    fprintf(stderr,
            "usage: chetayev sweep SCENE --vary SECTION.KEY=LO:HI:N [--vary ...]\n"
            "       [--measure max:COL|min:COL|max_tilt|megno|final ...] [--energy E]\n"
            "       [--method NAME] [--step H] [--duration T] [--threads N] [--out DIR]\n"
            "       [--max-cells N] [--progress SECONDS]\n");
}

int ch_cli_sweep(int argc, char **argv)
{
    sw_mpi_init(&argc, &argv);
    const int rank = sw_mpi_rank();
    int rc = 2;
    static sweep_ctx c;
    memset(&c, 0, sizeof c);
    sw_options o = {0};
    o.step = o.duration = o.energy = o.progress = NAN;
    const char *measures[MAX_MEASURES];
    int n_meas = 0;
    for (int i = 0; i < argc; i++) {
        int r = sw_parse_common("sweep", argc, argv, &i, &o);
        if (r < 0)
            goto out;
        if (r)
            continue;
        if (!strcmp(argv[i], "--measure") && i + 1 < argc) {
            if (n_meas == MAX_MEASURES) {
                fprintf(stderr, "chetayev sweep: --measure: at most %d\n", MAX_MEASURES);
                goto out;
            }
            measures[n_meas++] = argv[++i];
        } else if (!sw_parse_positional("sweep", argv[i], &o)) {
            goto out;
        }
    }
    if (!o.scene || o.n_axes == 0) {
        if (rank == 0) {
            fprintf(stderr, "chetayev sweep: %s\n",
                    o.scene ? "--vary is required" : "a SCENE is required");
            usage();
        }
        goto out;
    }
    if (!sw_grid_prepare("sweep", &o, &c.grid))
        goto out;
    if (n_meas == 0)
        measures[n_meas++] = "final";
    for (int j = 0; j < n_meas; j++)
        if (!parse_measure(&c, measures[j]))
            goto free_grid;
    int megno = 0;
    for (int j = 0; j < c.n_measures; j++)
        megno |= c.measures[j].kind == M_MEGNO;
    ch_ensemble e = {.count = c.grid.count, .method = c.grid.method, .step = c.grid.step,
                     .duration = c.grid.duration, .build = sw_grid_build,
                     .release = sw_grid_release, .observe = observe, .megno = megno,
                     .ctx = &c.grid};
    /* the callbacks see the sweep's context (its first member is the grid) */
    e.ctx = &c;
    ch_error err = {0, ""};
    if (ch_ensemble_validate(&e, &err)) {
        fprintf(stderr, "chetayev sweep: %s\n", err.message);
        goto free_grid;
    }
    sw_cell *cells = calloc((size_t)c.grid.count, sizeof *cells);
    if (!cells) {
        fprintf(stderr, "chetayev sweep: out of memory for %ld cells\n", c.grid.count);
        goto free_grid;
    }
    sw_runner run = {&e, sizeof(sweep_acc), NULL, collect, NULL, &c, o.threads, "sweep",
                     isnan(o.progress) ? 3.0 : o.progress};
    sw_summary sum;
    rc = 1;
    if (sw_run(&run, cells, &sum)) {
        fprintf(stderr, "chetayev sweep: gathering the results failed\n");
        goto free_cells;
    }
    rc = 0;
    if (rank == 0) {
        char path[4096];
        FILE *f = o.out ? sw_open_out(o.out, "sweep.csv", path, sizeof path) : stdout;
        if (!f) {
            rc = 1;
            goto free_cells;
        }
        write_header(f, &c);
        for (long i = 0; i < c.grid.count; i++)
            write_cell(f, &c, i, &cells[i]);
        if (ferror(f) || (f != stdout && fclose(f))) {
            fprintf(stderr, "chetayev sweep: write error\n");
            rc = 1;
        }
        sw_report("sweep", o.out, &sum);
        if (o.out) {
            if (o.n_axes == 2 && c.n_measures > 0 && c.measures[0].kind != M_FINAL &&
                sw_have_gnuplot())
                heat_map(&c, o.out, measures[0]);
        }
    }
free_cells:
    free(cells);
free_grid:
    sw_grid_free(&c.grid);
out:
    sw_mpi_finalize();
    return rc;
}
