/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   fix dem/guard

   fix ID group dem/guard N overlap F [energy G]

   Every N steps, the largest normal overlap (r_i + r_j - d) / min(r_i, r_j)
   over the pair style's neighbor list, for pairs with at least one atom in
   the group. Above F the run stops with an error that names the remedy.
   Walls are not checked: a grain pushed through a wall is lost, and
   `thermo_modify lost error` stops that run.

   energy G: also the group's mechanical energy, kinetic (translation and
   rotation of the spheres) plus gravitational (every fix gravity) plus the
   elastic energy of the Hertz normal contacts, (2/5) Fn delta, of the pairs
   and of fix wall/cell's planes. Damped contacts only lose energy, so a rise
   of more than G m g r_max above its lowest value in the run (m the group's
   mass, r_max its largest radius: lifting every grain by G largest radii)
   means the integration creates energy, and the run stops. The elastic term
   matters where a heavy body lands: the grains beneath it store much of its
   kinetic energy for a moment and give part of it back (the damping acts
   through the small grain's mass), which kinetic and gravitational energy
   alone would count as created. Atoms of a rigid body (fix rigid, rigid/
   single) count through their body: its translational and rotational
   kinetic energy with the body's own inertia, its weight at its centre of
   mass. The tangential (Mindlin) energy is not
   counted: it is capped by friction and small beside the normal one. Walls
   of other styles (fix wall/gran) are not counted (said in the log). The
   lowest value restarts whenever the atom count changes (a pour inserts
   grains, with their energy). Needs fix gravity.

   Scalar: the largest overlap at the last check; vector: [1] same,
   [2] the largest in the run so far, [3] the mechanical energy (J) and
   [4] its rise above the run's lowest value (J) at the last check (0 without
   energy). Cost: one pass over the neighbor list and one over the group's
   atoms every N steps (two with wall/cell planes), and three MPI_Allreduce.
------------------------------------------------------------------------- */

#include "fix_dem_guard.h"

#include "fix_wall_cell.h"
#include "hertz_mindlin_law.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_rigid.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "pair_granular.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixDemGuard::FixDemGuard(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 6 && narg != 8)
    error->all(FLERR, "Illegal fix dem/guard command: fix ID group dem/guard N overlap F [energy G]");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery < 1) error->all(FLERR, "Fix dem/guard N must be >= 1 (steps), got {}", arg[3]);
  if (strcmp(arg[4], "overlap") != 0)
    error->all(FLERR, "Fix dem/guard: expected keyword overlap, got {}", arg[4]);
  bound = utils::numeric(FLERR, arg[5], false, lmp);
  if (bound <= 0.0 || bound >= 1.0)
    error->all(FLERR, "Fix dem/guard overlap must be in (0, 1) (fraction of the smaller radius), got {}",
               bound);
  energy_bound = 0.0;
  if (narg == 8) {
    if (strcmp(arg[6], "energy") != 0)
      error->all(FLERR, "Fix dem/guard: expected keyword energy, got {}", arg[6]);
    energy_bound = utils::numeric(FLERR, arg[7], false, lmp);
    if (energy_bound <= 0.0)
      error->all(FLERR, "Fix dem/guard energy must be > 0 (largest radii the group could be lifted by), got {}",
                 arg[7]);
  }
  if (!atom->radius_flag) error->all(FLERR, "Fix dem/guard requires atom style sphere");
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 4;
  global_freq = nevery;
  extscalar = extvector = 0;
  worst = worst_run = 0.0;
  emech = erise = emin = 0.0;
  natoms_last = -1;
  ntypes_kn = 0;
  walls_uncounted = 0;
}

int FixDemGuard::setmask()
{
  return END_OF_STEP;
}

void FixDemGuard::init()
{
  if (!force->pair) error->all(FLERR, "Fix dem/guard needs a pair style (pair granular)");
  // gravity: the sum of every fix gravity's acceleration vector
  gvec[0] = gvec[1] = gvec[2] = 0.0;
  if (energy_bound > 0.0) {
    auto gravities = modify->get_fix_by_style("^gravity");
    if (gravities.empty()) error->all(FLERR, "Fix dem/guard energy needs fix gravity (its energy scale is m g r)");
    for (auto *f : gravities) {
      int dim = 0;
      auto *g = static_cast<double *>(f->extract("gvec", dim));
      if (g)
        for (int k = 0; k < 3; k++) gvec[k] += g[k];
    }
  }
}

