/* doline/error.h: status codes and error messages shared by every doline library.
 *
 * Every fallible library function returns an int status: DOLINE_OK (0) on success,
 * one of the codes below on failure. The function that detects the failure records a
 * one-line human-readable message (thread-local) with doline_error(); the caller reads
 * it with doline_errmsg(). Libraries never print to stderr for errors and never exit(). */
#ifndef DOLINE_ERROR_H
#define DOLINE_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum doline_status {
  DOLINE_OK = 0,
  DOLINE_EINVAL,    /* invalid argument or inconsistent setup */
  DOLINE_ENOMEM,    /* allocation failed */
  DOLINE_EIO,       /* file could not be opened, read or written */
  DOLINE_EPARSE,    /* malformed input (case file syntax, command line) */
  DOLINE_ERANGE,    /* value outside its allowed range */
  DOLINE_ESINGULAR, /* singular or indefinite linear system */
  DOLINE_ENOCONV,   /* iteration hit its cap without converging */
  DOLINE_ENUMERIC,  /* non-finite values or a blow-up */
  DOLINE_ECORRUPT,  /* truncated file, checksum mismatch, wrong format */
  DOLINE_EUNSUP     /* valid but unsupported configuration */
} doline_status;

/* Short fixed description of a status code ("invalid argument", ...). */
const char *doline_strerror(int code);

/* Records a printf-style message for the calling thread and returns code, so that
 * `return doline_error(DOLINE_EINVAL, "radius %g m must be > 0", r);` reads naturally. */
int doline_error(int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Prefixes the current message with context ("reading cases/a.ini: " + old message). */
int doline_error_prefix(int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The last message recorded on this thread ("" when none). */
const char *doline_errmsg(void);

/* Clears the message of this thread. */
void doline_error_clear(void);

/* GSL calls inside doline return errors instead of aborting. GSL reports a failure (no
 * memory, a non-finite objective, a singular system) through one process-wide handler whose
 * default aborts. Between doline_gsl_begin() and doline_gsl_end() on a thread, a GSL error is
 * recorded for that thread and the call returns its GSL status; doline_gsl_end() returns
 * DOLINE_OK, or the scope's first error as a doline status with its message. Outside a scope
 * the host's handler (the one installed when a scope last began, GSL's default: print and
 * abort) is called as before, so a host program keeps its own handling. Scopes nest: an error
 * belongs to the innermost open scope only. */
void doline_gsl_begin(void);
int doline_gsl_end(void);

#ifdef __cplusplus
}
#endif
#endif
