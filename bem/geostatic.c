/* Geostatic initial stress (DESIGN.md section 4): sigma_yy = -g int_y^surface rho dy,
 * sigma_xx = K0 sigma_yy of the layer at y, sigma_xy = 0, compression negative. It is in
 * equilibrium with gravity by itself, so the BEM only solves the excavation-induced part. */
#include "bem_internal.h"

#include <math.h>

static void stress_at(const bem_geostatic *gs, double y, double s[3])
{
  s[0] = s[1] = s[2] = 0.0;
  if (y >= gs->y_surface)
    return;
  double top = gs->y_surface, syy = 0.0, K0 = gs->K0[0];
  for (size_t k = 0; k < gs->nlayers; k++) {
    double bot = (k + 1 == gs->nlayers) ? -HUGE_VAL : gs->y_bottom[k];
    double lo = y > bot ? y : bot;
    if (lo < top)
      syy -= gs->g * gs->rho[k] * (top - lo);
    if (y >= bot || k + 1 == gs->nlayers) {
      K0 = gs->K0[k];
      break;
    }
    top = bot;
  }
  s[1] = syy;
  s[0] = K0 * syy;
}

int bem_geostatic_stress(const bem_geostatic *gs, double x, double y, double s[3])
{
  (void)x;
  if (!gs || !s)
    return doline_error(DOLINE_EINVAL, "bem_geostatic_stress: NULL argument");
  stress_at(gs, gs->loading == BEM_LOAD_UNIFORM ? gs->y_ref : y, s);
  return DOLINE_OK;
}

void bem_part_traction_given(const bem_model *m, const bem_part *p, size_t i, double t[2])
{
  t[0] = p->val[2 * i];
  t[1] = p->val[2 * i + 1];
  if (p->excavated && m->has_gs) {
    double s[3], side = p->region[0] >= 0 ? p->side[0] : 1;
    double nx = side * p->nrm[2 * i], ny = side * p->nrm[2 * i + 1];
    bem_geostatic_stress(&m->gs, p->cxy[2 * i], p->cxy[2 * i + 1], s);
    t[0] -= s[0] * nx + s[2] * ny;
    t[1] -= s[2] * nx + s[1] * ny;
  }
}
