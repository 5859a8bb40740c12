#include "discrete_damping.h"

#include <cmath>

namespace Saltation {

double damping_ratio(double e)
{
  const double le = std::log(e);
  return -le / std::sqrt(M_PI * M_PI + le * le);
}

double verlet_restitution(double zeta, double Omega, double phase)
{
  // time unit: one step; gap g (negative = overlap), relative velocity w; approach at
  // unit speed; the step that first finds g < 0 sees an overlap of phase (0 .. 1).
  const double om2 = Omega * Omega, c = 2.0 * zeta * Omega;
  double g = phase, w = -1.0, a = 0.0;
  for (int n = 0; n < 100000; n++) {
    const double wh = w + 0.5 * a;  // initial_integrate: v(n+1/2)
    g += wh;                        // x(n+1)
    a = (g < 0.0) ? (-om2 * g - c * wh) : 0.0;  // pair force from x(n+1), v(n+1/2)
    w = wh + 0.5 * a;               // final_integrate: v(n+1)
    if (g >= 0.0 && a == 0.0 && n > 0) return w;
  }
  return w;
}

double verlet_restitution_mean(double zeta, double Omega)
{
  double s = 0.0;
  for (int k = 0; k < DampingTable::NPHASE; k++)
    s += verlet_restitution(zeta, Omega, (k + 0.5) / DampingTable::NPHASE);
  return s / DampingTable::NPHASE;
}

bool DampingTable::build(double e, double Omega_lo, double Omega_hi, bool corrected)
{
  zeta0_ = damping_ratio(e);
  corrected_ = corrected;
  if (!corrected) return true;
  if (!(Omega_hi < OMEGA_LIMIT)) return false;
  if (key_[0] == e && key_[1] == Omega_lo && key_[2] == Omega_hi) return true;
  lo_ = Omega_lo;
  const double h = (Omega_hi - Omega_lo) / (NGRID - 1);
  inv_h_ = h > 0.0 ? 1.0 / h : 0.0;
  z_.assign(NGRID, zeta0_);
  for (int i = 0; i < NGRID; i++) {
    const double Om = Omega_lo + i * h;
    if (Om <= 0.0) continue;
    // the realised restitution falls with zeta: bisection between no dashpot and a
    // heavy one around the continuous value
    double lo = 0.0, hi = std::fmin(0.999, 2.0 * zeta0_ + 0.05);
    if (verlet_restitution_mean(hi, Om) > e) return false;
    for (int it = 0; it < 32; it++) {
      const double mid = 0.5 * (lo + hi);
      if (verlet_restitution_mean(mid, Om) > e) lo = mid;
      else hi = mid;
    }
    z_[i] = 0.5 * (lo + hi);
    if (h == 0.0) {  // a single Omega (the letter law): fill the table with it
      z_.assign(NGRID, z_[i]);
      break;
    }
  }
  key_[0] = e;
  key_[1] = Omega_lo;
  key_[2] = Omega_hi;
  return true;
}

}  // namespace Saltation
