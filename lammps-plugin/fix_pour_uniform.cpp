/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   fix pour/uniform

   fix ID group pour/uniform N type seed keyword values ...

   Pours N spheres of one atom type in batches. Radii are uniform in
   [rlo, rhi]. Each batch is placed at random, without overlaps, in a slab
   ("the zone") whose footprint is a block region's x-y rectangle and whose
   bottom sits `gap` above the current free surface of the bed, so every batch
   falls the same short height however full the cell already is.

   Free surface: the footprint is cut into columns of width `surface w`; in
   each column the top (z + radius) of the highest grain moving slower than
   `vrest` is taken; the surface is the median of the column tops (an empty
   column counts as the region's floor). Fast (bouncing or falling) grains do
   not count at all, and a few slow grains in odd places move only their own
   columns, which the median ignores. The estimate never decreases, so the
   zone only rises as the cell fills.

   Written after LAMMPS's fix pour (src/GRANULAR/fix_pour.cpp): same insertion
   in pre_exchange by the owning rank, same random stream on every rank (so
   any number of ranks inserts the same grains), but overlap checks go through
   a bin grid, batches follow the surface, a failed grain does not end its
   batch, and the state survives restart files.
------------------------------------------------------------------------- */

#include "fix_pour_uniform.h"

#include "sphere_bins.h"

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "math_const.h"
#include "memory.h"
#include "modify.h"
#include "platform.h"
#include "random_park.h"
#include "region.h"
#include "timer.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using MathConst::MY_4PI3;

static constexpr double EPSILON = 0.001;
// how long (in batch periods) to wait for a clear zone before inserting anyway
static constexpr int MAXWAIT_PERIODS = 20;

enum { PERIOD_FALL, PERIOD_TIME, PERIOD_STEPS };
enum { NINSERTED, NBATCH, SURFACE, ZONE_BOTTOM, KE, DONE, SECONDS, NVECTOR };

/* ---------------------------------------------------------------------- */

FixPourUniform::FixPourUniform(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), idregion(nullptr), random(nullptr)
{
  if (narg < 6) utils::missing_cmd_args(FLERR, "fix pour/uniform", error);
  if (lmp->kokkos) error->all(FLERR, "Fix pour/uniform does not support KOKKOS");
  if (domain->dimension != 3) error->all(FLERR, "Fix pour/uniform requires a 3d simulation");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "Fix pour/uniform requires atom style sphere (radius, rmass, omega)");
  if (atom->tag_enable == 0) error->all(FLERR, "Fix pour/uniform requires atom IDs");

  vector_flag = 1;
  size_vector = NVECTOR;
  global_freq = 1;
  extvector = 0;
  time_depend = 1;
  restart_global = 1;
  // Neighbor collects the fixes that force reneighboring at init: say so now
  force_reneighbor = 1;
  next_reneighbor = -1;

  ntotal = utils::bnumeric(FLERR, arg[3], false, lmp);
  if (ntotal < 1) error->all(FLERR, "Fix pour/uniform N must be >= 1, got {}", arg[3]);
  ntype = utils::inumeric(FLERR, arg[4], false, lmp);
  if (ntype < 1 || ntype > atom->ntypes)
    error->all(FLERR, "Fix pour/uniform type must be in 1..{} (atom types), got {}", atom->ntypes,
               arg[4]);
  seed = utils::inumeric(FLERR, arg[5], false, lmp);
  if (seed <= 0) error->all(FLERR, "Fix pour/uniform seed must be a positive integer, got {}", arg[5]);

  options(narg - 6, &arg[6]);

  random = new RanPark(lmp, seed);
  // warm up as fix pour does: consecutive seeds give uncorrelated first grains
  for (int i = 0; i < 30; i++) random->uniform();

  ninserted = nbatch = 0;
  next_batch = last_batch = -1;
  wait_start = -1;
  batch_tag0 = 0;
  surface = floor_z;
  ke_last = 0.0;
  done = 0;
  nfail_streak = 0;
  halted = 0;
  warned_short = warned_wait = 0;
  grav = 0.0;
  land_steps = 1;
  nper = 0;
}

/* ---------------------------------------------------------------------- */

