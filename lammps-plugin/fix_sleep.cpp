/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   fix sleep

   fix ID group sleep [speed v] [time t] [force f] [steady s] [scan auto|wakers|sleepers]
                      [awake region-ID]

   A grain of the group that has been slow (speed and the surface speed of
   its spin, |omega| r, below v) and steady (net force below s of its
   weight, net torque below s of its weight times its radius) for t, and
   that no waker (see below) touches, falls asleep: it
   joins the group ID_asleep and leaves ID_awake, its velocity and angular
   velocity are zeroed (and its force and torque too, at every step's end,
   while a fix not on ID_awake integrates or pushes it, so that the
   integrator leaves it where it is: x + dt*0 is x), pair
   granular/hertz/mindlin skips every pair of two sleepers (their history
   stays as it was) and fix wall/cell skips its wall contacts. Nothing is
   taken out of the neighbor lists, so they stay right whatever changes.

   A sleeper wakes
   - before any contact with it is computed in a step (pre_force), when an
     awake grain faster than v, or any atom outside the group (a rigid
     intruder), overlaps it: new grains of a pour, grains thrown by impacts
     and the intruder wake what they hit;
   - at a step's end, when the force its computed contacts (those with
     awake atoms) and gravity put on it differs from the reference taken
     when it fell asleep by more than f of its weight, or their torque by
     more than f of its weight times its radius: load travels through
     resting grains (a force chain under the intruder) without moving them,
     and a grain sheared between neighbours moving apart feels a couple
     with no net force.
     When a touching neighbour changes state, the load jumps by the contact
     that starts or stops being computed (a contact between two sleepers is
     not computed, one with an awake atom is; deep in a bed a contact
     carries many weights): the reference moves with the jump, so that the
     departure the sleeper had carries over. The test measures the change
     of its whole load since it fell asleep, however often its neighbours
     change state; a reference taken anew at each change would forgive the
     departure each time, and a sleeper among changing neighbours could
     come to hold any load;
   - before any contact with it is computed in a step, when it is inside
     the region of keyword awake. A grain inside it does not fall asleep
     either: the region (a dynamic one, moving with an intruder) marks
     where the approximation is not wanted, and the grains there are
     computed in full.

   A sleeper none of whose neighbours (full list) is awake is quiet: the
   pair style skips its row without visiting it (every pair in it is a
   pair of sleepers). Quiet is kept from step to step, found again for
   the atoms whose state or whose neighbour's state changed at this step,
   and for all after a neighbor list build.

   The touch test runs over the full neighbor lists of the wakers or of
   the sleepers, whichever hold fewer neighbors in total (scan auto): the
   same pairs either way, so the same wakes; a plunge moves most of a bed
   (few sleepers), a bed at rest has few wakers. scan wakers or sleepers
   fixes the side (for benchmarks and tests).

   Defaults, from the grains and gravity (|g| from every fix gravity, in
   the unit style's acceleration), with r_min the smallest radius in the
   group when it first holds atoms: v = 0.01 sqrt(|g| r_min), a hundredth
   of the speed a grain gains falling half its radius (1 mm/s for 1 mm
   grains in SI); t = sqrt(2 r_min / |g|), the time it takes to fall its
   own radius from rest (14 ms); f = 0.1; s = 0.1, whatever f: a grain
   falls asleep in balance only, not slow but out of balance (at the top of
   a bounce, sliding), while a sleeper bears load changes up to f.

   The fix keeps a second group, ID_awake: the group's atoms that are
   awake. An integrator and fix gravity given ID_awake leave sleepers out
   of their loops, so that a sleeper costs them nothing and keeps velocity
   and spin zero without being zeroed; while any other fix integrates or
   pushes the group's atoms, sleepers' velocity, spin, force and torque
   are zeroed at every step's end instead.

   Output: scalar, sleepers in the group; vector [1] sleepers, [2] falls
   asleep, [3] wakes by touch, [4] wakes by load, [5] wakes in the awake
   region, the last four since the fix was defined. Per-atom vector: 1 asleep, 0 awake. Restart files keep every
   atom's state (re-specify the fix with the same ID after read_restart).
------------------------------------------------------------------------- */

#include "fix_sleep.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "math_extra.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "region.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

// per-atom values in exchange and restart buffers: asleep, slow, loadtest[12], changed
static constexpr int NPERATOM = 15;
// columns of loadtest: a sleeper's reference force and torque, and its departure from them
static constexpr int NLOADTEST = 12;
static constexpr int REF = 0;
static constexpr int DEP = 6;
static constexpr double BIG = 1.0e30;
static constexpr double SPHERE_INERTIA = 0.4;    // I / (m r^2), fix nve/sphere's for solid spheres
enum { SCAN_AUTO, SCAN_WAKERS, SCAN_SLEEPERS };

FixSleep::FixSleep(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), speed(0.0), sleep_time(0.0), force_frac(0.1), steady_frac(0.1), speed_set(false),
    time_set(false), scan(SCAN_AUTO), idregion(nullptr), region(nullptr), gmag(0.0), zero_sleepers(true), zero_reported(-1), nsleep(1), slow(nullptr), loadtest(nullptr),
    changed(nullptr), request(nullptr), reref(nullptr), waker(nullptr), nearchange(nullptr),
    quiet(nullptr), visiting(nullptr), quiet_step(-1), quiet_current(false), reverse_size(1), lists_step(-1),
    asleep_count(0.0), asleep_neighs(0.0), nmax_request(0),
    list(nullptr), nfell(0), nwoke_touch(0), nwoke_force(0), nwoke_region(0), derived(false)
{
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag || !atom->rmass_flag)
    error->all(FLERR, "Fix sleep requires atom style sphere (radius, omega, torque, rmass)");

  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 2 > narg) error->all(FLERR, "Fix sleep: keyword {} needs a value", arg[iarg]);
    if (strcmp(arg[iarg], "scan") == 0) {
      if (strcmp(arg[iarg + 1], "auto") == 0)
        scan = SCAN_AUTO;
      else if (strcmp(arg[iarg + 1], "wakers") == 0)
        scan = SCAN_WAKERS;
      else if (strcmp(arg[iarg + 1], "sleepers") == 0)
        scan = SCAN_SLEEPERS;
      else
        error->all(FLERR, "Fix sleep scan must be auto, wakers or sleepers, got {}", arg[iarg + 1]);
      iarg += 2;
      continue;
    }
    if (strcmp(arg[iarg], "awake") == 0) {
      if (!domain->get_region_by_id(arg[iarg + 1]))
        error->all(FLERR, "Fix sleep awake: region {} does not exist (define it before the fix)", arg[iarg + 1]);
      delete[] idregion;
      idregion = utils::strdup(arg[iarg + 1]);
      iarg += 2;
      continue;
    }
    const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (strcmp(arg[iarg], "speed") == 0) {
      if (value <= 0.0) error->all(FLERR, "Fix sleep speed must be > 0 (velocity units), got {}", value);
      speed = value;
      speed_set = true;
    } else if (strcmp(arg[iarg], "time") == 0) {
      if (value <= 0.0) error->all(FLERR, "Fix sleep time must be > 0 (time units), got {}", value);
      sleep_time = value;
      time_set = true;
    } else if (strcmp(arg[iarg], "force") == 0) {
      if (value <= 0.0 || value > 10.0)
        error->all(FLERR, "Fix sleep force must be in (0, 10] (fraction of a grain's weight), got {}", value);
      force_frac = value;
    } else if (strcmp(arg[iarg], "steady") == 0) {
      if (value <= 0.0 || value > 10.0)
        error->all(FLERR, "Fix sleep steady must be in (0, 10] (fraction of a grain's weight), got {}", value);
      steady_frac = value;
    } else
      error->all(FLERR, "Fix sleep: unknown keyword {} (speed, time, force, steady, scan, awake)", arg[iarg]);
    iarg += 2;
  }

  sleepgroup = group->find_or_create((std::string(id) + "_asleep").c_str());
  sleepbit = group->bitmask[sleepgroup];
  awakegroup = group->find_or_create((std::string(id) + "_awake").c_str());
  awakebit = group->bitmask[awakegroup];

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 0;
  peratom_freq = 1;
  restart_peratom = 1;
  create_attribute = 1;
  comm_forward = 1;
  comm_reverse = 2;
  maxexchange = NPERATOM - 1;

  FixSleep::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  // atoms already asleep in a group of this name (a data file or a
  // restart file written without this fix's state) stay asleep
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

