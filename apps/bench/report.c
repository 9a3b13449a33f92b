/* The benchmark's report: the summary table and the ratios on stdout, CSV files always, and
 * gnuplot scripts with their SVG/PNG plots when gnuplot is on PATH. Every ratio is computed
 * here from the measurements, none by hand. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "run.h"

static const char *const kind_names[] = {"chetayev", "peer", "fused"};

/* Seconds as a short human figure ("12.3us"). */
static const char *fmt_time(double s, char *buf, size_t len)
{
    if (!isfinite(s))
        snprintf(buf, len, "-");
    else if (s < 1e-3)
        snprintf(buf, len, "%.3gus", s * 1e6);
    else if (s < 1.0)
        snprintf(buf, len, "%.3gms", s * 1e3);
    else
        snprintf(buf, len, "%.3gs", s);
    return buf;
}

static const char *param_name(const bench_solver *sv) { return sv->adaptive ? "tol" : "h"; }

/* The cheapest successful point of S with err <= level (by_energy: energy error, and with
 * constraints: also area and norm errors <= BENCH_CONSTRAINT_GOAL), or -1. */
static int cheapest(const bench_series *S, double level, int by_energy, int constraints)
{
    double cost[BENCH_MAX_POINTS], err[BENCH_MAX_POINTS];
    for (int i = 0; i < S->n; i++) {
        const bench_point *p = &S->p[i];
        cost[i] = p->r.status ? NAN : p->cpu;
        err[i] = by_energy ? p->energy : p->err;
        if (constraints && !(p->area <= BENCH_CONSTRAINT_GOAL && p->norm <= BENCH_CONSTRAINT_GOAL))
            err[i] = NAN;
    }
    return bench_cheapest(S->n, cost, err, level);
}

/* Fastest configuration over the solvers of one kind reaching a level: solver index and point
 * index, or -1. */
static int fastest_of_kind(const scene_bench *B, const bench_series *W, bench_kind kind,
                           double level, int by_energy, int constraints, int *point)
{
    int best = -1;
    *point = -1;
    for (int si = 0; si < B->nsolvers; si++) {
        if (B->sv[si].kind != kind)
            continue;
        int i = cheapest(&W[si], level, by_energy, constraints);
        if (i >= 0 && (best < 0 || W[si].p[i].cpu < W[best].p[*point].cpu)) {
            best = si;
            *point = i;
        }
    }
    return best;
}

/* ---- ratios -------------------------------------------------------------------------------- */

typedef struct ratio_row {
    char scene[64], what[64], level[16];
    char num[64], den[64];
    double a, b, ratio, target; /* target NaN: informative only */
} ratio_row;

typedef struct ratio_list {
    int n, cap;
    ratio_row *rows;
} ratio_list;

static ratio_row *ratio_add(ratio_list *L)
{
    if (L->n == L->cap) {
        int cap = L->cap ? 2 * L->cap : 64;
        ratio_row *r = realloc(L->rows, (size_t)cap * sizeof *r);
        if (!r)
            return NULL;
        L->rows = r;
        L->cap = cap;
    }
    ratio_row *r = &L->rows[L->n++];
    memset(r, 0, sizeof *r);
    r->a = r->b = r->ratio = r->target = NAN;
    return r;
}

static const char *verdict(double ratio, double target)
{
    if (isnan(target))
        return "";
    if (isnan(ratio))
        return "  (not measurable)";
    return ratio <= target ? "  (target met)" : "  (target NOT met)";
}

static int find(const scene_bench *B, const char *name)
{
    for (int i = 0; i < B->nsolvers; i++)
        if (!strcmp(B->sv[i].name, name))
            return i;
    return -1;
}

