/* Private to the program: the subcommand table and shared option parsing. */
#ifndef CH_CLI_H
#define CH_CLI_H

/* A subcommand: argv holds only its own arguments. Returns the exit code. */
typedef struct ch_cli_command {
    const char *name;
    int (*fn)(int argc, char **argv);
} ch_cli_command;

/* Parses a finite number for option `flag`, printing a message on failure (returns 0). */
int ch_cli_parse_double(const char *flag, const char *s, double *out);

/* `chetayev run [SCENE]` (run.c). */
int ch_cli_run(int argc, char **argv);

/* `chetayev check SCENE` (check.c). */
int ch_cli_check(int argc, char **argv);

/* Subcommands that live in other files (check, bench), added by their issues. */
/* `chetayev bench ...` (bench.c): runs the benchmark program chetayev-bench. */
int ch_cli_bench(int argc, char **argv);
#define CH_CLI_EXTRA_COMMANDS {"check", ch_cli_check}, {"bench", ch_cli_bench}, {NULL, NULL}

#endif
