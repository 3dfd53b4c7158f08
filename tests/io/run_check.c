/* Runs the real `doline config --check CASE` and checks its exit status and output:
 *   run_check DOLINE_BIN STATUS CASE [SUBSTRING...]
 * Passes when the status matches, the output (stdout + stderr) is exactly one line
 * containing every SUBSTRING, and no sanitizer report appears.
 * CASE "@unreadable" stands for a temporary case file without read permission; as root
 * (who reads it anyway) the test is skipped with status 77. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* Single-quotes s for the shell. */
static void quote(char *out, size_t size, const char *s)
{
  size_t n = 0;
  out[n++] = '\'';
  for (; *s && n + 5 < size; s++) {
    if (*s == '\'') {
      memcpy(out + n, "'\\''", 4);
      n += 4;
    } else {
      out[n++] = *s;
    }
  }
  out[n++] = '\'';
  out[n] = '\0';
}

int main(int argc, char **argv)
{
  if (argc < 4) {
    fprintf(stderr, "usage: run_check DOLINE_BIN STATUS CASE [SUBSTRING...]\n");
    return 2;
  }
  char bin[1024], cas[1024], cmd[2200];
  char unreadable[] = "/tmp/doline-unreadable-XXXXXX";
  const char *case_path = argv[3];
  if (!strcmp(case_path, "@unreadable")) {
    int fd = mkstemp(unreadable);
    if (fd < 0 || write(fd, "[case]\nname = t\n", 16) != 16 || fchmod(fd, 0) != 0) {
      perror("unreadable case file");
      return 1;
    }
    close(fd);
    if (access(unreadable, R_OK) == 0) {
      unlink(unreadable);
      printf("skipped: the file stays readable (running as root)\n");
      return 77;
    }
    case_path = unreadable;
  }
  quote(bin, sizeof bin, argv[1]);
  quote(cas, sizeof cas, case_path);
  snprintf(cmd, sizeof cmd, "%s config --check %s 2>&1", bin, cas);
  FILE *p = popen(cmd, "r");
  if (!p) {
    perror("popen");
    return 1;
  }
  static char out[65536];
  size_t n = fread(out, 1, sizeof out - 1, p);
  out[n] = '\0';
  int st = pclose(p);
  if (case_path == unreadable)
    unlink(unreadable);
  int status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  int want = atoi(argv[2]), fail = 0;
  printf("$ %s\n%s(exit status %d)\n", cmd, out, status);
  if (status != want) {
    printf("FAIL: exit status %d, want %d\n", status, want);
    fail = 1;
  }
  size_t lines = 0;
  for (size_t i = 0; i < n; i++)
    lines += out[i] == '\n';
  if (lines != 1 || n == 0 || out[n - 1] != '\n') {
    printf("FAIL: %zu lines of output, want exactly one\n", lines);
    fail = 1;
  }
  if (strstr(out, "Sanitizer") || strstr(out, "runtime error:") || strstr(out, "HDF5-DIAG")) {
    printf("FAIL: sanitizer or library report in the output\n");
    fail = 1;
  }
  for (int i = 4; i < argc; i++)
    if (!strstr(out, argv[i])) {
      printf("FAIL: output lacks \"%s\"\n", argv[i]);
      fail = 1;
    }
  return fail;
}
