/* Private to the program: where a scene named on the command line is. */
#ifndef CH_CLI_SCENE_PATH_H
#define CH_CLI_SCENE_PATH_H

/* The file a scene argument names: the argument itself when it exists (a file or a directory)
 * or is not found elsewhere, otherwise NAME or NAME.ini under $CHETAYEV_SCENES or under the
 * installed share/chetayev/scenes (found from the program's own location). The result is the
 * argument or a static buffer valid until the next call. */
const char *ch_cli_scene_path(const char *name);

#endif
