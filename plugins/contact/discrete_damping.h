/* Damping ratio of a linear spring-dashpot corrected for the velocity-Verlet step.

   In LAMMPS's velocity Verlet the force of step n is computed from the positions of
   step n and the half-step velocities v(n - 1/2), and a contact starts and ends between
   steps. The restitution a collision then realises is a function of the damping ratio
   zeta, of Omega = omega_0 dt (omega_0: undamped angular frequency of the pair's
   relative motion) and of the phase at which the contact starts. Averaged over that
   phase it drifts from the continuous e(zeta) = exp(-pi zeta / sqrt(1 - zeta^2)) by
   about -1 % at dt = t_c / 50 and -4 % (grains, e = 0.37) to -30 % (floor, e = 0.12) at
   dt = t_c / 10.

   DampingTable finds, for a target restitution e and each Omega on a grid, the zeta
   whose phase-averaged discrete restitution equals e, by simulating the head-on
   collision of the relative coordinate with exactly the update LAMMPS performs.
   It is a function of (e, Omega) alone: a linear contact has no velocity scale.
   docs/model.md ("Contacts") describes it; tests/test_contacts.py checks it in LAMMPS.
*/
#ifndef SALTATION_DISCRETE_DAMPING_H
#define SALTATION_DISCRETE_DAMPING_H

#include <vector>

namespace Saltation {

// zeta of the continuous spring-dashpot with restitution e
double damping_ratio(double e);

// restitution of one head-on collision integrated as LAMMPS does: relative motion
// g'' = -Omega^2 g - 2 zeta Omega g' (time in steps) while the gap g < 0; the first
// step inside the contact is reached at phase in [0, 1) of a step
double verlet_restitution(double zeta, double Omega, double phase);

// the mean of verlet_restitution over NPHASE evenly spaced phases
double verlet_restitution_mean(double zeta, double Omega);

class DampingTable {
 public:
  // e: target restitution; [Omega_lo, Omega_hi]: the range of omega_0 dt the table must
  // cover (all pairs of the system); corrected = false gives the continuous zeta at every
  // Omega (the LAMMPS default). Returns false if Omega_hi is beyond the range where a
  // correction exists. Rebuilding with the same arguments does nothing.
  bool build(double e, double Omega_lo, double Omega_hi, bool corrected);
  double zeta(double Omega) const
  {
    if (!corrected_) return zeta0_;
    double s = (Omega - lo_) * inv_h_;
    if (s <= 0.0) return z_[0];
    int i = static_cast<int>(s);
    if (i >= NGRID - 1) return z_[NGRID - 1];
    const double w = s - i;
    return z_[i] + w * (z_[i + 1] - z_[i]);
  }
  double zeta0() const { return zeta0_; }

  static constexpr int NPHASE = 64;  // phases averaged per restitution
  static constexpr int NGRID = 24;   // grid points in Omega
  // about 2.6 steps per contact; saltation/parameters.py OMEGA_LIMIT is the same number
  static constexpr double OMEGA_LIMIT = 1.2;

 private:
  std::vector<double> z_;
  double lo_ = 0.0, inv_h_ = 0.0, zeta0_ = 0.0;
  double key_[3] = {-1.0, -1.0, -1.0};
  bool corrected_ = false;
};

}  // namespace Saltation

#endif
