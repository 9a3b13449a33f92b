/* Scene files (INI, read with inih): one run of one body, its effects, its start and its
 * integrator settings. Format: docs/scenes.md. */
#ifndef CHETAYEV_SCENE_H
#define CHETAYEV_SCENE_H

#include "chetayev/model.h"
#include "chetayev/rigid_body.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A parsed scene. */
typedef struct ch_scene {
    ch_rigid_body_params body;
    double quaternion[4];       /* initial attitude (normalised on load) */
    double angular_velocity[3]; /* initial body rates (relative to a moving frame) */
    int normalised;             /* non-zero when the file's quaternion was not unit (1e-12) */
    double normalisation;       /* |quaternion| as written in the file */
    char method[64];
    double step;
    double duration;
    long output_every;
    ch_rb_frames frames; /* [rotating_frame] and [accelerating_frame] */
} ch_scene;

/* The built-in default: the asymmetric heavy top I = (1, 2, 3), r_c = (0, 0, 1), Mg = 1,
 * lambda0 = rotation of 0.5 rad about x, y0 = (1, 1, 1); rk4, h = 0.01, T = 10, every 10. */
void ch_scene_default(ch_scene *scene);

/* Reads a scene file. Errors name "file:line: [section] key: reason" in err. */
ch_status ch_scene_load(const char *path, ch_scene *scene, ch_error *err);

/* Reads a scene from text; `name` stands for the file name in messages. */
ch_status ch_scene_parse(const char *text, const char *name, ch_scene *scene, ch_error *err);

/* Builds the scene's model (body, effects and frames) in rb and its state (x, y) at t = 0 from
 * the initial quaternion and angular velocity (relative to the frame when a frame moves). */
ch_status ch_scene_model(const ch_scene *scene, ch_rigid_body *rb, double x[4], double y[3],
                         ch_error *err);

/* The rigid-body scene an instance of the rigid_body model was built from (for code that needs
 * the body's own view: parameters, frames, the start as quaternion and rates); CH_EINVAL when
 * the instance is another model. ch_scene_model of it rebuilds the same body and start. */
ch_status ch_scene_from_model(const ch_model_instance *inst, ch_scene *scene, ch_error *err);

#ifdef __cplusplus
}
#endif
#endif
