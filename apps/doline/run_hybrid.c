/* Mode hybrid of doline run (run_model.h): being built under issue 7; until then it refuses. */
#include "run_model.h"

int run_hybrid_attach(run_model *m, doline_h5 *h5)
{
  (void)m;
  (void)h5;
  return doline_error(DOLINE_EUNSUP, "[case] mode = hybrid: the DEM-BEM switch of doline run is not built yet (issue 7); allowed here: mode = dem or bem");
}
