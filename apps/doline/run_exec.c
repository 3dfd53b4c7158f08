/* The run framework (run.h): case loading with overrides, output directory, log file, HDF5
 * run file with status, progress line, dispatch on [case] mode. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "run.h"
#include "run_model.h"

void run_utc_now(char buf[32])
{
  time_t t = time(NULL);
  struct tm tm;
  gmtime_r(&t, &tm);
  strftime(buf, 32, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

int run_mkdirs(const char *path)
{
  size_t n = strlen(path);
  if (n == 0 || n >= 4096)
    return doline_error(DOLINE_EINVAL, "output directory '%s': empty or too long", path);
  char buf[4096];
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] != '/' && buf[i] != '\0')
      continue;
    char keep = buf[i];
    buf[i] = '\0';
    struct stat st;
    if (mkdir(buf, 0777) != 0) {
      int e = errno;
      /* a file in the way is the user's path (bad input); a permission or disk error is not */
      if (e == EEXIST && (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)))
        return doline_error(DOLINE_EINVAL, "cannot create the output directory %s: exists and is not a directory",
                            buf);
      if (e == ENOTDIR)
        return doline_error(DOLINE_EINVAL, "cannot create the output directory %s: a part of the path is a file", buf);
      if (e != EEXIST)
        return doline_error(DOLINE_EIO, "cannot create the output directory %s: %s", buf, strerror(e));
    }
    buf[i] = keep;
  }
  return DOLINE_OK;
}

/* Reads a whole (small) text file; the case parser checks what it holds. */
static int read_text(const char *path, char **text)
{
  *text = NULL;
  FILE *f = fopen(path, "rb");
  if (!f)
    return doline_error(DOLINE_EIO, "%s: cannot open the case file: %s", path, strerror(errno));
  struct stat st;
  if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
    fclose(f);
    return doline_error(DOLINE_EIO, "%s: cannot read the case file: %s", path, strerror(EISDIR));
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  int rc = DOLINE_OK;
  while (buf) {
    if (n + 1 >= cap) {
      if (cap >= (1u << 20)) {
        rc = doline_error(DOLINE_EPARSE, "%s: too large for a case file; allowed: at most 1 MiB", path);
        break;
      }
      char *nb = realloc(buf, cap * 2);
      if (!nb)
        break;
      buf = nb;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - 1 - n, f);
    n += got;
    if (got == 0)
      break;
  }
  if (!buf)
    rc = doline_error(DOLINE_ENOMEM, "%s: out of memory", path);
  else if (!rc && ferror(f))
    rc = doline_error(DOLINE_EIO, "%s: cannot read the case file: %s", path, strerror(errno));
  else if (!rc && memchr(buf, '\0', n))
    rc = doline_error(DOLINE_EPARSE, "%s: binary data (a NUL byte): not a text case file; allowed: UTF-8 text", path);
  fclose(f);
  if (rc) {
    free(buf);
    return rc;
  }
  buf[n] = '\0';
  *text = buf;
  return DOLINE_OK;
}

static char *dup_s(const char *s)
{
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d)
    memcpy(d, s, n);
  return d;
}

static char *trim(char *b, char *e)
{
  while (b < e && isspace((unsigned char)*b))
    b++;
  while (e > b && isspace((unsigned char)e[-1]))
    e--;
  *e = '\0';
  return b;
}

int run_override_parse(char *item, run_override *o)
{
  char *eq = strchr(item, '=');
  if (!eq)
    return 0;
  char *dot = NULL;
  for (char *q = item; q < eq; q++)
    if (*q == '.')
      dot = q;
  if (!dot)
    return 0;
  char *end = item + strlen(item);
  o->value = trim(eq + 1, end);
  o->key = trim(dot + 1, eq);
  o->section = trim(item, dot);
  return o->section[0] && o->key[0] && o->value[0];
}

/* run_case_text with the line map of the overrides (doline_case_text_override_map). */
static int case_text_map(const run_request *rq, char **text, char **dir, int **map, size_t *nmap);

