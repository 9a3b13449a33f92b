/* `chetayev bench`: hands over to the benchmark program chetayev-bench (apps/bench/), the only
 * program that links the peer libraries (GSL, SUNDIALS), so that `chetayev run` and `check` need
 * neither at run time (issue 11). The benchmark is found beside the running program (the build
 * tree, or an install that puts both in one folder), then in the install's libexec folder,
 * located relative to the program so that an installed tree can be moved. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#ifndef CH_BENCH_FROM_BINDIR
#error "CH_BENCH_FROM_BINDIR (libexec folder relative to the program's) comes from CMake"
#endif

#define BENCH_PROGRAM "chetayev-bench"

/* The folder of the running program, from /proc/self/exe (symlinks resolved), or 0. */
static int program_dir(char *dir, size_t len)
{
    ssize_t n = readlink("/proc/self/exe", dir, len - 1);
    if (n <= 0 || (size_t)n >= len - 1)
        return 0;
    dir[n] = '\0';
    char *slash = strrchr(dir, '/');
    if (!slash)
        return 0;
    *slash = '\0';
    return 1;
}

int ch_cli_bench(int argc, char **argv)
{
    char dir[PATH_MAX], tried[2][PATH_MAX + 64];
    int ntried = 0;
    if (program_dir(dir, sizeof dir)) {
        snprintf(tried[ntried++], sizeof tried[0], "%s/%s", dir, BENCH_PROGRAM);
        snprintf(tried[ntried++], sizeof tried[0], "%s/%s/%s", dir, CH_BENCH_FROM_BINDIR,
                 BENCH_PROGRAM);
    }
    char **args = calloc((size_t)argc + 2, sizeof *args);
    if (!args) {
        fprintf(stderr, "chetayev bench: out of memory\n");
        return 1;
    }
    args[0] = BENCH_PROGRAM;
    for (int i = 0; i < argc; i++)
        args[i + 1] = argv[i];
    for (int i = 0; i < ntried; i++) {
        if (access(tried[i], X_OK) != 0)
            continue;
        fflush(NULL);
        execv(tried[i], args);
        fprintf(stderr, "chetayev bench: cannot run %s: %s\n", tried[i], strerror(errno));
        free(args);
        return 1;
    }
    free(args);
    if (!ntried) {
        fprintf(stderr, "chetayev bench: cannot find the running program's folder "
                        "(/proc/self/exe), so not %s either\n", BENCH_PROGRAM);
        return 1;
    }
    fprintf(stderr, "chetayev bench: the benchmark program is not installed: no executable %s "
                    "or %s\n", tried[0], tried[1]);
    return 1;
}
