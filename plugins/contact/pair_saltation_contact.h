/* pair_style saltation/contact: normal-only soft-sphere contacts in 2D or 3D.

   pair_style saltation/contact LAW frozen FTYPE discrete yes|no [margin M]
   pair_coeff I J K E

   LAW pair:    the momentum-conserving linear spring-dashpot. K is the spring (N/m);
                the dashpot of each pair is 2 zeta sqrt(m_eff K), with zeta from the
                restitution E, so E holds for every size pair.
   LAW letter:  the letter's law: the force on grain i is m_i (K delta - gamma v_n),
                K per unit mass (1/s^2), both grains of a pair get the same acceleration;
                gamma from E for the pair's relative motion (omega_0^2 = 2K between
                mobile grains, K against a frozen grain, which does not move).
   FTYPE:       atoms of this type are frozen floor grains: infinitely heavy
                (m_eff = mass of the other grain), never integrated.
   discrete yes: zeta corrected for the velocity-Verlet step (discrete_damping.h), so
                that the realised restitution, averaged over contact phases, is E.
   margin M:    (distance) between neighbour-list builds, loop over a short list of the
                pairs whose gap was below M when it was made (below: how it stays exact);
                any M >= 0 gives the same forces, it only changes the speed. auto: M
                chosen anew at each remake from how fast the fastest grain moved (a bed at
                rest: only the touching pairs). Default -1: no short list.
   2D (x, y; discs in a plane) or 3D (x, y, z; spheres), from the LAMMPS dimension: the
   two are one template (DIM), so the 2D loop has no z term at all. docs/model.md
   ("Contacts") gives the equations.
*/
#ifdef PAIR_CLASS
#else

#ifndef SALTATION_PAIR_CONTACT_H
#define SALTATION_PAIR_CONTACT_H

#include "pair.h"
#include "discrete_damping.h"

#include <vector>

#include "lmptype.h"

namespace LAMMPS_NS {

class PairSaltationContact : public Pair {
 public:
  PairSaltationContact(class LAMMPS *);
  ~PairSaltationContact() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void *extract(const char *, int &) override;

 private:
  enum Law { PAIR = 0, LETTER = 1 };
  int law = PAIR;
  int frozen_type = 0;
  int discrete = 1;
  double **kcoef = nullptr;   // spring K of each type pair
  double **ecoef = nullptr;   // restitution E of each type pair
  double **gamma = nullptr;   // letter law: dashpot per unit mass (1/s)
  double **kscale = nullptr;  // letter law: 2 between mobile grains, 1 against frozen
  std::vector<Saltation::DampingTable> tables;  // pair law: per type pair, by omega_0 dt
  double maxrad = 0.0, minmass = 0.0, maxmass = 0.0, dt = 0.0;
  void allocate();
  int ntable = 0;  // ntypes + 1

  // Coefficients of every pair of the neighbour list, in its order, rebuilt whenever the
  // list is (sizes, masses and types do not change between builds): the force along the
  // normal is ks delta - kd v_n on i and ks_j delta - kd_j v_n (opposite) on j. A new list
  // is told by neighbor->ago == 0 (steps since the last build), not by neighbor->ncalls,
  // which every run set-up resets to 0: keyed on ncalls, a set-up that re-sorted the
  // atoms after a stretch without a build kept the old list's coefficients.
  struct PairCoef {
    double radsum, cutsq, ks, kd, ks_j, kd_j;
  };
  std::vector<PairCoef> coef;

  // The short contact list: the pairs of the neighbour list whose gap was below `margin`
  // when it was made, in the same order, with their coefficients. A pair outside it cannot
  // touch while every grain has moved less than margin / 2 since (the gap of a pair shrinks
  // by at most the sum of the two grains' displacements); fix saltation/step reports how
  // far the fastest grain moved in each step, and the list is made anew from the neighbour
  // list once the sum of those distances reaches margin / 2, or when LAMMPS builds a new
  // neighbour list. Between contacts and near misses, a resting bed's list holds few
  // non-touching pairs, whose unpredictable test costs as much as a contact. Without a
  // single fix saltation/step as the only integrator (or with margin < 0) the list is every
  // pair of the neighbour list and is made only with it.
  double margin = -1.0;                   // distance; < 0: no short list
  bool margin_auto = false;               // margin auto: chosen at each remake
  static constexpr double AUTO_STEPS = 15.0, AUTO_MIN = 0.02;
  double gap = 0.0;                       // the margin of the list in use
  double peak_step = 0.0;                 // the fastest grain's longest step since made
  class FixSaltationStep *stepfix = nullptr;
  bigint seen_moves = 0;                  // stepfix->moves when last looked at
  double travel = 0.0;                    // sum of the fastest grain's steps since made
  bool contacts_valid = false;
  struct Row {
    int i, begin, end;
  };
  std::vector<Row> rows;                  // atoms with pairs in the list
  std::vector<int> near_j;                // the other atom of each pair
  std::vector<PairCoef> near_c;           // its coefficients
  bigint contact_builds = 0;              // how often the list was made (extract "builds")
  double contact_builds_out = 0.0;
  void build_contact_list(double gap);
  template <int DIM> void build_contact_list_dim(double gap);
  template <int DIM> void contact_forces();

  // the deepest contact since the pair style was made: overlap over the pair's mean
  // diameter, the two grains' ids and the step (read by the wind fix, extract "overlap")
  double overlap_record[4] = {0.0, -1.0, -1.0, -1.0};
  bool coef_built = false;
  void build_coefficients();
  Saltation::DampingTable &table(int i, int j) { return tables[i * ntable + j]; }
};

}  // namespace LAMMPS_NS

#endif
#endif
