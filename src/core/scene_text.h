/* Private: what the model layer needs of scene text beyond the public accessors. */
#ifndef CH_SCENE_TEXT_H
#define CH_SCENE_TEXT_H

#include "chetayev/model.h"

/* Sets section.key to value (adding the section and key when absent); line becomes 0. */
ch_status ch_scene_text_put(ch_scene_text *scene, const char *section, const char *key,
                            const char *value, ch_error *err);

/* The entries in file order (headers have key ""), for checking them against a model. */
int ch_scene_text_count(const ch_scene_text *scene);
void ch_scene_text_entry(const ch_scene_text *scene, int i, const char **section,
                         const char **key, int *line);

/* [integrator] with its defaults and checks, each error at its key's line. */
ch_status ch_scene_text_run_settings(const ch_scene_text *scene, ch_run_settings *run,
                                     ch_error *err);

#endif