/* ---------------------------------------------------------------------- */

FixSleep::~FixSleep()
{
  if (copymode) return;
  delete[] idregion;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(slow);
  memory->destroy(loadtest);
  memory->destroy(changed);
  memory->destroy(vector_atom);
  memory->destroy(request);
  memory->destroy(reref);
  memory->destroy(waker);
  memory->destroy(nearchange);
  memory->destroy(quiet);
  memory->destroy(visiting);
}

/* ---------------------------------------------------------------------- */

int FixSleep::setmask()
{
  return PRE_FORCE | END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixSleep::init()
{
  if (modify->get_fix_by_style("^sleep$").size() > 1) error->all(FLERR, "Only one fix sleep may be defined");
  // only this pair style skips pairs of sleepers: with another, sleeping
  // saves nothing and its contacts would still be computed
  if (!force->pair_match("granular/hertz/mindlin", 1))
    error->all(FLERR, "Fix sleep needs pair_style granular/hertz/mindlin (it skips pairs of sleeping grains)");
  if (!utils::strmatch(update->integrate_style, "^verlet"))
    error->all(FLERR, "Fix sleep supports run_style verlet only");
  if (idregion) {
    region = domain->get_region_by_id(idregion);
    if (!region) error->all(FLERR, "Fix sleep awake: region {} does not exist", idregion);
    region->init();
  }

  // |g|: the sum of every fix gravity's acceleration
  double g[3] = {0.0, 0.0, 0.0};
  for (auto &fix : modify->get_fix_by_style("^gravity")) {
    int dim;
    auto gvec = (double *) fix->extract("gvec", dim);
    if (gvec)
      for (int k = 0; k < 3; k++) g[k] += gvec[k];
  }
  gmag = sqrt(MathExtra::lensq3(g));
  if (gmag == 0.0)
    error->all(FLERR, "Fix sleep needs fix gravity: its force threshold is a fraction of a grain's weight");
  // the fixes gravity on ID_awake give sleepers no weight: the load test
  // counts it, as a load and reference gravity reaches would hold it
  gawake[0] = gawake[1] = gawake[2] = 0.0;
  for (auto &fix : modify->get_fix_by_style("^gravity")) {
    int dim;
    auto gvec = (double *) fix->extract("gvec", dim);
    if (gvec && fix->igroup == awakegroup)
      for (int k = 0; k < 3; k++) gawake[k] += gvec[k];
  }

  // a rigid body's atoms move with their body, never on their own
  for (auto &fix : modify->get_fix_list()) {
    if (!fix->rigid_flag) continue;
    if (shares_atoms(fix))
      error->all(FLERR, "Fix sleep group {} shares atoms with rigid fix {}: give fix sleep the free grains only",
                 group->names[igroup], fix->id);
  }

  // a fix that integrates or pushes the group's atoms and is not on
  // ID_awake reaches sleepers: their velocity and force are zeroed at every
  // step's end (fix wall/cell skips sleepers itself)
  // (a group still empty, a pour's, may share atoms with any fix)
  zero_sleepers = false;
  const bool empty = group->count(igroup) == 0;
  for (auto &fix : modify->get_fix_list()) {
    if (fix == this || fix->igroup == awakegroup || utils::strmatch(fix->style, "^wall/cell$")) continue;
    if (!(fix->setmask() & (INITIAL_INTEGRATE | POST_FORCE | FINAL_INTEGRATE))) continue;
    if (empty || shares_atoms(fix)) {
      if (!zero_sleepers && comm->me == 0 && zero_reported != 1)
        utils::logmesg(lmp, "fix sleep: fix {} (group {}) reaches sleepers: their velocity, spin, force and torque "
                       "are zeroed at every step's end (give it group {} to leave them out)\n",
                       fix->id, group->names[fix->igroup], group->names[awakegroup]);
      zero_sleepers = true;
    }
  }
  if (!zero_sleepers && comm->me == 0 && zero_reported != 0)
    utils::logmesg(lmp, "fix sleep: no fix but those on group {} integrates or pushes the sleepers\n",
                   group->names[awakegroup]);
  zero_reported = zero_sleepers ? 1 : 0;

  // a force added after this fix's setup would move a sleeper at the next
  // step (setup computes forces but runs no end_of_step): every fix adding
  // forces to the group's atoms comes first, but those on ID_awake
  bool after = false;
  for (auto &fix : modify->get_fix_list()) {
    if (fix == this) {
      after = true;
      continue;
    }
    if (!after || fix->igroup == awakegroup || !(fix->setmask() & POST_FORCE)) continue;
    if (shares_atoms(fix))
      error->all(FLERR, "Fix sleep {} must be defined after fix {} (style {}), which adds forces to its atoms",
                 id, fix->id, fix->style);
  }

  // a full list to the largest grains' cutoff, not of the size kind: LAMMPS
  // 4Feb2025 would take a full size list as the parent of other size lists
  // (compute contact/atom's), a derivation it cannot build
  neighbor->add_request(this, NeighConst::REQ_FULL);
  derive_defaults();
}

/* ----------------------------------------------------------------------
   does fix f's group hold an atom of this fix's group (on any rank)
------------------------------------------------------------------------- */

bool FixSleep::shares_atoms(Fix *f) const
{
  const int *mask = atom->mask;
  int shared = 0, anyshared = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && (mask[i] & f->groupbit)) shared = 1;
  MPI_Allreduce(&shared, &anyshared, 1, MPI_INT, MPI_MAX, world);
  return anyshared;
}

