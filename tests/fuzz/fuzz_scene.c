/* libFuzzer target: the scene parser. Any text must give CH_OK or a negative status with a
 * message (no crash, no sanitizer report, no leak); a scene that parses must build a model,
 * and a few steps of its method must keep the stepping contract. */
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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    ch_scene sc;
    ch_error err = {0, ""};
    ch_status st = ch_scene_parse(text, "fuzz.ini", &sc, &err);
    free(text);
    REQUIRE(st <= 0 && st >= CH_ECHECK);
    REQUIRE(memchr(err.message, '\0', sizeof err.message) != NULL);
    if (st) {
        REQUIRE(err.status == st && err.message[0] != '\0');
        return 0;
    }
    /* what the parser accepts, the model accepts: the parser validates the body */
    REQUIRE(sc.step > 0.0 && isfinite(sc.step) && sc.duration >= 0.0 && sc.output_every >= 1);
    REQUIRE(fabs(ch_quat_norm2(sc.quaternion) - 1.0) <= 1e-12);
    ch_rigid_body *rb = malloc(sizeof *rb);
    if (!rb)
        return 0;
    double x[4], y[3];
    st = ch_scene_model(&sc, rb, x, y, &err);
    REQUIRE(st == CH_OK || st == CH_ENONFINITE); /* I omega may overflow */
    ch_stepper *s = NULL;
    if (st == CH_OK && ch_stepper_create_by_name(sc.method, &rb->system, &s, &err) == CH_OK) {
        double t = 0.0;
        for (int i = 0; i < 8; i++) {
            double tb = t, xb[4], yb[3];
            memcpy(xb, x, sizeof x);
            memcpy(yb, y, sizeof y);
            st = ch_step(s, &t, sc.step, x, y);
            if (st) {
                REQUIRE(t == tb && !memcmp(xb, x, sizeof x) && !memcmp(yb, y, sizeof y));
                break;
            }
            for (int j = 0; j < 4; j++)
                REQUIRE(isfinite(x[j]));
            for (int j = 0; j < 3; j++)
                REQUIRE(isfinite(y[j]));
        }
        ch_stepper_destroy(s);
    }
    free(rb);
    return 0;
}
