/* Runs a program through the shell and captures its exit status and output (tests only). */
#ifndef DOLINE_TEST_RUN_PROG_H
#define DOLINE_TEST_RUN_PROG_H

#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

/* Runs `cmd` (stderr merged into stdout), stores up to cap-1 bytes of output in out and
 * returns the exit status (-1 if it did not exit normally). */
static int run_prog(const char *cmd, char *out, size_t cap)
{
  char full[4096];
  snprintf(full, sizeof full, "%s 2>&1", cmd);
  FILE *p = popen(full, "r");
  if (!p)
    return -1;
  size_t n = fread(out, 1, cap - 1, p);
  out[n] = '\0';
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

#endif
