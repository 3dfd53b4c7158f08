/* doline/io.h: the shared I/O layer (libdoline-io): version, logging, progress,
 * atomic file writes and checksums, HDF5 run files. Case files are in doline/case.h.
 *
 * Every fallible function returns a doline_status (doline/error.h) and records a one-line
 * message readable with doline_errmsg(); nothing here exits or aborts. No HDF5 header is
 * needed to use this header. */
#ifndef DOLINE_IO_H
#define DOLINE_IO_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "doline/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define DOLINE_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define DOLINE_PRINTF(f, a)
#endif

/* ---------------------------------------------------------------- version */

/* "MAJOR.MINOR.PATCH" of the installed libraries. */
const char *doline_version(void);

/* The source revision the libraries were built from (`git describe --always --dirty`, e.g.
 * "ca56128e1f0a-dirty"), "unknown" when built outside a git checkout. */
const char *doline_revision(void);

/* Space-separated optional features this build has, e.g. "openmp mpi". */
const char *doline_build_features(void);

/* ---------------------------------------------------------------- logging
 * One line per message on the log stream (stderr unless changed):
 *   2026-12-12T21:01:10Z doline warn: surface gap 0.1 m is large
 * Messages above the current level are dropped. The level and the stream are the only
 * process-wide state of the logger (plain variables: set them from the main thread before
 * starting worker threads). A message goes out with one fputs, so lines from several
 * threads do not interleave within a line. */
typedef enum doline_log_level {
  DOLINE_LOG_ERROR = 0,
  DOLINE_LOG_WARN = 1,
  DOLINE_LOG_INFO = 2, /* the default */
  DOLINE_LOG_DEBUG = 3
} doline_log_level;

void doline_log_set_level(doline_log_level level);
doline_log_level doline_log_get_level(void);

/* Parses "error", "warn" (or "warning"), "info", "debug" (case-insensitive).
 * Returns DOLINE_EINVAL for anything else, leaving *level unchanged. */
int doline_log_level_parse(const char *word, doline_log_level *level);

/* Stream of the log lines; NULL restores stderr. The stream is not owned (never closed). */
void doline_log_set_stream(FILE *stream);

/* A second stream that receives a copy of every line written (e.g. a run's log file, while
 * the terminal keeps the lines too); NULL: none. Not owned (never closed). */
void doline_log_set_copy(FILE *copy);

/* Writes one message (a trailing newline is added when missing). */
void doline_log(doline_log_level level, const char *fmt, ...) DOLINE_PRINTF(2, 3);

#define doline_log_error(...) doline_log(DOLINE_LOG_ERROR, __VA_ARGS__)
#define doline_log_warn(...) doline_log(DOLINE_LOG_WARN, __VA_ARGS__)
#define doline_log_info(...) doline_log(DOLINE_LOG_INFO, __VA_ARGS__)
#define doline_log_debug(...) doline_log(DOLINE_LOG_DEBUG, __VA_ARGS__)

/* Seconds on the monotonic clock (CLOCK_MONOTONIC): differences are elapsed wall time, immune to
 * changes of the system time; the origin is arbitrary. The one clock of every module's timings. */
double doline_clock_seconds(void);

/* ---------------------------------------------------------------- progress
 * A progress reporter for long loops (DEM steps, growth rounds, BEM assembly).
 * On a terminal (isatty of the stream) it rewrites one line with '\r':
 *   settle  12000/50000  24.0%  3.1e+03 step/s  ETA 0:00:12  round=3 SR=2.1e-05
 * at most every 0.2 s; otherwise (a log file, CI) it writes a plain line at most every
 * 10 s (an info-level log line, or a bare line when a stream was set). Log messages written while a terminal line is showing clear it first and the next
 * update redraws it. A reporter belongs to one thread. */
typedef struct doline_progress doline_progress;

typedef enum doline_progress_mode {
  DOLINE_PROGRESS_AUTO = 0, /* terminal line when isatty(stream), plain lines otherwise */
  DOLINE_PROGRESS_TTY,      /* always the rewritten line */
  DOLINE_PROGRESS_PLAIN,    /* always plain lines */
  DOLINE_PROGRESS_QUIET     /* nothing */
} doline_progress_mode;

