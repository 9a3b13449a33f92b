/* The grid of a sweep and its parallel runner. Cells are dealt to MPI ranks cyclically
 * (cell c to rank c mod R), each rank runs its cells on OpenMP threads with a dynamic schedule,
 * and rank 0 gathers every cell's result and hands them back in cell order: the output does not
 * depend on how many ranks or threads ran it, since a cell's result depends on its index only
 * (ensemble.h) and nothing is summed across cells. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef CH_HAVE_MPI
#include <mpi.h>
#endif

#include "cli.h"
#include "sweep.h"

/* ---- MPI -------------------------------------------------------------------------------- */

static int mpi_on, mpi_rank, mpi_size = 1;

void sw_mpi_init(int *argc, char ***argv)
{
#ifdef CH_HAVE_MPI
    /* Only under a launcher: a plain run needs no MPI runtime (and starts no singleton). */
    if (getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK")) {
        int provided;
        MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &mpi_rank);
        MPI_Comm_size(MPI_COMM_WORLD, &mpi_size);
        mpi_on = 1;
    }
#else
    (void)argc, (void)argv, (void)mpi_on;
#endif
}

void sw_mpi_finalize(void)
{
#ifdef CH_HAVE_MPI
    if (mpi_on)
        MPI_Finalize();
    mpi_on = 0;
#endif
}

int sw_mpi_rank(void) { return mpi_rank; }
int sw_mpi_size(void) { return mpi_size; }

/* ---- options ---------------------------------------------------------------------------- */

static int parse_number(const char *flag, const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno == ERANGE || !isfinite(v)) {
        fprintf(stderr, "chetayev: %s: '%s' is not a finite number\n", flag, s);
        return 0;
    }
    *out = v;
    return 1;
}

int sw_parse_axis(const char *flag, const char *text, sw_axis *a)
{
    memset(a, 0, sizeof *a);
    a->component = -1;
    const char *eq = strchr(text, '='), *dot = strchr(text, '.');
    if (!eq || !dot || dot > eq || dot == text || eq == dot + 1) {
        fprintf(stderr, "chetayev: %s %s: expected SECTION.KEY=LO:HI:N\n", flag, text);
        return 0;
    }
    size_t ls = (size_t)(dot - text), lk = (size_t)(eq - dot - 1);
    if (ls >= sizeof a->section || lk >= sizeof a->key || (size_t)(eq - text) >= sizeof a->name) {
        fprintf(stderr, "chetayev: %s %s: section or key too long\n", flag, text);
        return 0;
    }
    memcpy(a->name, text, (size_t)(eq - text));
    memcpy(a->section, text, ls);
    memcpy(a->key, dot + 1, lk);
    char *br = strchr(a->key, '[');
    if (br) {
        char *end;
        long c = strtol(br + 1, &end, 10);
        if (end == br + 1 || *end != ']' || end[1] || c < 0 || c > 15) {
            fprintf(stderr, "chetayev: %s %s: a component is written KEY[i], i = 0..15\n", flag,
                    text);
            return 0;
        }
        a->component = (int)c;
        *br = '\0';
    }
    if (!strcmp(a->section, "integrator")) {
        fprintf(stderr,
                "chetayev: %s %s: the integrator is one for the whole sweep (use --method, "
                "--step, --duration)\n",
                flag, text);
        return 0;
    }
    char range[160];
    snprintf(range, sizeof range, "%s", eq + 1);
    char *c1 = strchr(range, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2 || strchr(c2 + 1, ':')) {
        fprintf(stderr, "chetayev: %s %s: the range must be LO:HI:N\n", flag, text);
        return 0;
    }
    *c1 = *c2 = '\0';
    double n;
    if (!parse_number(flag, range, &a->lo) || !parse_number(flag, c1 + 1, &a->hi) ||
        !parse_number(flag, c2 + 1, &n))
        return 0;
    if (n != floor(n) || n < 0 || n > 1e9) {
        fprintf(stderr, "chetayev: %s %s: N must be a whole number >= 1\n", flag, text);
        return 0;
    }
    if (n == 0) {
        fprintf(stderr, "chetayev: %s %s: N = 0 gives no cells\n", flag, text);
        return 0;
    }
    a->n = (long)n;
    if (a->hi < a->lo || (a->n > 1 && a->hi == a->lo)) {
        fprintf(stderr, "chetayev: %s %s: empty range (LO must be below HI%s)\n", flag, text,
                a->n > 1 ? " for N > 1" : "");
        return 0;
    }
    if (a->n == 1 && a->hi != a->lo) {
        fprintf(stderr, "chetayev: %s %s: N = 1 takes one value: write LO:LO:1\n", flag, text);
        return 0;
    }
    return 1;
}

