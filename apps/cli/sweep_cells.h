/* Private to sweep.c and section.c: what both build per cell (the member's model instance) and
 * the preparation they share (scene, axes checked, base instance, the ensemble's settings). */
#ifndef CH_SWEEP_CELLS_H
#define CH_SWEEP_CELLS_H

#include "sweep.h"

/* A prepared grid: the scene, its base instance's column names, the ensemble's settings. */
typedef struct sw_grid {
    sw_options *o;
    sw_scene *scene;
    const ch_method *method;
    double step, duration;
    int n_columns;
    char columns[SW_MAX_COLUMNS][48];
    int n_invariants; /* the invariants the base scene's exact motion keeps */
    char invariants[16][48];
    long count;
} sw_grid;

/* Loads the scene, checks every axis, builds the base instance (the scene as written, with
 * --energy) for the settings and names, refuses grids above --max-cells (default 1e6) with the
 * size. Prints the error (naming the flag) and returns 0 on failure. */
int sw_grid_prepare(const char *cmd, sw_options *o, sw_grid *g);
void sw_grid_free(sw_grid *g);

/* The ensemble's build and release over the grid (ctx: the sw_grid): a member's model is a
 * heap ch_model_instance. */
ch_status sw_grid_build(void *ctx, long cell, ch_member *m, ch_error *err);
void sw_grid_release(void *ctx, long cell, ch_member *m);

/* Writes the varied values of a cell as CSV fields (each followed by a comma). */
void sw_grid_write_values(FILE *f, const sw_grid *g, long cell);

#endif
