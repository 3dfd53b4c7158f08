/* Unit suffixes of case-file numbers and their factors to the SI unit of a key. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <string.h>
#include <strings.h>

#include "case_internal.h"
#include "doline/case.h"

typedef struct unit_row {
  const char *dim;  /* the key's SI unit */
  const char *sym;  /* suffix as written */
  double factor;    /* SI value = number x factor */
} unit_row;

static const unit_row units[] = {
  {"m", "m", 1}, {"m", "mm", 1e-3}, {"m", "cm", 1e-2}, {"m", "km", 1e3}, {"m", "um", 1e-6},
  {"Pa", "Pa", 1}, {"Pa", "kPa", 1e3}, {"Pa", "MPa", 1e6}, {"Pa", "GPa", 1e9}, {"Pa", "N/m^2", 1},
  {"kg/m^3", "kg/m^3", 1}, {"kg/m^3", "kg/m3", 1}, {"kg/m^3", "g/cm^3", 1e3}, {"kg/m^3", "g/cm3", 1e3},
  {"kg/m^3", "t/m^3", 1e3},
  {"m/s^2", "m/s^2", 1}, {"m/s^2", "m/s2", 1},
  {"s", "s", 1}, {"s", "ms", 1e-3}, {"s", "min", 60}, {"s", "h", 3600},
  {"deg", "deg", 1}, {"deg", "rad", 57.295779513082320876798}, /* 180/pi */
  {"m^2", "m^2", 1}, {"m^2", "m2", 1}, {"m^2", "cm^2", 1e-4}, {"m^2", "mm^2", 1e-6}, {"m^2", "km^2", 1e6},
  {"m^3", "m^3", 1}, {"m^3", "m3", 1}, {"m^3", "cm^3", 1e-6}, {"m^3", "mm^3", 1e-9},
  {"1", "1", 1}, {"1", "%", 1e-2},
};
#define NUNITS (sizeof units / sizeof units[0])

const char *doline__dimension_name(const char *dim)
{
  static const char *const names[][2] = {
    {"m", "a length"}, {"Pa", "a pressure"}, {"kg/m^3", "a density"}, {"m/s^2", "an acceleration"},
    {"s", "a time"}, {"deg", "an angle"}, {"m^2", "an area"}, {"m^3", "a volume"},
    {"1", "dimensionless"}};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (!strcmp(dim, names[i][0]))
      return names[i][1];
  return "of unknown dimension";
}

void doline__unit_list(const char *dim, char *buf, size_t size)
{
  size_t n = 0;
  buf[0] = '\0';
  for (size_t i = 0; i < NUNITS; i++)
    if (!strcmp(units[i].dim, dim)) {
      int m = snprintf(buf + n, size - n, "%s%s", n ? ", " : "", units[i].sym);
      if (m < 0 || (size_t)m >= size - n)
        return;
      n += (size_t)m;
    }
}

int doline__unit_factor(const char *dim, const char *sym, double *factor)
{
  for (size_t i = 0; i < NUNITS; i++)
    if (!strcmp(units[i].dim, dim) && !strcmp(units[i].sym, sym)) {
      *factor = units[i].factor;
      return 1;
    }
  return 0;
}

size_t doline__unit_alternatives(const char *dim, double used_factor, const char **syms,
                                 double *factors, size_t max)
{
  size_t k = 0;
  for (size_t i = 0; i < NUNITS && k < max; i++) {
    if (strcmp(units[i].dim, dim) || units[i].factor == used_factor)
      continue;
    int dup = 0;
    for (size_t j = 0; j < k; j++)
      dup |= factors[j] == units[i].factor;
    if (dup)
      continue;
    syms[k] = units[i].sym;
    factors[k] = units[i].factor;
    k++;
  }
  return k;
}

int doline__unit_error(const char *sym, const char *dim, char *buf, size_t size)
{
  char list[160];
  doline__unit_list(dim, list, sizeof list);
  /* A unit of another dimension: say which, the likeliest slip (E = 5 m). */
  for (size_t i = 0; i < NUNITS; i++)
    if (!strcmp(units[i].sym, sym) && strcmp(units[i].dim, dim)) {
      snprintf(buf, size, "unit '%s' is %s, expected %s; allowed: %s", sym,
               doline__dimension_name(units[i].dim), doline__dimension_name(dim), list);
      return DOLINE_EPARSE;
    }
  for (size_t i = 0; i < NUNITS; i++)
    if (!strcmp(units[i].dim, dim) && !strcasecmp(units[i].sym, sym)) {
      snprintf(buf, size, "unknown unit '%s' (did you mean %s?); allowed: %s", sym, units[i].sym,
               list);
      return DOLINE_EPARSE;
    }
  snprintf(buf, size, "unknown unit '%s'; allowed: %s", sym, list);
  return DOLINE_EPARSE;
}

int doline_unit_convert(double value, const char *unit, const char *dimension, double *si)
{
  if (!dimension || !si)
    return doline_error(DOLINE_EINVAL, "unit conversion: NULL argument");
  if (!unit || !*unit) {
    *si = value;
    return DOLINE_OK;
  }
  double f;
  if (!doline__unit_factor(dimension, unit, &f)) {
    char msg[256];
    doline__unit_error(unit, dimension, msg, sizeof msg);
    return doline_error(DOLINE_EPARSE, "%s", msg);
  }
  *si = value * f;
  return DOLINE_OK;
}
