/* The one list of registered models, X(descriptor) for each in the order `chetayev models`
 * would show them; the lookup by name and the test loops come from here. Adding a model: its
 * folder src/models/NAME/ and one line here. */
#ifndef CH_MODELS_H
#define CH_MODELS_H

#include "chetayev/model.h"

#define CH_MODEL_LIST(X)                                                                       \
    X(ch_model_rigid_body)                                                                     \
    X(ch_model_spherical_pendulum)                                                             \
    X(ch_model_chaplygin_sleigh)                                                               \
    X(ch_model_rolling_disk)                                                                   \
    X(ch_model_appell_hamel)                                                                   \
    X(ch_model_quasi_particle)                                                                 \
    X(ch_model_suslov)

#define CH_MODEL_DECLARE(m) extern const ch_model m;
CH_MODEL_LIST(CH_MODEL_DECLARE)
#undef CH_MODEL_DECLARE

/* Checks every section and key of the scene against the model's (sections [model] and
 * [integrator] are everyone's) and its required sections: the first unknown or missing one is
 * an error at its line. */
ch_status ch_model_check_keys(const ch_model *model, const ch_scene_text *scene, ch_error *err);

#endif
