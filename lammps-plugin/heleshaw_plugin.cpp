/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Registration of the Hele-Shaw intruder plugin's styles with LAMMPS,
   after LAMMPS's examples/plugins. Loaded by `plugin load heleshawplugin.so`
   or automatically from a directory in LAMMPS_PLUGIN_PATH.
------------------------------------------------------------------------- */

#include "lammpsplugin.h"
#include "version.h"

#include "compute_intruder_wall.h"
#include "fix_dem_guard.h"
#include "fix_pour_uniform.h"
#include "fix_rigid_single.h"
#include "fix_sleep.h"
#include "fix_wall_cell.h"
#include "pair_granular_hertz_mindlin.h"
#include "scale_history.h"

using namespace LAMMPS_NS;

static Fix *pour_uniform_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixPourUniform(lmp, argc, argv);
}

static Fix *dem_guard_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixDemGuard(lmp, argc, argv);
}

static Fix *wall_cell_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixWallCell(lmp, argc, argv);
}

static Fix *rigid_single_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixRigidSingle(lmp, argc, argv);
}

static Fix *sleep_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixSleep(lmp, argc, argv);
}

static Pair *granular_hertz_mindlin_creator(LAMMPS *lmp)
{
  return new PairGranularHertzMindlin(lmp);
}

static Compute *intruder_wall_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeIntruderWall(lmp, argc, argv);
}

static Command *scale_history_creator(LAMMPS *lmp)
{
  return new ScaleHistory(lmp);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  lammpsplugin_t plugin;
  auto register_plugin = (lammpsplugin_regfunc) regfunc;

  plugin.version = LAMMPS_VERSION;
  plugin.author = "Hele-Shaw intruder project";
  plugin.handle = handle;

  plugin.style = "fix";
  plugin.name = "pour/uniform";
  plugin.info = "batch pour of uniform-radius grains above the free surface, KE stop";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &pour_uniform_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "dem/guard";
  plugin.info = "stops a granular run whose overlaps pass a bound, naming the remedy";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &dem_guard_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "wall/cell";
  plugin.info = "the flat granular walls of a box-shaped cell in one pass (= fix wall/gran granular)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &wall_cell_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "rigid/single";
  plugin.info = "fix rigid single (one body) with its per-atom loops specialised, bitwise equal, faster";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &rigid_single_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "sleep";
  plugin.info = "grains at rest are not integrated and their mutual contacts not computed until touched or loaded";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &sleep_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "intruder/wall";
  plugin.info = "rigid intruder next to a wall: displacements, rotation, gap, forces";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &intruder_wall_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "command";
  plugin.name = "scale_history";
  plugin.info = "multiply the tangential history of every pair and wall contact (stiffening a bed)";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &scale_history_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "pair";
  plugin.name = "granular/hertz/mindlin";
  plugin.info = "pair granular for hertz/material + coeff_restitution + mindlin only, bitwise equal, faster";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &granular_hertz_mindlin_creator;
  (*register_plugin)(&plugin, lmp);
}
