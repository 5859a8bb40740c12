#include "fix_saltation_step.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "lammps.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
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
    } else if (strcmp(arg[i], "neighbor_check") == 0 && i + 1 < narg) {
      neighbor_check = utils::logical(FLERR, arg[i + 1], false, lmp);
      i += 2;
    } else {
      error->all(FLERR, "fix saltation/step: unknown or incomplete keyword {}", arg[i]);
    }
  }
  force_reneighbor = 1;  // LAMMPS asks this fix at every step whether to rebuild
  next_reneighbor = -1;  // (never, unless neighbor_check)
  maxexchange = 3;  // the wind force travels with an atom that changes processor
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
}

FixSaltationStep::~FixSaltationStep()
{
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(fwind);
  memory->destroy(invmass);
}

int FixSaltationStep::setmask()
{
  // post_force always: `fix_modify wind` may turn the wind on after the fix is made
  return INITIAL_INTEGRATE | POST_NEIGHBOR | POST_FORCE | FINAL_INTEGRATE;
}

int FixSaltationStep::modify_param(int narg, char **arg)
{
  if (strcmp(arg[0], "neighbor_check") == 0) {
    if (narg < 2) error->all(FLERR, "fix_modify {} neighbor_check: expected yes or no", id);
    neighbor_check = utils::logical(FLERR, arg[1], false, lmp);
    return 2;
  }
  if (strcmp(arg[0], "wind") != 0) return 0;
  if (narg < 2) error->all(FLERR, "fix_modify {} wind: expected N (steps between callbacks)", id);
  wind_every = utils::inumeric(FLERR, arg[1], false, lmp);
  if (wind_every < 0) error->all(FLERR, "fix_modify {} wind: N must be >= 0", id);
  if (wind_every == 0)  // no wind: nothing held from before
    for (int i = 0; i < atom->nmax; i++) fwind[i][0] = fwind[i][1] = fwind[i][2] = 0.0;
  return 2;
}

void FixSaltationStep::grow_arrays(int nmax)
{
  const int old = fwind ? nmax_grown : 0;
  memory->grow(fwind, nmax, 3, "saltation/step:fwind");
  memory->grow(invmass, nmax, "saltation/step:invmass");
  for (int i = old; i < nmax; i++) {
    fwind[i][0] = fwind[i][1] = fwind[i][2] = 0.0;
    invmass[i] = 0.0;
  }
  nmax_grown = nmax;
}

void FixSaltationStep::copy_arrays(int i, int j, int /*delflag*/)
{
  fwind[j][0] = fwind[i][0];
  fwind[j][1] = fwind[i][1];
  fwind[j][2] = fwind[i][2];
  invmass[j] = invmass[i];
}

int FixSaltationStep::pack_exchange(int i, double *buf)
{
  buf[0] = fwind[i][0];
  buf[1] = fwind[i][1];
  buf[2] = fwind[i][2];
  return 3;
}

int FixSaltationStep::unpack_exchange(int i, double *buf)
{
  fwind[i][0] = buf[0];
  fwind[i][1] = buf[1];
  fwind[i][2] = buf[2];
  return 3;
}

double FixSaltationStep::memory_usage()
{
  return 4.0 * sizeof(double) * atom->nmax;
}

void FixSaltationStep::refresh_invmass()
{
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    invmass[i] = (mask[i] & groupbit) ? 1.0 / rmass[i] : 0.0;
  }
}

void FixSaltationStep::post_neighbor()
{
  refresh_invmass();  // after a sort or an exchange
}

Fix *FixSaltationStep::other_integrator() const
{
  for (auto *fix : modify->get_fix_list())
    if (fix != this && fix->time_integrate) return fix;
  return nullptr;
}

