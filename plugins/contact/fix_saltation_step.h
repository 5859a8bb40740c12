/* fix ID GROUP saltation/step gravity G [wall LAW K E [discrete yes|no]]

   One pass per half step over the mobile grains for everything a saltation run does to
   them besides contacts and wind (five LAMMPS fixes before: nve, gravity, wall/reflect
   at the lid, enforce2d, and the floor left out by freeze):
   * velocity Verlet in x and y, with gravity G (m/s^2) along -y folded into the kick;
   * the specular lid at the top of the box: a grain above it is mirrored back, its
     y velocity reversed (as fix wall/reflect);
   * 2D: z velocity kept at zero, z never integrated.
   Frozen floor grains are simply not in GROUP.
   wall: an optional dissipative bottom wall at y = 0 for systems without a floor (the
   single-grain checks), acting like an immobile grain (see pair saltation/contact):
   LAW pair, K in N/m; LAW letter, K per unit mass (1/s^2); E its restitution.
*/
#ifdef FIX_CLASS
#else

#ifndef SALTATION_FIX_STEP_H
#define SALTATION_FIX_STEP_H

#include "fix.h"
#include "discrete_damping.h"

namespace LAMMPS_NS {

class FixSaltationStep : public Fix {
 public:
  FixSaltationStep(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void final_integrate() override;
  void reset_dt() override;

 private:
  double g = 0.0, dtv = 0.0, dtf = 0.0, lid = 0.0;
  int wall = 0, wall_law = 0, wall_discrete = 1;
  double wall_k = 0.0, wall_e = 0.0;
  Saltation::DampingTable wall_table;
};

}  // namespace LAMMPS_NS

#endif
#endif
