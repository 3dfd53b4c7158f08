/* Issue 4 test 1: head-on collision of two disks with a linear spring and normal dashpot.
 * Closed form for the linear spring-dashpot oscillator (e.g. Schaefer, Dippel & Wolf 1996,
 * J. Phys. I France 6, 5): with m_c = m1 m2 / (m1 + m2), omega0 = sqrt(kn / m_c), damping
 * ratio beta (c = 2 beta sqrt(m_c kn)), the contact lasts t_c = pi / (omega0 sqrt(1 - beta^2))
 * and the restitution coefficient is e = exp(-beta pi / sqrt(1 - beta^2)).
 * The contact ends when the overlap returns to zero (full dashpot, PFC dp_mode 0). */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "doline/dem.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void collide(double beta, double r1, double r2)
{
  dem_sim *s;
  CHECK(dem_create(&s) == DOLINE_OK);
  dem_material m;
  dem_material_default(&m);
  m.damp_n = beta;
  m.friction = 0.0;
  int mat, a, b;
  CHECK(dem_material_add(s, &m, &mat) == DOLINE_OK);
  double v0 = 0.5, gap0 = 1e-3;
  CHECK(dem_particle_add(s, 0.0, 0.0, r1, mat, &a) == DOLINE_OK);
  CHECK(dem_particle_add(s, r1 + r2 + gap0, 0.0, r2, mat, &b) == DOLINE_OK);
  dem_particle_set_velocity(s, a, v0, 0.0, 0.0);
  dem_particle_set_velocity(s, b, -v0, 0.0, 0.0);
  double m1 = m.density * M_PI * r1 * r1, m2 = m.density * M_PI * r2 * r2;
  double mc = m1 * m2 / (m1 + m2);
  double kn = 2.0 * fmin(r1, r2) * m.emod / (r1 + r2); /* PFC5 linear: A E* / L */
  double w0 = sqrt(kn / mc), tc = M_PI / (w0 * sqrt(1.0 - beta * beta));
  double e_exact = exp(-beta * M_PI / sqrt(1.0 - beta * beta));
  double dt = tc / 4000.0;
  CHECK(dem_set_timestep(s, dt) == DOLINE_OK);
  CHECK(dem_set_skin(s, 0.05) == DOLINE_OK);

  double t_in = -1.0, t_out = -1.0, gprev = gap0, tprev = 0.0;
  for (int k = 0; k < 200000 && t_out < 0.0; k++) {
    CHECK(dem_cycle(s, 1) == DOLINE_OK);
    dem_particle pa, pb;
    dem_particle_get(s, a, &pa);
    dem_particle_get(s, b, &pb);
    double g = pb.x - pa.x - r1 - r2, t = dem_time(s);
    /* positions are those of time t (after the step); interpolate the zero of the gap */
    if (t_in < 0.0 && gprev > 0.0 && g <= 0.0)
      t_in = tprev + (t - tprev) * gprev / (gprev - g);
    if (t_in >= 0.0 && gprev < 0.0 && g >= 0.0)
      t_out = tprev + (t - tprev) * (-gprev) / (g - gprev);
    gprev = g;
    tprev = t;
  }
  dem_cycle(s, 10);
  dem_particle pa, pb;
  dem_particle_get(s, a, &pa);
  dem_particle_get(s, b, &pb);
  double e = (pb.vx - pa.vx) / (2.0 * v0);
  printf("beta %.2f R %.2f/%.2f: e = %.6f (exact %.6f), t_c = %.6e s (exact %.6e s)\n", beta,
         r1, r2, e, e_exact, t_out - t_in, tc);
  /* 1 %: the brief's tolerance; the time discretisation (tc/dt = 4000) errs ~1e-4. */
  CHECK_REL(e, e_exact, 0.01);
  CHECK_REL(t_out - t_in, tc, 0.01);
  /* momentum is conserved exactly by the pair force */
  CHECK_NEAR(m1 * pa.vx + m2 * pb.vx, m1 * v0 - m2 * v0, 1e-9 * m1 * v0);
  dem_destroy(s);
}

int main(void)
{
  collide(0.0, 0.5, 0.5);
  collide(0.3, 0.5, 0.5);
  collide(0.7, 0.3, 0.5);
  return check_report("test_dem_restitution");
}