FixPourUniform::~FixPourUniform()
{
  delete random;
  delete[] idregion;
}

/* ---------------------------------------------------------------------- */

int FixPourUniform::setmask()
{
  int mask = 0;
  mask |= PRE_EXCHANGE;
  mask |= END_OF_STEP;
  mask |= POST_RUN;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixPourUniform::options(int narg, char **arg)
{
  rlo = rhi = -1.0;
  dlo = dhi = -1.0;
  gap = thickness = -1.0;
  period_style = PERIOD_FALL;
  period_time = -1.0;
  period_steps = -1;
  clearflag = 1;
  volfrac = 0.2;
  nper_fixed = 0;
  maxattempt = 100;
  vxlo = vxhi = vylo = vyhi = vz = 0.0;
  vz_last = 1.0;    // > 0: not given, the last batch starts at vz
  ke_stop = -1.0;
  nevery = 1000;
  column_width = vrest = -1.0;
  maxfail = 20;

  auto need = [&](int iarg, int n, const char *kw) {
    if (iarg + n >= narg)
      utils::missing_cmd_args(FLERR, fmt::format("fix pour/uniform {}", kw), error);
  };

  int iarg = 0;
  while (iarg < narg) {
    const char *kw = arg[iarg];
    if (strcmp(kw, "radius") == 0) {
      need(iarg, 2, kw);
      rlo = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      rhi = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (rlo <= 0.0 || rhi < rlo)
        error->all(FLERR, "Fix pour/uniform radius: need 0 < rlo <= rhi, got rlo = {} rhi = {}",
                   rlo, rhi);
      iarg += 3;
    } else if (strcmp(kw, "density") == 0) {
      need(iarg, 1, kw);
      dlo = dhi = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
      if (iarg < narg && utils::is_double(arg[iarg])) {
        dhi = utils::numeric(FLERR, arg[iarg], false, lmp);
        iarg++;
      }
      if (dlo <= 0.0 || dhi < dlo)
        error->all(FLERR, "Fix pour/uniform density: need 0 < lo <= hi, got {} {}", dlo, dhi);
    } else if (strcmp(kw, "region") == 0) {
      need(iarg, 1, kw);
      auto region = domain->get_region_by_id(arg[iarg + 1]);
      if (!region) error->all(FLERR, "Fix pour/uniform region {} does not exist", arg[iarg + 1]);
      delete[] idregion;
      idregion = utils::strdup(arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "gap") == 0) {
      need(iarg, 1, kw);
      gap = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (gap < 0.0) error->all(FLERR, "Fix pour/uniform gap must be >= 0, got {}", gap);
      iarg += 2;
    } else if (strcmp(kw, "thickness") == 0) {
      need(iarg, 1, kw);
      thickness = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (thickness <= 0.0)
        error->all(FLERR, "Fix pour/uniform thickness must be > 0, got {}", thickness);
      iarg += 2;
    } else if (strcmp(kw, "period") == 0) {
      need(iarg, 1, kw);
      period_time = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (period_time <= 0.0)
        error->all(FLERR, "Fix pour/uniform period must be > 0 (time units), got {}", period_time);
      period_style = PERIOD_TIME;
      iarg += 2;
    } else if (strcmp(kw, "every") == 0) {
      need(iarg, 1, kw);
      period_steps = utils::bnumeric(FLERR, arg[iarg + 1], false, lmp);
      if (period_steps < 1)
        error->all(FLERR, "Fix pour/uniform every must be >= 1 (steps), got {}", arg[iarg + 1]);
      period_style = PERIOD_STEPS;
      iarg += 2;
    } else if (strcmp(kw, "clear") == 0) {
      need(iarg, 1, kw);
      clearflag = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (strcmp(kw, "volfrac") == 0) {
      need(iarg, 1, kw);
      volfrac = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (volfrac <= 0.0 || volfrac > 0.5)
        error->all(FLERR, "Fix pour/uniform volfrac must be in (0, 0.5], got {}", volfrac);
      nper_fixed = 0;
      iarg += 2;
    } else if (strcmp(kw, "count") == 0) {
      need(iarg, 1, kw);
      nper_fixed = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (nper_fixed < 1)
        error->all(FLERR, "Fix pour/uniform count must be >= 1, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "attempts") == 0) {
      need(iarg, 1, kw);
      maxattempt = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (maxattempt < 1)
        error->all(FLERR, "Fix pour/uniform attempts must be >= 1, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "vel") == 0) {
      need(iarg, 5, kw);
      vxlo = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      vxhi = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      vylo = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      vyhi = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
      vz = utils::numeric(FLERR, arg[iarg + 5], false, lmp);
      if (vxhi < vxlo || vyhi < vylo)
        error->all(FLERR, "Fix pour/uniform vel: need vxlo <= vxhi and vylo <= vyhi");
      if (vz > 0.0) error->all(FLERR, "Fix pour/uniform vel: vz must be <= 0 (downwards), got {}", vz);
      iarg += 6;
    } else if (strcmp(kw, "vel_last") == 0) {
      need(iarg, 1, kw);
      vz_last = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (vz_last > 0.0)
        error->all(FLERR, "Fix pour/uniform vel_last: vz must be <= 0 (downwards), got {}", vz_last);
      iarg += 2;
    } else if (strcmp(kw, "ke_stop") == 0) {
      need(iarg, 1, kw);
      ke_stop = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (ke_stop <= 0.0)
        error->all(FLERR, "Fix pour/uniform ke_stop must be > 0 (energy units), got {}", ke_stop);
      iarg += 2;
    } else if (strcmp(kw, "check") == 0) {
      need(iarg, 1, kw);
      nevery = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (nevery < 1) error->all(FLERR, "Fix pour/uniform check must be >= 1 (steps), got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "surface") == 0) {
      need(iarg, 2, kw);
      column_width = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      vrest = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (column_width <= 0.0 || vrest <= 0.0)
        error->all(FLERR, "Fix pour/uniform surface: column width and vrest must be > 0, got {} {}",
                   column_width, vrest);
      iarg += 3;
    } else if (strcmp(kw, "maxfail") == 0) {
      need(iarg, 1, kw);
      maxfail = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (maxfail < 1) error->all(FLERR, "Fix pour/uniform maxfail must be >= 1, got {}", arg[iarg + 1]);
      iarg += 2;
    } else
      error->all(FLERR, "Unknown fix pour/uniform keyword: {}", kw);
  }

  if (rlo < 0.0) error->all(FLERR, "Fix pour/uniform requires keyword radius rlo rhi");
  if (dlo < 0.0) error->all(FLERR, "Fix pour/uniform requires keyword density rho [rho_hi]");
  if (!idregion) error->all(FLERR, "Fix pour/uniform requires keyword region ID (a block)");

  if (vz_last > 0.0) vz_last = vz;
  if (gap < 0.0) gap = 2.0 * rhi;
  if (thickness < 0.0) thickness = 8.0 * rhi;
  if (thickness < 2.0 * rhi)
    error->all(FLERR, "Fix pour/uniform thickness must be >= 2*rhi = {}, got {}", 2.0 * rhi,
               thickness);
  if (column_width < 0.0) column_width = 4.0 * rhi;

  // the footprint, and the floor the first batch falls onto
  auto region = domain->get_region_by_id(idregion);
  if (strcmp(region->style, "block") != 0)
    error->all(FLERR, "Fix pour/uniform region {} must be a block, is {}", idregion, region->style);
  if (region->dynamic_check()) error->all(FLERR, "Fix pour/uniform region {} cannot be dynamic", idregion);
  if (region->interior == 0)
    error->all(FLERR, "Fix pour/uniform region {} must be side in", idregion);
  fxlo = region->extent_xlo;
  fxhi = region->extent_xhi;
  fylo = region->extent_ylo;
  fyhi = region->extent_yhi;
  floor_z = region->extent_zlo;
  if (fxhi - fxlo < 2.0 * rhi || fyhi - fylo < 2.0 * rhi)
    error->all(FLERR, "Fix pour/uniform region {} is narrower than a grain (2*rhi = {})", idregion,
               2.0 * rhi);
  const double *blo = domain->boxlo, *bhi = domain->boxhi;
  if (fxlo < blo[0] || fxhi > bhi[0] || fylo < blo[1] || fyhi > bhi[1] || floor_z < blo[2] ||
      floor_z + gap + thickness > bhi[2])
    error->all(FLERR,
               "Fix pour/uniform insertion zone is outside the box: footprint x {} {} y {} {}, "
               "first zone z {} {} must lie inside box x {} {} y {} {} z {} {}",
               fxlo, fxhi, fylo, fyhi, floor_z + gap, floor_z + gap + thickness, blo[0], bhi[0],
               blo[1], bhi[1], blo[2], bhi[2]);
}

/* ---------------------------------------------------------------------- */

void FixPourUniform::init()
{
  if (domain->triclinic) error->all(FLERR, "Fix pour/uniform does not support a triclinic box");
  if (!domain->get_region_by_id(idregion))
    error->all(FLERR, "Fix pour/uniform region {} does not exist", idregion);

  auto fixlist = modify->get_fix_by_style("^gravity");
  if (fixlist.size() != 1)
    error->all(FLERR, "Fix pour/uniform needs exactly one fix gravity, found {}", fixlist.size());
  // gravity's acceleration vector (force/mass units); gravity must stay constant
  int dim;
  auto gvec = static_cast<double *>(fixlist.front()->extract("gvec", dim));
  if (!gvec) error->all(FLERR, "Fix pour/uniform cannot read the gravity vector");
  const double gmag = sqrt(gvec[0] * gvec[0] + gvec[1] * gvec[1] + gvec[2] * gvec[2]);
  if (gmag <= 0.0 || fabs(gvec[0]) > EPSILON * gmag || fabs(gvec[1]) > EPSILON * gmag ||
      gvec[2] > 0.0)
    error->all(FLERR, "Fix pour/uniform needs gravity along -z");
  grav = gmag * force->ftm2v;
  if (grav <= 0.0) error->all(FLERR, "Fix pour/uniform needs gravity > 0");

  // a grain this slow cannot have fallen more than half the gap: it is resting
  if (vrest < 0.0) vrest = 0.5 * sqrt(2.0 * grav * std::max(gap, rhi));

  reset_dt();

  // batch size: by count, or by volume fraction of the zone with the mean
  // grain volume of the uniform radius distribution, <r^3> = (rhi^4-rlo^4)/(4(rhi-rlo))
  if (nper_fixed > 0)
    nper = nper_fixed;
  else {
    double r3 = (rhi > rlo) ? (pow(rhi, 4) - pow(rlo, 4)) / (4.0 * (rhi - rlo)) : pow(rlo, 3);
    double vzone = (fxhi - fxlo) * (fyhi - fylo) * thickness;
    nper = static_cast<int>(volfrac * vzone / (MY_4PI3 * r3));
    if (nper < 1)
      error->all(FLERR, "Fix pour/uniform: volfrac {} of the zone holds no grain; raise volfrac "
                 "or thickness, or use count", volfrac);
  }
  if (next_batch < 0) next_batch = update->ntimestep + 1;

  if (comm->me == 0)
    utils::logmesg(lmp,
                   "fix pour/uniform: {} grains, {} per batch every {} steps, zone {} above the "
                   "surface, {} thick, free surface now {}\n",
                   ntotal, nper, period_steps, gap, thickness, surface);
  if (vz_last != vz && comm->me == 0)
    utils::logmesg(lmp, "fix pour/uniform: the last batch starts at vz {} and lands in {} steps\n",
                   vz_last, land_steps);
}

/* ---------------------------------------------------------------------- */

bigint FixPourUniform::fall_steps(double vz0)
{
  // time for a grain released at the zone top to fall to the surface:
  // thickness + gap = v0 t + g t^2 / 2 with v0 = -vz0 >= 0
  const double v0 = -vz0;
  const double h = thickness + gap;
  const double t = (-v0 + sqrt(v0 * v0 + 2.0 * grav * h)) / grav;
  return std::max<bigint>(1, static_cast<bigint>(ceil(t / update->dt)));
}

void FixPourUniform::reset_dt()
{
  if (period_style == PERIOD_TIME)
    period_steps = std::max<bigint>(1, static_cast<bigint>(period_time / update->dt + 0.5));
  else if (period_style == PERIOD_FALL && grav > 0.0)
    period_steps = fall_steps(vz);
  // the stop criterion waits for the last batch to land: a period, or its fall
  // if it starts slower (vel_last)
  land_steps = (vz_last != vz && grav > 0.0) ? std::max(period_steps, fall_steps(vz_last))
                                             : period_steps;
}

/* ---------------------------------------------------------------------- */

void FixPourUniform::setup_pre_exchange()
{
  // keep the schedule across runs and restarts: never restart it
  if (ninserted < ntotal) {
    if (next_batch <= update->ntimestep) next_batch = update->ntimestep + 1;
    next_reneighbor = next_batch;
  } else
    next_reneighbor = 0;
}

/* ---------------------------------------------------------------------- */

void FixPourUniform::pre_exchange()
{
  if (next_reneighbor != update->ntimestep) return;
  const double t_start = platform::walltime();
  next_batch_now();
  seconds += platform::walltime() - t_start;
}

// the batch due on this step: surface, zone, then insertion or a wait
void FixPourUniform::next_batch_now()
{
  update_surface();
  const double ztop = zone_bottom() + thickness;
  if (ztop > domain->boxhi[2])
    error->all(FLERR,
               "Fix pour/uniform: the insertion zone top z = {} is above the box top {} (free "
               "surface {}); make the box taller, or the zone thinner or lower (thickness, gap)",
               ztop, domain->boxhi[2], surface);

  // wait for the previous batch to leave the zone, but not for ever
  if (clearflag && zone_occupied()) {
    if (wait_start < 0) wait_start = update->ntimestep;
    if (update->ntimestep - wait_start < MAXWAIT_PERIODS * period_steps) {
      next_batch = update->ntimestep + std::max<bigint>(1, period_steps / 10);
      next_reneighbor = next_batch;
      return;
    }
    if (!warned_wait && comm->me == 0)
      error->warning(FLERR,
                     "Fix pour/uniform: the zone stayed occupied for {} batch periods; inserting "
                     "anyway (overlaps are still excluded)", MAXWAIT_PERIODS);
    warned_wait = 1;
  }
  wait_start = -1;

  insert_batch();
  last_batch = update->ntimestep;

  if (ninserted < ntotal) {
    next_batch = update->ntimestep + period_steps;
    next_reneighbor = next_batch;
  } else
    next_reneighbor = 0;
}

/* ----------------------------------------------------------------------
   Free surface: median over columns of the top of the highest slow grain.
------------------------------------------------------------------------- */

void FixPourUniform::update_surface()
{
  const int ncx = std::max(1, static_cast<int>((fxhi - fxlo) / column_width));
  const int ncy = std::max(1, static_cast<int>((fyhi - fylo) / column_width));
  std::vector<double> mine(static_cast<size_t>(ncx) * ncy, floor_z), tops(mine.size());

  double **x = atom->x, **v = atom->v;
  double *radius = atom->radius;
  int *mask = atom->mask;
  tagint *tag = atom->tag;
  const double vrest2 = vrest * vrest;
  // the batch in flight starts at rest in the zone: it is no part of the bed
  // until it has had a batch period to land
  const bool in_flight = last_batch >= 0 && update->ntimestep - last_batch < flight_steps();
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (in_flight && tag[i] > batch_tag0) continue;
    if (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2] > vrest2) continue;
    if (x[i][0] < fxlo || x[i][0] >= fxhi || x[i][1] < fylo || x[i][1] >= fyhi) continue;
    const int cx = std::min(ncx - 1, static_cast<int>((x[i][0] - fxlo) / (fxhi - fxlo) * ncx));
    const int cy = std::min(ncy - 1, static_cast<int>((x[i][1] - fylo) / (fyhi - fylo) * ncy));
    double &top = mine[static_cast<size_t>(cy) * ncx + cx];
    top = std::max(top, x[i][2] + radius[i]);
  }
  MPI_Allreduce(mine.data(), tops.data(), static_cast<int>(tops.size()), MPI_DOUBLE, MPI_MAX, world);
  const size_t mid = tops.size() / 2;
  std::nth_element(tops.begin(), tops.begin() + mid, tops.end());
  surface = std::max(surface, tops[mid]);
}

/* ---------------------------------------------------------------------- */

int FixPourUniform::zone_occupied()
{
  const double zlo = zone_bottom(), zhi = zlo + thickness;
  double **x = atom->x, **v = atom->v;
  int *mask = atom->mask;
  // only grains still falling (downwards faster than vrest) block: a resting
  // grain that sticks up into the zone from a rough surface is bed, and a
  // grain thrown up by an impact is no batch in flight; new grains avoid both
  // anyway (waiting for them stalled the pour for up to MAXWAIT_PERIODS)
  int mine = 0, all = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && x[i][2] >= zlo && x[i][2] <= zhi && x[i][0] >= fxlo &&
        x[i][0] <= fxhi && x[i][1] >= fylo && x[i][1] <= fyhi && v[i][2] < -vrest) mine++;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_SUM, world);
  return all > 0;
}

/* ----------------------------------------------------------------------
   All atoms (any group) that could touch a grain placed in the zone
   [fxlo,fxhi] x [fylo,fyhi] x [zlo,zhi], gathered on every rank as
   x, y, z, r; periodic images near the box faces included.
------------------------------------------------------------------------- */

void FixPourUniform::gather_near(double zlo, double zhi, double reach, std::vector<double> &near)
{
  double **x = atom->x;
  double *radius = atom->radius;
  const double lo[3] = {fxlo, fylo, zlo}, hi[3] = {fxhi, fyhi, zhi};
  std::vector<double> mine;
  for (int i = 0; i < atom->nlocal; i++) {
    const double r = radius[i] + reach;
    bool inside = true;
    for (int d = 0; d < 3 && inside; d++) {
      double xd = x[i][d];
      if (domain->periodicity[d]) {
        // the nearest image to the zone, along this dimension
        const double prd = domain->prd[d];
        while (xd < lo[d] - r && xd + prd <= hi[d] + r) xd += prd;
        while (xd > hi[d] + r && xd - prd >= lo[d] - r) xd -= prd;
      }
      inside = (xd >= lo[d] - r && xd <= hi[d] + r);
    }
    if (!inside) continue;
    // every image of the atom that comes within reach of the zone
    for (int ix = -1; ix <= 1; ix++)
      for (int iy = -1; iy <= 1; iy++)
        for (int iz = -1; iz <= 1; iz++) {
          const int shift[3] = {ix, iy, iz};
          double xs[3];
          bool ok = true;
          for (int d = 0; d < 3 && ok; d++) {
            if (shift[d] != 0 && !domain->periodicity[d]) ok = false;
            xs[d] = x[i][d] + shift[d] * domain->prd[d];
            ok = ok && xs[d] >= lo[d] - r && xs[d] <= hi[d] + r;
          }
          if (!ok) continue;
          mine.insert(mine.end(), {xs[0], xs[1], xs[2], radius[i]});
        }
  }

  int nmine = static_cast<int>(mine.size());
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < comm->nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  near.resize(static_cast<size_t>(displs.back()) + counts.back());
  MPI_Allgatherv(mine.data(), nmine, MPI_DOUBLE, near.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, world);
}

/* ---------------------------------------------------------------------- */

void FixPourUniform::insert_batch()
{
  // same start as Comm::exchange(): ghosts are about to be overwritten
  if (atom->map_style != Atom::MAP_NONE) atom->map_clear();
  atom->nghost = 0;
  atom->avec->clear_bonus();

  const int nnew = static_cast<int>(std::min<bigint>(nper, ntotal - ninserted));
  // the batch that brings the last grains may start slower (vel_last): fewer
  // grains then roll on the finished surface, which is what the stop waits for
  const double vz_batch = (ninserted + nnew >= ntotal) ? vz_last : vz;
  const double zlo = zone_bottom(), zhi = zlo + thickness;

  std::vector<double> near;
  gather_near(zlo, zhi, rhi, near);
  double rmax = rhi;
  for (size_t m = 3; m < near.size(); m += 4) rmax = std::max(rmax, near[m]);
  const double binsize = rhi + rmax;
  const double glo[3] = {fxlo - binsize, fylo - binsize, zlo - binsize};
  const double ghi[3] = {fxhi + binsize, fyhi + binsize, zhi + binsize};
  SphereBins bins;
  bins.setup(glo, ghi, binsize);
  for (size_t m = 0; m < near.size(); m += 4) bins.add(&near[m], near[m + 3]);

  tagint maxtag = 0, maxtag_all = 0;
  for (int i = 0; i < atom->nlocal; i++) maxtag = std::max(maxtag, atom->tag[i]);
  MPI_Allreduce(&maxtag, &maxtag_all, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  batch_tag0 = maxtag_all;

  // every rank draws the same numbers in the same order and keeps what it owns
  const double *sublo = domain->sublo, *subhi = domain->subhi;
  int placed = 0;
  for (int k = 0; k < nnew; k++) {
    const double r = rlo + random->uniform() * (rhi - rlo);
    double xnew[3];
    bool ok = false;
    for (int a = 0; a < maxattempt && !ok; a++) {
      xnew[0] = fxlo + r + random->uniform() * (fxhi - fxlo - 2.0 * r);
      xnew[1] = fylo + r + random->uniform() * (fyhi - fylo - 2.0 * r);
      xnew[2] = zlo + r + random->uniform() * (thickness - 2.0 * r);
      ok = !bins.overlaps(xnew, r);
    }
    if (!ok) continue;
    const double rho = dlo + random->uniform() * (dhi - dlo);
    const double vx = vxlo + random->uniform() * (vxhi - vxlo);
    const double vy = vylo + random->uniform() * (vyhi - vylo);
    bins.add(xnew, r);
    placed++;

    if (xnew[0] >= sublo[0] && xnew[0] < subhi[0] && xnew[1] >= sublo[1] && xnew[1] < subhi[1] &&
        xnew[2] >= sublo[2] && xnew[2] < subhi[2]) {
      atom->avec->create_atom(ntype, xnew);
      const int n = atom->nlocal - 1;
      atom->tag[n] = maxtag_all + placed;
      atom->mask[n] = 1 | groupbit;
      atom->image[n] = ((imageint) IMGMAX << IMG2BITS) | ((imageint) IMGMAX << IMGBITS) | IMGMAX;
      atom->v[n][0] = vx;
      atom->v[n][1] = vy;
      atom->v[n][2] = vz_batch;
      atom->radius[n] = r;
      atom->rmass[n] = MY_4PI3 * r * r * r * rho;
      modify->create_attribute(n);
    }
  }

  nbatch++;
  ninserted += placed;
  atom->natoms += placed;
  if (maxtag_all + placed >= MAXTAGINT) error->all(FLERR, "New atom IDs exceed maximum allowed ID");
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }

  if (placed < nnew && !warned_short && comm->me == 0)
    error->warning(FLERR,
                   "Fix pour/uniform: batch {} placed {} of {} grains in {} attempts each; the "
                   "rest come in later batches (this is said once)",
                   nbatch, placed, nnew, maxattempt);
  if (placed < nnew) warned_short = 1;
  nfail_streak = (placed == 0) ? nfail_streak + 1 : 0;
  if (nfail_streak >= maxfail)
    error->all(FLERR,
               "Fix pour/uniform: {} batches in a row placed no grain ({} of {} in); the zone is "
               "full or too small: raise thickness or attempts, or lower volfrac/count",
               nfail_streak, ninserted, ntotal);
}

/* ---------------------------------------------------------------------- */

double FixPourUniform::kinetic_energy()
{
  // translational + rotational (solid spheres, I = 2/5 m r^2)
  double **v = atom->v, **omega = atom->omega;
  double *rmass = atom->rmass, *radius = atom->radius;
  int *mask = atom->mask;
  double ke = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      const double v2 = v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2];
      const double w2 = omega[i][0] * omega[i][0] + omega[i][1] * omega[i][1] +
          omega[i][2] * omega[i][2];
      ke += 0.5 * rmass[i] * (v2 + 0.4 * radius[i] * radius[i] * w2);
    }
  double all = 0.0;
  MPI_Allreduce(&ke, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all * force->mvv2e;
}

