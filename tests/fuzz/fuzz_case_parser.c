/* libFuzzer harness for the case-file parser: any bytes must give either a parsed case or
 * a clean error with a message, never a crash, a leak or undefined behaviour. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "doline/case.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  char *text = malloc(size + 1);
  if (!text)
    return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  doline_case *c = NULL;
  int rc = doline_case_parse_string(text, "fuzz.ini", &c);
  if (rc == DOLINE_OK) {
    /* A parsed case answers its queries for every section it has. */
    size_t n = doline_case_section_count(c, "");
    for (size_t i = 0; i < n; i++)
      (void)doline_case_has_section(c, doline_case_section_name(c, "", i));
    (void)doline_case_text(c);
    doline_case_destroy(c);
  } else if (c != NULL || doline_errmsg()[0] == '\0') {
    abort(); /* failure must leave no case behind and must say why */
  }
  free(text);
  return 0;
}