int run_case_text(const run_request *rq, char **text, char **dir)
{
  int *map = NULL;
  size_t nmap = 0;
  int rc = case_text_map(rq, text, dir, &map, &nmap);
  free(map);
  return rc;
}

static int case_text_map(const run_request *rq, char **text, char **dir, int **map, size_t *nmap)
{
  *text = NULL;
  *map = NULL;
  *nmap = 0;
  if (dir)
    *dir = NULL;
  char *t = NULL;
  int rc;
  if (rq->case_path) {
    rc = read_text(rq->case_path, &t);
  } else if (rq->case_text) {
    t = dup_s(rq->case_text);
    rc = t ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
  } else {
    rc = doline_error(DOLINE_EINVAL, "no case given");
  }
  for (size_t i = 0; !rc && i < rq->noverrides; i++) {
    char *nt = NULL;
    const run_override *o = &rq->overrides[i];
    rc = doline_case_text_override_map(t, o->section, o->key, o->value, &nt, map, nmap);
    free(t);
    t = nt;
  }
  if (rc) {
    free(t);
    free(*map);
    *map = NULL;
    return rc;
  }
  if (dir) {
    char *d = run_path_dir(rq->case_path);
    if (!d) {
      free(t);
      free(*map);
      *map = NULL;
      return doline_error(DOLINE_ENOMEM, "out of memory");
    }
    *dir = d;
  }
  *text = t;
  return DOLINE_OK;
}

static int load_case(const run_request *rq, doline_case **c)
{
  *c = NULL;
  if (rq->case_path && rq->noverrides == 0)
    return doline_case_load(rq->case_path, c);
  char *text = NULL, *dir = NULL;
  int *map = NULL; /* messages give the file's line numbers, not the overridden text's */
  size_t nmap = 0;
  int rc = case_text_map(rq, &text, &dir, &map, &nmap);
  if (!rc)
    rc = doline_case_parse_string_map(text, rq->case_path ? rq->case_path : rq->case_name, dir, map, nmap, 0, c);
  free(text);
  free(dir);
  free(map);
  return rc;
}

int run_output_dir(const run_request *rq, const doline_case *c, char **dir)
{
  *dir = NULL;
  if (rq->task_dir) {
    *dir = dup_s(rq->task_dir);
  } else {
    const char *root = rq->output_root, *name = "";
    if (!root)
      doline_case_get_string(c, "output", "directory", &root);
    if (!*root)
      return doline_error(DOLINE_EINVAL, "%s:%d: [output] directory: empty (the run would write at the file "
                          "system's root); allowed: a path, e.g. out", doline_case_path(c),
                          doline_case_line(c, "output", "directory"));
    doline_case_get_string(c, "case", "name", &name);
    size_t n = strlen(root) + strlen(name) + 2;
    if ((*dir = malloc(n)))
      snprintf(*dir, n, "%s/%s", root, name);
  }
  return *dir ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
}

/* The case name names a directory: one plain path component. */
static int check_name(const doline_case *c, const char *name)
{
  int line = doline_case_line(c, "case", "name");
  if (!*name || !strcmp(name, ".") || !strcmp(name, "..") || strchr(name, '/') || strlen(name) > 200)
    return doline_error(DOLINE_EPARSE, "%s:%d: [case] name: '%s' cannot name the output directory; allowed: 1-200 characters, no '/', not '.' or '..'",
                        doline_case_path(c), line, name);
  return DOLINE_OK;
}

static void set_msg(run_report *rep, int status, const char *msg)
{
  rep->status = status;
  snprintf(rep->message, sizeof rep->message, "%s", msg);
}

