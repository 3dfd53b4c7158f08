/* doline version: prints the version, the source revision and the build's optional features. */
#include <stdio.h>

#include "doline/io.h"

const char cmd_version_summary[] = "print the version, source revision and build features";

int cmd_version(int argc, char **argv)
{
  (void)argc;
  (void)argv;
  printf("doline %s\nrevision: %s\nfeatures: %s\n", doline_version(), doline_revision(), doline_build_features());
  return 0;
}
