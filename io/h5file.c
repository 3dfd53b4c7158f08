/* HDF5 run files behind the opaque doline_h5 handle (doline/io.h). HDF5's automatic error
 * printing is switched off and each failure is turned into a doline status whose message
 * carries HDF5's innermost reason ("file signature not found", "truncated file", ...). */
#define _POSIX_C_SOURCE 200809L
#include "doline/io.h"

#include <errno.h>
#include <hdf5.h>
#include <stdlib.h>
#include <string.h>

struct doline_h5 {
  hid_t file;
  char *path;
};

#define TABLE_CHUNK 256 /* rows per chunk of a table column: per-round tables stay small */

/* ---------------------------------------------------------------- errors */

static herr_t walk_cb(unsigned n, const H5E_error2_t *e, void *data)
{
  char *buf = data;
  if (n == 0 && e && e->desc) {
    snprintf(buf, 256, "%s", e->desc);
    for (char *c = buf; *c; c++) /* one line: the file driver's text holds newlines */
      if (*c == '\n' || *c == '\r' || *c == '\t')
        *c = ' ';
  }
  return 0;
}

/* HDF5's innermost message of the current error stack (then cleared). */
static const char *h5_reason(void)
{
  static _Thread_local char buf[256];
  buf[0] = '\0';
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, walk_cb, buf);
  H5Eclear2(H5E_DEFAULT);
  if (!buf[0])
    snprintf(buf, sizeof buf, "HDF5 error");
  return buf;
}

static void quiet(void)
{
  /* Library-wide but idempotent: doline never wants HDF5 to print on its own. HDF5's exit
   * handler closes what is still open: after a close that failed (a full disk) that crashed
   * the program at exit (status 139), and doline closes every file itself. H5dont_atexit
   * takes effect only before HDF5's first call (else it fails, harmlessly). */
  static int once = 0;
  if (!once) {
    H5dont_atexit();
    once = 1;
  }
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

#define H5FAIL(code, h, obj, what)                                                     \
  doline_error((code), "%s: %s%s%s: %s", (h)->path, (obj) ? (obj) : "", (obj) ? ": " : "", \
               (what), h5_reason())

static char *dup_str(const char *s)
{
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d)
    memcpy(d, s, n);
  return d;
}

/* ---------------------------------------------------------------- files */

static hid_t make_fapl(void)
{
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0)
    return fapl;
  /* The 1.8 object format stores large attributes densely, so a long case text fits
   * (the oldest format limits an object's attributes to 64 KiB). Readable by HDF5 >= 1.8. */
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18);
  H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
  return fapl;
}

static int new_handle(const char *path, doline_h5 **out)
{
  doline_h5 *h = calloc(1, sizeof *h);
  if (!h || !(h->path = dup_str(path))) {
    free(h);
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", path);
  }
  h->file = -1;
  *out = h;
  return DOLINE_OK;
}

static void free_handle(doline_h5 *h)
{
  free(h->path);
  free(h);
}

int doline_h5_create(const char *path, doline_h5 **out)
{
  if (!path || !out)
    return doline_error(DOLINE_EINVAL, "HDF5 create: NULL path or handle");
  *out = NULL;
  quiet();
  doline_h5 *h = NULL;
  int rc = new_handle(path, &h);
  if (rc)
    return rc;
  hid_t fapl = make_fapl();
  h->file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  if (h->file < 0) {
    rc = H5FAIL(DOLINE_EIO, h, NULL, "cannot create HDF5 file"); /* before any other call clears the stack */
    H5Pclose(fapl);
    free_handle(h);
    return rc;
  }
  H5Pclose(fapl);
  *out = h;
  return DOLINE_OK;
}