int run_file_read(const char *path, char **status, char **case_text, char **message, double *wall,
                  run_results *res, int *have_results)
{
  if (status)
    *status = NULL;
  if (case_text)
    *case_text = NULL;
  if (message)
    *message = NULL;
  if (have_results)
    *have_results = 0;
  doline_h5 *h = NULL;
  int rc = doline_h5_open(path, 0, &h);
  if (rc)
    return rc;
  if (status)
    rc = doline_h5_get_attr(h, "/", "status", status);
  if (!rc && case_text)
    rc = doline_h5_get_case_text(h, case_text);
  if (!rc && message && doline_h5_get_attr(h, "/", "message", message)) {
    *message = NULL; /* only failed runs have one */
    doline_error_clear();
  }
  char *w = NULL;
  if (!rc && wall) {
    *wall = NAN;
    if (!doline_h5_get_attr(h, "/", "wall_time", &w))
      *wall = strtod(w, NULL);
    free(w);
  }
  if (!rc && res && doline_h5_exists(h, "/results") == 1) {
    double row[RUN_NRESULTS];
    int ok = 1;
    for (int k = 0; k < RUN_NRESULTS && ok; k++) {
      double *col = NULL;
      size_t n = 0;
      if (doline_h5_table_column(h, "/results", run_result_names[k], &col, &n) || n != 1) {
        /* run files written before the columns after the first 7 existed */
        if (k >= RUN_NRESULTS_V1)
          row[k] = NAN;
        else
          ok = 0;
      } else {
        row[k] = col[0];
      }
      free(col);
    }
    if (ok) {
      run_results_from_row(row, res);
      char *s = NULL;
      if (!doline_h5_get_attr(h, "/", "seed", &s))
        res->seed = strtoll(s, NULL, 10);
      free(s);
      if (have_results)
        *have_results = 1;
    }
    doline_error_clear();
  }
  doline_h5_close(h);
  if (rc) {
    if (status) {
      free(*status);
      *status = NULL;
    }
    if (case_text) {
      free(*case_text);
      *case_text = NULL;
    }
  }
  return rc;
}

int run_file_done(const char *dir, const char *case_text, double *wall, run_results *res)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, RUN_FILE);
  struct stat st;
  if (stat(path, &st) != 0) /* no run file: not run (no error to leave behind) */
    return 0;
  char *status = NULL, *text = NULL;
  int have = 0, done = 0;
  if (run_file_read(path, &status, &text, NULL, wall, res, &have) == DOLINE_OK)
    done = !strcmp(status, "ok") && have && !strcmp(text, case_text);
  doline_error_clear();
  free(status);
  free(text);
  return done;
}

/* The run file session every mode shares: the log file, the HDF5 run file with the case
 * text, build and start attributes and status "running"; closing it writes the end time,
 * wall time, the message of a failed run and the final status. */
typedef struct run_session {
  FILE *logf;
  doline_h5 *h5;
  double t0;
  int resumed;
  int lock_fd; /* holds RUN_LOCK for the session (-1: none) */
} run_session;

#define RUN_LOCK ".doline.lock"

/* One run at a time in a directory: a second one would truncate the first's log and replace
 * its files under it. A POSIX record lock, released when the process ends however it ends. */
static int lock_dir(const char *dir, int *fd)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, RUN_LOCK);
  *fd = open(path, O_RDWR | O_CREAT, 0644);
  if (*fd < 0)
    return doline_error(DOLINE_EIO, "cannot create the lock %s: %s", path, strerror(errno));
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (fcntl(*fd, F_SETLK, &fl) != 0) {
    int e = errno;
    close(*fd);
    *fd = -1;
    if (e == EACCES || e == EAGAIN)
      return doline_error(DOLINE_EINVAL, "%s: another doline run is writing this directory (it holds %s): wait "
                          "for it to end, or write elsewhere (--output)", dir, RUN_LOCK);
    return doline_error(DOLINE_EIO, "cannot lock %s: %s", path, strerror(e));
  }
  return DOLINE_OK;
}

/* A new run in a directory replaces the run that was there: what that run wrote and this one
 * may not (a checkpoint --resume would take for this run's, another mode's profile, an
 * interrupted run file whose snapshots a resume would copy) goes first, its run.h5 too, so that
 * a failure to start this run leaves no run file saying "ok" without its outputs. */
