/* fix ID GROUP saltation/step gravity G [wall LAW K E] [discrete yes|no] [neighbor_check yes|no]
   fix_modify ID wind N
   fix_modify ID neighbor_check yes|no

   One pass per half step over the mobile grains for everything a saltation run does to
   them besides contacts (six LAMMPS fixes before: nve, gravity, wall/reflect at the lid,
   enforce2d, external for the wind, and the floor left out by freeze):
   * velocity Verlet in x and y (and z in 3D), with gravity G (m/s^2) along -y folded
     into the kick;
   * the wind: `fix_modify ID wind N` makes the fix call a callback every N steps (set
     with saltation_set_wind_callback, below; the same arguments as fix external's
     pf/callback) that writes the fluid force on every grain into the fix's per-atom
     array; the force is held in between and added in the two kicks, not to f (so
     nothing else sees it in f: dumps and computes of f show the contact forces);
   * the specular lid at the top of the box: a grain above it is mirrored back, its
     y velocity reversed (as fix wall/reflect);
   * 2D (LAMMPS dimension 2): z velocity kept at zero, z never integrated; 3D: z as x
     (periodic, no force along it but contacts and the wind's z component).
   Frozen floor grains are simply not in GROUP.
   neighbor_check yes: LAMMPS's test whether a grain has moved half the skin since the last
   neighbour-list build (Neighbor::check_distance, a pass over all atoms at every step) is
   made by this fix instead, and only once the farthest move measured last plus the
   fastest grain's steps since reach half the skin (no grain can have moved farther
   before); it asks for the rebuild (force_reneighbor), and the template turns LAMMPS's own
   test off (neigh_modify every 1000000000 delay 0 check yes). The same test on the same positions: the list is rebuilt at the same steps.
   Only for a fix that moves every atom that moves (error otherwise).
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
  // the wind callback: (caller, step, nlocal, tag, x, fwind), as fix external's
  typedef void (*WindCallback)(void *, bigint, int, tagint *, double **, double **);

  FixSaltationStep(class LAMMPS *, int, char **);
  ~FixSaltationStep() override;
  int setmask() override;
  int modify_param(int, char **) override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_neighbor() override;
  void post_force(int) override;
  void final_integrate() override;
  void reset_dt() override;

  // per-atom arrays (the wind force follows its grain when LAMMPS sorts or moves atoms)
  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;

  void set_wind_callback(WindCallback cb, void *caller)
  {
    wind_callback = cb;
    wind_caller = caller;
  }

  // For pair saltation/contact's short contact list: the longest distance any grain of the
  // group moved in the last position update (|v| dt of the fastest, an upper bound also
  // for a grain mirrored at the lid), and how many position updates there have been.
  double step_travel = 0.0;
  bigint moves = 0;
  bool checks_neighbor_list() const { return neighbor_check != 0; }
  // The first other fix that moves atoms, or nullptr: then this fix moves every atom that
  // moves, and step_travel bounds all motion (asked by the short contact list and by the
  // neighbour-list check).
  Fix *other_integrator() const;

 private:
  double g = 0.0, dtv = 0.0, dtf = 0.0, lid = 0.0;
  int wall = 0, wall_law = 0, wall_discrete = 1;
  double wall_k = 0.0, wall_e = 0.0;
  Saltation::DampingTable wall_table;

  int neighbor_check = 0;  // yes: the neighbour-list check of LAMMPS made here
  bool checking = false;   // neighbor_check, and LAMMPS keeps xhold (check yes)
  double trigger_sq = 0.0, trigger = 0.0;  // (skin / 2)^2, skin / 2
  bigint seen_build = -1;                   // neighbor->lastcall when last looked at
  double reach = 0.0;                       // bound on any atom's distance from xhold
  int wind_every = 0;  // 0: no wind
  WindCallback wind_callback = nullptr;
  void *wind_caller = nullptr;
  double **fwind = nullptr;  // N, per atom (z unused; three columns as fix external's)
  double *invmass = nullptr;  // 1 / m per atom of the group (0 outside), refreshed
                              // whenever atoms may have moved
  int nmax_grown = 0;
  void refresh_invmass();
};

}  // namespace LAMMPS_NS

// for the Python side (ctypes): register the wind callback of fix FIX_ID; 0 on success,
// 1 if there is no such fix, 2 if it is not a saltation/step fix
extern "C" int saltation_set_wind_callback(void *lmp, const char *fix_id,
                                           LAMMPS_NS::FixSaltationStep::WindCallback cb,
                                           void *caller);

#endif
#endif