int doline_h5_open(const char *path, int writable, doline_h5 **out)
{
  if (!path || !out)
    return doline_error(DOLINE_EINVAL, "HDF5 open: NULL path or handle");
  *out = NULL;
  quiet();
  /* Tell "cannot read" apart from "not HDF5" before HDF5 blurs the two. */
  FILE *f = fopen(path, writable ? "r+b" : "rb");
  if (!f)
    return doline_error(DOLINE_EIO, "%s: cannot open: %s", path, strerror(errno));
  fclose(f);
  htri_t is = H5Fis_hdf5(path);
  if (is <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return doline_error(DOLINE_ECORRUPT, "%s: not an HDF5 file (no HDF5 signature)", path);
  }
  doline_h5 *h = NULL;
  int rc = new_handle(path, &h);
  if (rc)
    return rc;
  hid_t fapl = make_fapl();
  h->file = H5Fopen(path, writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl);
  if (h->file < 0) {
    rc = H5FAIL(DOLINE_ECORRUPT, h, NULL, "cannot open HDF5 file (truncated or damaged?)");
    H5Pclose(fapl);
    free_handle(h);
    return rc;
  }
  H5Pclose(fapl);
  *out = h;
  return DOLINE_OK;
}

int doline_h5_close(doline_h5 *h)
{
  if (!h)
    return DOLINE_OK;
  int rc = DOLINE_OK;
  if (h->file >= 0 && H5Fclose(h->file) < 0) {
    rc = H5FAIL(DOLINE_EIO, h, NULL, "closing the file failed");
    /* the file stays open inside HDF5 and must not be touched again: a second close (also
     * the one HDF5's exit handler made, which quiet() turns off) crashes in H5F__close_cb */
  }
  free_handle(h);
  return rc;
}

int doline_h5_flush(doline_h5 *h)
{
  if (!h)
    return doline_error(DOLINE_EINVAL, "HDF5 flush: NULL handle");
  if (H5Fflush(h->file, H5F_SCOPE_GLOBAL) < 0)
    return H5FAIL(DOLINE_EIO, h, NULL, "flush failed");
  return DOLINE_OK;
}

/* ---------------------------------------------------------------- objects */

static int exists(doline_h5 *h, const char *path)
{
  if (!strcmp(path, "/") || !strcmp(path, "."))
    return 1;
  /* H5Lexists fails unless every parent exists: test the prefixes one by one. */
  size_t n = strlen(path);
  char *buf = malloc(n + 1);
  if (!buf)
    return 0;
  int ok = 1;
  for (size_t i = 1; i <= n && ok; i++) {
    if (i == n || path[i] == '/') {
      memcpy(buf, path, i);
      buf[i] = '\0';
      if (!strcmp(buf, "/"))
        continue;
      htri_t e = H5Lexists(h->file, buf, H5P_DEFAULT);
      if (e <= 0)
        ok = 0;
      else if (H5Oexists_by_name(h->file, buf, H5P_DEFAULT) <= 0)
        ok = 0;
    }
  }
  H5Eclear2(H5E_DEFAULT);
  free(buf);
  return ok;
}

int doline_h5_exists(doline_h5 *h, const char *path)
{
  if (!h || !path)
    return 0;
  return exists(h, path);
}

