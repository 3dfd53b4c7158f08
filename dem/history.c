/* dem/history.c: histories, a table of named columns with one row appended per call
 * (paper B5.2: tracked parameters per step or growth round). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "doline/dem_measure.h"

struct dem_history {
  int rows, rcap;
  int cols, ccap;
  char **name;
  double **data; /* data[col][row] */
};

int dem_history_create(dem_history **h)
{
  *h = calloc(1, sizeof **h);
  if (!*h)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate a history");
  return DOLINE_OK;
}

void dem_history_destroy(dem_history *h)
{
  if (!h)
    return;
  for (int c = 0; c < h->cols; c++) {
    free(h->name[c]);
    free(h->data[c]);
  }
  free(h->name), free(h->data);
  free(h);
}

static int find(const dem_history *h, const char *name)
{
  for (int c = 0; c < h->cols; c++)
    if (strcmp(h->name[c], name) == 0)
      return c;
  return -1;
}

static int add_column(dem_history *h, const char *name)
{
  if (h->cols == h->ccap) {
    int nc = h->ccap ? 2 * h->ccap : 8;
    char **nn = realloc(h->name, sizeof(char *) * (size_t)nc);
    if (!nn)
      return doline_error(DOLINE_ENOMEM, "dem: cannot grow the history");
    h->name = nn;
    double **nd = realloc(h->data, sizeof(double *) * (size_t)nc);
    if (!nd)
      return doline_error(DOLINE_ENOMEM, "dem: cannot grow the history");
    h->data = nd;
    h->ccap = nc;
  }
  size_t len = strlen(name);
  char *copy = malloc(len + 1);
  double *d = malloc(sizeof(double) * (size_t)(h->rcap > 0 ? h->rcap : 1));
  if (!copy || !d) {
    free(copy), free(d);
    return doline_error(DOLINE_ENOMEM, "dem: cannot add the history column '%s'", name);
  }
  memcpy(copy, name, len + 1);
  for (int r = 0; r < h->rows; r++)
    d[r] = NAN;
  h->name[h->cols] = copy;
  h->data[h->cols] = d;
  h->cols++;
  return DOLINE_OK;
}

int dem_history_append(dem_history *h, int n, const char *const *names, const double *values)
{
  for (int k = 0; k < n; k++) {
    if (!names[k] || !names[k][0])
      return doline_error(DOLINE_EINVAL, "dem: history value %d has no name", k);
    for (int q = 0; q < k; q++)
      if (strcmp(names[q], names[k]) == 0)
        return doline_error(DOLINE_EINVAL, "dem: history name '%s' given twice", names[k]);
  }
  for (int k = 0; k < n; k++)
    if (find(h, names[k]) < 0) {
      int rc = add_column(h, names[k]);
      if (rc)
        return rc;
    }
  if (h->rows == h->rcap) {
    int nr = h->rcap ? 2 * h->rcap : 64;
    for (int c = 0; c < h->cols; c++) {
      double *d = realloc(h->data[c], sizeof(double) * (size_t)nr);
      if (!d)
        return doline_error(DOLINE_ENOMEM, "dem: cannot grow the history to %d rows", nr);
      h->data[c] = d;
    }
    h->rcap = nr;
  }
  for (int c = 0; c < h->cols; c++)
    h->data[c][h->rows] = NAN;
  for (int k = 0; k < n; k++)
    h->data[find(h, names[k])][h->rows] = values[k];
  h->rows++;
  return DOLINE_OK;
}

int dem_history_rows(const dem_history *h) { return h->rows; }
int dem_history_columns(const dem_history *h) { return h->cols; }

const char *dem_history_name(const dem_history *h, int col)
{
  return (col >= 0 && col < h->cols) ? h->name[col] : NULL;
}

const double *dem_history_column(const dem_history *h, const char *name)
{
  int c = find(h, name);
  return c < 0 ? NULL : h->data[c];
}