/* ---------------------------------------------------------------------- */

void FixPourUniform::end_of_step()
{
  const double t_start = platform::walltime();
  check_state();
  seconds += platform::walltime() - t_start;
}

void FixPourUniform::check_state()
{
  update_surface();
  ke_last = kinetic_energy();
  if (ke_stop < 0.0 || done || ninserted < ntotal) return;
  // the last batch must have had a batch period to land: it is at rest
  // (KE = 0) the moment it is inserted
  if (update->ntimestep - last_batch < land_steps) return;
  if (ke_last < ke_stop) {
    done = 1;
    halted = 1;
    if (comm->me == 0)
      utils::logmesg(lmp,
                     "fix pour/uniform: stop criterion met on step {}: all {} grains in, kinetic "
                     "energy {} < {}\n",
                     update->ntimestep, ntotal, ke_last, ke_stop);
    timer->force_timeout();
  }
}

/* ---------------------------------------------------------------------- */

void FixPourUniform::post_run()
{
  // the halt ends one run; a later run (more relaxation) goes on
  if (halted) timer->reset_timeout();
  halted = 0;
}

/* ----------------------------------------------------------------------
   pair granular and fix wall/gran ask every fix whose style starts with
   "pour" for the largest radius it will insert of each type, to size the
   neighbor cutoff before any grain exists (same contract as fix pour)
------------------------------------------------------------------------- */

