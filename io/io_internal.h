/* Internal helpers shared by the files of libdoline-io (not installed). */
#ifndef DOLINE_IO_INTERNAL_H
#define DOLINE_IO_INTERNAL_H

#include <stdio.h>

/* The stream log lines go to (stderr unless doline_log_set_stream changed it). */
FILE *doline__log_stream(void);

/* A progress reporter tells the logger that a terminal line (no newline yet) is showing on
 * `stream` (NULL: none), so that a log message first clears it with "\r\033[K". */
void doline__log_set_open_line(FILE *stream);

/* The stream with a terminal line showing (NULL: none, or a log message cleared it). */
FILE *doline__log_open_line(void);

#endif