void FixDemGuard::setup(int)
{
  // the pair style's neighbor list exists from the setup of the run on
  if (!force->pair->list) error->all(FLERR, "Fix dem/guard needs a pair style with a neighbor list");
  worst_run = 0.0;
  natoms_last = -1;
  if (energy_bound > 0.0) find_energy_terms();
  check();
}

/* ----------------------------------------------------------------------
   the elastic energy's terms: the pair's Hertz stiffness per type pair (set
   up by the pair's init, which runs before this setup) and the walls
------------------------------------------------------------------------- */

void FixDemGuard::find_energy_terms()
{
  pair_kn.clear();
  ntypes_kn = atom->ntypes + 1;
  auto *granular = dynamic_cast<PairGranular *>(force->pair);
  std::string why = granular ? "" : "the pair style is not pair granular";
  if (granular) {
    std::vector<double> kn(ntypes_kn * ntypes_kn, 0.0);
    for (int i = 1; i < ntypes_kn && why.empty(); i++)
      for (int j = 1; j < ntypes_kn && why.empty(); j++) {
        auto *m = granular->models_list[granular->types_indices[i][j]];
        why = HertzMindlinLaw::unsupported(m);
        if (why.empty()) kn[i * ntypes_kn + j] = HertzMindlinLaw::constants(m, HertzMindlinLaw::PARTICLE, error).kn;
      }
    if (why.empty()) pair_kn = kn;
  }
  cell_walls.clear();
  walls_uncounted = 0;
  for (auto *f : modify->get_fix_by_style("^wall/cell$")) {
    auto *w = dynamic_cast<FixWallCell *>(f);
    if (w && w->has_elastic_energy())
      cell_walls.push_back(w);
    else
      walls_uncounted++;
  }
  walls_uncounted += modify->get_fix_by_style("^wall/gran").size();
  rigids.clear();
  for (auto *f : modify->get_fix_by_style("^rigid"))
    // a body counts as a whole when the guard watches all of it
    if (auto *r = dynamic_cast<FixRigid *>(f))
      if (igroup == 0 || r->igroup == igroup) rigids.push_back(r);
  if (comm->me == 0 && (!why.empty() || walls_uncounted))
    utils::logmesg(lmp, "fix dem/guard {}: the energy check counts no elastic energy of {}{}{}\n", id,
                   why.empty() ? "" : "the pairs (" + why + ")", !why.empty() && walls_uncounted ? " and " : "",
                   walls_uncounted ? std::to_string(walls_uncounted) + " wall fix(es) of other styles than wall/cell" : "");
}

void FixDemGuard::end_of_step()
{
  check();
}

void FixDemGuard::check()
{
  // lost atoms: LAMMPS itself sees them only at thermo output (thermo_modify
  // lost) and write_restart refuses to write then, naming no cause
  bigint mine_n = atom->nlocal, all_n = 0;
  MPI_Allreduce(&mine_n, &all_n, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (all_n != atom->natoms)
    error->all(FLERR,
               "Fix dem/guard: {} of {} atoms lost by step {} (time {:.6g}): an atom left the box, through a "
               "wall or an open side, or moved farther than the neighbor skin in one step; lower the timestep "
               "or enlarge the box, and check the largest overlap",
               atom->natoms - all_n, atom->natoms, update->ntimestep, update->atime + (update->ntimestep - update->atimestep) * update->dt);
  NeighList *list = force->pair->list;
  double **x = atom->x;
  double *radius = atom->radius;
  int *mask = atom->mask, *type = atom->type;
  const int nlocal = atom->nlocal;
  // with newton off, a pair of an owned and a ghost atom is on both ranks
  const double ghost_share = force->newton_pair ? 1.0 : 0.5;
  const bool elastic = energy_bound > 0.0 && !pair_kn.empty();
  double mine = 0.0, elastic_pairs = 0.0;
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
      const double delta = rsum - sqrt(d2);
      const double ov = delta / std::min(radius[i], radius[j]);
      if (elastic)
        elastic_pairs += (j < nlocal ? 1.0 : ghost_share) *
            HertzMindlinLaw::elastic_energy(pair_kn[type[i] * ntypes_kn + type[j]], delta,
                                            radius[i] * radius[j] / rsum);
      if (ov > mine) {
        mine = ov;
        wi = i;
        wj = j;
      }
    }
  }
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  worst_run = std::max(worst_run, worst);
  if (worst > bound) overlap_error(mine, wi, wj);
  if (energy_bound > 0.0) check_energy(elastic_pairs);
}

