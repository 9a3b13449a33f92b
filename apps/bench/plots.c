/* The plots: gnuplot data and scripts (log-log work-precision, energy against CPU time, drift
 * of each invariant against t), drawn to SVG and PNG when gnuplot is on PATH. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "report.h"

static int gnuplot_on_path(void)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    char dir[1024];
    while (*path) {
        size_t n = strcspn(path, ":");
        if (n > 0 && n < sizeof dir - 10) {
            memcpy(dir, path, n);
            snprintf(dir + n, sizeof dir - n, "/gnuplot");
            if (access(dir, X_OK) == 0)
                return 1;
        }
        path += n + (path[n] == ':');
    }
    return 0;
}

/* One curve of a plot. */
typedef struct curve {
    const char *name;
    bench_kind kind;
    int n;
    double x[BENCH_DRIFT_MAX], y[BENCH_DRIFT_MAX];
} curve;

typedef struct plot {
    int n;
    curve *c; /* room for one per solver */
} plot;

/* Writes stem.dat (one block per curve, positive finite points only) and stem.gp, which
 * draws stem.svg and stem.png on log-log axes. */
static int write_plot(const char *dir, const char *stem, const char *title, const char *xlabel,
                      const char *ylabel, const plot *P, int points, int *scripts)
{
    char path[1100];
    char name[256];
    snprintf(name, sizeof name, "%s.dat", stem);
    FILE *f = bench_open_out(dir, name, path, sizeof path);
    if (!f)
        return -1;
    int blocks = 0, *idx = calloc((size_t)P->n + 1, sizeof *idx);
    if (!idx) {
        fclose(f);
        return -1;
    }
    for (int c = 0; c < P->n; c++) {
        idx[c] = -1;
        int any = 0;
        for (int i = 0; i < P->c[c].n; i++)
            any |= P->c[c].x[i] > 0 && P->c[c].y[i] > 0 && isfinite(P->c[c].x[i]) &&
                   isfinite(P->c[c].y[i]);
        if (!any)
            continue;
        fprintf(f, "%s# %s\n", blocks ? "\n\n" : "", P->c[c].name);
        for (int i = 0; i < P->c[c].n; i++)
            if (P->c[c].x[i] > 0 && P->c[c].y[i] > 0 && isfinite(P->c[c].x[i]) &&
                isfinite(P->c[c].y[i]))
                fprintf(f, "%.6g %.6g\n", P->c[c].x[i], P->c[c].y[i]);
        idx[c] = blocks++;
    }
    if (bench_close_out(f, path) || !blocks) {
        free(idx);
        return blocks ? -1 : 0;
    }
    snprintf(name, sizeof name, "%s.gp", stem);
    if (!(f = bench_open_out(dir, name, path, sizeof path))) {
        free(idx);
        return -1;
    }
    fprintf(f, "# written by chetayev bench; run in this folder: gnuplot %s.gp\n", stem);
    fprintf(f, "set logscale xy\nset format x '10^{%%L}'\nset format y '10^{%%L}'\n"
               "set grid\nset key outside right top spacing 0.9 font ',8'\n");
    fprintf(f, "set title \"%s\" noenhanced\nset xlabel \"%s\"\nset ylabel \"%s\"\n", title,
            xlabel, ylabel);
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 0)
            fprintf(f,
                    "set terminal svg size 960,640 dynamic font 'sans,11'\nset output '%s.svg'\n",
                    stem);
        else
            fprintf(f, "set terminal pngcairo size 960,640 font 'sans,10'\nset output '%s.png'\n",
                    stem);
        fprintf(f, "plot ");
        int first = 1;
        for (int c = 0; c < P->n; c++) {
            if (idx[c] < 0)
                continue;
            /* chetayev solid, peers dashed, fused kernels dotted */
            int dt = P->c[c].kind == BENCH_CHETAYEV ? 1 : (P->c[c].kind == BENCH_PEER ? 2 : 3);
            /* ten distinct colours against thirteen point types (and three dash types) */
            static const char *const colours[10] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                    "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                                    "#bcbd22", "#17becf"};
            char style[32] = "lines";
            if (points)
                snprintf(style, sizeof style, "linespoints pt %d ps 0.6", 1 + c % 13);
            fprintf(f, "%s'%s.dat' index %d using 1:2 with %s dt %d lc rgb '%s' title '%s' "
                       "noenhanced",
                    first ? "" : ", \\\n     ", stem, idx[c], style, dt, colours[c % 10],
                    P->c[c].name);
            first = 0;
        }
        fprintf(f, "\nunset output\n");
    }
    *scripts += 1;
    free(idx);
    return bench_close_out(f, path);
}

