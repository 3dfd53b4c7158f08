/* Thread-local error messages behind doline/error.h. */
#include "doline/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define DOLINE_ERRMSG_MAX 1024

static _Thread_local char errmsg[DOLINE_ERRMSG_MAX];

const char *doline_strerror(int code)
{
  switch (code) {
  case DOLINE_OK: return "success";
  case DOLINE_EINVAL: return "invalid argument";
  case DOLINE_ENOMEM: return "out of memory";
  case DOLINE_EIO: return "input/output error";
  case DOLINE_EPARSE: return "parse error";
  case DOLINE_ERANGE: return "value out of range";
  case DOLINE_ESINGULAR: return "singular system";
  case DOLINE_ENOCONV: return "no convergence";
  case DOLINE_ENUMERIC: return "non-finite values";
  case DOLINE_ECORRUPT: return "corrupt or truncated data";
  case DOLINE_EUNSUP: return "unsupported";
  default: return "unknown error";
  }
}

int doline_error(int code, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(errmsg, sizeof errmsg, fmt, ap);
  va_end(ap);
  return code;
}

int doline_error_prefix(int code, const char *fmt, ...)
{
  char head[DOLINE_ERRMSG_MAX], old[DOLINE_ERRMSG_MAX];
  va_list ap;
  memcpy(old, errmsg, sizeof old);
  va_start(ap, fmt);
  vsnprintf(head, sizeof head, fmt, ap);
  va_end(ap);
  /* Concatenate by hand: snprintf("%s%s") of two full buffers trips -Wformat-truncation. */
  size_t nh = strlen(head), no = strlen(old);
  if (nh > sizeof errmsg - 1)
    nh = sizeof errmsg - 1;
  if (no > sizeof errmsg - 1 - nh)
    no = sizeof errmsg - 1 - nh;
  memcpy(errmsg, head, nh);
  memcpy(errmsg + nh, old, no);
  errmsg[nh + no] = '\0';
  return code;
}

const char *doline_errmsg(void) { return errmsg; }

void doline_error_clear(void) { errmsg[0] = '\0'; }