/* Per-step cost of the generic path over the fused kernel of the same scheme. */
static void ratios_fused(FILE *f, const scene_bench *B, ratio_list *L)
{
    static const char *const pairs[][2] = {
#define PAIR_ROW(g, fu) {g, fu},
        BENCH_FUSED_PAIRS(PAIR_ROW)
#undef PAIR_ROW
    };
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
        int g = find(B, pairs[i][0]), k = find(B, pairs[i][1]);
        if (k < 0)
            continue;
        if (g < 0) {
            fprintf(f, "  generic %s / %s per step: no method '%s' registered (yet)\n",
                    pairs[i][0], pairs[i][1], pairs[i][0]);
            continue;
        }
        ratio_row *r = ratio_add(L);
        if (!r)
            return;
        snprintf(r->scene, sizeof r->scene, "%s", B->sc.name);
        snprintf(r->what, sizeof r->what, "generic/fused per-step cost");
        snprintf(r->level, sizeof r->level, "h=0.01");
        snprintf(r->num, sizeof r->num, "%s", pairs[i][0]);
        snprintf(r->den, sizeof r->den, "%s", pairs[i][1]);
        r->a = B->ns_per_step[g];
        r->b = B->ns_per_step[k];
        r->ratio = r->a / r->b;
        r->target = 1.5;
        fprintf(f, "  generic %s / %s per step: %.1f ns / %.1f ns = %.2f%s\n", pairs[i][0],
                pairs[i][1], r->a, r->b, r->ratio, verdict(r->ratio, r->target));
    }
}

/* At each final-state level: chetayev's fastest configuration over the fastest peer's. */
static void ratios_levels(FILE *f, const scene_bench *B, ratio_list *L)
{
    char t1[32], t2[32];
    for (int l = 0; l < BENCH_LEVELS; l++) {
        double level = bench_level(l);
        int pc, pp;
        int c = fastest_of_kind(B, B->shortw, BENCH_CHETAYEV, level, 0, 0, &pc);
        int p = fastest_of_kind(B, B->shortw, BENCH_PEER, level, 0, 0, &pp);
        ratio_row *r = ratio_add(L);
        if (!r)
            return;
        snprintf(r->scene, sizeof r->scene, "%s", B->sc.name);
        snprintf(r->what, sizeof r->what, "chetayev/peer CPU, T=10 final error");
        snprintf(r->level, sizeof r->level, "%.0e", level);
        snprintf(r->num, sizeof r->num, "%s", c >= 0 ? B->sv[c].name : "none");
        snprintf(r->den, sizeof r->den, "%s", p >= 0 ? B->sv[p].name : "none");
        r->target = 1.5;
        if (c >= 0)
            r->a = B->shortw[c].p[pc].cpu;
        if (p >= 0)
            r->b = B->shortw[p].p[pp].cpu;
        r->ratio = r->a / r->b;
        fprintf(f, "  T = 10, error <= %.0e: chetayev %s %s / peer %s %s = %.2f%s\n", level,
                r->num, fmt_time(r->a, t1, sizeof t1), r->den, fmt_time(r->b, t2, sizeof t2),
                r->ratio, verdict(r->ratio, r->target));
    }
}

/* Long horizons: chetayev's fastest configuration keeping energy and constraints over the
 * fastest peer keeping the energy. */
static void ratios_long(FILE *f, const scene_bench *B, const bench_series *W, double T,
                        ratio_list *L)
{
    char t1[32], t2[32];
    int pc, pp;
    int c = fastest_of_kind(B, W, BENCH_CHETAYEV, BENCH_ENERGY_GOAL, 1, 1, &pc);
    int p = fastest_of_kind(B, W, BENCH_PEER, BENCH_ENERGY_GOAL, 1, 0, &pp);
    ratio_row *r = ratio_add(L);
    if (!r)
        return;
    snprintf(r->scene, sizeof r->scene, "%s", B->sc.name);
    snprintf(r->what, sizeof r->what, "chetayev/peer CPU, T=%g energy<=1e-10", T);
    snprintf(r->level, sizeof r->level, "1e-10");
    snprintf(r->num, sizeof r->num, "%s", c >= 0 ? B->sv[c].name : "none");
    snprintf(r->den, sizeof r->den, "%s", p >= 0 ? B->sv[p].name : "none");
    /* the target is stated for T = 1e6; shorter horizons are shown against it as a preview */
    r->target = 0.5;
    if (c >= 0)
        r->a = W[c].p[pc].cpu;
    if (p >= 0)
        r->b = W[p].p[pp].cpu;
    r->ratio = r->a / r->b;
    fprintf(f,
            "  T = %g, energy <= 1e-10 (chetayev also norm, area <= 1e-12): chetayev %s %s / "
            "peer %s %s = %.2f%s%s\n",
            T, r->num, fmt_time(r->a, t1, sizeof t1), r->den, fmt_time(r->b, t2, sizeof t2),
            r->ratio, verdict(r->ratio, r->target),
            T < BENCH_T_VLONG ? " [target stated at T = 1e6: run --long]" : "");
    /* the same without the constraints on chetayev's side: what the energy alone costs */
    c = fastest_of_kind(B, W, BENCH_CHETAYEV, BENCH_ENERGY_GOAL, 1, 0, &pc);
    ratio_row *q = ratio_add(L);
    if (!q)
        return;
    *q = *r;
    snprintf(q->what, sizeof q->what, "chetayev/peer CPU, T=%g energy only", T);
    snprintf(q->num, sizeof q->num, "%s", c >= 0 ? B->sv[c].name : "none");
    q->a = c >= 0 ? W[c].p[pc].cpu : NAN;
    q->ratio = q->a / q->b;
    q->target = NAN;
    fprintf(f, "  T = %g, energy <= 1e-10 alone: chetayev %s %s / peer %s %s = %.2f\n", T,
            q->num, fmt_time(q->a, t1, sizeof t1), q->den, fmt_time(q->b, t2, sizeof t2),
            q->ratio);
}

