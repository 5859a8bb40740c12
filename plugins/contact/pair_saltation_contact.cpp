#include "pair_saltation_contact.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_saltation_step.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;

PairSaltationContact::PairSaltationContact(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 0;
  restartinfo = 0;
  finitecutflag = 1;
  no_virial_fdotr_compute = 1;  // the letter law is not pairwise symmetric
}

PairSaltationContact::~PairSaltationContact()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(kcoef);
    memory->destroy(ecoef);
    memory->destroy(gamma);
    memory->destroy(kscale);
  }
}

void PairSaltationContact::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(kcoef, n + 1, n + 1, "pair:kcoef");
  memory->create(ecoef, n + 1, n + 1, "pair:ecoef");
  memory->create(gamma, n + 1, n + 1, "pair:gamma");
  memory->create(kscale, n + 1, n + 1, "pair:kscale");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) {
      setflag[i][j] = 0;
      kcoef[i][j] = ecoef[i][j] = gamma[i][j] = 0.0;
      kscale[i][j] = 1.0;
    }
  ntable = n + 1;
  tables.assign(ntable * ntable, Saltation::DampingTable());
}

void PairSaltationContact::settings(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "pair_style saltation/contact: expected LAW (pair or letter)");
  if (strcmp(arg[0], "pair") == 0) law = PAIR;
  else if (strcmp(arg[0], "letter") == 0) law = LETTER;
  else error->all(FLERR, "pair_style saltation/contact: unknown law {} (pair or letter)", arg[0]);
  for (int i = 1; i < narg; i += 2) {
    if (i + 1 >= narg) error->all(FLERR, "pair_style saltation/contact: {} needs a value", arg[i]);
    if (strcmp(arg[i], "frozen") == 0) frozen_type = utils::inumeric(FLERR, arg[i + 1], false, lmp);
    else if (strcmp(arg[i], "discrete") == 0) discrete = utils::logical(FLERR, arg[i + 1], false, lmp);
    else if (strcmp(arg[i], "margin") == 0) {
      margin_auto = strcmp(arg[i + 1], "auto") == 0;
      margin = margin_auto ? 0.0 : utils::numeric(FLERR, arg[i + 1], false, lmp);
    }
    else error->all(FLERR, "pair_style saltation/contact: unknown keyword {}", arg[i]);
  }
}

void PairSaltationContact::coeff(int narg, char **arg)
{
  if (narg != 4) error->all(FLERR, "pair_coeff I J K E expected for pair saltation/contact");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double k = utils::numeric(FLERR, arg[2], false, lmp);
  const double e = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(k > 0.0)) error->all(FLERR, "pair saltation/contact: K must be > 0, got {}", k);
  if (!(e > 0.0 && e < 1.0)) error->all(FLERR, "pair saltation/contact: E must be in (0, 1), got {}", e);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = (jlo > i ? jlo : i); j <= jhi; j++) {
      kcoef[i][j] = k;
      ecoef[i][j] = e;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairSaltationContact::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "pair saltation/contact requires atom_style sphere (radius, rmass)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair saltation/contact requires comm_modify vel yes");
  neighbor->add_request(this, NeighConst::REQ_SIZE);
  dt = update->dt;

  // a list that LAMMPS never checks must be checked by fix saltation/step
  if (neighbor->every >= 1000000) {
    bool checked = false;
    for (auto *fix : modify->get_fix_by_style("^saltation/step$"))
      checked = checked || static_cast<FixSaltationStep *>(fix)->checks_neighbor_list();
    if (!checked)
      error->all(FLERR, "pair saltation/contact: neigh_modify every {} leaves the neighbour-list "
                 "check to fix saltation/step neighbor_check yes, and there is none: give the fix "
                 "neighbor_check yes, or neigh_modify every 1 delay 0 check yes", neighbor->every);
  }

  // the short contact list needs to know how far grains move: only when one fix
  // saltation/step moves them all (no other integrator, nothing else moving atoms)
  stepfix = nullptr;
  if (margin_auto || margin >= 0.0) {
    auto steps = modify->get_fix_by_style("^saltation/step$");
    if (steps.size() == 1) {
      auto *fix = static_cast<FixSaltationStep *>(steps[0]);
      if (!fix->other_integrator()) stepfix = fix;
    }
  }
  contacts_valid = false;

  // largest radius (cutoff) and smallest mass (largest omega_0 dt) of all atoms
  // and the mass range of the mobile grains (the range of omega_0 dt of the pair law)
  double rmax = 0.0, mmin = 1e300, mmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    rmax = std::fmax(rmax, atom->radius[i]);
    if (atom->type[i] == frozen_type) continue;
    mmin = std::fmin(mmin, atom->rmass[i]);
    mmax = std::fmax(mmax, atom->rmass[i]);
  }
  MPI_Allreduce(&rmax, &maxrad, 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&mmin, &minmass, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(&mmax, &maxmass, 1, MPI_DOUBLE, MPI_MAX, world);
}