void FixSaltationStep::init()
{
  if (!atom->rmass_flag) error->all(FLERR, "fix saltation/step requires per-atom masses (rmass)");
  reset_dt();
  lid = domain->boxhi[1];
  // the check LAMMPS would make (Neighbor::check_distance), done in the position update;
  // with neigh_modify check no LAMMPS rebuilds on its own schedule and keeps no xhold
  checking = neighbor_check && neighbor->dist_check;
  if (neighbor_check) {
    if (!neighbor->dist_check && neighbor->every >= 1000000)
      error->all(FLERR, "fix saltation/step neighbor_check yes: neigh_modify check no with "
                 "every {} never rebuilds the list; use check yes", neighbor->every);
    if (neighbor->delay != 0)
      error->all(FLERR, "fix saltation/step neighbor_check yes needs neigh_modify delay 0");
    if (domain->box_change)
      error->all(FLERR, "fix saltation/step neighbor_check yes: the box changes; use neighbor_check no");
    if (Fix *other = other_integrator())
      error->all(FLERR, "fix saltation/step neighbor_check yes: fix {} also moves atoms, which "
                 "this fix does not see; use neighbor_check no", other->id);
    trigger_sq = 0.25 * neighbor->skin * neighbor->skin;  // as Neighbor::init
    trigger = 0.5 * neighbor->skin;
  }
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
  refresh_invmass();
  if (wind_every > 0 && wind_callback == nullptr)
    error->all(FLERR, "fix saltation/step: the wind is on (fix_modify {} wind {}) but no "
               "callback is set (saltation_set_wind_callback)", id, wind_every);
  post_force(vflag);  // the wind callback at the set-up step, as fix external does
}

namespace {
struct Vec3 {
  double x, y, z;
};
// flat, non-aliasing views of LAMMPS's per-atom N x 3 arrays (each one contiguous block)
inline Vec3 *flat(double **a) { return reinterpret_cast<Vec3 *>(a[0]); }

// the first half kick and the drift of the group's grains; returns the largest squared
// speed of the step. DIM 2: the grains stay in the plane (v_z = 0, z never moves: what
// enforce2d did); DIM 3: z is integrated as x is (no gravity, no lid along it)
template <int DIM>
double first_half(Vec3 *__restrict x, Vec3 *__restrict v, const Vec3 *__restrict f,
                  const Vec3 *__restrict fw, const double *__restrict im,
                  const int *__restrict mask, int groupbit, int nlocal, double dtf, double dtv,
                  double dg, double lid)
{
  double v2max = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf * im[i];
    const double vx = v[i].x + dtfm * (f[i].x + fw[i].x);
    double vy = v[i].y + dtfm * (f[i].y + fw[i].y) - dg;
    const double vz = DIM == 3 ? v[i].z + dtfm * (f[i].z + fw[i].z) : 0.0;
    const double v2 = vx * vx + vy * vy + (DIM == 3 ? vz * vz : 0.0);
    v2max = v2 > v2max ? v2 : v2max;  // one instruction (std::fmax is a libm call)
    double y = x[i].y + dtv * vy;
    if (y > lid) {  // the specular lid
      y = 2.0 * lid - y;
      vy = -vy;
    }
    v[i] = {vx, vy, vz};
    x[i].x += dtv * vx;
    x[i].y = y;
    if (DIM == 3) x[i].z += dtv * vz;
  }
  return v2max;
}

// Neighbor::check_distance's measure: the largest squared distance of an atom from xh,
// its position at the last list build (LAMMPS rebuilds when it exceeds (skin/2)^2)
double farthest_move_sq(const Vec3 *__restrict x, const Vec3 *__restrict xh, int nlocal)
{
  double d2max = 0.0;
  for (int i = 0; i < nlocal; i++) {
    const double dx = x[i].x - xh[i].x, dy = x[i].y - xh[i].y, dz = x[i].z - xh[i].z;
    const double d2 = dx * dx + dy * dy + dz * dz;
    d2max = d2 > d2max ? d2 : d2max;
  }
  return d2max;
}
}  // namespace