static hid_t lcpl_parents(void)
{
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  if (lcpl >= 0)
    H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

int doline_h5_copy(doline_h5 *src, const char *path, doline_h5 *dst)
{
  if (!src || !dst || !path || !*path)
    return doline_error(DOLINE_EINVAL, "HDF5 copy: NULL handle or empty path");
  if (!exists(src, path))
    return doline_error(DOLINE_EIO, "%s: %s: no such object to copy", src->path, path);
  if (exists(dst, path))
    return doline_error(DOLINE_EINVAL, "%s: %s: exists already, not overwritten by a copy", dst->path, path);
  hid_t lcpl = lcpl_parents();
  herr_t e = lcpl < 0 ? -1 : H5Ocopy(src->file, path, dst->file, path, H5P_DEFAULT, lcpl);
  if (lcpl >= 0)
    H5Pclose(lcpl);
  return e < 0 ? H5FAIL(DOLINE_EIO, dst, path, "cannot copy the object") : DOLINE_OK;
}

typedef struct list_acc {
  char **names;
  size_t n, cap;
  int oom;
} list_acc;

#if H5_VERSION_GE(1, 12, 0)
typedef H5L_info2_t list_info;
#define LIST_ITERATE H5Literate2
#else /* Debian 12's HDF5 1.10 */
typedef H5L_info_t list_info;
#define LIST_ITERATE H5Literate
#endif

static herr_t list_cb(hid_t g, const char *name, const list_info *info, void *data)
{
  (void)g, (void)info;
  list_acc *a = data;
  if (a->n == a->cap) {
    size_t cap = a->cap ? 2 * a->cap : 16;
    char **nn = realloc(a->names, cap * sizeof *nn);
    if (!nn) {
      a->oom = 1;
      return 1;
    }
    a->names = nn, a->cap = cap;
  }
  if (!(a->names[a->n] = dup_str(name))) {
    a->oom = 1;
    return 1;
  }
  a->n++;
  return 0;
}

int doline_h5_list(doline_h5 *h, const char *path, char ***names, size_t *n)
{
  *names = NULL;
  *n = 0;
  if (!h || !path)
    return doline_error(DOLINE_EINVAL, "HDF5 list: NULL handle or path");
  hid_t g = H5Gopen2(h->file, path, H5P_DEFAULT);
  if (g < 0)
    return H5FAIL(DOLINE_EIO, h, path, "cannot open the group");
  list_acc a = {0};
  hsize_t idx = 0;
  herr_t e = LIST_ITERATE(g, H5_INDEX_NAME, H5_ITER_INC, &idx, list_cb, &a);
  H5Gclose(g);
  if (a.oom || e < 0) {
    for (size_t k = 0; k < a.n; k++)
      free(a.names[k]);
    free(a.names);
    return a.oom ? doline_error(DOLINE_ENOMEM, "%s: %s: out of memory listing the group", h->path, path)
                 : H5FAIL(DOLINE_EIO, h, path, "cannot list the group");
  }
  *names = a.names;
  *n = a.n;
  return DOLINE_OK;
}

int doline_h5_create_group(doline_h5 *h, const char *path)
{
  if (!h || !path || !*path)
    return doline_error(DOLINE_EINVAL, "HDF5 group: NULL handle or empty path");
  if (exists(h, path)) {
    H5O_info_t info;
    if (H5Oget_info_by_name(h->file, path, &info, H5P_DEFAULT) < 0)
      return H5FAIL(DOLINE_ECORRUPT, h, path, "cannot inspect object");
    if (info.type != H5O_TYPE_GROUP)
      return doline_error(DOLINE_EINVAL, "%s: %s exists and is not a group", h->path, path);
    return DOLINE_OK;
  }
  hid_t lcpl = lcpl_parents();
  hid_t g = H5Gcreate2(h->file, path, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  if (g < 0)
    return H5FAIL(DOLINE_EIO, h, path, "cannot create group");
  H5Gclose(g);
  return DOLINE_OK;
}

/* ---------------------------------------------------------------- attributes */

static int set_attr_on(doline_h5 *h, hid_t obj, const char *objname, const char *name,
                       const char *value)
{
  int rc = DOLINE_OK;
  htri_t ex = H5Aexists(obj, name);
  if (ex > 0 && H5Adelete(obj, name) < 0)
    return H5FAIL(DOLINE_EIO, h, objname, "cannot replace attribute");
  size_t len = strlen(value);
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, len + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0)
    rc = H5FAIL(DOLINE_EIO, h, objname, "cannot create attribute");
  else if (H5Awrite(a, type, value) < 0)
    rc = H5FAIL(DOLINE_EIO, h, objname, "cannot write attribute");
  if (a >= 0)
    H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  return rc;
}

int doline_h5_set_attr(doline_h5 *h, const char *obj, const char *name, const char *value)
{
  if (!h || !obj || !name || !value)
    return doline_error(DOLINE_EINVAL, "HDF5 attribute: NULL argument");
  hid_t o = H5Oopen(h->file, obj, H5P_DEFAULT);
  if (o < 0)
    return H5FAIL(DOLINE_EINVAL, h, obj, "no such object");
  int rc = set_attr_on(h, o, obj, name, value);
  H5Oclose(o);
  return rc;
}

int doline_h5_get_attr(doline_h5 *h, const char *obj, const char *name, char **value)
{
  if (!h || !obj || !name || !value)
    return doline_error(DOLINE_EINVAL, "HDF5 attribute: NULL argument");
  *value = NULL;
  if (!exists(h, obj))
    return doline_error(DOLINE_EINVAL, "%s: %s: no such object", h->path, obj);
  htri_t ex = H5Aexists_by_name(h->file, obj, name, H5P_DEFAULT);
  if (ex <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return doline_error(DOLINE_EINVAL, "%s: %s: no attribute '%s'", h->path, obj, name);
  }
  hid_t a = H5Aopen_by_name(h->file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0)
    return H5FAIL(DOLINE_ECORRUPT, h, obj, "cannot open attribute");
  int rc = DOLINE_OK;
  hid_t ftype = H5Aget_type(a);
  hid_t space = H5Aget_space(a);
  if (ftype < 0 || H5Tget_class(ftype) != H5T_STRING) {
    rc = doline_error(DOLINE_EINVAL, "%s: %s: attribute '%s' is not a string", h->path, obj, name);
  } else if (H5Sget_simple_extent_npoints(space) != 1) {
    rc = doline_error(DOLINE_EINVAL, "%s: %s: attribute '%s' is not a single string", h->path, obj,
                      name);
  } else if (H5Tis_variable_str(ftype) > 0) {
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5Tget_cset(ftype)); /* HDF5 converts no ASCII <-> UTF-8 */
    char *s = NULL;
    if (H5Aread(a, mt, &s) < 0 || !s)
      rc = H5FAIL(DOLINE_ECORRUPT, h, obj, "cannot read attribute");
    else if (!(*value = dup_str(s)))
      rc = doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
    if (s)
      H5free_memory(s);
    H5Tclose(mt);
  } else {
    size_t n = H5Tget_size(ftype);
    char *s = malloc(n + 1);
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, n);
    H5Tset_strpad(mt, H5T_STR_NULLTERM);
    H5Tset_cset(mt, H5Tget_cset(ftype));
    if (!s)
      rc = doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
    else if (H5Aread(a, mt, s) < 0)
      rc = H5FAIL(DOLINE_ECORRUPT, h, obj, "cannot read attribute");
    if (rc) {
      free(s);
    } else {
      s[n] = '\0';
      *value = s;
    }
    H5Tclose(mt);
  }
  if (space >= 0)
    H5Sclose(space);
  if (ftype >= 0)
    H5Tclose(ftype);
  H5Aclose(a);
  return rc;
}