int sw_parse_common(const char *cmd, int argc, char **argv, int *i, sw_options *o)
{
    const char *a = argv[*i], *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    int takes = !strcmp(a, "--vary") || !strcmp(a, "--method") || !strcmp(a, "--step") ||
                !strcmp(a, "--duration") || !strcmp(a, "--threads") || !strcmp(a, "--out") ||
                !strcmp(a, "--energy") || !strcmp(a, "--max-cells") || !strcmp(a, "--progress");
    if (!takes)
        return 0;
    if (!v) {
        fprintf(stderr, "chetayev %s: %s needs a value\n", cmd, a);
        return -1;
    }
    (*i)++;
    double d;
    if (!strcmp(a, "--vary")) {
        if (o->n_axes == SW_MAX_AXES) {
            fprintf(stderr, "chetayev %s: --vary: at most %d keys\n", cmd, SW_MAX_AXES);
            return -1;
        }
        if (!sw_parse_axis("--vary", v, &o->axes[o->n_axes]))
            return -1;
        for (int j = 0; j < o->n_axes; j++)
            if (!strcmp(o->axes[j].name, o->axes[o->n_axes].name)) {
                fprintf(stderr, "chetayev %s: --vary %s given twice\n", cmd, o->axes[j].name);
                return -1;
            }
        o->n_axes++;
    } else if (!strcmp(a, "--method")) {
        if (!ch_method_find(v)) {
            fprintf(stderr, "chetayev %s: --method: unknown method '%s' (`chetayev methods`)\n",
                    cmd, v);
            return -1;
        }
        o->method = v;
    } else if (!strcmp(a, "--out")) {
        o->out = v;
    } else {
        if (!parse_number(a, v, &d))
            return -1;
        if (!strcmp(a, "--step")) {
            if (!(d > 0.0)) {
                fprintf(stderr, "chetayev %s: --step must be positive, got %g\n", cmd, d);
                return -1;
            }
            o->step = d;
        } else if (!strcmp(a, "--duration")) {
            if (!(d >= 0.0)) {
                fprintf(stderr, "chetayev %s: --duration must not be negative, got %g\n", cmd,
                        d);
                return -1;
            }
            o->duration = d;
        } else if (!strcmp(a, "--threads")) {
            if (d != floor(d) || d < 1 || d > 1024) {
                fprintf(stderr, "chetayev %s: --threads needs a whole number 1..1024, got %s\n",
                        cmd, v);
                return -1;
            }
            o->threads = (int)d;
        } else if (!strcmp(a, "--energy")) {
            o->energy = d;
        } else if (!strcmp(a, "--progress")) {
            if (!(d >= 0.0)) {
                fprintf(stderr, "chetayev %s: --progress must not be negative\n", cmd);
                return -1;
            }
            o->progress = d;
        } else {
            if (!(d >= 1.0)) {
                fprintf(stderr, "chetayev %s: --max-cells must be >= 1\n", cmd);
                return -1;
            }
            o->max_cells = d;
        }
    }
    return 1;
}

double sw_cell_count(const sw_options *o)
{
    double n = 1.0;
    for (int j = 0; j < o->n_axes; j++)
        n *= (double)o->axes[j].n;
    return n;
}

void sw_cell_values(const sw_options *o, long cell, double *values)
{
    /* the last axis varies fastest */
    for (int j = o->n_axes - 1; j >= 0; j--) {
        const sw_axis *a = &o->axes[j];
        long i = cell % a->n;
        cell /= a->n;
        values[j] = a->n == 1 ? a->lo
                              : (i == a->n - 1 ? a->hi
                                               : a->lo + (a->hi - a->lo) * (double)i /
                                                             (double)(a->n - 1));
    }
}