/* A reporter for `total` steps (0: unknown total, then no percentage and no ETA), writing
 * to the log stream. label is copied (at most 31 characters are kept).
 * Returns DOLINE_ENOMEM or DOLINE_EINVAL (NULL out). Free with doline_progress_destroy. */
int doline_progress_create(const char *label, long long total, doline_progress **out);

/* Frees the reporter; a terminal line still showing is ended with a newline. NULL is fine. */
void doline_progress_destroy(doline_progress *p);

/* Overrides: output mode, stream (NULL: the log stream), minimum seconds between updates
 * (negative keeps the default: 0.2 s on a terminal, 10 s plain), and the clock
 * (seconds, monotonic; NULL restores the real clock) so tests can drive time. */
void doline_progress_set_mode(doline_progress *p, doline_progress_mode mode);
void doline_progress_set_stream(doline_progress *p, FILE *stream);
void doline_progress_set_interval(doline_progress *p, double tty_seconds, double plain_seconds);
void doline_progress_set_clock(doline_progress *p, double (*now)(void *ctx), void *ctx);
void doline_progress_set_total(doline_progress *p, long long total);
/* Restarts the clock at step step0: rate, ETA and "took" count from now and that step (the
 * rounds of a run after its generation, or after a resume at round step0). */
void doline_progress_set_origin(doline_progress *p, long long step0);
/* What a step counts, shown in the rate ("round" gives "0.5 round/s"); NULL or "" restores
 * "step"; at most 15 characters are kept. */
void doline_progress_set_unit(doline_progress *p, const char *unit);

/* Sets (or replaces) a free-form field shown after the ETA as name=value, e.g.
 * doline_progress_field(p, "SR", "%.1e", ratio). At most 8 fields, 23-character names and
 * 47-character values; extra fields are ignored. Shown at the next update. */
void doline_progress_field(doline_progress *p, const char *name, const char *fmt, ...)
    DOLINE_PRINTF(3, 4);

/* Reports that `step` steps of the total are done. Cheap when throttled (one clock read).
 * Returns 1 when a line was written, 0 otherwise. */
int doline_progress_update(doline_progress *p, long long step);

/* Writes the final state unconditionally (with elapsed time instead of ETA), ending a
 * terminal line with a newline. step < 0: the last step given to doline_progress_update. */
void doline_progress_finish(doline_progress *p, long long step);

/* Formats the line into buf (no '\r', no newline) as it would be shown `elapsed_seconds`
 * after creation (rate = step / elapsed); returns the length written. For tests and logs. */
int doline_progress_format(const doline_progress *p, long long step, double elapsed_seconds,
                           char *buf, size_t size);

/* ---------------------------------------------------------------- checksums */

/* CRC-32 (ISO-HDLC / IEEE 802.3 / zlib): polynomial 0x04C11DB7 (reflected 0xEDB88320),
 * initial value 0xFFFFFFFF, reflected in and out, final XOR 0xFFFFFFFF. Incremental:
 * start with crc = 0 and pass the previous result for the next chunk. The check value
 * doline_crc32(0, "123456789", 9) is 0xCBF43926. */
uint32_t doline_crc32(uint32_t crc, const void *buf, size_t n);

/* ---------------------------------------------------------------- atomic writes
 * A file appears at `path` complete or not at all: data go to a temporary file in the same
 * directory (".NAME.tmp.XXXXXX"), which is flushed, fsync'ed, renamed over `path`, and the
 * directory is fsync'ed so the rename survives a power cut. Until the commit the old file
 * at `path` (if any) stays untouched; a crash leaves at most a stray temporary file. */

/* Writes n bytes of buf to path atomically. DOLINE_EIO with the failing step and errno text. */
int doline_write_atomic(const char *path, const void *buf, size_t n);

/* Streaming variant, for writers that produce data piece by piece or write the file by
 * another library (HDF5: create the file at *tmp_path, close it, then commit). */
typedef struct doline_atomic doline_atomic;

/* Creates the temporary file (mode 0666 minus umask) and returns the handle; *tmp_path
 * (may be NULL) points to its name, owned by the handle and valid until commit/abort. */
int doline_atomic_begin(const char *path, doline_atomic **out, const char **tmp_path);

/* The stdio stream open on the temporary file (write with fwrite/fprintf if convenient). */
FILE *doline_atomic_stream(doline_atomic *a);

