/* ----------------------------------------------------------------------
   fix dem/guard

   fix ID group dem/guard N overlap F

   Every N steps, the largest normal overlap (r_i + r_j - d) / min(r_i, r_j)
   over the pair style's neighbor list, for pairs with at least one atom in
   the group. Above F the run stops with an error that names the remedy.
   Scalar: the largest overlap at the last check; vector: [1] same,
   [2] the largest in the run so far. Cost: one pass over the neighbor list
   every N steps and one MPI_Allreduce. Walls are not checked: a grain pushed
   through a wall is lost, and `thermo_modify lost error` stops that run.
------------------------------------------------------------------------- */

#include "fix_dem_guard.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixDemGuard::FixDemGuard(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 6) error->all(FLERR, "Illegal fix dem/guard command: fix ID group dem/guard N overlap F");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery < 1) error->all(FLERR, "Fix dem/guard N must be >= 1 (steps), got {}", arg[3]);
  if (strcmp(arg[4], "overlap") != 0)
    error->all(FLERR, "Fix dem/guard: expected keyword overlap, got {}", arg[4]);
  bound = utils::numeric(FLERR, arg[5], false, lmp);
  if (bound <= 0.0 || bound >= 1.0)
    error->all(FLERR, "Fix dem/guard overlap must be in (0, 1) (fraction of the smaller radius), got {}",
               bound);
  if (!atom->radius_flag) error->all(FLERR, "Fix dem/guard requires atom style sphere");
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 2;
  global_freq = nevery;
  extscalar = extvector = 0;
  worst = worst_run = 0.0;
}

int FixDemGuard::setmask()
{
  return END_OF_STEP;
}

void FixDemGuard::init()
{
  if (!force->pair) error->all(FLERR, "Fix dem/guard needs a pair style (pair granular)");
}

void FixDemGuard::setup(int)
{
  // the pair style's neighbor list exists from the setup of the run on
  if (!force->pair->list) error->all(FLERR, "Fix dem/guard needs a pair style with a neighbor list");
  worst_run = 0.0;
  check();
}

void FixDemGuard::end_of_step()
{
  check();
}

void FixDemGuard::check()
{
  NeighList *list = force->pair->list;
  double **x = atom->x;
  double *radius = atom->radius;
  int *mask = atom->mask;
  double mine = 0.0;
  int wi = -1, wj = -1;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[i] & groupbit) && !(mask[j] & groupbit)) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double rsum = radius[i] + radius[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= rsum * rsum) continue;
      const double ov = (rsum - sqrt(d2)) / std::min(radius[i], radius[j]);
      if (ov > mine) {
        mine = ov;
        wi = i;
        wj = j;
      }
    }
  }
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  worst_run = std::max(worst_run, worst);
  if (worst <= bound) return;

  // name the pair: the rank that holds it sends IDs, types and the contact point
  struct {
    double value;
    int rank;
  } in = {mine, comm->me}, out;
  MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  double info[7] = {0, 0, 0, 0, 0, 0, 0};
  if (comm->me == out.rank && wi >= 0) {
    info[0] = atom->tag[wi];
    info[1] = atom->tag[wj];
    info[2] = atom->type[wi];
    info[3] = atom->type[wj];
    for (int k = 0; k < 3; k++) info[4 + k] = 0.5 * (x[wi][k] + x[wj][k]);
  }
  MPI_Bcast(info, 7, MPI_DOUBLE, out.rank, world);
  error->all(FLERR,
             "Fix dem/guard: a contact overlaps {:.3g} of the smaller radius on step {}, past "
             "the bound {}: the timestep is too large for the stiffness or the contacts too "
             "soft for the load; lower the timestep (material.in: safety, dt_user) or raise "
             "Young's modulus E. Contact between atoms {} (type {}) and {} (type {}) at "
             "({:.6g}, {:.6g}, {:.6g})",
             worst, update->ntimestep, bound, (long) info[0], (int) info[2], (long) info[1],
             (int) info[3], info[4], info[5], info[6]);
}

double FixDemGuard::compute_scalar()
{
  return worst;
}

double FixDemGuard::compute_vector(int n)
{
  return n == 0 ? worst : worst_run;
}
