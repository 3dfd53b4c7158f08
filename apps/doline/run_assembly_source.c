/* [case] assembly: start a run from the settled box another run stored (its assembly
 * checkpoint), e.g. M1-M4 or several void depths on one 400 m assembly whose generation
 * costs an hour (issue 5). The stored box is only the same box if everything that made it
 * is the same, so the two cases are compared key by key through the schema. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/case.h"
#include "doline/error.h"
#include "run_model.h"

/* Keys that make the box: every key of [domain], [equilibrium] (but the rounds' ratio and cap,
 * which act after the box is stored, and the bonded cycling's, compared as the values used by
 * same_bonded), [layer.*]; the particle, contact and bond keys of [material.*] (not the far
 * field's elastic constants, which only the BEM reads); [patch] width and depth in mode hybrid
 * (the band and its guard act after the generation). [case] mode and seed are checked on their
 * own. */
static int box_key(const char *sec, const char *key, int hybrid)
{
  if (!strcmp(sec, "material.*"))
    return strcmp(key, "bem_modulus") && strcmp(key, "bem_poisson") && strcmp(key, "bulk_density") &&
           strcmp(key, "k0");
  if (!strcmp(sec, "patch"))
    return hybrid && (!strcmp(key, "width") || !strcmp(key, "depth"));
  if (!strcmp(sec, "equilibrium"))
    return strcmp(key, "round_ratio") && strcmp(key, "round_max_steps") && strcmp(key, "bonded_ratio") &&
           strcmp(key, "bonded_max_steps");
  return !strcmp(sec, "domain") || !strcmp(sec, "layer.*");
}

static int fail(const doline_case *c, const char *sec, const char *key, const char *fmt, const char *here,
                const char *there, const char *ckpath)
{
  int line = doline_case_line(c, sec, key);
  char where[32] = "", msg[900];
  if (line > 0)
    snprintf(where, sizeof where, ":%d", line);
  snprintf(msg, sizeof msg, fmt, here, there);
  return doline_error(DOLINE_EINVAL,
                      "%s%s: [%s] %s: %s in the assembly of %s; allowed: the values the stored box was made with "
                      "(the keys of [domain], [equilibrium] but round_ratio and round_max_steps (bonded_ratio and "
                      "bonded_max_steps fix the stored box's own cycling, round_ratio then the rest), [layer.*], "
                      "[material.*] but the far field's, [patch] width and depth, [case] mode and seed), or no "
                      "[case] assembly",
                      doline_case_path(c), where, sec, key, msg, ckpath);
}

/* One key of one concrete section in both cases: values as the getters give them (SI numbers,
 * canonical enum words, resolved paths, defaults for unset keys). */
