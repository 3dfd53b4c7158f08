/* [void] method = growth of doline run (run_model.h): being built under issue 8; until then it refuses. */
#include "run_model.h"

int run_growth_execute(run_model *m, doline_h5 *h5, const char *dir, doline_progress *pg,
                       run_results *res)
{
  (void)m;
  (void)h5;
  (void)dir;
  (void)pg;
  (void)res;
  return doline_error(DOLINE_EUNSUP, "[void] method = growth: subrosion rounds in doline run are not built yet (issue 8); allowed here: method = M1, M2, M3 or M4");
}
