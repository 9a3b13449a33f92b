/* The grid shared by sweep and section: preparation with the input checks, and the ensemble's
 * per-cell build (one model instance per member: members share nothing mutable). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep_cells.h"

int sw_grid_prepare(const char *cmd, sw_options *o, sw_grid *g)
{
    memset(g, 0, sizeof *g);
    g->o = o;
    const int quiet = sw_mpi_rank() != 0;
    double cells = sw_cell_count(o), limit = o->max_cells > 0 ? o->max_cells : 1e6;
    if (cells > limit) {
        if (!quiet) {
            fprintf(stderr, "chetayev %s: the grid has %.0f cells (", cmd, cells);
            for (int j = 0; j < o->n_axes; j++)
                fprintf(stderr, "%s%ld", j ? " x " : "", o->axes[j].n);
            fprintf(stderr, "), more than the limit %.0f: refused before starting (raise it "
                            "with --max-cells)\n",
                    limit);
        }
        return 0;
    }
    g->count = (long)cells;
    ch_error err = {0, ""};
    if (sw_scene_load(o->scene, &g->scene, &err)) {
        if (!quiet)
            fprintf(stderr, "chetayev %s: %s\n", cmd, err.message);
        return 0;
    }
    for (int j = 0; j < o->n_axes; j++)
        if (sw_scene_check_axis(g->scene, &o->axes[j], &err)) {
            if (!quiet)
                fprintf(stderr, "chetayev %s: %s\n", cmd, err.message);
            sw_grid_free(g);
            return 0;
        }
    ch_model_instance base;
    if (sw_scene_build(g->scene, NULL, 0, NULL, o->energy, &base, &err)) {
        if (!quiet)
            fprintf(stderr, "chetayev %s: %s\n", cmd, err.message);
        sw_grid_free(g);
        return 0;
    }
    g->method = ch_method_find(o->method ? o->method : base.run.method);
    g->step = isnan(o->step) ? base.run.step : o->step;
    g->duration = isnan(o->duration) ? base.run.duration : o->duration;
    const char *names[SW_MAX_COLUMNS];
    g->n_columns = sw_columns(&base, names);
    for (int i = 0; i < g->n_columns; i++)
        snprintf(g->columns[i], sizeof g->columns[i], "%s", names[i]);
    const ch_system *sys = base.system;
    for (int i = 0; i < sys->n_invariants && g->n_invariants < 16; i++)
        if (ch_model_invariant_kept(&base, i, NULL, 0) == CH_MODEL_KEPT)
            snprintf(g->invariants[g->n_invariants++], 48, "%s", sys->invariant_names[i]);
    ch_model_instance_free(&base);
    if (!g->method) {
        if (!quiet)
            fprintf(stderr, "chetayev %s: the scene's method is unknown\n", cmd);
        sw_grid_free(g);
        return 0;
    }
    return 1;
}

void sw_grid_free(sw_grid *g)
{
    sw_scene_free(g->scene);
    g->scene = NULL;
}

ch_status sw_grid_build(void *ctx, long cell, ch_member *m, ch_error *err)
{
    const sw_grid *g = ctx;
    double values[SW_MAX_AXES];
    sw_cell_values(g->o, cell, values);
    ch_model_instance *inst = malloc(sizeof *inst);
    if (!inst) {
        snprintf(err->message, sizeof err->message, "out of memory");
        return err->status = CH_ENOMEM;
    }
    ch_status st = sw_scene_build(g->scene, g->o->axes, g->o->n_axes, values, g->o->energy,
                                  inst, err);
    if (st) {
        free(inst);
        return st;
    }
    m->model = inst;
    m->sys = inst->system;
    m->t0 = inst->t0;
    memcpy(m->x, inst->x0, sizeof(double) * (size_t)inst->system->n);
    memcpy(m->y, inst->y0, sizeof(double) * (size_t)inst->system->k);
    return CH_OK;
}

void sw_grid_release(void *ctx, long cell, ch_member *m)
{
    (void)ctx, (void)cell;
    ch_model_instance *inst = m->model;
    if (inst) {
        ch_model_instance_free(inst);
        free(inst);
    }
    m->model = NULL;
}

void sw_grid_write_values(FILE *f, const sw_grid *g, long cell)
{
    double values[SW_MAX_AXES];
    sw_cell_values(g->o, cell, values);
    for (int j = 0; j < g->o->n_axes; j++)
        fprintf(f, "%.17g,", values[j]);
}