static int same_key(const doline_case *c, const doline_case *o, const doline_key_spec *k, const char *sec,
                    const char *ckpath)
{
  char a[128], b[128];
  int hc = doline_case_has(c, sec, k->key), ho = doline_case_has(o, sec, k->key);
  if ((k->flags & DOLINE_KEY_OPTIONAL) && (!hc || !ho)) {
    if (hc == ho)
      return DOLINE_OK;
    return fail(c, sec, k->key, "%s here, %s", hc ? "set" : "not set", ho ? "set" : "not set", ckpath);
  }
  switch (k->type) {
  case DOLINE_KEY_DOUBLE: {
    double x = 0, y = 0;
    if (doline_case_get_double(c, sec, k->key, &x) || doline_case_get_double(o, sec, k->key, &y))
      return doline_error(DOLINE_EINVAL, "[%s] %s: cannot read it to compare with %s", sec, k->key, ckpath);
    if (x == y)
      return DOLINE_OK;
    int unit = k->unit[0] && strcmp(k->unit, "1");
    snprintf(a, sizeof a, "%.10g%s%s", x, unit ? " " : "", unit ? k->unit : "");
    snprintf(b, sizeof b, "%.10g%s%s", y, unit ? " " : "", unit ? k->unit : "");
    break;
  }
  case DOLINE_KEY_INT:
  case DOLINE_KEY_BOOL: {
    long long x = 0, y = 0;
    int bx = 0, by = 0, e;
    if (k->type == DOLINE_KEY_INT)
      e = doline_case_get_int(c, sec, k->key, &x) || doline_case_get_int(o, sec, k->key, &y);
    else
      e = doline_case_get_bool(c, sec, k->key, &bx) || doline_case_get_bool(o, sec, k->key, &by);
    if (e)
      return doline_error(DOLINE_EINVAL, "[%s] %s: cannot read it to compare with %s", sec, k->key, ckpath);
    if (k->type == DOLINE_KEY_BOOL) {
      x = bx != 0;
      y = by != 0;
    }
    if (x == y)
      return DOLINE_OK;
    snprintf(a, sizeof a, "%lld", x);
    snprintf(b, sizeof b, "%lld", y);
    break;
  }
  default: {
    const char *x = "", *y = "";
    if (doline_case_get_string(c, sec, k->key, &x) || doline_case_get_string(o, sec, k->key, &y))
      return doline_error(DOLINE_EINVAL, "[%s] %s: cannot read it to compare with %s", sec, k->key, ckpath);
    if (!strcmp(x, y))
      return DOLINE_OK;
    snprintf(a, sizeof a, "'%.100s'", x);
    snprintf(b, sizeof b, "'%.100s'", y);
  }
  }
  return fail(c, sec, k->key, "%s here, %s", a, b, ckpath);
}

/* The NAME.* sections: the same names in the same order (materials are indexed by order). */
static int same_names(const doline_case *c, const doline_case *o, const char *prefix, const char *ckpath)
{
  size_t n = doline_case_section_count(c, prefix), no = doline_case_section_count(o, prefix);
  for (size_t i = 0; i < n || i < no; i++) {
    const char *x = doline_case_section_name(c, prefix, i), *y = doline_case_section_name(o, prefix, i);
    if (x && y && !strcmp(x, y))
      continue;
    char a[160], b[160], sec[64];
    snprintf(a, sizeof a, "section %zu is [%.60s]", i + 1, x ? x : "(none)");
    snprintf(b, sizeof b, "[%.60s]", y ? y : "(none)");
    snprintf(sec, sizeof sec, "%.*s*", (int)strlen(prefix), prefix);
    return doline_error(DOLINE_EINVAL,
                        "%s: [%s]: %s here, %s in the assembly of %s; allowed: the same [%s] sections in the same "
                        "order as the stored box, or no [case] assembly",
                        doline_case_path(c), sec, a, b, ckpath, sec);
  }
  return DOLINE_OK;
}

/* The bonded cycling's ratio and cap as the run uses them: [equilibrium] bonded_ratio
 * (bonded_max_steps), or round_ratio (round_max_steps) where unset. A box stored before the
 * bonded keys existed was cycled to its round_ratio. */
static int bonded_value(const doline_case *c, const char *key, const char *fallback, double *v)
{
  const char *k = doline_case_has(c, "equilibrium", key) ? key : fallback;
  if (!strcmp(key, "bonded_ratio"))
    return doline_case_get_double(c, "equilibrium", k, v);
  long long n = 0;
  int rc = doline_case_get_int(c, "equilibrium", k, &n);
  *v = (double)n;
  return rc;
}