/* ---- output helpers --------------------------------------------------------------------- */

void sw_csv_text(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s == '\n' ? ' ' : *s, f);
    }
    fputc('"', f);
}

FILE *sw_open_out(const char *dir, const char *name, char *path, size_t len)
{
    if (mkdir(dir, 0777) && errno != EEXIST) {
        fprintf(stderr, "chetayev: --out %s: cannot create the directory: %s\n", dir,
                strerror(errno));
        return NULL;
    }
    snprintf(path, len, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        fprintf(stderr, "chetayev: cannot write %s: %s\n", path, strerror(errno));
    return f;
}

int sw_have_gnuplot(void) { return system("command -v gnuplot >/dev/null 2>&1") == 0; }

void sw_gnuplot(const char *label, const char *dir, const char *script)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot %s 2>/dev/null", dir, script);
    if (system(cmd) != 0)
        fprintf(stderr, "chetayev %s: gnuplot failed on %s/%s (the CSV is written)\n", label,
                dir, script);
}

int sw_parse_positional(const char *cmd, const char *arg, sw_options *o)
{
    if (arg[0] == '-' && arg[1]) {
        if (mpi_rank == 0)
            fprintf(stderr, "chetayev %s: unknown option or missing value: %s\n", cmd, arg);
        return 0;
    }
    if (o->scene) {
        if (mpi_rank == 0)
            fprintf(stderr, "chetayev %s: more than one scene given (%s)\n", cmd, arg);
        return 0;
    }
    o->scene = arg;
    return 1;
}

void sw_report(const char *label, const char *out, const sw_summary *s)
{
    sw_print_summary(stderr, label, s);
    if (!out)
        return;
    char path[4096];
    FILE *t = sw_open_out(out, "timing.txt", path, sizeof path);
    if (t) {
        sw_print_summary(t, label, s);
        fclose(t);
    }
}

void sw_print_summary(FILE *f, const char *label, const sw_summary *s)
{
    fprintf(f,
            "chetayev %s: %ld cells, %ld failed, %.3f s, %.1f cells/s, %d rank%s x %d thread%s\n",
            label, s->cells, s->failed, s->seconds,
            s->seconds > 0 ? (double)s->cells / s->seconds : 0.0, s->ranks,
            s->ranks == 1 ? "" : "s", s->threads, s->threads == 1 ? "" : "s");
}

/* ---- the runner ------------------------------------------------------------------------- */

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void run_local(const sw_runner *run, long count, sw_cell *local, long n_local,
                      double t_start, long *failed)
{
    const int rank = mpi_rank, size = mpi_size;
    long done = 0, bad = 0;
    double last_print = t_start;
#ifdef _OPENMP
    if (run->threads > 0)
        omp_set_num_threads(run->threads);
#endif
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : bad)
#endif
    for (long j = 0; j < n_local; j++) {
        const long cell = rank + j * size;
        void *acc = NULL;
        if (run->acc_size) {
            acc = calloc(1, run->acc_size);
            if (acc && run->acc_init)
                run->acc_init(run->ctx, cell, acc);
        }
        ch_member_result *r = malloc(sizeof *r);
        memset(&local[j], 0, sizeof local[j]);
        if (!r || (run->acc_size && !acc)) {
            local[j].status = CH_ENOMEM;
            snprintf(local[j].message, sizeof local[j].message, "out of memory");
        } else {
            ch_ensemble_run_member(run->ensemble, cell, acc, r);
            run->collect(run->ctx, cell, r, acc, &local[j]);
        }
        if (local[j].status)
            bad++;
        if (acc && run->acc_free)
            run->acc_free(run->ctx, acc);
        free(acc);
        free(r);
        if (rank == 0) {
#ifdef _OPENMP
#pragma omp critical(sw_progress)
#endif
            {
                done++;
                double t = now();
                /* progress only for runs longer than a few seconds (--progress, default 3 s),
                 * then every 2 s (or every cell for --progress 0) */
                const double after = run->progress_after;
                if (t - t_start > after && t - last_print > fmin(2.0, after) &&
                    done < n_local) {
                    double rate = (double)done / (t - t_start);
                    fprintf(stderr, "chetayev %s: %ld/%ld cells%s, %.1f cells/s, ~%.0f s left\n",
                            run->label, done * size, count, size > 1 ? " (rank 0's share)" : "",
                            rate * size, (double)(n_local - done) / rate);
                    last_print = t;
                }
            }
        }
    }
    *failed = bad;
}