void *FixPourUniform::extract(const char *str, int &itype)
{
  if (strcmp(str, "radius") == 0) {
    oneradius = (itype == ntype) ? rhi : 0.0;
    itype = 0;
    return &oneradius;
  }
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double FixPourUniform::compute_vector(int n)
{
  switch (n) {
    case NINSERTED: return static_cast<double>(ninserted);
    case NBATCH: return static_cast<double>(nbatch);
    case SURFACE: return surface;
    case ZONE_BOTTOM: return zone_bottom();
    case KE: return ke_last;
    case DONE: return done;
    case SECONDS: {
      double all = 0.0;
      MPI_Allreduce(&seconds, &all, 1, MPI_DOUBLE, MPI_SUM, world);
      return all / comm->nprocs;
    }
  }
  return 0.0;
}

/* ---------------------------------------------------------------------- */

void FixPourUniform::write_restart(FILE *fp)
{
  double list[13];
  int n = 0;
  list[n++] = static_cast<double>(ntotal);
  list[n++] = seed;
  list[n++] = static_cast<double>(ninserted);
  list[n++] = static_cast<double>(nbatch);
  list[n++] = static_cast<double>(next_batch);
  list[n++] = static_cast<double>(last_batch);
  list[n++] = static_cast<double>(wait_start);
  list[n++] = surface;
  list[n++] = ke_last;
  list[n++] = done;
  list[n++] = nfail_streak;
  list[n++] = random->state();
  list[n++] = static_cast<double>(batch_tag0);
  if (comm->me == 0) {
    int size = n * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), n, fp);
  }
}

void FixPourUniform::restart(char *buf)
{
  auto list = reinterpret_cast<double *>(buf);
  const auto ntotal_saved = static_cast<bigint>(list[0]);
  const int seed_saved = static_cast<int>(list[1]);
  if (ntotal_saved != ntotal || seed_saved != seed)
    error->all(FLERR,
               "Fix pour/uniform {}: the restart file was written with N = {} seed = {}, this "
               "fix has N = {} seed = {}; use the same N and seed to continue a pour",
               id, ntotal_saved, seed_saved, ntotal, seed);
  ninserted = static_cast<bigint>(list[2]);
  nbatch = static_cast<bigint>(list[3]);
  next_batch = static_cast<bigint>(list[4]);
  last_batch = static_cast<bigint>(list[5]);
  wait_start = static_cast<bigint>(list[6]);
  surface = list[7];
  ke_last = list[8];
  done = static_cast<int>(list[9]);
  nfail_streak = static_cast<int>(list[10]);
  random->reset(static_cast<int>(list[11]));
  batch_tag0 = static_cast<tagint>(list[12]);
}