/* Builds the plot of one quantity from a series set: x = cpu or evals, y = err or energy. */
enum { X_CPU, X_EVALS };
enum { Y_ERR, Y_ENERGY };

static void fill_wp(plot *P, const scene_bench *B, const bench_series *W, int xq, int yq)
{
    P->n = 0;
    for (int si = 0; si < B->nsolvers; si++) {
        curve *c = &P->c[P->n++];
        c->name = B->sv[si].name;
        c->kind = B->sv[si].kind;
        c->n = 0;
        for (int i = 0; i < W[si].n && c->n < BENCH_DRIFT_MAX; i++) {
            const bench_point *p = &W[si].p[i];
            double y = yq == Y_ERR ? p->err : p->energy;
            /* an error above 1 says only that the run blew up; it would crush the scale */
            if (p->r.status || !(y <= 1.0))
                continue;
            c->x[c->n] = xq == X_CPU ? p->cpu : (double)p->r.evals;
            c->y[c->n] = y;
            c->n++;
        }
    }
}

/* The drift curve of each solver: its long run with the step nearest 0.025 (tolerance nearest
 * 1e-10 for adaptive peers), so that every method is shown at one comparable setting. */
static const bench_point *drift_point(const bench_solver *sv, const bench_series *S)
{
    const double want = sv->adaptive ? 1e-10 : 0.025;
    const bench_point *best = NULL;
    for (int i = 0; i < S->n; i++) {
        const bench_point *p = &S->p[i];
        if (p->r.status || !p->drift)
            continue;
        if (!best || fabs(log(p->param / want)) < fabs(log(best->param / want)))
            best = p;
    }
    return best;
}

static void fill_drift(plot *P, const scene_bench *B, const bench_series *W, int q,
                       char names[][64])
{
    P->n = 0;
    for (int si = 0; si < B->nsolvers; si++) {
        const bench_point *p = drift_point(&B->sv[si], &W[si]);
        if (!p)
            continue;
        curve *c = &P->c[P->n];
        snprintf(names[P->n], 64, "%s %s=%.3g", B->sv[si].name, bench_param_name(&B->sv[si]),
                 p->param);
        c->name = names[P->n];
        c->kind = B->sv[si].kind;
        c->n = p->drift->n;
        for (int k = 0; k < c->n; k++) {
            c->x[k] = p->drift->t[k];
            const bench_drift *d = p->drift;
            c->y[k] = q == 0 ? d->energy[k] : (q == 1 ? d->area[k] : d->norm[k]);
        }
        P->n++;
    }
}