#ifdef CH_HAVE_MPI
/* Packs cells into one byte buffer: each cell's fixed part, then its extra doubles. */
static char *pack(const sw_cell *cells, long n, size_t *len)
{
    size_t total = 0;
    for (long j = 0; j < n; j++)
        total += sizeof(sw_cell) + sizeof(double) * (size_t)cells[j].n_extra;
    char *buf = malloc(total ? total : 1), *p = buf;
    if (!buf)
        return NULL;
    for (long j = 0; j < n; j++) {
        memcpy(p, &cells[j], sizeof(sw_cell));
        p += sizeof(sw_cell);
        if (cells[j].n_extra) {
            memcpy(p, cells[j].extra, sizeof(double) * (size_t)cells[j].n_extra);
            p += sizeof(double) * (size_t)cells[j].n_extra;
        }
    }
    *len = total;
    return buf;
}

static int unpack(const char *p, size_t len, sw_cell *cells, long first, long stride, long n)
{
    const char *end = p + len;
    for (long j = 0; j < n; j++) {
        sw_cell *c = &cells[first + j * stride];
        if ((size_t)(end - p) < sizeof(sw_cell))
            return 1;
        memcpy(c, p, sizeof(sw_cell));
        p += sizeof(sw_cell);
        c->extra = NULL;
        if (c->n_extra) {
            size_t b = sizeof(double) * (size_t)c->n_extra;
            if ((size_t)(end - p) < b || !(c->extra = malloc(b)))
                return 1;
            memcpy(c->extra, p, b);
            p += b;
        }
    }
    return 0;
}
#endif

int sw_run(const sw_runner *run, sw_cell *cells, sw_summary *summary)
{
    const long count = run->ensemble->count;
    const int rank = mpi_rank, size = mpi_size;
    const long n_local = count > rank ? (count - rank + size - 1) / size : 0;
    sw_cell *local = size == 1 ? cells : calloc((size_t)(n_local ? n_local : 1), sizeof *local);
    if (!local)
        return 1;
#ifdef CH_HAVE_MPI
    if (mpi_on)
        MPI_Barrier(MPI_COMM_WORLD);
#endif
    const double t0 = now();
    long failed = 0;
    run_local(run, count, local, n_local, t0, &failed);
    int threads = 1;
#ifdef _OPENMP
    threads = run->threads > 0 ? run->threads : omp_get_max_threads();
#endif
    int rc = 0;
#ifdef CH_HAVE_MPI
    if (mpi_on && size > 1) {
        long all_failed = 0;
        MPI_Reduce(&failed, &all_failed, 1, MPI_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
        failed = all_failed;
        if (rank == 0) {
            for (long j = 0; j < n_local; j++)
                cells[j * size] = local[j];
            for (int r = 1; r < size; r++) {
                MPI_Status stt;
                int len;
                MPI_Probe(r, 1, MPI_COMM_WORLD, &stt);
                MPI_Get_count(&stt, MPI_BYTE, &len);
                char *buf = malloc(len ? (size_t)len : 1);
                if (!buf)
                    MPI_Abort(MPI_COMM_WORLD, 1);
                MPI_Recv(buf, len, MPI_BYTE, r, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                long nr = count > r ? (count - r + size - 1) / size : 0;
                if (unpack(buf, (size_t)len, cells, r, size, nr))
                    rc = 1;
                free(buf);
            }
        } else {
            size_t len = 0;
            char *buf = pack(local, n_local, &len);
            if (!buf)
                MPI_Abort(MPI_COMM_WORLD, 1);
            MPI_Send(buf, (int)len, MPI_BYTE, 0, 1, MPI_COMM_WORLD);
            free(buf);
            for (long j = 0; j < n_local; j++)
                free(local[j].extra);
        }
        free(local);
    }
#endif
    summary->cells = count;
    summary->failed = failed;
    summary->seconds = now() - t0;
    summary->ranks = size;
    summary->threads = threads;
    return rc;
}
