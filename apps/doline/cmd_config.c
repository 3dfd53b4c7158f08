/* doline config: print the case-file schema with its defaults, or check case files. */
#include <stdio.h>
#include <string.h>

#include "doline/case.h"
#include "run.h"

const char cmd_config_summary[] = "print the case-file defaults or check case files";

static void usage(FILE *f)
{
  fprintf(f,
          "usage: doline config --defaults        print every section and key with default, unit,\n"
          "                                       range and description (a commented case file)\n"
          "       doline config --check CASE...   validate case files as doline run does, without\n"
          "                                       running them (keys, their relations, a stored box);\n"
          "                                       prints \"CASE: ok\" or the error, exit 2 if bad\n");
}

int cmd_config(int argc, char **argv)
{
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    usage(stdout);
    return 0;
  }
  if (!strcmp(argv[1], "--defaults")) {
    if (argc != 2) {
      usage(stderr);
      return 2;
    }
    if (doline_case_print_defaults(stdout)) {
      fprintf(stderr, "doline config: %s\n", doline_errmsg());
      return 1;
    }
    return 0;
  }
  if (!strcmp(argv[1], "--check")) {
    if (argc < 3) {
      usage(stderr);
      return 2;
    }
    int bad = 0;
    for (int i = 2; i < argc; i++) {
      doline_case *c = NULL;
      if (doline_case_load(argv[i], &c) || run_case_check(c)) {
        fprintf(stderr, "%s\n", doline_errmsg());
        doline_case_destroy(c);
        bad = 1;
      } else {
        printf("%s: ok\n", argv[i]);
        doline_case_destroy(c);
      }
    }
    fflush(stdout);
    return bad ? 2 : 0;
  }
  fprintf(stderr, "doline config: unknown option '%s'\n", argv[1]);
  usage(stderr);
  return 2;
}