static void clear_previous(const char *dir)
{
  static const char *const names[] = {RUN_FILE,  RUN_CHECKPOINT, RUN_CHECKPOINT_PREV, "checkpoint.new.ck",
                                      RUN_FILE_INTERRUPTED, RUN_CSV, RUN_PNG, "picture.png", "sites.csv",
                                      "sites.png", "rounds.csv", "profiles.png"};
  char path[4400];
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
    snprintf(path, sizeof path, "%s/%s", dir, names[k]);
    if (unlink(path) != 0 && errno != ENOENT)
      doline_log_warn("cannot remove the earlier run's %s: %s", path, strerror(errno));
  }
  snprintf(path, sizeof path, "%s/pictures", dir);
  DIR *d = opendir(path);
  struct dirent *e;
  while (d && (e = readdir(d))) {
    size_t n = strlen(e->d_name);
    if (n > 4 && !strcmp(e->d_name + n - 4, ".png")) {
      char p2[4800];
      snprintf(p2, sizeof p2, "%s/%s", path, e->d_name);
      unlink(p2);
    }
  }
  if (d)
    closedir(d);
}

/* A resume killed before it ended left run.interrupted.h5 (what the runs before it wrote) and
 * its own run.h5 (the snapshots it copied or wrote since): the snapshots only run.h5 has go into
 * the interrupted file, which stays the one the next resume copies from; run.h5 is then
 * written anew. Renaming run.h5 over it lost the earlier snapshots when the resume was killed
 * before copying them. */
static void keep_interrupted(const char *cur, const char *old)
{
  doline_h5 *src = NULL, *dst = NULL;
  char **names = NULL;
  size_t n = 0, moved = 0;
  struct stat st;
  if (stat(cur, &st) != 0) /* killed before it had a run file: nothing to keep */
    return;
  int rc = doline_h5_open(cur, 0, &src);
  if (!rc && doline_h5_exists(src, "/snapshots"))
    rc = doline_h5_list(src, "/snapshots", &names, &n);
  if (!rc && n)
    rc = doline_h5_open(old, 1, &dst);
  for (size_t k = 0; k < n && !rc; k++) {
    char p[300];
    snprintf(p, sizeof p, "/snapshots/%s", names[k]);
    if (!doline_h5_exists(dst, p) && !(rc = doline_h5_copy(src, p, dst)))
      moved++;
  }
  doline_h5_free_strings(names, n);
  int rc2 = doline_h5_close(dst);
  doline_h5_close(src);
  rc = rc ? rc : rc2;
  if (rc) {
    doline_log_warn("the snapshots of %s not in %s may be lost: %s", cur, old, doline_errmsg());
    doline_error_clear();
  } else if (moved) {
    doline_log_info("%zu snapshots of the unfinished resume's %s kept in %s", moved, cur, old);
  }
}

static void unlock_dir(run_session *ss)
{
  if (ss->lock_fd >= 0)
    close(ss->lock_fd);
  ss->lock_fd = -1;
}

