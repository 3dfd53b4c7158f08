/* The mud of the paper's Table 3 (lacustrine mud, with annealing) as a dem_material, for the
 * rock tests of tests/dem (the case file cases/calibration-mud.ini says the same). */
#ifndef DOLINE_TESTS_ROCKTEST_MUD_H
#define DOLINE_TESTS_ROCKTEST_MUD_H

#include <math.h>

#include "doline/dem.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static inline void rocktest_mud(dem_material *m)
{
  dem_material_default(m);
  m->density = 2715.0;
  m->emod = m->pb_emod = 0.1e9;
  m->kratio = m->pb_kratio = 2.5;
  m->friction = 0.5;
  m->damp_n = 0.7;
  m->damp_s = 0.0;
  m->pb_ten = 0.1e6;
  m->pb_coh = 0.02e6;
  m->pb_phi = 2.4 * M_PI / 180.0;
  m->pb_mcf = 1.0;
  m->pb_rmul = 1.0;
  m->anneal = 1;
}

#endif