void FixDemGuard::check_energy(double elastic_pairs)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double *radius = atom->radius, *rmass = atom->rmass;
  int *mask = atom->mask;
  double local[3] = {0.0, 0.0, 0.0}, rmax = 0.0;    // energy, mass; largest radius
  const double mvv2e = force->mvv2e;
  // atoms of a rigid body count through the body, below
  std::vector<int> in_body(atom->nlocal, 0);
  for (auto *r : rigids) {
    int dim;
    auto *body = static_cast<int *>(r->extract("body", dim));
    if (body)
      for (int i = 0; i < atom->nlocal; i++)
        if (body[i] >= 0) in_body[i] = 1;
  }
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit) || in_body[i]) continue;
    // kinetic energy through mvv2e (the unit style's mass velocity^2 to energy);
    // fix gravity's force m g is in force units, so m g . x is an energy already
    const double m = rmass[i], inertia = 0.4 * m * radius[i] * radius[i];
    local[0] += mvv2e * (0.5 * m * (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]) +
                         0.5 * inertia * (omega[i][0] * omega[i][0] + omega[i][1] * omega[i][1] +
                                          omega[i][2] * omega[i][2])) -
        m * (gvec[0] * x[i][0] + gvec[1] * x[i][1] + gvec[2] * x[i][2]);
    local[1] += m;
    rmax = std::max(rmax, radius[i]);
  }
  // the bodies (each rank knows them all: counted once, by rank 0)
  if (comm->me == 0)
    for (auto *r : rigids) {
      int dim;
      auto *masstotal = static_cast<double *>(r->extract("masstotal", dim));
      if (!masstotal) continue;
      local[0] += mvv2e * (r->extract_ke() + r->extract_erotational());
      for (int b = 0; b < r->size_array_rows; b++) {
        local[0] -= masstotal[b] * (gvec[0] * r->compute_array(b, 0) + gvec[1] * r->compute_array(b, 1) +
                                    gvec[2] * r->compute_array(b, 2));
        local[1] += masstotal[b];
      }
    }
  local[0] += elastic_pairs;
  for (auto *w : cell_walls) local[0] += w->elastic_energy(groupbit);
  double all[3];
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&rmax, &all[2], 1, MPI_DOUBLE, MPI_MAX, world);
  emech = all[0];
  if (atom->natoms != natoms_last) {
    natoms_last = atom->natoms;
    emin = emech;
  }
  emin = std::min(emin, emech);
  erise = emech - emin;
  const double g = sqrt(gvec[0] * gvec[0] + gvec[1] * gvec[1] + gvec[2] * gvec[2]);
  const double allowed = energy_bound * all[1] * g * all[2];
  if (erise > allowed)
    error->all(FLERR,
               "Fix dem/guard: the mechanical energy (kinetic + gravitational + elastic) of group {} rose by "
               "{:.4g} above its lowest value in this run ({:.6g}; energy units) by step {}, past "
               "the bound {:.4g} (energy {}: lifting the group's mass {:.4g} by {} x its largest "
               "radius {:.4g}). Unless something other than gravity drives the grains, the "
               "integration creates energy: lower the timestep (timestep command) or stiffen the "
               "contacts (Young's modulus of the pair style)",
               group->names[igroup], erise, emin, update->ntimestep, allowed, energy_bound, all[1],
               energy_bound, all[2]);
}

void FixDemGuard::overlap_error(double mine, int wi, int wj)
{
  double **x = atom->x;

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
             "soft for the load; lower the timestep (timestep command) or stiffen the contacts "
             "(Young's modulus of the pair style). Contact between atoms {} (type {}) and {} (type {}) at "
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
  switch (n) {
    case 0: return worst;
    case 1: return worst_run;
    case 2: return emech;
    default: return erise;
  }
}
