/* Progress lines of a bench run (see progress.h). The estimate of the time left in a phase is
 * the mean wall time of the finished units times the units left, or, for a unit with a predicted
 * cost (a T = 1e6 run), that prediction scaled by how far the run has come. */
#define _POSIX_C_SOURCE 200809L
#include "progress.h"

#include <math.h>
#include <stdio.h>
#include <time.h>

static struct {
    double every, start, last;
    const char *scene, *phase, *unit;
    int units, index, runs;
    double phase_start, unit_start, predicted;
    double t, T; /* within a long run (T = 0: no tick yet) */
} P;

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void seconds(char *buf, size_t len, double s)
{
    if (!isfinite(s) || s < 0.0)
        snprintf(buf, len, "?");
    else if (s < 100.0)
        snprintf(buf, len, "%.0f s", s);
    else
        snprintf(buf, len, "%.0f min %02.0f s", floor(s / 60.0), fmod(s, 60.0));
}

/* The wall seconds left in the phase: the unit's own prediction for the rest of the unit when
 * it has one, else the mean of the finished units for the rest of the phase. */
static double left(double now)
{
    double in_unit = now - P.unit_start;
    if (!isnan(P.predicted)) {
        double f = P.T > 0.0 ? P.t / P.T : 0.0;
        double rest = f > 0.05 ? in_unit * (1.0 - f) / f : P.predicted - in_unit;
        return rest > 0.0 ? rest : 0.0;
    }
    if (P.index <= 0)
        return NAN;
    double mean = (P.unit_start - P.phase_start) / P.index;
    double rest = mean * (P.units - P.index) - in_unit;
    return rest > 0.0 ? rest : 0.0;
}

static void line(double now, int final)
{
    char el[32], ph[32], lf[32], at[64] = "";
    seconds(el, sizeof el, now - P.start);
    seconds(ph, sizeof ph, now - P.phase_start);
    if (P.T > 0.0 && !final)
        snprintf(at, sizeof at, " at t = %.3g of %.3g", P.t, P.T);
    if (final) {
        fprintf(stderr, "chetayev bench: %s, %s done: %d runs in %s (elapsed %s)\n", P.scene,
                P.phase, P.runs, ph, el);
    } else {
        seconds(lf, sizeof lf, left(now));
        fprintf(stderr,
                "chetayev bench: %s, %s: %s%s (%d of %d, %d runs done), elapsed %s (phase %s), "
                "about %s left in this %s\n",
                P.scene, P.phase, P.unit ? P.unit : "-", at, P.index + 1, P.units, P.runs, el, ph,
                lf, isnan(P.predicted) ? "phase" : "run");
    }
    fflush(stderr);
    P.last = now;
}

static void maybe(void)
{
    double now = wall();
    if (P.phase && now - P.last >= P.every)
        line(now, 0);
}

void bench_progress_start(double every)
{
    P.every = every > 0.0 ? every : 0.0;
    P.start = P.last = wall();
    P.phase = NULL;
}

void bench_progress_phase(const char *scene, const char *phase, int units)
{
    P.scene = scene;
    P.phase = phase;
    P.unit = NULL;
    P.units = units;
    P.index = 0;
    P.runs = 0;
    P.phase_start = P.unit_start = wall();
    P.predicted = NAN;
    P.T = 0.0;
}

void bench_progress_unit(int index, const char *name, double predicted)
{
    P.index = index;
    P.unit = name;
    P.unit_start = wall();
    P.predicted = predicted;
    P.T = 0.0;
    maybe();
}

void bench_progress_run(void)
{
    P.runs++;
    maybe();
}

void bench_progress_tick(double t, double T)
{
    P.t = t;
    P.T = T;
    maybe();
}

void bench_progress_end(void)
{
    double now = wall();
    if (P.phase && now - P.phase_start >= P.every)
        line(now, 1);
    P.phase = NULL;
}
