/* Private to the program: parameter sweeps and Poincare sections over a Cartesian grid of
 * scenes (sweep.c, section.c), the scene adapter (sweep_scene.c) and the parallel cell runner
 * with its output in cell order (sweep_run.c). */
#ifndef CH_SWEEP_H
#define CH_SWEEP_H

#include <stdio.h>

#include "chetayev/chetayev.h"

#define SW_MAX_AXES 6
#define SW_MAX_COLUMNS (CH_MODEL_MAX_COLUMNS + 4)
#define SW_MAX_VALUES 96
#define SW_MESSAGE 320

/* ---- the scene adapter (sweep_scene.c): the one place that knows how scenes are read ---- */

/* One varied key: SECTION.KEY or SECTION.KEY[i] (a component of a vector value). */
typedef struct sw_axis {
    char section[48];
    char key[48];
    int component; /* -1: the whole value */
    double lo, hi;
    long n;
    char name[100]; /* as written: section.key or section.key[i] */
} sw_axis;

typedef struct sw_scene sw_scene;

/* Reads the scene file once (messages name the path). */
ch_status sw_scene_load(const char *path, sw_scene **out, ch_error *err);
void sw_scene_free(sw_scene *s);

/* Builds the scene with axis j set to values[j] (n_axes of them) and, when energy is finite,
 * the initial momenta scaled so that H* = energy (a mechanical model only). */
ch_status sw_scene_build(const sw_scene *s, const sw_axis *axes, int n_axes,
                         const double *values, double energy, ch_model_instance *inst,
                         ch_error *err);

/* Whether the axis names a key the scene's model reads (the override applies): CH_EINVAL with
 * "--vary NAME: ..." otherwise. */
ch_status sw_scene_check_axis(const sw_scene *s, const sw_axis *a, ch_error *err);

/* The columns a row has: the model's, then derived ones (gamma1..3 and tilt, the angle of the
 * body's third axis from the vertical, for models whose state columns include a unit
 * quaternion lambda0..3). Returns the count, names into names[SW_MAX_COLUMNS]. */
int sw_columns(const ch_model_instance *inst, const char **names);

/* The row (sw_columns values) at a state; non-zero on failure. */
int sw_row(const ch_model_instance *inst, double t, const double *x, const double *y,
           double *values);

/* ---- the grid and its runner (sweep_run.c) ---------------------------------------------- */

/* Parses "SECTION.KEY=LO:HI:N" (or SECTION.KEY[i]=...) for flag --vary; prints the error
 * naming the flag and returns 0 on failure. */
int sw_parse_axis(const char *flag, const char *text, sw_axis *axis);

/* Options shared by sweep and section. */
typedef struct sw_options {
    const char *scene;
    sw_axis axes[SW_MAX_AXES];
    int n_axes;
    const char *method;
    double step, duration, energy; /* NAN: the scene's (energy: unchanged) */
    int threads;                   /* 0: OpenMP's default */
    const char *out;               /* directory, or NULL: CSV to stdout */
    double max_cells;
    double progress; /* --progress S: progress lines after S seconds (NAN: 3) */
} sw_options;

/* Parses one common option at argv[*i] (advancing *i past its value); 1 when consumed, 0 when
 * not a common option, -1 on a bad value (message printed). */
int sw_parse_common(const char *cmd, int argc, char **argv, int *i, sw_options *o);

/* Number of cells of the grid (1 without axes), and the values of cell c. */
double sw_cell_count(const sw_options *o);
void sw_cell_values(const sw_options *o, long cell, double *values);

/* What a cell's run leaves for the writer: fixed part plus `n_extra` doubles (crossings). */
typedef struct sw_cell {
    int status;
    unsigned long steps;
    char message[SW_MESSAGE];
    int n_values;
    double values[SW_MAX_VALUES];
    long n_extra;
    double *extra;
} sw_cell;

/* Runs cells 0 .. count-1 of an ensemble in parallel (the ranks of MPI, then OpenMP threads
 * within each), collect(ctx, cell, result, acc, out) turning each member's result into its
 * sw_cell. On rank 0 every cell ends up in cells[] (in cell order); on other ranks cells is
 * untouched. Progress lines go to stderr on rank 0 for runs longer than a few seconds. */
typedef struct sw_runner {
    const ch_ensemble *ensemble;
    size_t acc_size;
    void (*acc_init)(void *ctx, long cell, void *acc);
    void (*collect)(void *ctx, long cell, const ch_member_result *r, void *acc, sw_cell *out);
    void (*acc_free)(void *ctx, void *acc);
    void *ctx;
    int threads;
    const char *label; /* "sweep" or "section", for progress and the summary */
    double progress_after; /* seconds before the first progress line */
} sw_runner;

/* Returns 0 on success; fills the summary figures. */
typedef struct sw_summary {
    long cells, failed;
    double seconds;
    int ranks, threads;
} sw_summary;
int sw_run(const sw_runner *run, sw_cell *cells, sw_summary *summary);

/* MPI (when built with it and launched by mpirun): rank and size, init and finalize. */
void sw_mpi_init(int *argc, char ***argv);
void sw_mpi_finalize(void);
int sw_mpi_rank(void);
int sw_mpi_size(void);

/* The summary line ("... 2 ranks x 1 thread") to f. */
void sw_print_summary(FILE *f, const char *label, const sw_summary *s);

/* Writes a CSV field with quotes when needed. */
void sw_csv_text(FILE *f, const char *s);

/* Opens DIR/name for writing (creating DIR); prints the error and returns NULL on failure. */
FILE *sw_open_out(const char *dir, const char *name, char *path, size_t len);

/* Non-zero when gnuplot is on PATH. */
int sw_have_gnuplot(void);

/* Runs gnuplot on DIR/script in DIR (message on failure). */
void sw_gnuplot(const char *label, const char *dir, const char *script);

/* A non-option argument (the scene) of command cmd; 0 with a message for an unknown option or
 * a second scene. */
int sw_parse_positional(const char *cmd, const char *arg, sw_options *o);

/* The summary line to stderr and, with out, to out/timing.txt. */
void sw_report(const char *label, const char *out, const sw_summary *s);

/* The sweep and section commands. */
int ch_cli_sweep(int argc, char **argv);
int ch_cli_section(int argc, char **argv);

#endif