static int session_open(const doline_case *c, const char *dir, const char *mode, const char *describe,
                        const char *resumed_from, run_session *ss, run_report *rep)
{
  memset(ss, 0, sizeof *ss);
  ss->lock_fd = -1;
  if (lock_dir(dir, &ss->lock_fd)) {
    set_msg(rep, RUN_FAILED, doline_errmsg());
    return rep->status;
  }
  if (!resumed_from)
    clear_previous(dir);
  char path[4200], t_start[32];
  snprintf(path, sizeof path, "%s/%s", dir, RUN_LOG);
  /* A resumed run continues the log of the run it resumes: the lines before the checkpoint
   * stay (they are how the state it restores was made). */
  ss->logf = fopen(path, resumed_from ? "a" : "w");
  ss->resumed = resumed_from != NULL;
  if (!ss->logf) {
    doline_error(DOLINE_EIO, "cannot write the log %s: %s", path, strerror(errno));
    set_msg(rep, RUN_FAILED, doline_errmsg());
    unlock_dir(ss);
    return rep->status;
  }
  doline_log_set_copy(ss->logf);
  ss->t0 = doline_clock_seconds();
  run_utc_now(t_start);
  const char *name = "";
  doline_case_get_string(c, "case", "name", &name);
  if (resumed_from)
    doline_log_info("resuming from %s", resumed_from);
  doline_log_info("run %s (%s): doline %s (%s) [%s], output %s", name, doline_case_path(c), doline_version(),
                  doline_revision(), doline_build_features(), dir);
  if (describe && *describe)
    doline_log_info("%s", describe);

  snprintf(path, sizeof path, "%s/%s", dir, RUN_FILE);
  if (resumed_from) {
    /* the interrupted run's file is kept aside: the new one is written from the checkpoint,
     * and what only the old one has (growth snapshots) is copied from it */
    char old[4400];
    snprintf(old, sizeof old, "%s/%s", dir, RUN_FILE_INTERRUPTED);
    struct stat st;
    if (stat(old, &st) == 0)
      keep_interrupted(path, old);
    else if (rename(path, old) != 0 && errno != ENOENT)
      doline_log_warn("cannot keep %s as %s: %s", path, old, strerror(errno));
  }
  long long seed = 0;
  doline_case_get_int(c, "case", "seed", &seed);
  char seedtxt[32];
  snprintf(seedtxt, sizeof seedtxt, "%lld", seed);
  int rc = doline_h5_create(path, &ss->h5);
  if (!rc)
    rc = doline_h5_set_case_text(ss->h5, doline_case_text(c));
  if (!rc)
    rc = doline_h5_set_attr(ss->h5, "/", "case_file", doline_case_path(c));
  if (!rc)
    rc = doline_h5_set_attr(ss->h5, "/", "name", name);
  if (!rc)
    rc = doline_h5_set_attr(ss->h5, "/", "mode", mode);
  if (!rc)
    rc = doline_h5_set_attr(ss->h5, "/", "seed", seedtxt);
  if (!rc)
    rc = doline_h5_set_attr(ss->h5, "/", "doline_version", doline_version());
  if (!rc)
    rc = doline_h5_set_attr(ss->h5, "/", "doline_revision", doline_revision());
  if (!rc)
    rc = doline_h5_set_attr(ss->h5, "/", "build_features", doline_build_features());
  if (!rc)
    rc = doline_h5_set_attr(ss->h5, "/", "start_time", t_start);
  if (!rc && resumed_from)
    rc = doline_h5_set_attr(ss->h5, "/", "resumed_from", resumed_from);
  if (!rc)
    rc = doline_h5_set_attr(ss->h5, "/", "status", "running");
  if (!rc)
    rc = doline_h5_flush(ss->h5);
  if (rc) {
    set_msg(rep, RUN_FAILED, doline_errmsg());
    doline_log_error("%s", rep->message);
    doline_h5_close(ss->h5);
    ss->h5 = NULL;
    doline_log_set_copy(NULL);
    fclose(ss->logf);
    ss->logf = NULL;
    unlock_dir(ss);
    return rep->status;
  }
  return RUN_OK;
}

/* The outputs a run may write, as they are found in dir (the modes write different sets). */
static void list_outputs(const char *dir, char *buf, size_t size)
{
  static const char *const names[] = {RUN_FILE,    RUN_LOG,      "sites.csv",    "sites.png", RUN_CSV,       RUN_PNG,
                                      "picture.png", "rounds.csv", "profiles.png", "pictures/", RUN_CHECKPOINT};
  size_t used = 0;
  buf[0] = '\0';
  for (size_t k = 0; k < sizeof names / sizeof names[0] && used < size; k++) {
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", dir, names[k]);
    struct stat st;
    if (stat(path, &st) != 0)
      continue;
    int w = snprintf(buf + used, size - used, "%s%s", used ? ", " : "", names[k]);
    if (w < 0)
      break;
    used += (size_t)w;
  }
}

