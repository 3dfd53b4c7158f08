/* Kirsch's circular excavation in an infinite plane, plane strain, written out here so the
 * BEM tests do not depend on the analytical module (Brady & Brown, "Rock Mechanics for
 * Underground Mining", 3rd ed., sec. 7.2; compression positive there). Far-field vertical
 * stress p (compression > 0), horizontal K p; polar angle theta from the x axis about the
 * cavity centre; a the radius, rr the distance.
 *   sigma_rr = p/2 [(1+K)(1-a^2/rr^2) - (1-K)(1 - 4a^2/rr^2 + 3a^4/rr^4) cos 2theta]
 *   sigma_tt = p/2 [(1+K)(1+a^2/rr^2) + (1-K)(1 + 3a^4/rr^4) cos 2theta]
 *   sigma_rt = p/2 [(1-K)(1 + 2a^2/rr^2 - 3a^4/rr^4) sin 2theta]
 *   u_r = -p a^2/(4 G rr) [(1+K) - (1-K)(4(1-nu) - a^2/rr^2) cos 2theta]
 *   u_t = -p a^2/(4 G rr) [(1-K)(2(1-2nu) + a^2/rr^2) sin 2theta]
 * (u outward / anticlockwise positive, excavation-induced). Output: u (m) and the total stress
 * sxx, syy, sxy in Pa, COMPRESSION NEGATIVE. */
#ifndef DOLINE_TEST_KIRSCH_REF_H
#define DOLINE_TEST_KIRSCH_REF_H
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void kirsch_ref(double p, double K, double E, double nu, double a, double dx, double dy,
                       double u[2], double s[3])
{
  double G = E / (2.0 * (1.0 + nu));
  double rr = hypot(dx, dy), th = atan2(dy, dx), c2 = cos(2.0 * th), s2 = sin(2.0 * th);
  double q = a * a / (rr * rr);
  double srr = 0.5 * p * ((1 + K) * (1 - q) - (1 - K) * (1 - 4 * q + 3 * q * q) * c2);
  double stt = 0.5 * p * ((1 + K) * (1 + q) + (1 - K) * (1 + 3 * q * q) * c2);
  double srt = 0.5 * p * ((1 - K) * (1 + 2 * q - 3 * q * q) * s2);
  double f = -p * a * a / (4.0 * G * rr);
  double ur = f * ((1 + K) - (1 - K) * (4 * (1 - nu) - q) * c2);
  double ut = f * ((1 - K) * (2 * (1 - 2 * nu) + q) * s2);
  double c = cos(th), sn = sin(th);
  u[0] = ur * c - ut * sn;
  u[1] = ur * sn + ut * c;
  /* rotate to Cartesian and flip to compression negative */
  s[0] = -(srr * c * c + stt * sn * sn - 2 * srt * sn * c);
  s[1] = -(srr * sn * sn + stt * c * c + 2 * srt * sn * c);
  s[2] = -((srr - stt) * sn * c + srt * (c * c - sn * sn));
}
#endif