/* Cost growth with T: the cheapest CPU time keeping the energy goal at each horizon, as an
 * exponent of T (1 = linear, the best possible), and the per-step cost at h near 0.01. */
static void ratios_growth(FILE *f, const scene_bench *B, ratio_list *L)
{
    const bench_series *horizons[3] = {B->shortw, B->longw, B->vlongw};
    for (int si = 0; si < B->nsolvers; si++) {
        const bench_solver *sv = &B->sv[si];
        double cost[3] = {NAN, NAN, NAN};
        for (int h = 0; h < 3; h++) {
            if (!horizons[h])
                continue;
            int i = cheapest(&horizons[h][si], BENCH_ENERGY_GOAL, 1, 0);
            if (i >= 0)
                cost[h] = horizons[h][si].p[i].cpu;
        }
        char line[256];
        int used = snprintf(line, sizeof line, "  %-22s", sv->name);
        int any = 0;
        for (int h = 1; h < 3; h++) {
            if (!horizons[h] || !isfinite(cost[0]) || !isfinite(cost[h]))
                continue;
            double T0 = BENCH_T_SHORT, T1 = horizons[h][si].T;
            double e = log(cost[h] / cost[0]) / log(T1 / T0);
            ratio_row *r = ratio_add(L);
            if (!r)
                return;
            snprintf(r->scene, sizeof r->scene, "%s", B->sc.name);
            snprintf(r->what, sizeof r->what, "cost growth exponent, energy<=1e-10");
            snprintf(r->level, sizeof r->level, "T=%g", T1);
            snprintf(r->num, sizeof r->num, "%s", sv->name);
            snprintf(r->den, sizeof r->den, "T=10");
            r->a = cost[h];
            r->b = cost[0];
            r->ratio = e;
            used += snprintf(line + used, sizeof line - (size_t)used,
                             " T = 10 -> %g: cost x %.3g (T^%.2f);", T1, cost[h] / cost[0], e);
            any = 1;
            if (used >= (int)sizeof line)
                break;
        }
        /* per-step cost at h near 0.01 on the long horizon against the short one */
        if (B->longw && !sv->adaptive && isfinite(B->ns_per_step[si])) {
            const bench_series *S = &B->longw[si];
            int best = -1;
            for (int i = 0; i < S->n; i++)
                if (!S->p[i].r.status && S->p[i].r.steps > 0 &&
                    (best < 0 || fabs(log(S->p[i].param / 0.01)) <
                                     fabs(log(S->p[best].param / 0.01))))
                    best = i;
            if (best >= 0 && used < (int)sizeof line) {
                double ns = S->p[best].cpu * 1e9 / (double)S->p[best].r.steps;
                used += snprintf(line + used, sizeof line - (size_t)used,
                                 " per step at T = 1e4 (h = %.3g) / T = 10: %.2f", S->p[best].param,
                                 ns / B->ns_per_step[si]);
                any = 1;
            }
        }
        if (any)
            fprintf(f, "%s\n", line);
    }
}

/* ---- tables -------------------------------------------------------------------------------- */

