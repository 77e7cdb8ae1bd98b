/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   scale_history

   scale_history s

   Multiplies the tangential history (the Mindlin displacement) of every
   contact of pair_style granular/hertz/mindlin and of every fix wall/cell
   by s > 0. Its use: a bed prepared with Young's modulus E0 and continued
   with E = k E0. Mindlin's force is kt a xi, kt proportional to E and the
   contact radius a to E^(-1/3) once the overlaps have relaxed under the
   same loads, so every loaded contact's tangential force would grow by
   k^(2/3) and push the bed towards the Coulomb limit; s = k^(-2/3) keeps
   it. The pair's history lives in its neighbor list, so a run must have
   set it up since the last read_restart or pair_coeff (run 0 does).
------------------------------------------------------------------------- */

#include "scale_history.h"

#include "fix_wall_cell.h"
#include "pair_granular_hertz_mindlin.h"

#include "comm.h"
#include "error.h"
#include "force.h"
#include "modify.h"

using namespace LAMMPS_NS;

void ScaleHistory::command(int narg, char **arg)
{
  if (narg != 1) error->all(FLERR, "Illegal scale_history command: scale_history s");
  const double s = utils::numeric(FLERR, arg[0], false, lmp);
  if (!(s > 0.0)) error->all(FLERR, "scale_history s must be > 0, got {}", arg[0]);

  bigint npair = 0, nwall = 0;
  if (force->pair) {
    auto pair = dynamic_cast<PairGranularHertzMindlin *>(force->pair_match("granular/hertz/mindlin", 1));
    if (!pair) {
      if (force->pair_match("^granular", 0))
        error->all(FLERR, "scale_history supports pair_style granular/hertz/mindlin (the history layout it knows)");
    } else {
      const bigint n = pair->scale_tangential_history(s);
      if (n < 0) error->all(FLERR, "scale_history: the pair's history is not set up yet: run 0 first");
      npair = n;
    }
  }
  for (auto &fix : modify->get_fix_by_style("^wall/cell$"))
    nwall += dynamic_cast<FixWallCell *>(fix)->scale_tangential_history(s);

  bigint all[2], mine[2] = {npair, nwall};
  MPI_Allreduce(mine, all, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (comm->me == 0)
    utils::logmesg(lmp, "scale_history: tangential history of {} pair contacts (counted on each rank holding them) "
                   "and {} wall contacts multiplied by {}\n", all[0], all[1], s);
}