/* ---------------------------------------------------------------------- */

void FixSleep::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ----------------------------------------------------------------------
   speed and time from the smallest grain of the group, once it has any
   (a pour starts empty); nsleep from the timestep
------------------------------------------------------------------------- */

void FixSleep::derive_defaults()
{
  if (!derived) {
    double rmin = BIG, rmin_all;
    const int *mask = atom->mask;
    for (int i = 0; i < atom->nlocal; i++)
      if (mask[i] & groupbit) rmin = MIN(rmin, atom->radius[i]);
    MPI_Allreduce(&rmin, &rmin_all, 1, MPI_DOUBLE, MPI_MIN, world);
    if (rmin_all < BIG || (speed_set && time_set)) {
      const double gaccel = gmag * force->ftm2v;    // acceleration in distance/time^2
      if (!speed_set) speed = 0.01 * sqrt(gaccel * rmin_all);
      if (!time_set) sleep_time = sqrt(2.0 * rmin_all / gaccel);
      derived = true;
      if (comm->me == 0)
        utils::logmesg(lmp, "fix sleep: speed {:.4g}, time {:.4g} ({} steps), force {}, steady {} of a grain's weight\n",
                       speed, sleep_time, static_cast<bigint>(ceil(sleep_time / update->dt)), force_frac,
                       steady_frac);
    }
  }
  if (derived) nsleep = MAX(1, static_cast<bigint>(ceil(sleep_time / update->dt)));
}

