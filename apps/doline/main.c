/* doline: the command-line front end. Dispatches to the sub-commands of commands.h. */
#include <stdio.h>
#include <string.h>

#include "commands.h"

static const doline_command *const commands = doline_commands;

static void usage(FILE *f)
{
  fprintf(f, "usage: doline COMMAND [ARGS]\n\ncommands:\n");
  for (const doline_command *c = commands; c->name; c++)
    fprintf(f, "  %-10s %s\n", c->name, c->summary);
  fprintf(f, "\n`doline COMMAND --help` describes each command.\n");
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    usage(stdout);
    return 0;
  }
  for (const doline_command *c = commands; c->name; c++)
    if (!strcmp(argv[1], c->name))
      return c->run(argc - 1, argv + 1);
  fprintf(stderr, "doline: unknown command '%s'\n", argv[1]);
  usage(stderr);
  return 2;
}
