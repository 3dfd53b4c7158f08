/* The key results of a run (run.h): the /results columns and their row form. */
#include <math.h>
#include <string.h>

#include "run.h"

const char *const run_result_names[RUN_NRESULTS] = {
  "uy_axis", "peak_subsidence", "x_peak_subsidence", "peak_uplift", "peak_ux", "depth", "radius",
  "removed_volume", "de", "di", "collapse", "collapse_volume", "td_crit"};
const char *const run_result_units[RUN_NRESULTS] = {"m", "m", "m", "m", "m", "m", "m",
                                                     "m^3", "m", "m", "1", "m^3", "1"};

void run_results_init(run_results *r)
{
  memset(r, 0, sizeof *r);
  r->removed_volume = r->de = r->di = r->collapse = r->collapse_volume = r->td_crit = NAN;
}

void run_results_to_row(const run_results *r, double row[RUN_NRESULTS])
{
  row[0] = r->uy_axis;
  row[1] = r->peak_subsidence;
  row[2] = r->x_peak_subsidence;
  row[3] = r->peak_uplift;
  row[4] = r->peak_ux;
  row[5] = r->depth;
  row[6] = r->radius;
  row[7] = r->removed_volume;
  row[8] = r->de;
  row[9] = r->di;
  row[10] = r->collapse;
  row[11] = r->collapse_volume;
  row[12] = r->td_crit;
}

void run_results_from_row(const double row[RUN_NRESULTS], run_results *r)
{
  r->uy_axis = row[0];
  r->peak_subsidence = row[1];
  r->x_peak_subsidence = row[2];
  r->peak_uplift = row[3];
  r->peak_ux = row[4];
  r->depth = row[5];
  r->radius = row[6];
  r->removed_volume = row[7];
  r->de = row[8];
  r->di = row[9];
  r->collapse = row[10];
  r->collapse_volume = row[11];
  r->td_crit = row[12];
}