/* ---------------------------------------------------------------------- */

void FixSleep::reset_dt()
{
  derive_defaults();
}

/* ---------------------------------------------------------------------- */

void FixSleep::setup(int /*vflag*/)
{
  // setup's forces on sleepers go, as at every step's end
  const int *mask = atom->mask;
  double **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
  for (int i = 0; i < atom->nlocal; i++) {
    vector_atom[i] = (mask[i] & sleepbit) ? 1.0 : 0.0;
    if (!(mask[i] & sleepbit)) continue;
    v[i][0] = v[i][1] = v[i][2] = 0.0;
    omega[i][0] = omega[i][1] = omega[i][2] = 0.0;
    f[i][0] = f[i][1] = f[i][2] = 0.0;
    torque[i][0] = torque[i][1] = torque[i][2] = 0.0;
  }
  comm->forward_comm(this);
  // a run's setup may have sorted and exchanged the atoms: quiet and the
  // lists are found anew
  quiet_step = -1;
  lists_step = -1;
  quiet_current = false;
}

/* ---------------------------------------------------------------------- */

void FixSleep::set_asleep(int i, bool asleep)
{
  int &mask = atom->mask[i];
  if (asleep)
    mask = (mask | sleepbit) & ~awakebit;
  else {
    mask &= ~sleepbit;
    if (mask & groupbit)
      mask |= awakebit;
    else
      mask &= ~awakebit;
  }
  vector_atom[i] = asleep ? 1.0 : 0.0;
}

/* ---------------------------------------------------------------------- */

void FixSleep::grow_request()
{
  if (atom->nmax > nmax_request) {
    nmax_request = atom->nmax;
    memory->destroy(request);
    memory->destroy(reref);
    memory->destroy(waker);
    memory->destroy(nearchange);
    memory->destroy(quiet);
    memory->destroy(visiting);
    memory->create(request, nmax_request, "sleep:request");
    memory->create(reref, nmax_request, "sleep:reref");
    memory->create(waker, nmax_request, "sleep:waker");
    memory->create(nearchange, nmax_request, "sleep:nearchange");
    memory->create(quiet, nmax_request, "sleep:quiet");
    memory->create(visiting, nmax_request, "sleep:visiting");
    quiet_step = -1;    // quiet and the lists lost: found anew for every atom
    lists_step = -1;
  }
}

/* ----------------------------------------------------------------------
   do atoms i and j overlap (the test of both scans: the same pairs give
   the same answer whichever side runs it)
------------------------------------------------------------------------- */

static inline bool overlap(double **x, const double *radius, int i, int j)
{
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
  const double radsum = radius[i] + radius[j];
  return dx * dx + dy * dy + dz * dz < radsum * radsum;
}

/* ----------------------------------------------------------------------
   request[j] = 1 for every sleeper j (owned or ghost) that atom i
   overlaps; with near, near[j] = 1 for every neighbour j too (atom i
   changed state at this step: the sleepers it touches take a new
   reference, its neighbours' quiet rows may change)
------------------------------------------------------------------------- */

void FixSleep::request_touching_sleepers(int i, double *near)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int *jlist = list->firstneigh[i];
  for (int jj = 0; jj < list->numneigh[i]; jj++) {
    const int j = jlist[jj] & NEIGHMASK;
    const bool touching = (mask[j] & sleepbit) && overlap(x, radius, i, j);
    if (!near && !touching) continue;
    mark(j);
    if (near) near[j] = 1.0;
    if (touching) request[j] = 1.0;
  }
}

/* ----------------------------------------------------------------------
   atom j (owned or ghost) is about to get a request or a change near it:
   listed once, so that both are zeroed again after this step's use (the
   arrays stay zero between steps without a pass over every atom)
------------------------------------------------------------------------- */

void FixSleep::mark(int j)
{
  if (request[j] == 0.0 && nearchange[j] == 0.0) marked.push_back(j);
}

/* ---------------------------------------------------------------------- */

void FixSleep::clear_marks()
{
  for (const int j : marked) request[j] = nearchange[j] = 0.0;
  marked.clear();
}

/* ----------------------------------------------------------------------
   owned atom i of the group is visited at this step's end
------------------------------------------------------------------------- */

void FixSleep::visit(int i)
{
  if (visiting[i] || !(atom->mask[i] & groupbit)) return;
  visiting[i] = 1;
  visits.push_back(i);
}

/* ----------------------------------------------------------------------
   the lists from every owned atom (after a neighbor list build, which may
   have sorted and exchanged the atoms, or a step without them): the
   atoms outside the group, every atom of the group to visit, the
   sleepers' count and neighbours, the atoms whose state changed for this
   step; the per-step arrays zeroed
------------------------------------------------------------------------- */

void FixSleep::rebuild_lists()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int *mask = atom->mask;
  const int *numneigh = list->numneigh;
  const bigint step = update->ntimestep;
  for (int i = 0; i < nall; i++) {
    request[i] = nearchange[i] = 0.0;
    reref[i] = waker[i] = visiting[i] = 0;
  }
  marked.clear();
  reref_list.clear();
  visits.clear();
  outside.clear();
  changed_now.clear();
  changed_next.clear();
  asleep_count = asleep_neighs = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (mask[i] & sleepbit) {
      asleep_count += 1.0;
      asleep_neighs += numneigh[i];
    }
    if (mask[i] & groupbit)
      visit(i);
    else
      outside.push_back(i);
    if (changed[i] == step) changed_now.push_back(i);
  }
}

