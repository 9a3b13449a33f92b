/* Private: the rigid body's scene reader, shared by its model descriptor and ch_scene_*. */
#ifndef CH_RB_MODEL_H
#define CH_RB_MODEL_H

#include "chetayev/model.h"
#include "chetayev/scene.h"

/* The rigid body's scene keys (docs/scenes.md), ended by {NULL}. */
extern const ch_model_key ch_rb_scene_keys[];

/* Reads a rigid-body scene whose keys are known to be the model's: numbers, the rules between
 * keys, the library's value checks (located at their keys), the quaternion normalised. */
ch_status ch_rb_scene_read(const ch_scene_text *scene, ch_scene *out, ch_error *err);

#endif