double PairSaltationContact::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "pair saltation/contact: pair_coeff {} {} missing", i, j);
  kcoef[j][i] = kcoef[i][j];
  ecoef[j][i] = ecoef[i][j];
  const bool frozen = (i == frozen_type) != (j == frozen_type);  // one of them frozen
  const double k = kcoef[i][j], e = ecoef[i][j];
  double Omega_lo, Omega_max;
  if (law == PAIR) {
    // omega_0^2 = K / m_eff: from the heaviest pair to the lightest (two of the smallest
    // grains, or the smallest on a frozen grain)
    const double f = frozen ? 1.0 : 0.5;
    Omega_lo = std::sqrt(k / (f * maxmass)) * dt;
    Omega_max = std::sqrt(k / (f * minmass)) * dt;
  } else {
    kscale[i][j] = kscale[j][i] = frozen ? 1.0 : 2.0;
    Omega_lo = Omega_max = std::sqrt(kscale[i][j] * k) * dt;
  }
  auto &t = table(i, j);
  if (i == frozen_type && j == frozen_type) return 2.0 * maxrad;  // never in contact
  if (!t.build(e, Omega_lo, Omega_max, discrete != 0))
    error->all(FLERR, "pair saltation/contact: the time step is too long for contacts of types "
               "{} {} (omega_0 dt = {:.3g} > {}): lower dt_fraction", i, j, Omega_max,
               Saltation::DampingTable::OMEGA_LIMIT);
  if (i != j) table(j, i) = t;
  if (law == LETTER) {
    // relative motion delta'' = -kscale K delta - kscale gamma delta': 2 zeta omega_0 = kscale gamma
    const double omega0 = std::sqrt(kscale[i][j] * k);
    gamma[i][j] = gamma[j][i] = 2.0 * t.zeta(omega0 * dt) * omega0 / kscale[i][j];
  }
  return 2.0 * maxrad;
}

namespace {
struct Vec3 {
  double x, y, z;
};
}  // namespace

void PairSaltationContact::build_coefficients()
{
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *type = atom->type;
  const int inum = list->inum;
  const int *ilist = list->ilist, *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const int ft = frozen_type;
  bigint total = 0;
  for (int ii = 0; ii < inum; ii++) total += numneigh[ilist[ii]];
  coef.resize(total);
  PairCoef *c = coef.data();
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double mi = rmass[i];
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++, c++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double mj = rmass[j];
      const bool fi = itype == ft, fj = jtype == ft;
      c->radsum = radius[i] + radius[j];
      if (fi && fj) {  // frozen pairs never touch (LAMMPS lists them: its exclusion costs more)
        *c = {c->radsum, -1.0, 0.0, 0.0, 0.0, 0.0};
        continue;
      }
      c->cutsq = c->radsum * c->radsum;
      const double k = kcoef[itype][jtype];
      if (law == PAIR) {
        // momentum conserving: m_eff of the pair (a frozen grain is infinitely heavy)
        const double meff = fi ? mj : (fj ? mi : mi * mj / (mi + mj));
        const double skm = std::sqrt(k * meff);
        const double zeta = table(itype, jtype).zeta(skm / meff * dt);
        c->ks = c->ks_j = k;
        c->kd = c->kd_j = 2.0 * zeta * skm;
      } else {
        // the letter's law: equal and opposite accelerations, forces scaled by each mass
        const double g = gamma[itype][jtype];
        c->ks = mi * k;
        c->kd = mi * g;
        c->ks_j = mj * k;
        c->kd_j = mj * g;
      }
    }
  }
  coef_built = true;
}

void PairSaltationContact::build_contact_list(double gap)
{
  if (domain->dimension == 3) build_contact_list_dim<3>(gap);
  else build_contact_list_dim<2>(gap);
}

template <int DIM> void PairSaltationContact::build_contact_list_dim(double gap)
{
  const Vec3 *__restrict x = reinterpret_cast<const Vec3 *>(atom->x[0]);
  const int inum = list->inum;
  const int *ilist = list->ilist, *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  near_j.resize(coef.size());
  near_c.resize(coef.size());
  rows.clear();
  const PairCoef *__restrict c = coef.data();
  int *__restrict nj = near_j.data();
  PairCoef *__restrict nc = near_c.data();
  int k = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = x[i].x, yi = x[i].y, zi = x[i].z;
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const int begin = k;
    for (int jj = 0; jj < jnum; jj++, c++) {  // branch-free: write every pair, keep the near
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = xi - x[j].x, dy = yi - x[j].y;
      const double dz = DIM == 3 ? zi - x[j].z : 0.0;
      const double reach = c->radsum + gap;
      nj[k] = j;
      nc[k] = *c;
      k += (c->cutsq >= 0.0) & (dx * dx + dy * dy + (DIM == 3 ? dz * dz : 0.0) < reach * reach);
    }
    if (k > begin) rows.push_back({i, begin, k});
  }
  travel = 0.0;
  contacts_valid = true;
  contact_builds++;
}