/* ----------------------------------------------------------------------
   is owned atom i a sleeper with no awake neighbour (owned or ghost, in
   the full list, which holds the pair style's half list: its cutoff is
   the largest)
------------------------------------------------------------------------- */

int FixSleep::quiet_row(int i) const
{
  const int *mask = atom->mask;
  if (!(mask[i] & sleepbit)) return 0;
  const int *jlist = list->firstneigh[i];
  for (int jj = 0; jj < list->numneigh[i]; jj++)
    if (!(mask[jlist[jj] & NEIGHMASK] & sleepbit)) return 0;
  return 1;
}

/* ----------------------------------------------------------------------
   quiet for every owned atom (all), or for those whose state or whose
   neighbour's changed at this step: the others' rows hold the same atoms
   (no list build) in the same states. An atom of the group whose row is
   not quiet is visited at this step's end.
------------------------------------------------------------------------- */

void FixSleep::update_quiet(bool all)
{
  const int nlocal = atom->nlocal;
  auto find_quiet = [&](int i) {
    quiet[i] = quiet_row(i);
    if (!quiet[i]) visit(i);
  };
  if (all)
    for (int i = 0; i < nlocal; i++) find_quiet(i);
  else {
    for (const int i : changed_now) find_quiet(i);
    for (const int j : marked)
      if (j < nlocal && nearchange[j] > 0.0) find_quiet(j);
  }
}

/* ----------------------------------------------------------------------
   does a waker (owned or ghost) overlap owned atom j
------------------------------------------------------------------------- */

bool FixSleep::touched_by_waker(int j)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *ilist = list->firstneigh[j];
  for (int ii = 0; ii < list->numneigh[j]; ii++) {
    const int i = ilist[ii] & NEIGHMASK;
    if (waker[i] && overlap(x, radius, i, j)) return true;
  }
  return false;
}

/* ----------------------------------------------------------------------
   owned atom i changes state at the end of this step (next) or, woken by
   touch, at this step: the sleepers' count follows, the atom is visited
------------------------------------------------------------------------- */

void FixSleep::change_state(int i, bool asleep, bigint when)
{
  set_asleep(i, asleep);
  if (!asleep) slow[i] = 0.0;
  if (asleep)    // its reference is its load at the next step's end
    for (int k = 0; k < 6; k++) loadtest[i][DEP + k] = 0.0;
  changed[i] = when;
  const double sign = asleep ? 1.0 : -1.0;
  asleep_count += sign;
  asleep_neighs += sign * list->numneigh[i];
  if (asleep)
    waker[i] = 0;    // sleepers are never wakers; the awake are found anew each step
  if (when == update->ntimestep)
    changed_now.push_back(i);
  else
    changed_next.push_back(i);
  visit(i);
}

/* ---------------------------------------------------------------------- */

void FixSleep::wake_by_touch(int i)
{
  change_state(i, false, update->ntimestep);
  nwoke_touch++;
}

/* ----------------------------------------------------------------------
   owned atom i of the group takes a new reference at this step's end
------------------------------------------------------------------------- */

void FixSleep::request_reref(int i)
{
  if (reref[i] || !(atom->mask[i] & groupbit)) return;
  reref[i] = 1;
  reref_list.push_back(i);
  visit(i);
}

/* ----------------------------------------------------------------------
   after the neighbor lists are current, before any force: wake sleepers
   that a waker overlaps, then mark the sleepers touching an atom whose
   state changed for this step (they take a new reference at its end), and
   send the states to the ghosts.

   Between list builds the work goes over lists, not over every atom: the
   atoms outside the group and those of the group visited at the step's
   end (every awake one, every sleeper whose row is not quiet), the atoms
   whose state changed, and those a request reached. A quiet sleeper
   feels nothing at all (no contact with it is computed, and no fix on
   ID_awake reaches it): its load stays what it was when it was last
   tested, so it is not visited until a change near it.
------------------------------------------------------------------------- */