int doline_h5_set_case_text(doline_h5 *h, const char *text)
{
  return doline_h5_set_attr(h, "/", "case", text ? text : "");
}

int doline_h5_get_case_text(doline_h5 *h, char **text) { return doline_h5_get_attr(h, "/", "case", text); }

/* ---------------------------------------------------------------- datasets */

static int write_ds(doline_h5 *h, const char *path, int rank, const size_t *dims, hid_t ftype,
                    hid_t mtype, const void *data, const char *unit)
{
  if (!h || !path || !dims || (rank != 1 && rank != 2))
    return doline_error(DOLINE_EINVAL, "HDF5 dataset %s: rank must be 1 or 2",
                        path ? path : "(null)");
  hsize_t d[2] = {dims[0], rank == 2 ? dims[1] : 1};
  if (!data && d[0] * d[1] > 0)
    return doline_error(DOLINE_EINVAL, "HDF5 dataset %s: NULL data", path);
  if (exists(h, path))
    return doline_error(DOLINE_EINVAL, "%s: %s: dataset exists already", h->path, path);
  int rc = DOLINE_OK;
  hid_t space = H5Screate_simple(rank, d, NULL);
  hid_t lcpl = lcpl_parents();
  hid_t ds = H5Dcreate2(h->file, path, ftype, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0)
    rc = H5FAIL(DOLINE_EIO, h, path, "cannot create dataset");
  else if (d[0] * d[1] > 0 && H5Dwrite(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    rc = H5FAIL(DOLINE_EIO, h, path, "cannot write dataset");
  if (!rc)
    rc = set_attr_on(h, ds, path, "unit", unit ? unit : "");
  if (ds >= 0)
    H5Dclose(ds);
  H5Pclose(lcpl);
  H5Sclose(space);
  return rc;
}

int doline_h5_write_double(doline_h5 *h, const char *path, int rank, const size_t *dims,
                           const double *data, const char *unit)
{
  return write_ds(h, path, rank, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, unit);
}

int doline_h5_write_int64(doline_h5 *h, const char *path, int rank, const size_t *dims,
                          const int64_t *data, const char *unit)
{
  return write_ds(h, path, rank, dims, H5T_STD_I64LE, H5T_NATIVE_INT64, data, unit);
}

/* Opens a numeric dataset of rank 1 or 2 and reports its shape. */
static int open_numeric(doline_h5 *h, const char *path, hid_t *ds, int *rank, size_t dims[2])
{
  if (!h || !path)
    return doline_error(DOLINE_EINVAL, "HDF5 dataset: NULL argument");
  if (!exists(h, path))
    return doline_error(DOLINE_EINVAL, "%s: %s: no such dataset", h->path, path);
  *ds = H5Dopen2(h->file, path, H5P_DEFAULT);
  if (*ds < 0)
    return H5FAIL(DOLINE_ECORRUPT, h, path, "cannot open dataset");
  hid_t t = H5Dget_type(*ds);
  H5T_class_t cls = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
  if (t >= 0)
    H5Tclose(t);
  hid_t sp = H5Dget_space(*ds);
  int r = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
  hsize_t d[2] = {0, 0};
  if (r == 1 || r == 2)
    H5Sget_simple_extent_dims(sp, d, NULL);
  if (sp >= 0)
    H5Sclose(sp);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) {
    H5Dclose(*ds);
    return doline_error(DOLINE_EINVAL, "%s: %s: not a numeric dataset", h->path, path);
  }
  if (r != 1 && r != 2) {
    H5Dclose(*ds);
    return doline_error(DOLINE_EINVAL, "%s: %s: rank %d, expected 1 or 2", h->path, path, r);
  }
  *rank = r;
  dims[0] = (size_t)d[0];
  dims[1] = r == 2 ? (size_t)d[1] : 1;
  return DOLINE_OK;
}

int doline_h5_shape(doline_h5 *h, const char *path, int *rank, size_t dims[2])
{
  hid_t ds = -1;
  int r = 0;
  size_t d[2] = {0, 0};
  int rc = open_numeric(h, path, &ds, &r, d);
  if (rc)
    return rc;
  H5Dclose(ds);
  if (rank)
    *rank = r;
  if (dims) {
    dims[0] = d[0];
    dims[1] = r == 2 ? d[1] : 0;
  }
  return DOLINE_OK;
}

static int read_ds(doline_h5 *h, const char *path, int *rank, size_t dims[2], hid_t mtype,
                   size_t elsize, void **data)
{
  if (!data)
    return doline_error(DOLINE_EINVAL, "HDF5 read: NULL data pointer");
  *data = NULL;
  hid_t ds = -1;
  int r = 0;
  size_t d[2] = {0, 0};
  int rc = open_numeric(h, path, &ds, &r, d);
  if (rc)
    return rc;
  size_t n = d[0] * d[1];
  void *buf = malloc((n ? n : 1) * elsize);
  if (!buf) {
    H5Dclose(ds);
    return doline_error(DOLINE_ENOMEM, "%s: %s: out of memory for %zu values", h->path, path, n);
  }
  if (n && H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
    rc = H5FAIL(DOLINE_ECORRUPT, h, path, "cannot read dataset");
    free(buf);
    H5Dclose(ds);
    return rc;
  }
  H5Dclose(ds);
  if (rank)
    *rank = r;
  if (dims) {
    dims[0] = d[0];
    dims[1] = r == 2 ? d[1] : 0;
  }
  *data = buf;
  return DOLINE_OK;
}

int doline_h5_read_double(doline_h5 *h, const char *path, int *rank, size_t dims[2],
                          double **data)
{
  return read_ds(h, path, rank, dims, H5T_NATIVE_DOUBLE, sizeof(double), (void **)data);
}

int doline_h5_read_int64(doline_h5 *h, const char *path, int *rank, size_t dims[2],
                         int64_t **data)
{
  return read_ds(h, path, rank, dims, H5T_NATIVE_INT64, sizeof(int64_t), (void **)data);
}

/* ---------------------------------------------------------------- tables */

/* Column names of a table: the "columns" attribute split at ','. *names is one malloc'ed
 * block (pointers followed by the text); the caller frees it. */
static int table_columns(doline_h5 *h, const char *path, size_t *ncol, char ***names)
{
  char *kind = NULL, *cols = NULL;
  int rc = doline_h5_get_attr(h, path, "doline_table", &kind);
  if (rc)
    return doline_error(DOLINE_EINVAL, "%s: %s: not a doline table", h->path, path);
  free(kind);
  rc = doline_h5_get_attr(h, path, "columns", &cols);
  if (rc)
    return doline_error(DOLINE_ECORRUPT, "%s: %s: table without a 'columns' attribute", h->path, path);
  size_t n = 1, len = strlen(cols);
  for (size_t i = 0; i < len; i++)
    n += cols[i] == ',';
  char **v = malloc(n * sizeof *v + len + 1);
  if (!v) {
    free(cols);
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
  }
  char *text = (char *)(v + n);
  memcpy(text, cols, len + 1);
  free(cols);
  size_t k = 0;
  v[k++] = text;
  for (char *c = text; *c; c++)
    if (*c == ',') {
      *c = '\0';
      v[k++] = c + 1;
    }
  *ncol = n;
  *names = v;
  return DOLINE_OK;
}

static char *column_path(const char *table, const char *col)
{
  size_t n = strlen(table) + strlen(col) + 2;
  char *p = malloc(n);
  if (p)
    snprintf(p, n, "%s/%s", table, col);
  return p;
}

int doline_h5_table_create(doline_h5 *h, const char *path, size_t ncol,
                           const char *const *names, const char *const *units)
{
  if (!h || !path || !ncol || !names)
    return doline_error(DOLINE_EINVAL, "HDF5 table: NULL argument or no columns");
  size_t len = 0;
  for (size_t i = 0; i < ncol; i++) {
    if (!names[i] || !*names[i] || strpbrk(names[i], ",/"))
      return doline_error(DOLINE_EINVAL, "HDF5 table %s: column %zu: empty name or ',' or '/'",
                          path, i);
    for (size_t j = 0; j < i; j++)
      if (!strcmp(names[i], names[j]))
        return doline_error(DOLINE_EINVAL, "HDF5 table %s: duplicate column '%s'", path, names[i]);
    len += strlen(names[i]) + 1;
  }
  if (exists(h, path))
    return doline_error(DOLINE_EINVAL, "%s: %s: exists already", h->path, path);
  int rc = doline_h5_create_group(h, path);
  if (rc)
    return rc;
  char *cols = malloc(len);
  if (!cols)
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
  cols[0] = '\0';
  for (size_t i = 0; i < ncol; i++) {
    if (i)
      strcat(cols, ",");
    strcat(cols, names[i]);
  }
  rc = doline_h5_set_attr(h, path, "doline_table", "columns");
  if (!rc)
    rc = doline_h5_set_attr(h, path, "columns", cols);
  free(cols);
  hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = TABLE_CHUNK;
  for (size_t i = 0; i < ncol && !rc; i++) {
    char *cp = column_path(path, names[i]);
    if (!cp)
      return doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
    hid_t space = H5Screate_simple(1, &zero, &unlimited);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &chunk);
    hid_t ds = H5Dcreate2(h->file, cp, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (ds < 0)
      rc = H5FAIL(DOLINE_EIO, h, cp, "cannot create table column");
    else
      rc = set_attr_on(h, ds, cp, "unit", units && units[i] ? units[i] : "");
    if (ds >= 0)
      H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
    free(cp);
  }
  return rc;
}

int doline_h5_table_size(doline_h5 *h, const char *path, size_t *ncol, size_t *nrows)
{
  if (!h || !path)
    return doline_error(DOLINE_EINVAL, "HDF5 table: NULL argument");
  size_t n;
  char **names;
  int rc = table_columns(h, path, &n, &names);
  if (rc)
    return rc;
  size_t rows = 0;
  for (size_t i = 0; i < n && !rc; i++) {
    char *cp = column_path(path, names[i]);
    if (!cp) {
      rc = doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
      break;
    }
    int r = 0;
    size_t d[2] = {0, 0};
    rc = doline_h5_shape(h, cp, &r, d);
    if (!rc && r != 1)
      rc = doline_error(DOLINE_ECORRUPT, "%s: %s: table column is not 1-D", h->path, cp);
    if (!rc && i > 0 && d[0] != rows)
      rc = doline_error(DOLINE_ECORRUPT, "%s: %s: %zu rows, column 1 has %zu", h->path, cp, d[0],
                        rows);
    if (!rc)
      rows = d[0];
    free(cp);
  }
  free(names);
  if (rc)
    return rc;
  if (ncol)
    *ncol = n;
  if (nrows)
    *nrows = rows;
  return DOLINE_OK;
}

int doline_h5_table_append(doline_h5 *h, const char *path, const double *row)
{
  if (!h || !path || !row)
    return doline_error(DOLINE_EINVAL, "HDF5 table: NULL argument");
  size_t rows;
  int rc = doline_h5_table_size(h, path, NULL, &rows); /* also checks equal lengths */
  if (rc)
    return rc;
  size_t n;
  char **names;
  rc = table_columns(h, path, &n, &names);
  if (rc)
    return rc;
  hsize_t newsize = (hsize_t)rows + 1, start = rows, one = 1;
  for (size_t i = 0; i < n && !rc; i++) {
    char *cp = column_path(path, names[i]);
    if (!cp) {
      rc = doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
      break;
    }
    hid_t ds = H5Dopen2(h->file, cp, H5P_DEFAULT);
    if (ds < 0 || H5Dset_extent(ds, &newsize) < 0) {
      rc = H5FAIL(DOLINE_EIO, h, cp, "cannot extend table column");
    } else {
      hid_t fs = H5Dget_space(ds);
      hid_t ms = H5Screate_simple(1, &one, NULL);
      if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, NULL, &one, NULL) < 0 ||
          H5Dwrite(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, &row[i]) < 0)
        rc = H5FAIL(DOLINE_EIO, h, cp, "cannot write table row");
      H5Sclose(ms);
      H5Sclose(fs);
    }
    if (ds >= 0)
      H5Dclose(ds);
    free(cp);
  }
  free(names);
  return rc;
}

