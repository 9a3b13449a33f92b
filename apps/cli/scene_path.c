/* Finding a scene by name: `chetayev run heavy_top` (or heavy_top.ini, or hard/fast_top) in the
 * installed share/chetayev/scenes, located relative to the program (so an installed tree that
 * is moved keeps working), or in $CHETAYEV_SCENES. A path that exists is taken as it is. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "scene_path.h"

/* From the installed program's directory to the installed scenes (set by the build from the
 * install layout, e.g. "../share/chetayev/scenes"). */
#ifndef CH_BIN_TO_SCENES
#define CH_BIN_TO_SCENES "../share/chetayev/scenes"
#endif

static char found[4096];

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* dir/name or dir/name.ini into found when one is a regular file. */
static int try_dir(const char *dir, const char *name)
{
    static const char *const suffix[2] = {"", ".ini"};
    for (int i = 0; i < 2; i++) {
        struct stat st;
        int w = snprintf(found, sizeof found, "%s/%s%s", dir, name, suffix[i]);
        if (w > 0 && (size_t)w < sizeof found && stat(found, &st) == 0 && S_ISREG(st.st_mode))
            return 1;
    }
    return 0;
}

const char *ch_cli_scene_path(const char *name)
{
    if (!name || !name[0] || name[0] == '/' || exists(name))
        return name;
    const char *env = getenv("CHETAYEV_SCENES");
    if (env && env[0] && try_dir(env, name))
        return found;
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0 || (size_t)n >= sizeof exe - 1)
        return name;
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash)
        return name;
    *slash = '\0';
    char dir[4096 + sizeof CH_BIN_TO_SCENES + 1];
    snprintf(dir, sizeof dir, "%s/%s", exe, CH_BIN_TO_SCENES);
    return try_dir(dir, name) ? found : name;
}
