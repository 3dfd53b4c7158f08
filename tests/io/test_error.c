/* The error channel: codes round-trip, messages are per call, prefixes compose. */
#include <string.h>

#include "check.h"
#include "doline/error.h"

int main(void)
{
  CHECK(doline_error(DOLINE_ERANGE, "porosity %g must be in [0, 1)", 1.2) == DOLINE_ERANGE);
  CHECK(strcmp(doline_errmsg(), "porosity 1.2 must be in [0, 1)") == 0);
  CHECK(doline_error_prefix(DOLINE_ERANGE, "a.ini:3: ") == DOLINE_ERANGE);
  CHECK(strcmp(doline_errmsg(), "a.ini:3: porosity 1.2 must be in [0, 1)") == 0);
  CHECK(strcmp(doline_strerror(DOLINE_ESINGULAR), "singular system") == 0);
  CHECK(strcmp(doline_strerror(12345), "unknown error") == 0);
  doline_error_clear();
  CHECK(doline_errmsg()[0] == '\0');
  return check_report("test_error");
}