static int same_bonded(const doline_case *c, const doline_case *o, const char *ckpath)
{
  static const char *keys[2][2] = {{"bonded_ratio", "round_ratio"}, {"bonded_max_steps", "round_max_steps"}};
  for (int i = 0; i < 2; i++) {
    double x = 0, y = 0;
    if (bonded_value(c, keys[i][0], keys[i][1], &x) || bonded_value(o, keys[i][0], keys[i][1], &y))
      return doline_error(DOLINE_EINVAL, "[equilibrium] %s: cannot read it to compare with %s", keys[i][0], ckpath);
    if (x == y)
      continue;
    const char *ka = doline_case_has(c, "equilibrium", keys[i][0]) ? keys[i][0] : keys[i][1];
    const char *kb = doline_case_has(o, "equilibrium", keys[i][0]) ? keys[i][0] : keys[i][1];
    char exact[40]; /* the stored value in the fewest digits that read back to it */
    for (int prec = 1; prec <= 17; prec++) {
      snprintf(exact, sizeof exact, "%.*g", prec, y);
      if (strtod(exact, NULL) == y)
        break;
    }
    int line = doline_case_line(c, "equilibrium", ka);
    char where[32] = "";
    if (line > 0)
      snprintf(where, sizeof where, ":%d", line);
    return doline_error(DOLINE_EINVAL,
                        "%s%s: [equilibrium] %s: the bonded cycling would be %.10g here, the stored box in %s was "
                        "cycled to %.10g (its %s); allowed: %s = %s (a %s of its own may then differ), or no "
                        "[case] assembly",
                        doline_case_path(c), where, ka, x, ckpath, y, kb, keys[i][0], exact, keys[i][1]);
  }
  return DOLINE_OK;
}

static int same_box(const doline_case *c, const doline_case *o, int hybrid, const char *ckpath)
{
  int rc;
  if ((rc = same_bonded(c, o, ckpath)))
    return rc;
  if ((rc = same_names(c, o, "material.", ckpath)) || (rc = same_names(c, o, "layer.", ckpath)))
    return rc;
  size_t n = 0;
  const doline_key_spec *ks = doline_case_schema(&n);
  for (size_t i = 0; i < n; i++) {
    const doline_key_spec *k = &ks[i];
    if (!strcmp(k->section, "case")) {
      if ((!strcmp(k->key, "mode") || !strcmp(k->key, "seed")) && (rc = same_key(c, o, k, "case", ckpath)))
        return rc;
      continue;
    }
    if (!box_key(k->section, k->key, hybrid))
      continue;
    const char *star = strchr(k->section, '*');
    if (!star) {
      if ((rc = same_key(c, o, k, k->section, ckpath)))
        return rc;
      continue;
    }
    char prefix[64];
    snprintf(prefix, sizeof prefix, "%.*s", (int)(star - k->section), k->section);
    size_t ns = doline_case_section_count(c, prefix);
    for (size_t j = 0; j < ns; j++)
      if ((rc = same_key(c, o, k, doline_case_section_name(c, prefix, j), ckpath)))
        return rc;
  }
  return DOLINE_OK;
}

int run_assembly_source_read(const doline_case *c, const char *dir, run_checkpoint *ck)
{
  memset(ck, 0, sizeof *ck);
  int rc = run_checkpoint_read(dir, ck);
  if (rc) {
    int line = doline_case_line(c, "case", "assembly");
    char where[32] = "";
    if (line > 0)
      snprintf(where, sizeof where, ":%d", line);
    return doline_error_prefix(rc, "%s%s: [case] assembly = %s: ", doline_case_path(c), where, dir);
  }
  if (strcmp(ck->stage, "assembly")) {
    rc = doline_error(DOLINE_EINVAL,
                      "%s: [case] assembly: %s is of stage '%s' (round %lld); allowed: a run directory whose "
                      "checkpoint is of stage assembly (the settled box before any void: the checkpoint of a "
                      "mode dem or hybrid run with method M1-M4, or of a growth run before its first round "
                      "checkpoint)",
                      doline_case_path(c), ck->path, ck->stage, ck->round);
    run_checkpoint_free(ck);
    return rc;
  }
  doline_case *o = NULL;
  rc = run_checkpoint_case(ck, &o);
  if (rc) {
    doline_error_prefix(rc, "[case] assembly: ");
  } else {
    const char *mode = "";
    doline_case_get_string(c, "case", "mode", &mode);
    rc = same_box(c, o, !strcmp(mode, "hybrid"), ck->path);
  }
  doline_case_destroy(o);
  if (rc)
    run_checkpoint_free(ck);
  return rc;
}
