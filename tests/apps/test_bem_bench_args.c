/* bem-bench refuses bad arguments with a one-line message and exit status 2, before it
 * computes or writes anything. */
#include "run_prog.h"

#include "check.h"

int main(int argc, char **argv)
{
  if (argc < 3)
    return 2;
  const char *prog = argv[1], *dir = argv[2];
  char cmd[2048], out[8192];
  snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
  CHECK(system(cmd) == 0);
  struct { const char *args, *expect; } bad[] = {
    {"--bogus 1", "unknown option --bogus"},
    {"--E abc", "--E 'abc' is not a number"},
    {"--nu 0.6", "--nu 0.6 is out of range"},
    {"--radius -5", "--radius -5 is out of range"},
    {"--depth 4", "must exceed --radius"},
    {"--mode sphere", "--mode 'sphere': allowed box, halfplane, fullplane"},
    {"--load none", "--load 'none': allowed gravity, uniform"},
    {"--dx", "needs a value"},
    {"--elements 10.5", "whole number"},
    {"--xmax 300", "beyond the box half-width"},
    {"--csv /nonexistent-dir/p.csv", "cannot write"},
    {"stray", "unexpected argument"},
    {"--dh 1", "--dh 1 puts the fixed point at 35 m depth, inside the cavity"},
    {"--mode halfplane --dh 1000", "below the half plane's truncation at 16000 m"},
    {"--mode halfplane --depth 5000", "--depth 5000 m: the half-plane mode"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' --png '' %s", dir, prog, bad[i].args);
    int st = run_prog(cmd, out, sizeof out);
    CHECK(st == 2);
    CHECK(strstr(out, bad[i].expect) != NULL);
    CHECK(strchr(out, '\n') == strrchr(out, '\n')); /* one line */
    if (st != 2 || !strstr(out, bad[i].expect))
      fprintf(stderr, "  args '%s' gave status %d: %s", bad[i].args, st, out);
  }
  snprintf(cmd, sizeof cmd, "'%s' --help", prog);
  CHECK(run_prog(cmd, out, sizeof out) == 0);
  CHECK(strstr(out, "--mode") && strstr(out, "--elements"));
  return check_report("test_bem_bench_args");
}