static void table_short(FILE *f, const scene_bench *B)
{
    char t[32];
    fprintf(f,
            "\nwork-precision, %s, T = 10: CPU time of the cheapest configuration with final-state "
            "error <= level\n",
            B->sc.name);
    fprintf(f, "%-22s %-8s %5s %9s %7s |", "method", "kind", "order", "ns/step", "ev/step");
    for (int l = 0; l < BENCH_LEVELS; l++)
        fprintf(f, " %8.0e", bench_level(l));
    fprintf(f, "\n");
    for (int si = 0; si < B->nsolvers; si++) {
        const bench_solver *sv = &B->sv[si];
        char order[8];
        snprintf(order, sizeof order, sv->order > 0 ? "%d" : "var", sv->order);
        fprintf(f, "%-22s %-8s %5s %9.1f %7.2f |", sv->name, kind_names[sv->kind], order,
                B->ns_per_step[si], B->evals_per_step[si]);
        for (int l = 0; l < BENCH_LEVELS; l++) {
            int i = cheapest(&B->shortw[si], bench_level(l), 0, 0);
            fprintf(f, " %8s", i >= 0 ? fmt_time(B->shortw[si].p[i].cpu, t, sizeof t) : "-");
        }
        fprintf(f, "\n");
    }
    fprintf(f, "cheapest configuration (h or tol) at each level:\n");
    for (int si = 0; si < B->nsolvers; si++) {
        const bench_solver *sv = &B->sv[si];
        fprintf(f, "%-22s %-8s %3s |", sv->name, kind_names[sv->kind], param_name(sv));
        for (int l = 0; l < BENCH_LEVELS; l++) {
            int i = cheapest(&B->shortw[si], bench_level(l), 0, 0);
            if (i >= 0)
                fprintf(f, " %8.3g", B->shortw[si].p[i].param);
            else
                fprintf(f, " %8s", "-");
        }
        fprintf(f, "   (sweep: %d runs, stopped: %s)\n", B->shortw[si].n, B->shortw[si].stop);
    }
}

static void table_long(FILE *f, const scene_bench *B, const bench_series *W, double T)
{
    char t[32];
    fprintf(f,
            "\nlong horizon, %s, T = %g: cheapest configuration keeping the relative energy error "
            "<= 1e-10 throughout\n",
            B->sc.name, T);
    fprintf(f, "%-22s %-8s %3s %10s %9s %9s %9s %9s | %-22s %s\n", "method", "kind", "", "config",
                "CPU", "energy", "area", "norm", "+ norm,area <= 1e-12", "swept");
    for (int si = 0; si < B->nsolvers; si++) {
        const bench_solver *sv = &B->sv[si];
        const bench_series *S = &W[si];
        int i = cheapest(S, BENCH_ENERGY_GOAL, 1, 0);
        int j = cheapest(S, BENCH_ENERGY_GOAL, 1, 1);
        fprintf(f, "%-22s %-8s %3s ", sv->name, kind_names[sv->kind], param_name(sv));
        if (i >= 0)
            fprintf(f, "%10.3g %9s %9.2e %9.2e %9.2e |", S->p[i].param,
                    fmt_time(S->p[i].cpu, t, sizeof t), S->p[i].energy, S->p[i].area,
                    S->p[i].norm);
        else
            fprintf(f, "%10s %9s %9s %9s %9s |", "-", "-", "-", "-", "-");
        char c[48] = "-";
        if (j >= 0) {
            char tt[32];
            snprintf(c, sizeof c, "%.3g: %s", S->p[j].param, fmt_time(S->p[j].cpu, tt, sizeof tt));
        }
        /* the best energy reached tells how far a solver that missed the goal got */
        double best = INFINITY;
        for (int k = 0; k < S->n; k++)
            if (!S->p[k].r.status && S->p[k].energy < best)
                best = S->p[k].energy;
        fprintf(f, " %-22s %d runs, best energy %.1e, stopped: %s\n", c, S->n, best, S->stop);
    }
}

/* ---- CSV ----------------------------------------------------------------------------------- */