/* Appends n bytes to the temporary file. DOLINE_EIO on a short write. */
int doline_atomic_write(doline_atomic *a, const void *buf, size_t n);

/* Flushes, fsyncs, closes and renames the temporary file onto the target, then fsyncs the
 * directory. Frees the handle whatever the outcome; on failure the temporary file is
 * removed and the old target is left as it was. */
int doline_atomic_commit(doline_atomic *a);

/* Removes the temporary file and frees the handle; the target is untouched. NULL is fine. */
void doline_atomic_abort(doline_atomic *a);

/* ---------------------------------------------------------------- checkpoints
 * A checkpoint file holds named binary sections (a DEM snapshot, a driver's state, ...):
 * a header (magic "DOLINECK", format version, section count, total data length, one entry per
 * section with its name, size and CRC-32), a CRC-32 over the header, then the section data,
 * each padded to 8 bytes. Written atomically (doline_atomic_*): a crash leaves the old file.
 * The loader reads the file once and checks every count and length against the bytes that are
 * left before it allocates, then every checksum: a truncated, bit-flipped or foreign file
 * gives DOLINE_ECORRUPT and one line "FILE: section 'NAME': what is wrong" (or "FILE: header:
 * ..."), never a crash. Integers are little-endian; section bytes are the caller's (a
 * snapshot is for restart on the same build, dem.h). */
typedef struct doline_ckpt doline_ckpt;

#define DOLINE_CKPT_VERSION 1
#define DOLINE_CKPT_NAME_MAX 63 /* section names: 1-63 characters of A-Z a-z 0-9 _ . - */

/* Writes n sections (names[k], sizes[k] bytes at data[k]; data[k] may be NULL when
 * sizes[k] == 0) to path atomically. Names must be valid and distinct (DOLINE_EINVAL). */
int doline_ckpt_write(const char *path, size_t n, const char *const *names,
                      const void *const *data, const size_t *sizes);

/* Reads and verifies a checkpoint file. DOLINE_EIO when it cannot be read, DOLINE_ECORRUPT
 * when damaged. Free with doline_ckpt_destroy. */
int doline_ckpt_read(const char *path, doline_ckpt **out);

/* The same from memory (the bytes are copied); label names the data in messages (NULL:
 * "(memory)"). flags DOLINE_CKPT_SKIP_CRC skips the checksums, the header's and the sections'
 * (fuzzing the structure checks behind them); every length is still checked. */
enum { DOLINE_CKPT_SKIP_CRC = 1 };
int doline_ckpt_parse(const void *buf, size_t size, const char *label, unsigned flags,
                      doline_ckpt **out);

/* A section by name: *data (8-byte aligned, valid until doline_ckpt_destroy) and *size
 * (either may be NULL). DOLINE_ECORRUPT "FILE: no section 'NAME'" when it is missing. */
int doline_ckpt_section(const doline_ckpt *ck, const char *name, const void **data, size_t *size);

size_t doline_ckpt_count(const doline_ckpt *ck);                /* number of sections */
const char *doline_ckpt_name(const doline_ckpt *ck, size_t i);   /* NULL past the end */
const char *doline_ckpt_path(const doline_ckpt *ck);             /* the file (or label) */
void doline_ckpt_destroy(doline_ckpt *ck);                       /* NULL is fine */

/* ---------------------------------------------------------------- HDF5 run files
 * An opaque handle on one HDF5 file. Objects are named by absolute or relative paths
 * ("/rounds", "snapshots/0003/x"); "/" is the root group. Numeric datasets carry a string
 * attribute "unit" (SI, "1" for dimensionless, "" if not given). HDF5's own error printing is
 * switched off; every HDF5 failure becomes a doline status with a message that names the
 * file, the object and HDF5's innermost reason. Files that are not HDF5 or are truncated
 * give DOLINE_ECORRUPT.
 *
 * Tables (per-round results, histories): a group with attribute "doline_table" = "columns"
 * and "columns" = "name1,name2,...", holding one 1-D chunked, extendable double dataset per
 * column (each with its "unit"), all of the same length. One dataset per column keeps every
 * column readable on its own by h5py/ParaView and lets columns be added later. */
typedef struct doline_h5 doline_h5;