void FixSleep::pre_force(int /*vflag*/)
{
  grow_request();
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const bigint step = update->ntimestep;
  double **v = atom->v;
  int *mask = atom->mask;
  const double speed2 = speed * speed;
  const int *numneigh = list->numneigh;

  // after a list build (atoms sorted, exchanged, new), or a step without
  // this fix, from every atom; else the last step's changes
  const bool rebuild = lists_step != step - 1 || neighbor->ago == 0;
  if (rebuild)
    rebuild_lists();
  else {
    changed_now.swap(changed_next);
    changed_next.clear();
  }
  lists_step = step;

  // wakers: awake atoms faster than speed, and every atom outside the group
  auto is_waker = [&](int i) {
    return !(mask[i] & sleepbit) &&
        (!(mask[i] & groupbit) || MathExtra::lensq3(v[i]) > speed2);
  };

  // from the owned atoms (their states are current): each side's work, the
  // neighbors its scan visits, the sleepers, and the grains that may fall
  // asleep at this step's end (slow for all but this step). Every awake
  // atom of the group is among the visits.
  double waker_neighs = 0.0;
  candidates.clear();
  for (const int i : outside) {
    waker[i] = is_waker(i);
    if (waker[i]) waker_neighs += numneigh[i];
  }
  for (const int i : visits) {
    if (mask[i] & sleepbit) continue;
    waker[i] = is_waker(i);
    if (waker[i]) waker_neighs += numneigh[i];
    if (derived && slow[i] + 1.0 >= nsleep) candidates.push_back(i);
  }
  double mine[4] = {waker_neighs, asleep_neighs, asleep_count, static_cast<double>(candidates.size())}, all[4];
  MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_SUM, world);
  const bool anyasleep = all[2] > 0.0;
  const bool anycandidate = all[3] > 0.0;

  // the ghosts take the states their owners left at the last step's end (a
  // step without reneighboring brings no mask): both sides of a contact
  // across ranks see the same states, whichever side runs the test
  if (anyasleep || anycandidate) comm->forward_comm(this);

  // the ghosts' wakers, for the tests run from owned atoms: the sleepers'
  // scan and the candidates'
  const bool touch_test = derived && anyasleep;
  const bool by_wakers = scan == SCAN_WAKERS || (scan == SCAN_AUTO && all[0] <= all[1]);
  if (anycandidate || (touch_test && !by_wakers))
    for (int i = nlocal; i < nall; i++) waker[i] = is_waker(i);

  if (touch_test) {
    if (by_wakers) {
      for (const int i : outside)
        if (waker[i]) request_touching_sleepers(i);
      for (const int i : visits)
        if (waker[i]) request_touching_sleepers(i);
      reverse_size = 1;
      comm->reverse_comm(this, 1);
      for (const int j : marked)
        if (j < nlocal && request[j] > 0.0 && (mask[j] & sleepbit)) wake_by_touch(j);
      clear_marks();
    } else {
      // an owned sleeper's full list holds every atom it may touch (ghosts
      // included): no communication
      const int inum = list->inum;
      const int *ilist = list->ilist;
      for (int ii = 0; ii < inum; ii++) {
        const int j = ilist[ii];
        if ((mask[j] & sleepbit) && touched_by_waker(j)) wake_by_touch(j);
      }
    }
  }

  // sleepers inside the awake region wake, as by touch (before any force)
  if (region) {
    region->prematch();
    if (anyasleep)
      for (int i = 0; i < nlocal; i++)
        if ((mask[i] & sleepbit) && in_region(i)) {
          change_state(i, false, step);
          nwoke_region++;
        }
  }

  // a waker's contact is not steady: a grain it touches does not fall
  // asleep (it would be woken at the next step with its velocity and spin
  // zeroed, a drag on whatever moves it, the intruder's roll among them).
  // Its slow count stops one short, so it falls asleep at the end of the
  // first step that no waker touches it.
  for (const int i : candidates)
    if (touched_by_waker(i)) slow[i] = MIN(slow[i], static_cast<double>(nsleep) - 2.0);

  // sleepers touching an atom that changed state for this step take a new
  // reference, and the atoms near one find their quiet anew
  if (anyasleep) {
    for (const int i : changed_now) request_touching_sleepers(i, nearchange);
    reverse_size = 2;
    comm->reverse_comm(this, 2);
  }
  for (const int i : changed_now) request_reref(i);
  for (const int j : marked)
    if (j < nlocal && request[j] > 0.0) request_reref(j);

  comm->forward_comm(this);

  // the rows the pair style skips at this step, once the ghosts hold
  // this step's states: all of them after a list build or a step without
  // them, else where a state changed
  if (anyasleep) {
    update_quiet(rebuild || quiet_step != step - 1);
    quiet_step = step;
    quiet_current = true;
  } else
    quiet_step = -1;
  clear_marks();
}

/* ----------------------------------------------------------------------
   a load (force, torque) past a bound: the force's magnitude above it, or
   the torque's above it times the grain's radius (the wake by load and,
   negated, steady)
------------------------------------------------------------------------- */

static inline bool load_exceeds(const double *force, const double *torque, double bound, double radius)
{
  const double bound2 = bound * bound;
  return MathExtra::lensq3(force) > bound2 || MathExtra::lensq3(torque) > bound2 * radius * radius;
}

/* ----------------------------------------------------------------------
   after the step's forces and integration: sleepers test their load (or
   take a new reference), awake grains count their slow and steady steps
   and fall asleep; while another fix reaches sleepers they are left with
   zero velocity, spin, force and torque, so that the next step's
   integration does not move them. Over the visits: a quiet sleeper,
   tested once with the load it keeps, leaves them.
------------------------------------------------------------------------- */