/* rc: the outcome of the mode's work (its message is doline_errmsg() when rc != 0). */
static void session_close(run_session *ss, int rc, const char *dir, run_report *rep)
{
  char t_end[32];
  if (rc)
    set_msg(rep, RUN_FAILED, doline_errmsg());
  else
    rep->have_results = 1;
  rep->wall = doline_clock_seconds() - ss->t0;
  run_utc_now(t_end);
  char wall[64];
  snprintf(wall, sizeof wall, "%.6f", rep->wall);
  /* The status goes last: a run file says "ok" only when everything before it was written. */
  int rc2 = doline_h5_set_attr(ss->h5, "/", "end_time", t_end);
  if (!rc2)
    rc2 = doline_h5_set_attr(ss->h5, "/", "wall_time", wall);
  if (!rc2 && rc)
    rc2 = doline_h5_set_attr(ss->h5, "/", "message", rep->message);
  if (!rc2)
    rc2 = doline_h5_set_attr(ss->h5, "/", "status", rc ? "failed" : "ok");
  int rc3 = doline_h5_close(ss->h5);
  ss->h5 = NULL;
  if (!rc && (rc2 || rc3)) {
    set_msg(rep, RUN_FAILED, doline_errmsg());
    rep->have_results = 0;
  }
  if (ss->resumed && rep->status == RUN_OK) {
    /* everything of the interrupted run's file is in the new one now */
    char old[4400];
    snprintf(old, sizeof old, "%s/%s", dir, RUN_FILE_INTERRUPTED);
    unlink(old);
  }
  list_outputs(dir, rep->outputs, sizeof rep->outputs);
  if (rep->status == RUN_OK) {
    run_results *r = &rep->res;
    doline_log_info("done in %.2f s: Uy above the cavity %.4f mm, peak subsidence %.4f mm at x = %g m, peak uplift %.4f mm, peak |Ux| %.4f mm",
                    rep->wall, 1e3 * r->uy_axis, 1e3 * r->peak_subsidence, r->x_peak_subsidence,
                    1e3 * r->peak_uplift, 1e3 * r->peak_ux);
    doline_log_info("wrote %s: %s", dir, rep->outputs);
  } else {
    doline_log_error("run failed: %s", rep->message);
  }
  doline_log_set_copy(NULL);
  fclose(ss->logf);
  ss->logf = NULL;
  unlock_dir(ss);
}

/* mode bem once the output directory exists. */
static int run_bem_mode(const doline_case *c, run_bem *b, const char *dir, int quiet, run_report *rep)
{
  char buf[512];
  run_bem_describe(b, buf, sizeof buf);
  run_session ss;
  if (session_open(c, dir, "bem", buf, NULL, &ss, rep))
    return rep->status;
  doline_progress *pg = NULL;
  if (doline_progress_create("bem", 3, &pg) == DOLINE_OK && quiet)
    doline_progress_set_mode(pg, DOLINE_PROGRESS_QUIET);
  int rc = run_bem_compute(b, pg);
  if (!rc) {
    doline_progress_field(pg, "stage", "writing");
    doline_progress_update(pg, 3);
    rc = run_bem_write(b, ss.h5, dir);
  }
  doline_progress_finish(pg, rc ? 0 : 3);
  doline_progress_destroy(pg);
  if (!rc)
    run_bem_results(b, &rep->res);
  session_close(&ss, rc, dir, rep);
  return rep->status;
}

/* modes dem and hybrid once the output directory exists (run_dem.c does the work); ck: the
 * checkpoint a resumed run continues from (NULL: a new run); box: the stored assembly a new
 * run starts from ([case] assembly; NULL: generate it). */