void PairSaltationContact::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (neighbor->ago == 0 || !coef_built) {  // a list built this step
    build_coefficients();
    contacts_valid = false;
  }
  if (stepfix) {
    // how far grains moved since the last call: one position update, or none (a set-up)
    if (stepfix->moves == seen_moves + 1) {
      double step = stepfix->step_travel;
      if (comm->nprocs > 1) MPI_Allreduce(&stepfix->step_travel, &step, 1, MPI_DOUBLE, MPI_MAX, world);
      travel += step;
      peak_step = std::fmax(peak_step, step);
    } else if (stepfix->moves != seen_moves) {
      contacts_valid = false;  // steps without a force computation: unknown
    }
    seen_moves = stepfix->moves;
    if (!contacts_valid || 2.0 * travel >= gap) {
      // auto: a margin the fastest grain of the last list's lifetime needs AUTO_STEPS steps
      // to use up, between AUTO_MIN of the skin (a bed at rest: the touching pairs only)
      // and the skin (fast grains: the neighbour list itself)
      const double skin = neighbor->skin;
      gap = margin_auto ? std::fmin(skin, std::fmax(AUTO_MIN * skin, 2.0 * AUTO_STEPS * peak_step))
                        : margin;
      build_contact_list(gap);
      peak_step = 0.0;
    }
  } else if (!contacts_valid) {
    build_contact_list(std::numeric_limits<double>::infinity());  // every pair
  }
  if (domain->dimension == 3) contact_forces<3>();
  else contact_forces<2>();
}

// the forces of the short contact list's pairs (DIM 2: x and y only, z never read)
template <int DIM> void PairSaltationContact::contact_forces()
{
  // flat, non-aliasing views of the per-atom arrays (LAMMPS stores x, v, f contiguously)
  const Vec3 *__restrict x = reinterpret_cast<const Vec3 *>(atom->x[0]);
  const Vec3 *__restrict v = reinterpret_cast<const Vec3 *>(atom->v[0]);
  Vec3 *__restrict f = reinterpret_cast<Vec3 *>(atom->f[0]);
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int *__restrict nj = near_j.data();
  const PairCoef *__restrict c = near_c.data();
  double deepest = overlap_record[0];  // overlap / (r_i + r_j) of the deepest contact
  int deep_i = -1, deep_j = -1;

  for (const Row &row : rows) {
    const int i = row.i;
    const double xi = x[i].x, yi = x[i].y, zi = DIM == 3 ? x[i].z : 0.0;
    const double vxi = v[i].x, vyi = v[i].y, vzi = DIM == 3 ? v[i].z : 0.0;
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;
    for (int k = row.begin; k < row.end; k++) {
      const int j = nj[k];
      const double dx = xi - x[j].x, dy = yi - x[j].y;
      const double dz = DIM == 3 ? zi - x[j].z : 0.0;
      const double rsq = dx * dx + dy * dy + (DIM == 3 ? dz * dz : 0.0);
      if (rsq >= c[k].cutsq) continue;
      const double r = std::sqrt(rsq), rinv = 1.0 / r;
      const double nx = dx * rinv, ny = dy * rinv, nz = DIM == 3 ? dz * rinv : 0.0;
      const double delta = c[k].radsum - r;
      if (delta > deepest * c[k].radsum) {  // rare: no division in the common case
        deepest = delta / c[k].radsum;
        deep_i = i;
        deep_j = j;
      }
      double vn = (vxi - v[j].x) * nx + (vyi - v[j].y) * ny;
      if (DIM == 3) vn += (vzi - v[j].z) * nz;
      const double fn_i = c[k].ks * delta - c[k].kd * vn;
      const double fn_j = c[k].ks_j * delta - c[k].kd_j * vn;
      fxi += fn_i * nx;
      fyi += fn_i * ny;
      if (DIM == 3) fzi += fn_i * nz;
      if (newton_pair || j < nlocal) {
        f[j].x -= fn_j * nx;
        f[j].y -= fn_j * ny;
        if (DIM == 3) f[j].z -= fn_j * nz;
      }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fn_i * nx, fn_i * ny, fn_i * nz, dx,
                     dy, dz);
    }
    f[i].x += fxi;
    f[i].y += fyi;
    if (DIM == 3) f[i].z += fzi;
  }
  if (deep_i >= 0) {
    overlap_record[0] = deepest;
    overlap_record[1] = static_cast<double>(atom->tag[deep_i]);
    overlap_record[2] = static_cast<double>(atom->tag[deep_j]);
    overlap_record[3] = static_cast<double>(update->ntimestep);
  }
}

void *PairSaltationContact::extract(const char *str, int &dim)
{
  dim = 0;
  if (strcmp(str, "dt") == 0) return (void *) &dt;
  if (strcmp(str, "builds") == 0) {  // how often the short contact list was made
    contact_builds_out = static_cast<double>(contact_builds);
    return (void *) &contact_builds_out;
  }
  if (strcmp(str, "overlap") == 0) {
    dim = 1;
    return (void *) overlap_record;
  }
  return nullptr;
}