int doline_h5_table_column(doline_h5 *h, const char *path, const char *column, double **data,
                           size_t *n)
{
  if (!h || !path || !column || !data)
    return doline_error(DOLINE_EINVAL, "HDF5 table: NULL argument");
  *data = NULL;
  size_t nc;
  char **names;
  int rc = table_columns(h, path, &nc, &names);
  if (rc)
    return rc;
  int found = 0;
  for (size_t i = 0; i < nc; i++)
    found |= !strcmp(names[i], column);
  free(names);
  if (!found)
    return doline_error(DOLINE_EINVAL, "%s: %s: no column '%s'", h->path, path, column);
  char *cp = column_path(path, column);
  if (!cp)
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
  int r = 0;
  size_t d[2] = {0, 0};
  rc = doline_h5_read_double(h, cp, &r, d, data);
  free(cp);
  if (!rc && n)
    *n = d[0];
  return rc;
}

/* ---------------------------------------------------------------- string lists */

int doline_h5_write_strings(doline_h5 *h, const char *path, size_t n, const char *const *strs)
{
  if (!h || !path || (!strs && n))
    return doline_error(DOLINE_EINVAL, "HDF5 strings %s: NULL argument", path ? path : "(null)");
  if (exists(h, path))
    return doline_error(DOLINE_EINVAL, "%s: %s: dataset exists already", h->path, path);
  for (size_t i = 0; i < n; i++)
    if (!strs[i])
      return doline_error(DOLINE_EINVAL, "%s: %s: string %zu is NULL", h->path, path, i);
  int rc = DOLINE_OK;
  hsize_t d = n;
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t space = H5Screate_simple(1, &d, NULL);
  hid_t lcpl = lcpl_parents();
  hid_t ds = H5Dcreate2(h->file, path, type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0)
    rc = H5FAIL(DOLINE_EIO, h, path, "cannot create dataset");
  else if (n && H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, strs) < 0)
    rc = H5FAIL(DOLINE_EIO, h, path, "cannot write dataset");
  if (ds >= 0)
    H5Dclose(ds);
  H5Pclose(lcpl);
  H5Sclose(space);
  H5Tclose(type);
  return rc;
}