void FixSaltationStep::initial_integrate(int /*vflag*/)
{
  const double dg = dtf * g / force->ftm2v;  // half-step velocity change from gravity
  const double v2max =
      domain->dimension == 3
          ? first_half<3>(flat(atom->x), flat(atom->v), flat(atom->f), flat(fwind), invmass,
                          atom->mask, groupbit, atom->nlocal, dtf, dtv, dg, lid)
          : first_half<2>(flat(atom->x), flat(atom->v), flat(atom->f), flat(fwind), invmass,
                          atom->mask, groupbit, atom->nlocal, dtf, dtv, dg, lid);
  step_travel = dtv * std::sqrt(v2max);
  moves++;
  if (!checking) return;
  // No atom can be farther from its position at the last list build than `reach`: the
  // farthest one was when last measured, plus the fastest grain's steps since. While that
  // is below the trigger distance (with room for rounding), LAMMPS's test would say no,
  // and it is not made.
  if (neighbor->lastcall != seen_build) {
    seen_build = neighbor->lastcall;
    reach = 0.0;
  }
  reach += step_travel;
  int flag = 0;
  if (reach >= 0.999 * trigger) {
    const double d2max = farthest_move_sq(flat(atom->x), flat(neighbor->get_xhold()), atom->nlocal);
    flag = d2max > trigger_sq;
    reach = std::sqrt(d2max);  // a grain rattling in place does not use up the skin
  }
  int any = flag;
  if (comm->nprocs > 1) MPI_Allreduce(&flag, &any, 1, MPI_INT, MPI_MAX, world);
  if (any) next_reneighbor = update->ntimestep;  // rebuild in this step
}

void FixSaltationStep::post_force(int /*vflag*/)
{
  if (wind_every > 0 && update->ntimestep % wind_every == 0)
    wind_callback(wind_caller, update->ntimestep, atom->nlocal, atom->tag, atom->x, fwind);
  if (!wall) return;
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
  Vec3 *__restrict v = flat(atom->v);
  const Vec3 *__restrict f = flat(atom->f), *__restrict fw = flat(fwind);
  const double *__restrict im = invmass;
  const int *__restrict mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dg = dtf * g / force->ftm2v;
  const bool three = domain->dimension == 3;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf * im[i];
    v[i].x += dtfm * (f[i].x + fw[i].x);
    v[i].y += dtfm * (f[i].y + fw[i].y) - dg;
    if (three) v[i].z += dtfm * (f[i].z + fw[i].z);
  }
}

extern "C" int saltation_set_wind_callback(void *lmp, const char *fix_id,
                                           FixSaltationStep::WindCallback cb, void *caller)
{
  Fix *fix = static_cast<LAMMPS *>(lmp)->modify->get_fix_by_id(fix_id);
  if (fix == nullptr) return 1;
  if (strcmp(fix->style, "saltation/step") != 0) return 2;
  static_cast<FixSaltationStep *>(fix)->set_wind_callback(cb, caller);
  return 0;
}

// Sum (op 0) or maximum (op 1) of n doubles over the ranks of ``lmp``'s world, in place:
// the wind fix's reductions of the grain stress, the flux and its checks when a run is
// split over MPI ranks (each rank holds only its own grains). Returns 0, or 1 for an
// unknown op.
extern "C" int saltation_allreduce(void *lmp, double *buf, int n, int op)
{
  if (op != 0 && op != 1) return 1;
  MPI_Allreduce(MPI_IN_PLACE, buf, n, MPI_DOUBLE, op == 0 ? MPI_SUM : MPI_MAX,
                static_cast<LAMMPS *>(lmp)->world);
  return 0;
}

// MPI_Finalize (once): the last call of a run on several ranks (saltation/mpi.py). It
// waits for every rank, so that no rank leaves while rank 0 still writes the run's files
// (the launcher ends the whole job when a rank exits without it).
extern "C" void saltation_mpi_finalize()
{
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (initialized && !finalized) MPI_Finalize();
}
