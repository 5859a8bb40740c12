#include "fix_saltation_step.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixSaltationStep::FixSaltationStep(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  time_integrate = 1;
  int i = 3;
  while (i < narg) {
    if (strcmp(arg[i], "gravity") == 0 && i + 1 < narg) {
      g = utils::numeric(FLERR, arg[i + 1], false, lmp);
      i += 2;
    } else if (strcmp(arg[i], "wall") == 0 && i + 3 < narg) {
      wall = 1;
      if (strcmp(arg[i + 1], "pair") == 0) wall_law = 0;
      else if (strcmp(arg[i + 1], "letter") == 0) wall_law = 1;
      else error->all(FLERR, "fix saltation/step: wall law {} is not pair or letter", arg[i + 1]);
      wall_k = utils::numeric(FLERR, arg[i + 2], false, lmp);
      wall_e = utils::numeric(FLERR, arg[i + 3], false, lmp);
      if (!(wall_k > 0.0) || !(wall_e > 0.0 && wall_e < 1.0))
        error->all(FLERR, "fix saltation/step: wall needs K > 0 and 0 < E < 1");
      i += 4;
    } else if (strcmp(arg[i], "discrete") == 0 && i + 1 < narg) {
      wall_discrete = utils::logical(FLERR, arg[i + 1], false, lmp);
      i += 2;
    } else {
      error->all(FLERR, "fix saltation/step: unknown or incomplete keyword {}", arg[i]);
    }
  }
}

int FixSaltationStep::setmask()
{
  int mask = INITIAL_INTEGRATE | FINAL_INTEGRATE;
  if (wall) mask |= POST_FORCE;
  return mask;
}

void FixSaltationStep::init()
{
  if (domain->dimension != 2) error->all(FLERR, "fix saltation/step is 2D only");
  if (!atom->rmass_flag) error->all(FLERR, "fix saltation/step requires per-atom masses (rmass)");
  reset_dt();
  lid = domain->boxhi[1];
  if (wall) {
    // largest omega_0 dt of a wall contact: the lightest grain of the group
    double mm[2] = {1e300, 1e300}, all[2];  // smallest mass, minus the largest
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit) {
        mm[0] = std::fmin(mm[0], atom->rmass[i]);
        mm[1] = std::fmin(mm[1], -atom->rmass[i]);
      }
    MPI_Allreduce(mm, all, 2, MPI_DOUBLE, MPI_MIN, world);
    const double dt = update->dt;
    const double hi = wall_law == 0 ? std::sqrt(wall_k / all[0]) * dt : std::sqrt(wall_k) * dt;
    const double lo = wall_law == 0 ? std::sqrt(wall_k / -all[1]) * dt : hi;
    if (!wall_table.build(wall_e, lo, hi, wall_discrete != 0))
      error->all(FLERR, "fix saltation/step: the time step is too long for the wall contact: "
                 "lower dt_fraction");
  }
}

void FixSaltationStep::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

void FixSaltationStep::setup(int vflag)
{
  if (wall) post_force(vflag);
}

void FixSaltationStep::initial_integrate(int /*vflag*/)
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dg = dtf * g / force->ftm2v;  // half-step velocity change from gravity
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / rmass[i];
    v[i][0] += dtfm * f[i][0];
    v[i][1] += dtfm * f[i][1] - dg;
    v[i][2] = 0.0;
    x[i][0] += dtv * v[i][0];
    x[i][1] += dtv * v[i][1];
    if (x[i][1] > lid) {  // the specular lid
      x[i][1] = 2.0 * lid - x[i][1];
      v[i][1] = -v[i][1];
    }
  }
}

void FixSaltationStep::post_force(int /*vflag*/)
{
  // the bottom wall at y = 0: an immobile grain at the contact point
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double delta = radius[i] - x[i][1];
    if (delta <= 0.0) continue;
    const double m = rmass[i];
    const double w2 = wall_law == 0 ? wall_k / m : wall_k;  // omega_0^2
    const double w0 = std::sqrt(w2);
    const double zeta = wall_table.zeta(w0 * dt);
    // normal velocity: the grain's approach to the wall is -v_y
    f[i][1] += m * (w2 * delta - 2.0 * zeta * w0 * v[i][1]);
  }
}

void FixSaltationStep::final_integrate()
{
  double **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dg = dtf * g / force->ftm2v;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / rmass[i];
    v[i][0] += dtfm * f[i][0];
    v[i][1] += dtfm * f[i][1] - dg;
  }
}