void doline_h5_free_strings(char **strs, size_t n)
{
  if (!strs)
    return;
  for (size_t i = 0; i < n; i++)
    free(strs[i]);
  free(strs);
}

int doline_h5_read_strings(doline_h5 *h, const char *path, char ***strs, size_t *n)
{
  if (!h || !path || !strs || !n)
    return doline_error(DOLINE_EINVAL, "HDF5 strings: NULL argument");
  *strs = NULL;
  *n = 0;
  if (!exists(h, path))
    return doline_error(DOLINE_EINVAL, "%s: %s: no such dataset", h->path, path);
  hid_t ds = H5Dopen2(h->file, path, H5P_DEFAULT);
  if (ds < 0)
    return H5FAIL(DOLINE_ECORRUPT, h, path, "cannot open dataset");
  int rc = DOLINE_OK;
  hid_t ftype = H5Dget_type(ds), space = H5Dget_space(ds);
  hssize_t np = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
  if (ftype < 0 || H5Tget_class(ftype) != H5T_STRING || H5Tis_variable_str(ftype) <= 0 || np < 0 ||
      H5Sget_simple_extent_ndims(space) != 1) {
    rc = doline_error(DOLINE_EINVAL, "%s: %s: not a 1-D list of variable-length strings", h->path, path);
  } else {
    size_t cnt = (size_t)np;
    char **raw = calloc(cnt ? cnt : 1, sizeof *raw);
    char **out = calloc(cnt ? cnt : 1, sizeof *out);
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5Tget_cset(ftype));
    if (!raw || !out)
      rc = doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
    else if (cnt && H5Dread(ds, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw) < 0)
      rc = H5FAIL(DOLINE_ECORRUPT, h, path, "cannot read dataset");
    for (size_t i = 0; i < cnt && raw && out && !rc; i++)
      if (!(out[i] = dup_str(raw[i] ? raw[i] : "")))
        rc = doline_error(DOLINE_ENOMEM, "%s: out of memory", h->path);
    if (raw && cnt)
      H5Dvlen_reclaim(mt, space, H5P_DEFAULT, raw);
    free(raw);
    H5Tclose(mt);
    if (rc) {
      doline_h5_free_strings(out, cnt);
    } else {
      *strs = out;
      *n = cnt;
    }
  }
  if (space >= 0)
    H5Sclose(space);
  if (ftype >= 0)
    H5Tclose(ftype);
  H5Dclose(ds);
  return rc;
}
