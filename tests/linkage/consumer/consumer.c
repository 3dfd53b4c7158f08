/* Calls one function of each installed doline library and prints the results. */
#include <stdio.h>

#include <doline/io.h>

int main(void)
{
  printf("doline %s\n", doline_version());
  return 0;
}