void FixSleep::end_of_step()
{
  if (!derived) {
    derive_defaults();
    if (!derived) {
      lists_step = -1;    // the lists' step-end upkeep skipped: found anew
      return;
    }
  }
  const bool quiet_valid = quiet_current;
  quiet_current = false;    // states change from here on
  const bigint next = update->ntimestep + 1;
  double **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
  double *radius = atom->radius, *rmass = atom->rmass;
  int *mask = atom->mask;
  const double speed2 = speed * speed;
  // fix nve/sphere's half step, for a grain woken by load outside the integrator
  const double dtf = 0.5 * update->dt * force->ftm2v;
  const double dtfrotate = dtf / SPHERE_INERTIA;

  std::size_t kept = 0;
  for (std::size_t n = 0; n < visits.size(); n++) {
    const int i = visits[n];
    const bool was_asleep = mask[i] & sleepbit;
    bool asleep = was_asleep;
    if (asleep) {
      // left out by the fixes gravity on ID_awake, the sleeper's weight is
      // counted here, as they would add it: the load and its reference are
      // the same numbers whether or not gravity reaches sleepers
      double load[3];
      for (int k = 0; k < 3; k++) load[k] = zero_sleepers ? f[i][k] : f[i][k] + rmass[i] * gawake[k];
      double *ref = loadtest[i] + REF, *dforce = loadtest[i] + DEP, *dtorque = loadtest[i] + DEP + 3;
      if (reref[i]) {
        // the jump of a neighbour's change moves the reference; the
        // departure of the last test carries over (zero for a new sleeper),
        // kept as a test would find it now (rounded the same, whether or
        // not the sleeper is tested at every step)
        for (int k = 0; k < 3; k++) {
          ref[k] = load[k] - dforce[k];
          ref[3 + k] = torque[i][k] - dtorque[k];
        }
      }
      MathExtra::sub3(load, ref, dforce);
      MathExtra::sub3(torque[i], ref + 3, dtorque);
      if (!reref[i]) {
        if (load_exceeds(dforce, dtorque, force_frac * rmass[i] * gmag, radius[i])) {
          // awake, from rest, with the half kick fix nve/sphere gives a
          // solid sphere (velocity Verlet), whoever integrates it. Its
          // whole load is its departure: its contacts with sleepers and
          // walls, not computed, hold what they held when it fell asleep in
          // balance (within steady, left out). The computed load alone
          // lacks them, and would kick the grain with its awake
          // neighbours' push unopposed, many weights deep in a bed. The
          // force is kept for the next step's half kick
          const double dtfm = dtf / rmass[i];
          const double dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i]);
          for (int k = 0; k < 3; k++) {
            f[i][k] = dforce[k];
            torque[i][k] = dtorque[k];
            v[i][k] = dtfm * f[i][k];
            omega[i][k] = dtirotate * torque[i][k];
          }
          change_state(i, false, next);
          asleep = false;
          nwoke_force++;
        }
      }
    } else {
      const double v2 = MathExtra::lensq3(v[i]);
      const double w2 = MathExtra::lensq3(omega[i]) * radius[i] * radius[i];
      const bool steady = !load_exceeds(f[i], torque[i], steady_frac * rmass[i] * gmag, radius[i]);
      slow[i] = (v2 < speed2 && w2 < speed2 && steady && !in_region(i)) ? slow[i] + 1.0 : 0.0;
      if (slow[i] >= nsleep) {
        change_state(i, true, next);
        asleep = true;
        nfell++;
        if (!zero_sleepers) {
          v[i][0] = v[i][1] = v[i][2] = 0.0;
          omega[i][0] = omega[i][1] = omega[i][2] = 0.0;
        }
      }
    }
    if (asleep && zero_sleepers) {
      v[i][0] = v[i][1] = v[i][2] = 0.0;
      omega[i][0] = omega[i][1] = omega[i][2] = 0.0;
      f[i][0] = f[i][1] = f[i][2] = 0.0;
      torque[i][0] = torque[i][1] = torque[i][2] = 0.0;
    }
    // a sleeper that stays asleep in a quiet row has been tested with the
    // load it keeps (its weight, nothing else, with no fix but those on
    // ID_awake reaching it): it leaves the visits
    if (!zero_sleepers && was_asleep && asleep && quiet_valid && quiet[i])
      visiting[i] = 0;
    else
      visits[kept++] = i;
  }
  visits.resize(kept);
  for (const int i : reref_list) reref[i] = 0;
  reref_list.clear();
}

/* ----------------------------------------------------------------------
   owned atom i inside the awake region (prematched once in this step's
   pre_force: neither the grains nor the intruder move between it and the
   step's end)
------------------------------------------------------------------------- */

bool FixSleep::in_region(int i) const
{
  return region && region->match(atom->x[i][0], atom->x[i][1], atom->x[i][2]);
}

/* ---------------------------------------------------------------------- */

void *FixSleep::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "sleepbit") == 0) return (void *) &sleepbit;
  // per owned atom, 1: a row the pair style may skip; null when not
  // current (setup, no sleepers, outside pre_force to end_of_step)
  if (strcmp(name, "quiet") == 0) return quiet_current ? (void *) quiet : nullptr;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double FixSleep::compute_scalar()
{
  return compute_vector(0);
}

/* ---------------------------------------------------------------------- */

double FixSleep::compute_vector(int n)
{
  double mine[5] = {0.0, static_cast<double>(nfell), static_cast<double>(nwoke_touch),
                    static_cast<double>(nwoke_force), static_cast<double>(nwoke_region)};
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && (mask[i] & sleepbit)) mine[0] += 1.0;
  MPI_Allreduce(mine, counts, 5, MPI_DOUBLE, MPI_SUM, world);
  return counts[n];
}

