/* libFuzzer target: scene reading for every model, through the model descriptor. Any text
 * must give CH_OK or a negative status with a message (no crash, no sanitizer report, no
 * leak); a scene that builds gives a model whose row evaluates, and a few steps of its method
 * keep the stepping contract. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "chetayev/chetayev.h"

#define REQUIRE(c)                                                                            \
    do {                                                                                      \
        if (!(c))                                                                             \
            __builtin_trap();                                                                 \
    } while (0)

static int finite_state(int n, const double *x, int k, const double *y)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return 0;
    for (int i = 0; i < k; i++)
        if (!isfinite(y[i]))
            return 0;
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    ch_model_instance inst; /* any model's scene, through the descriptor */
    ch_error err = {0, "", ""};
    ch_status st = ch_model_parse(text, "fuzz.ini", NULL, 0, &inst, &err);
    free(text);
    REQUIRE(st <= 0 && st >= CH_EINVAL);
    REQUIRE(memchr(err.message, '\0', sizeof err.message) != NULL);
    REQUIRE(memchr(err.field, '\0', sizeof err.field) != NULL);
    if (st) {
        REQUIRE(err.status == st && err.message[0] != '\0');
        return 0;
    }
    /* what the reader accepts, the model built: a valid start and settings */
    const ch_run_settings *r = &inst.run;
    REQUIRE(r->step > 0.0 && isfinite(r->step) && r->duration >= 0.0 && r->output_every >= 1);
    const ch_system *sys = inst.system;
    REQUIRE(sys && inst.n_columns >= 1 && inst.n_columns <= CH_MODEL_MAX_COLUMNS);
    const int n = sys->n, k = sys->k;
    double x[CH_MAX_N], y[CH_MAX_K], row[CH_MODEL_MAX_COLUMNS];
    memcpy(x, inst.x0, sizeof x);
    memcpy(y, inst.y0, sizeof y);
    if (!finite_state(n, x, k, y)) { /* I omega may overflow to Inf */
        ch_model_instance_free(&inst);
        return 0;
    }
    REQUIRE(ch_model_row(&inst, inst.t0, x, y, row) == CH_OK);
    ch_stepper *s = NULL;
    if (ch_stepper_create_by_name(r->method, sys, &s, &err) == CH_OK) {
        double t = inst.t0;
        for (int i = 0; i < 8; i++) {
            double tb = t, xb[CH_MAX_N], yb[CH_MAX_K];
            memcpy(xb, x, sizeof x);
            memcpy(yb, y, sizeof y);
            st = ch_step(s, &t, r->step, x, y);
            if (st) {
                REQUIRE(t == tb && !memcmp(xb, x, sizeof x) && !memcmp(yb, y, sizeof y));
                break;
            }
            for (int j = 0; j < n; j++)
                REQUIRE(isfinite(x[j]));
            for (int j = 0; j < k; j++)
                REQUIRE(isfinite(y[j]));
        }
        ch_stepper_destroy(s);
    }
    ch_model_instance_free(&inst);
    return 0;
}
