/* Registers pair saltation/contact and fix saltation/step with `plugin load`.
   lammpsplugin.h and version.h are not shipped with the LAMMPS wheel: the plugin
   interface (a small C struct and an init function) is declared here, and the version
   string LAMMPS compares against its own comes from the build (CMakeLists.txt). */
#include "fix_saltation_step.h"
#include "pair_saltation_contact.h"

using namespace LAMMPS_NS;

extern "C" {
typedef void *(saltation_factory1)(void *);
typedef void *(saltation_factory2)(void *, int, char **);
typedef struct {
  const char *version;
  const char *style;
  const char *name;
  const char *info;
  const char *author;
  union {
    saltation_factory1 *v1;
    saltation_factory2 *v2;
  } creator;
  void *handle;
} lammpsplugin_t;
typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);
void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

static Pair *make_pair(LAMMPS *lmp) { return new PairSaltationContact(lmp); }
static Fix *make_fix(LAMMPS *lmp, int narg, char **arg) { return new FixSaltationStep(lmp, narg, arg); }

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t p;
  p.version = SALTATION_LAMMPS_VERSION;
  p.author = "saltation project";
  p.handle = handle;

  p.style = "pair";
  p.name = "saltation/contact";
  p.info = "normal-only soft-sphere contacts (2D or 3D): per-pair restitution or the letter's law";
  p.creator.v1 = (saltation_factory1 *) &make_pair;
  (*reg)(&p, lmp);

  p.style = "fix";
  p.name = "saltation/step";
  p.info = "velocity Verlet with gravity, specular lid and (in 2D) the plane in one pass";
  p.creator.v2 = (saltation_factory2 *) &make_fix;
  (*reg)(&p, lmp);
}