/* ---------------------------------------------------------------------- */

double FixSleep::memory_usage()
{
  return (double) atom->nmax * NPERATOM * sizeof(double) +
      (double) nmax_request * (2 * sizeof(double) + 4 * sizeof(int)) +
      (double) (visits.capacity() + outside.capacity() + marked.capacity() + reref_list.capacity() +
                changed_now.capacity() + changed_next.capacity() + candidates.capacity()) * sizeof(int);
}

/* ---------------------------------------------------------------------- */

void FixSleep::grow_arrays(int nmax)
{
  memory->grow(slow, nmax, "sleep:slow");
  memory->grow(loadtest, nmax, NLOADTEST, "sleep:loadtest");
  memory->grow(changed, nmax, "sleep:changed");
  memory->grow(vector_atom, nmax, "sleep:vector_atom");
}

/* ---------------------------------------------------------------------- */

void FixSleep::copy_arrays(int i, int j, int /*delflag*/)
{
  slow[j] = slow[i];
  for (int k = 0; k < NLOADTEST; k++) loadtest[j][k] = loadtest[i][k];
  changed[j] = changed[i];
  vector_atom[j] = vector_atom[i];
}

/* ----------------------------------------------------------------------
   a new atom (a pour's) is awake
------------------------------------------------------------------------- */

void FixSleep::set_arrays(int i)
{
  slow[i] = 0.0;
  for (int k = 0; k < NLOADTEST; k++) loadtest[i][k] = 0.0;
  changed[i] = -1.0;
  // a grain of the group joins ID_awake, so that an integrator on it moves the grain
  set_asleep(i, atom->mask[i] & sleepbit);
}

/* ---------------------------------------------------------------------- */

int FixSleep::pack_exchange(int i, double *buf)
{
  buf[0] = slow[i];
  for (int k = 0; k < NLOADTEST; k++) buf[1 + k] = loadtest[i][k];
  buf[13] = changed[i];
  return NPERATOM - 1;
}

/* ---------------------------------------------------------------------- */

int FixSleep::unpack_exchange(int nlocal, double *buf)
{
  slow[nlocal] = buf[0];
  for (int k = 0; k < NLOADTEST; k++) loadtest[nlocal][k] = buf[1 + k];
  changed[nlocal] = buf[13];
  vector_atom[nlocal] = (atom->mask[nlocal] & sleepbit) ? 1.0 : 0.0;
  return NPERATOM - 1;
}

/* ----------------------------------------------------------------------
   restart: count, asleep, slow, loadtest, changed
------------------------------------------------------------------------- */

int FixSleep::pack_restart(int i, double *buf)
{
  buf[0] = NPERATOM + 1;
  buf[1] = (atom->mask[i] & sleepbit) ? 1.0 : 0.0;
  buf[2] = slow[i];
  for (int k = 0; k < NLOADTEST; k++) buf[3 + k] = loadtest[i][k];
  buf[15] = changed[i];
  return NPERATOM + 1;
}

/* ---------------------------------------------------------------------- */

void FixSleep::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  const int count = static_cast<int>(extra[nlocal][m++]);
  if (count != NPERATOM + 1)
    error->one(FLERR, "Fix sleep {}: the restart file holds {} values per atom, this fix reads {}: "
               "it was written by another layout of fix sleep (pour the bed again)", id, count, NPERATOM + 1);
  set_asleep(nlocal, extra[nlocal][m++] > 0.0);
  slow[nlocal] = extra[nlocal][m++];
  for (int k = 0; k < NLOADTEST; k++) loadtest[nlocal][k] = extra[nlocal][m++];
  changed[nlocal] = extra[nlocal][m++];
}

/* ---------------------------------------------------------------------- */

int FixSleep::maxsize_restart()
{
  return NPERATOM + 1;
}

/* ---------------------------------------------------------------------- */

int FixSleep::size_restart(int /*nlocal*/)
{
  return NPERATOM + 1;
}

/* ----------------------------------------------------------------------
   forward: an owned atom's state to its ghosts (the sleep bit of their mask)
------------------------------------------------------------------------- */

int FixSleep::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  const int *mask = atom->mask;
  for (int k = 0; k < n; k++) buf[k] = (mask[list_[k]] & sleepbit) ? 1.0 : 0.0;
  return n;
}

/* ---------------------------------------------------------------------- */

void FixSleep::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) set_asleep(first + k, buf[k] > 0.0);
}

/* ----------------------------------------------------------------------
   reverse: requests on ghosts added into their owners (and, with
   reverse_size 2, the changes near them)
------------------------------------------------------------------------- */

int FixSleep::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    buf[m++] = request[first + k];
    if (reverse_size == 2) buf[m++] = nearchange[first + k];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

void FixSleep::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list_[k];
    const double req = buf[m++];
    const double near = reverse_size == 2 ? buf[m++] : 0.0;
    if (req == 0.0 && near == 0.0) continue;
    mark(j);
    request[j] += req;
    nearchange[j] += near;
  }
}