static int write_plots(const char *dir, scene_bench *const *S, int n, int *scripts)
{
    int most = 1;
    for (int s = 0; s < n; s++)
        most = S[s]->nsolvers > most ? S[s]->nsolvers : most;
    plot *P = malloc(sizeof *P);
    curve *curves = malloc((size_t)most * sizeof *curves);
    char(*names)[64] = malloc((size_t)most * sizeof *names);
    int rc = 0;
    if (!P || !curves || !names) {
        free(P);
        free(curves);
        free(names);
        return -1;
    }
    P->c = curves;
    char stem[160], title[300];
    for (int s = 0; s < n && !rc; s++) {
        const scene_bench *B = S[s];
        const char *sn = B->sc.name;
        fill_wp(P, B, B->shortw, X_CPU, Y_ERR);
        snprintf(stem, sizeof stem, "%s-wp-T10", sn);
        snprintf(title, sizeof title, "%s, T = 10: final-state error against CPU time", sn);
        rc |= write_plot(dir, stem, title, "CPU time [s]", "final-state error", P, 1, scripts);
        fill_wp(P, B, B->shortw, X_EVALS, Y_ERR);
        snprintf(stem, sizeof stem, "%s-wp-evals-T10", sn);
        snprintf(title, sizeof title, "%s, T = 10: final-state error against evaluations of H*",
                 sn);
        rc |= write_plot(dir, stem, title, "evaluations of H*", "final-state error", P, 1,
                         scripts);
        const bench_series *longs[2] = {B->longw, B->vlongw};
        const char *tags[2] = {"T1e4", "T1e6"};
        for (int a = 0; a < 2; a++) {
            if (!longs[a])
                continue;
            fill_wp(P, B, longs[a], X_CPU, Y_ENERGY);
            snprintf(stem, sizeof stem, "%s-energy-%s", sn, tags[a]);
            snprintf(title, sizeof title,
                     "%s, T = %g: maximum relative energy error against CPU time", sn,
                     longs[a][0].T);
            rc |= write_plot(dir, stem, title, "CPU time [s]", "max relative energy error", P, 1,
                             scripts);
            static const char *const q[3] = {"energy", "area", "norm"};
            static const char *const ql[3] = {"relative energy error", "area error |A - A0|",
                                              "| |lambda|^2 - 1 |"};
            for (int k = 0; k < 3; k++) {
                fill_drift(P, B, longs[a], k, names);
                snprintf(stem, sizeof stem, "%s-drift-%s-%s", sn, q[k], tags[a]);
                snprintf(title, sizeof title, "%s: %s against t (largest since previous sample)",
                         sn, ql[k]);
                /* sixty samples per curve: lines only keep the SVG small */
                rc |= write_plot(dir, stem, title, "t", ql[k], P, 0, scripts);
            }
        }
    }
    free(P);
    free(curves);
    free(names);
    return rc ? -1 : 0;
}

/* Runs every script with gnuplot in dir. */
static int run_gnuplot(const char *dir, scene_bench *const *S, int n)
{
    char cmd[2400], quoted[1100];
    size_t q = 0;
    /* single-quote the folder for the shell */
    quoted[q++] = '\'';
    for (const char *c = dir; *c && q < sizeof quoted - 6; c++) {
        if (*c == '\'') {
            memcpy(quoted + q, "'\\''", 4);
            q += 4;
        } else {
            quoted[q++] = *c;
        }
    }
    quoted[q++] = '\'';
    quoted[q] = '\0';
    int used = snprintf(cmd, sizeof cmd, "cd %s && for f in", quoted);
    for (int s = 0; s < n && used < (int)sizeof cmd; s++)
        used += snprintf(cmd + used, sizeof cmd - (size_t)used, " '%s'-*.gp", S[s]->sc.name);
    if (used >= (int)sizeof cmd - 40)
        return -1;
    snprintf(cmd + used, sizeof cmd - (size_t)used, "; do gnuplot \"$f\" || exit 1; done");
    fflush(stdout);
    return system(cmd) == 0 ? 0 : -1;
}

int bench_plots(FILE *f, const char *dir, scene_bench *const *S, int n)
{
    int scripts = 0;
    if (write_plots(dir, S, n, &scripts))
        return -1;
    if (!scripts)
        return 0;
    if (!gnuplot_on_path()) {
        fprintf(f, "plots: gnuplot not on PATH; %d scripts written to %s\n", scripts, dir);
        return 0;
    }
    if (run_gnuplot(dir, S, n)) {
        fprintf(stderr, "chetayev bench: gnuplot failed on the scripts in %s\n", dir);
        return -1;
    }
    fprintf(f, "plots: %d gnuplot scripts and their SVG/PNG in %s\n", scripts, dir);
    return 0;
}