static FILE *open_out(const char *dir, const char *name, char *path, size_t len)
{
    snprintf(path, len, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        fprintf(stderr, "chetayev bench: cannot write %s: %s\n", path, strerror(errno));
    return f;
}

static int close_out(FILE *f, const char *path)
{
    int bad = ferror(f);
    if (fclose(f) || bad) {
        fprintf(stderr, "chetayev bench: write error on %s\n", path);
        return -1;
    }
    return 0;
}

static void csv_series(FILE *f, const scene_bench *B, const bench_series *W)
{
    for (int si = 0; si < B->nsolvers; si++) {
        const bench_solver *sv = &B->sv[si];
        for (int i = 0; i < W[si].n; i++) {
            const bench_point *p = &W[si].p[i];
            fprintf(f,
                    "%s,%g,%s,%s,%d,%s,%.6g,%d,%ld,%lu,%lu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                    "%.6g\n",
                    B->sc.name, W[si].T, sv->name, kind_names[sv->kind], sv->order,
                    param_name(sv), p->param, p->r.status, p->r.steps, p->r.evals,
                    p->r.exp_evals, p->cpu,
                    p->r.steps > 0 ? p->cpu * 1e9 / (double)p->r.steps : NAN, p->err, p->att,
                    p->mom, p->energy, p->area, p->norm);
        }
    }
}

static int write_csv(const char *dir, scene_bench *const *S, int n, const ratio_list *L)
{
    char path[1100];
    int rc = 0;
    FILE *f = open_out(dir, "workprecision.csv", path, sizeof path);
    if (!f)
        return -1;
    fprintf(f, "scene,T,solver,kind,order,param_kind,param,status,steps,evals,exp_evals,cpu_s,"
               "ns_per_step,final_error,attitude_error,momentum_error,max_rel_energy_error,"
               "max_area_error,max_norm_error\n");
    for (int s = 0; s < n; s++) {
        csv_series(f, S[s], S[s]->shortw);
        if (S[s]->longw)
            csv_series(f, S[s], S[s]->longw);
        if (S[s]->vlongw)
            csv_series(f, S[s], S[s]->vlongw);
    }
    rc |= close_out(f, path);

    if (!(f = open_out(dir, "summary.csv", path, sizeof path)))
        return -1;
    fprintf(f, "scene,solver,kind,order,ns_per_step,evals_per_step,level,param_kind,"
               "cheapest_param,cpu_s,final_error\n");
    for (int s = 0; s < n; s++) {
        const scene_bench *B = S[s];
        for (int si = 0; si < B->nsolvers; si++) {
            const bench_solver *sv = &B->sv[si];
            for (int l = 0; l < BENCH_LEVELS; l++) {
                int i = cheapest(&B->shortw[si], bench_level(l), 0, 0);
                const bench_point *p = i >= 0 ? &B->shortw[si].p[i] : NULL;
                fprintf(f, "%s,%s,%s,%d,%.6g,%.6g,%.0e,%s,%.6g,%.6g,%.6g\n", B->sc.name,
                        sv->name, kind_names[sv->kind], sv->order, B->ns_per_step[si],
                        B->evals_per_step[si], bench_level(l), param_name(sv),
                        p ? p->param : NAN, p ? p->cpu : NAN, p ? p->err : NAN);
            }
        }
    }
    rc |= close_out(f, path);

    if (!(f = open_out(dir, "ratios.csv", path, sizeof path)))
        return -1;
    fprintf(f, "scene,ratio,level,numerator,numerator_value,denominator,denominator_value,ratio_"
               "value,target,met\n");
    for (int i = 0; i < L->n; i++) {
        const ratio_row *r = &L->rows[i];
        fprintf(f, "%s,%s,%s,%s,%.6g,%s,%.6g,%.6g,%.6g,%s\n", r->scene, r->what, r->level, r->num,
                r->a, r->den, r->b, r->ratio, r->target,
                isnan(r->target) ? "" : (r->ratio <= r->target ? "yes" : "no"));
    }
    rc |= close_out(f, path);

    if (!(f = open_out(dir, "drift.csv", path, sizeof path)))
        return -1;
    fprintf(f, "scene,T,solver,kind,param,t,energy_error,area_error,norm_error\n");
    for (int s = 0; s < n; s++) {
        const scene_bench *B = S[s];
        const bench_series *all[2] = {B->longw, B->vlongw};
        for (int a = 0; a < 2; a++) {
            if (!all[a])
                continue;
            for (int si = 0; si < B->nsolvers; si++)
                for (int i = 0; i < all[a][si].n; i++) {
                    const bench_point *p = &all[a][si].p[i];
                    if (!p->drift || p->r.status)
                        continue;
                    for (int k = 0; k < p->drift->n; k++)
                        fprintf(f, "%s,%g,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g\n", B->sc.name,
                                all[a][si].T, B->sv[si].name, kind_names[B->sv[si].kind],
                                p->param, p->drift->t[k], p->drift->energy[k], p->drift->area[k],
                                p->drift->norm[k]);
                }
        }
    }
    rc |= close_out(f, path);
    return rc ? -1 : 0;
}

/* ---- plots --------------------------------------------------------------------------------- */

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
    curve c[BENCH_MAX_SOLVERS];
} plot;