static int run_dem_mode(const doline_case *c, const run_setup *s, const char *dir, int quiet,
                        run_checkpoint *ck, run_checkpoint *box, run_report *rep)
{
  char buf[512], from[4400];
  run_dem_describe(s, buf, sizeof buf);
  if (ck)
    snprintf(from, sizeof from, "%s (stage %s, round %lld%s)", ck->path, ck->stage, ck->round,
             ck->fallback ? "; the newer checkpoint was unusable" : "");
  run_session ss;
  if (session_open(c, dir, s->hybrid ? "hybrid" : "dem", buf, ck ? from : NULL, &ss, rep))
    return rep->status;
  int rc = run_dem_execute(s, ss.h5, dir, quiet, ck, box, &rep->res);
  session_close(&ss, rc, dir, rep);
  return rep->status;
}

/* 1 when the paths a and b name the same existing directory. */
static int same_dir(const char *a, const char *b)
{
  struct stat sa, sb;
  return !stat(a, &sa) && !stat(b, &sb) && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* What doline run checks of a case before it writes anything: its name, the mode's keys and
 * their relations (*setup for modes dem and hybrid, *b for mode bem), a new run's [case]
 * assembly box (read into *src, *from = src) and that the box is not the run's own output
 * directory (*dir: rq's, or a resume's directory). Every error but DOLINE_ENOMEM is bad input.
 * The caller frees *setup, *b, *src and *dir also on an error. */
static int check_case(const doline_case *c, const run_request *rq, run_setup **setup, run_bem **b, run_checkpoint *src,
                      run_checkpoint **from, char **dir)
{
  const char *name = "", *mode = "";
  doline_case_get_string(c, "case", "name", &name);
  doline_case_get_string(c, "case", "mode", &mode);
  int rc = check_name(c, name);
  if (rc)
    return rc;
  if (!strcmp(mode, "dem") || !strcmp(mode, "hybrid")) {
    *setup = calloc(1, sizeof **setup);
    rc = *setup ? run_setup_read(c, *setup) : doline_error(DOLINE_ENOMEM, "out of memory");
  } else if (!strcmp(mode, "bem")) {
    rc = run_bem_prepare(c, b);
  } else {
    rc = doline_error(DOLINE_EINVAL, "%s:%d: [case] mode = %s is not known to doline run; allowed: bem, dem, hybrid",
                      doline_case_path(c), doline_case_line(c, "case", "mode"), mode);
  }
  if (rc)
    return rc;
  if (rq->resume_dir && !*setup)
    return doline_error(DOLINE_EINVAL, "--resume: the checkpoint's case is not of mode dem or hybrid");
  /* the stored box is read and matched to this case before any output (a resumed run has its
   * own checkpoint, so the key is only for new runs) */
  if (*setup && (*setup)->assembly_dir && !rq->resume_dir) {
    if ((rc = run_assembly_source_read(c, (*setup)->assembly_dir, src)))
      return rc;
    *from = src;
  }
  if (rq->resume_dir)
    rc = (*dir = dup_s(rq->resume_dir)) ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
  else
    rc = run_output_dir(rq, c, dir);
  if (!rc && *from && same_dir(*dir, (*setup)->assembly_dir))
    rc = doline_error(DOLINE_EINVAL,
                      "%s:%d: [case] assembly: %s is this run's own output directory, whose run.h5 and checkpoint "
                      "the run would replace; allowed: another directory (give the run another [case] name or "
                      "--output DIR)",
                      doline_case_path(c), doline_case_line(c, "case", "assembly"), (*setup)->assembly_dir);
  return rc;
}

int run_case_check(const doline_case *c)
{
  run_request rq; /* no --output: the case's own directory */
  memset(&rq, 0, sizeof rq);
  run_setup *setup = NULL;
  run_bem *b = NULL;
  run_checkpoint src, *from = NULL;
  memset(&src, 0, sizeof src);
  char *dir = NULL;
  int rc = check_case(c, &rq, &setup, &b, &src, &from, &dir);
  free(dir);
  free(setup);
  run_bem_destroy(b);
  run_checkpoint_free(&src);
  return rc;
}

/* --resume of a run that ended well (its run.h5 says ok, of the checkpoint's case): nothing to
 * do, and nothing is redone (an M1 run's checkpoint is the box: its void would be computed
 * again, hours on the 400 m benchmark). rep gets the stored results. */
static int resume_finished(const char *rdir, const doline_case *c, run_report *rep)
{
  double wall = NAN;
  if (!run_file_done(rdir, doline_case_text(c), &wall, &rep->res)) {
    memset(&rep->res, 0, sizeof rep->res);
    return 0;
  }
  rep->status = RUN_OK;
  rep->have_results = 1;
  rep->wall = wall;
  snprintf(rep->dir, sizeof rep->dir, "%s", rdir);
  list_outputs(rdir, rep->outputs, sizeof rep->outputs);
  doline_log_info("%s: the run ended well (run.h5 status ok): nothing to resume", rdir);
  return 1;
}

/* doline run --resume DIR: the last good checkpoint of DIR and the case it carries (the
 * effective text of the run that wrote it, so the resumed run is that run whatever happened
 * to the case file since). Relative paths in it refer to the original case file's directory. */
static int load_checkpoint_case(const char *rdir, run_checkpoint *ck, doline_case **c)
{
  *c = NULL;
  int rc = run_checkpoint_read(rdir, ck);
  return rc ? rc : run_checkpoint_case(ck, c);
}

int run_execute(const run_request *rq, run_report *rep)
{
  memset(rep, 0, sizeof *rep);
  double t0 = doline_clock_seconds();
  doline_log_level level0 = doline_log_get_level(); /* [case] log_level holds for this run only */
  doline_case *c = NULL;
  run_bem *b = NULL;
  run_setup *setup = NULL;
  char *dir = NULL;
  run_checkpoint ck, *resume = NULL, src, *from = NULL;
  memset(&ck, 0, sizeof ck);
  memset(&src, 0, sizeof src);
  int rc;
  if (rq->resume_dir) {
    resume = &ck;
    rc = load_checkpoint_case(rq->resume_dir, &ck, &c);
  } else {
    rc = load_case(rq, &c);
  }
  if (rc) {
    set_msg(rep, rc == DOLINE_ENOMEM ? RUN_FAILED : RUN_BAD_INPUT, doline_errmsg());
    goto out;
  }
  const char *name = "", *mode = "", *level = "info";
  doline_case_get_string(c, "case", "name", &name);
  doline_case_get_string(c, "case", "mode", &mode);
  doline_case_get_string(c, "case", "log_level", &level);
  snprintf(rep->name, sizeof rep->name, "%s", name);
  snprintf(rep->mode, sizeof rep->mode, "%s", mode);
  doline_log_level lv;
  if (!doline_log_level_parse(level, &lv))
    doline_log_set_level(lv);
  if (resume && resume_finished(rq->resume_dir, c, rep))
    goto out;
  /* Everything is checked: only then does output appear (a resumed run writes where it was). */
  if ((rc = check_case(c, rq, &setup, &b, &src, &from, &dir))) {
    set_msg(rep, rc == DOLINE_ENOMEM ? RUN_FAILED : RUN_BAD_INPUT, doline_errmsg());
    goto out;
  }
  long long threads = 0;
  doline_case_get_int(c, "case", "threads", &threads);
  run_set_blas_threads((int)threads);
  rc = run_mkdirs(dir);
  if (rc) {
    set_msg(rep, rc == DOLINE_EINVAL ? RUN_BAD_INPUT : RUN_FAILED, doline_errmsg());
    goto out;
  }
  snprintf(rep->dir, sizeof rep->dir, "%s", dir);
  if (setup)
    run_dem_mode(c, setup, dir, rq->quiet, resume, from, rep);
  else
    run_bem_mode(c, b, dir, rq->quiet, rep);
out:
  doline_log_set_level(level0);
  if (!rep->wall)
    rep->wall = doline_clock_seconds() - t0;
  free(dir);
  run_bem_destroy(b);
  free(setup);
  run_checkpoint_free(&ck);
  run_checkpoint_free(&src);
  doline_case_destroy(c);
  return rep->status;
}
