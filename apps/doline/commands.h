/* Sub-commands of the doline program. Each returns the process exit status:
 * 0 success, 1 run failed (numerical / I/O), 2 bad input or usage. */
#ifndef DOLINE_APP_COMMANDS_H
#define DOLINE_APP_COMMANDS_H

typedef struct doline_command {
  const char *name;
  const char *summary;
  int (*run)(int argc, char **argv); /* argv[0] is the sub-command name */
} doline_command;

/* The table generated from apps/doline/cmd_*.c, ended by a NULL name. */
extern const doline_command doline_commands[];

#endif