/* Writes stem.dat (one block per curve, positive finite points only) and stem.gp, which
 * draws stem.svg and stem.png on log-log axes. */
static int write_plot(const char *dir, const char *stem, const char *title, const char *xlabel,
                      const char *ylabel, const plot *P, int points, int *scripts)
{
    char path[1100];
    char name[256];
    snprintf(name, sizeof name, "%s.dat", stem);
    FILE *f = open_out(dir, name, path, sizeof path);
    if (!f)
        return -1;
    int blocks = 0, idx[BENCH_MAX_SOLVERS];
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
    if (close_out(f, path))
        return -1;
    if (!blocks)
        return 0;
    snprintf(name, sizeof name, "%s.gp", stem);
    if (!(f = open_out(dir, name, path, sizeof path)))
        return -1;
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
    return close_out(f, path);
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
        snprintf(names[P->n], 64, "%s %s=%.3g", B->sv[si].name, param_name(&B->sv[si]), p->param);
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
    plot *P = malloc(sizeof *P);
    char(*names)[64] = malloc(BENCH_MAX_SOLVERS * sizeof *names);
    int rc = 0;
    if (!P || !names) {
        free(P);
        free(names);
        return -1;
    }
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

int bench_report(FILE *f, scene_bench *const *S, int n, const bench_config *cfg,
                 const char *machine)
{
    ratio_list L = {0, 0, NULL};
    fprintf(f, "\n==== chetayev bench summary (%s) ====\n", machine);
    for (int s = 0; s < n; s++) {
        const scene_bench *B = S[s];
        fprintf(f, "\nscene %s: %s\n  %s\n  peers compiled in: %s\n", B->sc.name, B->sc.title,
                B->ref_text, B->peers_line);
        fprintf(f, "  right-hand side: chetayev methods through the library's generic ch_system "
                   "of the model;%s\n",
                B->sc.hand_ok ? " peers and fused kernels through bench_rhs (apps/bench/model.h), "
                                "the same formula written out by hand"
                              : " no peers or fused kernels (effects beyond gravity)");
        for (int i = 0; i < B->nskipped; i++)
            fprintf(f, "  skipped %s\n", B->skipped[i]);
        fprintf(f, "  invariant monitor: %.1f ns per call, subtracted from monitored runs\n",
                B->monitor_cost * 1e9);
        fprintf(f, "  %s\n", B->cost_text);
        table_short(f, B);
        if (B->longw)
            table_long(f, B, B->longw, BENCH_T_LONG);
        if (B->vlongw)
            table_long(f, B, B->vlongw, BENCH_T_VLONG);
        fprintf(f, "\nratios, %s:\n", B->sc.name);
        ratios_fused(f, B, &L);
        ratios_levels(f, B, &L);
        if (B->longw)
            ratios_long(f, B, B->longw, BENCH_T_LONG, &L);
        if (B->vlongw)
            ratios_long(f, B, B->vlongw, BENCH_T_VLONG, &L);
        if (B->longw) {
            fprintf(f, "  cost growth with T (cheapest run keeping energy <= 1e-10):\n");
            ratios_growth(f, B, &L);
        }
    }
    int rc = write_csv(cfg->out, S, n, &L);
    int scripts = 0;
    if (!rc)
        rc = write_plots(cfg->out, S, n, &scripts);
    fprintf(f, "\nCSV: %s/{workprecision,summary,ratios,drift}.csv\n", cfg->out);
    if (!rc && scripts) {
        if (gnuplot_on_path()) {
            if (run_gnuplot(cfg->out, S, n)) {
                fprintf(stderr, "chetayev bench: gnuplot failed on the scripts in %s\n",
                        cfg->out);
                rc = -1;
            } else {
                fprintf(f, "plots: %d gnuplot scripts and their SVG/PNG in %s\n", scripts,
                        cfg->out);
            }
        } else {
            fprintf(f, "plots: gnuplot not on PATH; %d scripts written to %s\n", scripts,
                    cfg->out);
        }
    }
    free(L.rows);
    return rc;
}