/* Creates (truncating) a file for writing. */
int doline_h5_create(const char *path, doline_h5 **out);

/* Opens an existing file, read-only unless writable != 0. */
int doline_h5_open(const char *path, int writable, doline_h5 **out);

/* Flushes and closes; returns the status of the close. NULL is fine. */
int doline_h5_close(doline_h5 *h);

/* Flushes buffered data to the file (so a reader or a crash sees it). */
int doline_h5_flush(doline_h5 *h);

/* Creates a group and any missing parents; an existing group is fine. */
int doline_h5_create_group(doline_h5 *h, const char *path);

/* 1 when an object (group or dataset) exists at path, 0 when not. */
int doline_h5_exists(doline_h5 *h, const char *path);

/* Copies the object at path (a dataset, or a group with everything in it) of src to the same
 * path of dst, creating missing parent groups; an existing object at path in dst is an error. */
int doline_h5_copy(doline_h5 *src, const char *path, doline_h5 *dst);

/* The names of the members of the group at path (sorted by name), malloc'ed; free them with
 * doline_h5_free_strings. */
int doline_h5_list(doline_h5 *h, const char *path, char ***names, size_t *n);

/* String attribute on the object at obj ("/" for the file). Replaces an existing one.
 * get: *value is malloc'ed, the caller frees it. */
int doline_h5_set_attr(doline_h5 *h, const char *obj, const char *name, const char *value);
int doline_h5_get_attr(doline_h5 *h, const char *obj, const char *name, char **value);

/* The full case text as the root attribute "case" (so a run file documents itself). */
int doline_h5_set_case_text(doline_h5 *h, const char *text);
int doline_h5_get_case_text(doline_h5 *h, char **text);

/* Writes a new dataset of rank 1 or 2 (dims[0] rows x dims[1] columns, row-major data),
 * creating parent groups. unit: SI unit string stored as attribute "unit" (NULL: "").
 * An existing dataset of the same name is an error (DOLINE_EINVAL). */
int doline_h5_write_double(doline_h5 *h, const char *path, int rank, const size_t *dims,
                           const double *data, const char *unit);
int doline_h5_write_int64(doline_h5 *h, const char *path, int rank, const size_t *dims,
                          const int64_t *data, const char *unit);

/* Shape of a dataset: *rank (1 or 2) and dims[0..rank-1] (dims has room for 2). */
int doline_h5_shape(doline_h5 *h, const char *path, int *rank, size_t dims[2]);

/* Reads a whole dataset of rank 1 or 2 into a malloc'ed array (caller frees), converting
 * from the stored numeric type. rank/dims may be NULL. */
int doline_h5_read_double(doline_h5 *h, const char *path, int *rank, size_t dims[2],
                          double **data);
int doline_h5_read_int64(doline_h5 *h, const char *path, int *rank, size_t dims[2],
                         int64_t **data);

/* Tables (see above). create: ncol named columns (names must be distinct and contain no
 * ',' or '/'), units[i] may be NULL ("" then); the table starts with 0 rows. */
int doline_h5_table_create(doline_h5 *h, const char *path, size_t ncol,
                           const char *const *names, const char *const *units);

/* Appends one row: row[i] is the value of column i, in creation order. */
int doline_h5_table_append(doline_h5 *h, const char *path, const double *row);

/* Number of columns and rows of a table (either pointer may be NULL). */
int doline_h5_table_size(doline_h5 *h, const char *path, size_t *ncol, size_t *nrows);

/* Reads one column by name into a malloc'ed array of *n values (caller frees). */
int doline_h5_table_column(doline_h5 *h, const char *path, const char *column,
                           double **data, size_t *n);

/* Lists of strings (names, statuses, messages of a summary): a 1-D dataset of variable-length
 * UTF-8 strings. write: n strings (none NULL); an existing dataset is an error (DOLINE_EINVAL).
 * read: *strs receives n malloc'ed strings in a malloc'ed array, freed with
 * doline_h5_free_strings(*strs, *n). */
int doline_h5_write_strings(doline_h5 *h, const char *path, size_t n, const char *const *strs);
int doline_h5_read_strings(doline_h5 *h, const char *path, char ***strs, size_t *n);
void doline_h5_free_strings(char **strs, size_t n);

#ifdef __cplusplus
}
#endif
#endif
