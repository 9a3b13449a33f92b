/* The scenes the bench runs: the two built-in ones and scene files, each a model instance built
 * through the model descriptor. */
#ifndef CH_BENCH_SCENES_H
#define CH_BENCH_SCENES_H

#include <stddef.h>

#include "solver.h"

/* The default asymmetric heavy top; 0, or -1 with why in msg. */
int bench_scene_heavy_top(bench_scene *sc, char *msg, size_t len);

/* Hairer, Lubich and Wanner's free body I = (2, 1, 2/3); 0, or -1 with why in msg. */
int bench_scene_free_body(bench_scene *sc, char *msg, size_t len);

/* A scene file; 0, or -1 with why (file:line: [section] key: reason) in msg. */
int bench_scene_file(bench_scene *sc, const char *path, char *msg, size_t len);

/* Releases the scene's model instance. */
void bench_scene_release(bench_scene *sc);

#endif
