/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   fix wall/cell

   fix ID group wall/cell granular MODEL ... [xplane lo hi] [yplane lo hi]
                                             [zplane lo hi] [contacts]

   The walls of a box-shaped cell in one fix. MODEL ... is what fix
   wall/gran granular takes (normal model and its coefficients, then
   damping, tangential, rolling, twisting, limit_damping); at least one
   plane pair; lo or hi may be NULL (no wall there), lo < hi when both given.

   Each defined plane acts as its own fix wall/gran with that plane alone:
   the force on an atom is GranularModel's, called exactly as fix
   wall/gran calls it (dx = atom coordinate minus plane coordinate along
   the normal, radj 0, wall at rest), with its own tangential history per
   atom and plane. Planes are applied in the order xlo xhi ylo yhi zlo zhi,
   so the sums into f and torque are those of stock fixes defined in that
   order. (A stock `xplane lo hi` fix applies only the nearer plane; the
   two agree unless an atom touches both, i.e. the cell is narrower than a
   grain.) Contacts with atoms of a rigid body use the body's mass, found
   in the first rigid fix as fix wall/gran does.

   Cost: one loop over the atoms; an atom farther than its radius from
   every plane, and touching none at the last step, costs a few compares.
   History is written only for atoms in contact, and cleared when an atom
   leaves a contact (fix wall/gran clears it every step for every atom not
   in contact: same values, since history starts at 0 in a new contact).

   contacts: per-atom array of 24 columns, 4 per plane slot in the order
   xlo xhi ylo yhi zlo zhi (slot k: columns 4k+1 .. 4k+4 in f_ID[n]):
   1 if the atom touches that plane else 0, then the force of that plane
   on the atom (x, y, z). Slots of undefined planes stay 0.

   Restart: the history (and which planes each atom touches) is stored per
   atom; re-specify the fix with the same ID and planes after read_restart.
------------------------------------------------------------------------- */

#include "fix_wall_cell.h"

#include "hertz_mindlin_law.h"

#include "rigid_body_masses.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "granular_model.h"
#include "gran_sub_mod.h"
#include "gran_sub_mod_damping.h"
#include "gran_sub_mod_normal.h"
#include "gran_sub_mod_tangential.h"
#include "math_extra.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;
using namespace Granular_NS;
using namespace FixConst;

static const char *const PLANE_KEYWORDS[3] = {"xplane", "yplane", "zplane"};

static int plane_keyword(const char *s)
{
  for (int d = 0; d < 3; d++)
    if (strcmp(s, PLANE_KEYWORDS[d]) == 0) return d;
  return -1;
}

/* ---------------------------------------------------------------------- */

FixWallCell::FixWallCell(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), model(nullptr), history(nullptr), touching(nullptr),
    fix_rigid(nullptr), mass_rigid(nullptr), nmax(0), fast(0), force_generic(0), law{0.0, 0.0, 0.0, 0.0}, is_law(0)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "fix wall/cell", error);
  if (!atom->omega_flag) error->all(FLERR, "Fix wall/cell requires atom attribute omega");
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Fix wall/cell requires atom attributes radius and rmass (atom_style sphere)");
  if (strcmp(arg[3], "granular") != 0)
    error->all(FLERR,
               "Fix wall/cell takes the granular model syntax only: wall/cell granular MODEL ... "
               "(as fix wall/gran granular), got {}",
               arg[3]);

  create_attribute = 1;

  // HELESHAW_WALL_GENERIC=1 (anything but empty or 0): always the generic path
  const char *generic = getenv("HELESHAW_WALL_GENERIC");
  force_generic = (generic && generic[0] != '\0' && strcmp(generic, "0") != 0) ? 1 : 0;

  // the model, parsed as fix wall/gran granular does
  model = new GranularModel(lmp);
  model->contact_type = WALL;
  int iarg = model->add_sub_model(arg, 4, narg, NORMAL);
  while (iarg < narg) {
    if (strcmp(arg[iarg], "damping") == 0) {
      iarg = model->add_sub_model(arg, iarg + 1, narg, DAMPING);
    } else if (strcmp(arg[iarg], "tangential") == 0) {
      iarg = model->add_sub_model(arg, iarg + 1, narg, TANGENTIAL);
    } else if (strcmp(arg[iarg], "rolling") == 0) {
      iarg = model->add_sub_model(arg, iarg + 1, narg, ROLLING);
    } else if (strcmp(arg[iarg], "twisting") == 0) {
      iarg = model->add_sub_model(arg, iarg + 1, narg, TWISTING);
    } else if (strcmp(arg[iarg], "limit_damping") == 0) {
      model->limit_damping = 1;
      iarg++;
    } else if (strcmp(arg[iarg], "heat") == 0) {
      // the heat model needs a wall temperature; no scene of this project uses it
      error->all(FLERR, "Fix wall/cell does not support the heat model: use fix wall/gran");
    } else if (plane_keyword(arg[iarg]) >= 0 || strcmp(arg[iarg], "contacts") == 0) {
      break;
    } else {
      error->all(FLERR,
                 "Unknown fix wall/cell model keyword {}: allowed are damping, tangential, "
                 "rolling, twisting, limit_damping, then xplane, yplane, zplane, contacts",
                 arg[iarg]);
    }
  }
  if (!model->damping_model) model->construct_sub_model("viscoelastic", DAMPING);
  model->init();

  size_history = model->size_history;
  if (model->beyond_contact) size_history += 1;    // slot 0: touch flag, as fix wall/gran
  use_history = restart_peratom = (size_history > 0) ? 1 : 0;

  // the planes
  for (int k = 0; k < NSLOT; k++) slot_plane[k] = -1;
  double lo[3], hi[3];
  bool given[3] = {false, false, false}, null_lo[3], null_hi[3];
  peratom_flag = 0;
  while (iarg < narg) {
    const int d = plane_keyword(arg[iarg]);
    if (d >= 0) {
      if (iarg + 2 >= narg)
        error->all(FLERR, "Fix wall/cell {} needs two values: lo hi (a number or NULL each)",
                   arg[iarg]);
      if (given[d]) error->all(FLERR, "Fix wall/cell {} given twice", arg[iarg]);
      given[d] = true;
      null_lo[d] = strcmp(arg[iarg + 1], "NULL") == 0;
      null_hi[d] = strcmp(arg[iarg + 2], "NULL") == 0;
      lo[d] = null_lo[d] ? 0.0 : utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      hi[d] = null_hi[d] ? 0.0 : utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (null_lo[d] && null_hi[d])
        error->all(FLERR, "Fix wall/cell {} NULL NULL defines no wall: give lo, hi or both",
                   arg[iarg]);
      if (!null_lo[d] && !null_hi[d] && lo[d] >= hi[d])
        error->all(FLERR, "Fix wall/cell {} needs lo < hi, got {} {}", arg[iarg], lo[d], hi[d]);
      if (domain->periodicity[d])
        error->all(FLERR, "Fix wall/cell {}: the box is periodic in {}, so it has no wall there",
                   arg[iarg], "xyz"[d]);
      iarg += 3;
    } else if (strcmp(arg[iarg], "contacts") == 0) {
      peratom_flag = 1;
      size_peratom_cols = NSLOT * NCOL;
      peratom_freq = 1;
      iarg++;
    } else {
      error->all(FLERR,
                 "Unknown fix wall/cell keyword {}: after the model allowed are xplane lo hi, "
                 "yplane lo hi, zplane lo hi, contacts",
                 arg[iarg]);
    }
  }

  nplanes = 0;
  for (int d = 0; d < 3; d++) {
    if (!given[d]) continue;
    for (int side = 0; side < 2; side++) {
      if (side == 0 ? null_lo[d] : null_hi[d]) continue;
      pdim[nplanes] = d;
      pslot[nplanes] = 2 * d + side;
      ppos[nplanes] = (side == 0) ? lo[d] : hi[d];
      slot_plane[2 * d + side] = nplanes;
      nplanes++;
    }
  }
  if (nplanes == 0)
    error->all(FLERR, "Fix wall/cell needs at least one plane: xplane lo hi, yplane lo hi or "
                      "zplane lo hi (lo or hi may be NULL)");

  // values pack_exchange() sends per atom (fix wall/gran relies on Comm's slack)
  maxexchange = 1 + (use_history ? nplanes * size_history : 0) + (peratom_flag ? size_peratom_cols : 0);

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

/* ---------------------------------------------------------------------- */

FixWallCell::~FixWallCell()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  delete model;
  memory->destroy(history);
  memory->destroy(touching);
  memory->destroy(array_atom);
  memory->destroy(mass_rigid);
}

/* ---------------------------------------------------------------------- */

int FixWallCell::setmask()
{
  return POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixWallCell::init()
{
  if (!utils::strmatch(update->integrate_style, "^verlet"))
    error->all(FLERR, "Fix wall/cell supports run_style verlet only (use fix wall/gran with respa)");

  model->dt = update->dt;

  // post_force_fast's list of atoms near a plane relies on no atom moving
  // more than skin/2 between neighbor list builds: these settings ensure it
  near_exact = neighbor->every == 1 && neighbor->delay == 0 && neighbor->dist_check && neighbor->skin > 0.0;
  near_nlocal = -1;

  // the first rigid fix gives body masses, as in fix wall/gran
  fix_rigid = nullptr;
  for (auto &f : modify->get_fix_list())
    if (f->rigid_flag) {
      fix_rigid = f;
      break;
    }

  // history layout of the sub-models, as in fix wall/gran
  int next_index = model->beyond_contact ? 1 : 0;
  for (int i = 0; i < NSUBMODELS; i++) {
    model->sub_models[i]->history_index = next_index;
    next_index += model->sub_models[i]->size_history;
  }

  // the sleeping group of fix sleep (0: none)
  sleepbit = 0;
  const auto sleepers = modify->get_fix_by_style("^sleep$");
  if (!sleepers.empty()) {
    int dim;
    sleepbit = *static_cast<int *>(sleepers[0]->extract("sleepbit", dim));
  }

  choose_path();
}

/* ----------------------------------------------------------------------
   the fast path: the decks' contact law (HertzMindlinLaw, shared with pair
   granular/hertz/mindlin), with mindlin's 3 history values at index 0, and
   its constants for a WALL contact. HELESHAW_WALL_GENERIC=1 when the fix
   is defined forces the generic path (tests compare the two).
------------------------------------------------------------------------- */

void FixWallCell::choose_path()
{
  fast = 0;
  const std::string not_law = HertzMindlinLaw::unsupported(model);
  is_law = not_law.empty() ? 1 : 0;
  if (is_law) law = HertzMindlinLaw::constants(model, HertzMindlinLaw::WALL, error);
  // why the fast path is not taken ("" if it is): said in the log
  std::string fast_refusal;
  if (force_generic)
    fast_refusal = "HELESHAW_WALL_GENERIC was set when the fix was defined";
  else
    fast_refusal = not_law;
  if (fast_refusal.empty() &&
      (model->beyond_contact || size_history != 3 || model->tangential_model->history_index != 0))
    fast_refusal = "unexpected history layout";
  if (!fast_refusal.empty()) {
    if (comm->me == 0) utils::logmesg(lmp, "fix wall/cell {}: generic contact path ({})\n", id, fast_refusal);
    return;
  }

  fast = 1;
}

/* ----------------------------------------------------------------------
   elastic energy of the wall contacts of this rank's atoms in a group:
   for fix dem/guard's energy check, which would otherwise read the energy a
   heavy body's impact stores in the contacts beneath it, and gives back, as
   energy created. Sleeping atoms count: their overlaps hold energy too.
------------------------------------------------------------------------- */

double FixWallCell::elastic_energy(int bits) const
{
  double energy = 0.0;
  if (!is_law) return energy;
  double **x = atom->x;
  double *radius = atom->radius;
  int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & bits) || !(mask[i] & groupbit)) continue;
    for (int p = 0; p < nplanes; p++) {
      const double delta = radius[i] - std::fabs(x[i][pdim[p]] - ppos[p]);
      if (delta > 0.0) energy += HertzMindlinLaw::elastic_energy(law.kn, delta, radius[i]);
    }
  }
  return energy;
}

/* ----------------------------------------------------------------------
   extract("fast", dim 0): 1 if post_force takes the fast path
------------------------------------------------------------------------- */

void *FixWallCell::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "fast") == 0) return &fast;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

void FixWallCell::setup(int vflag)
{
  post_force(vflag);
}

/* ---------------------------------------------------------------------- */

double FixWallCell::plane_position(int dim, int side) const
{
  const int p = slot_plane[2 * dim + side];
  return (p >= 0) ? ppos[p] : 0.0;
}

/* ----------------------------------------------------------------------
   scale_history: the tangential history of every wall contact times s
------------------------------------------------------------------------- */

bigint FixWallCell::scale_tangential_history(double s)
{
  if (!use_history) return 0;
  const int first = model->tangential_model->history_index;
  const int nvalues = model->tangential_model->size_history;
  bigint n = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int p = 0; p < nplanes; p++) {
      if (!(touching[i] & (1 << p))) continue;
      for (int k = 0; k < nvalues; k++) history[i][p * size_history + first + k] *= s;
      n++;
    }
  return n;
}

/* ----------------------------------------------------------------------
   atom i no longer touches plane p: zero what fix wall/gran would have
------------------------------------------------------------------------- */

void FixWallCell::release(int i, int p)
{
  touching[i] &= ~(1 << p);
  if (use_history)
    for (int m = 0; m < size_history; m++) history[i][p * size_history + m] = 0.0;
  if (peratom_flag)
    for (int c = 0; c < NCOL; c++) array_atom[i][NCOL * pslot[p] + c] = 0.0;
}

/* ---------------------------------------------------------------------- */

void FixWallCell::post_force(int /*vflag*/)
{
  // no history update during setup, as in fix wall/gran
  model->history_update = update->setupflag ? 0 : 1;
  model->calculate_svector = 0;

  // after reneighboring: body masses of owned atoms (as fix wall/gran)
  if (neighbor->ago == 0 && fix_rigid)
    rigid_body_masses(lmp, fix_rigid, mass_rigid, nmax, "wall/cell:mass_rigid");

  if (fast) {
    post_force_fast();
    return;
  }

  // the wall is at rest and flat
  double vwall[3] = {0.0, 0.0, 0.0}, w0[3] = {0.0, 0.0, 0.0};
  model->vj = vwall;
  model->omegaj = w0;

  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  double *radius = atom->radius, *rmass = atom->rmass;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (mask[i] & sleepbit) continue;    // fix sleep: a sleeper's wall contacts wait, history kept
    const double r = radius[i];
    for (int p = 0; p < nplanes; p++) {
      const double d = x[i][pdim[p]] - ppos[p];
      // early exit: |d| >= r means d*d >= r*r in floating point too (rounding
      // is monotone), so check_contact() would say no; an atom that touched
      // at the last step goes through check_contact (beyond-contact models)
      if (std::fabs(d) >= r && !(touching[i] & (1 << p))) continue;

      double *hist = use_history ? &history[i][p * size_history] : nullptr;
      model->dx[0] = model->dx[1] = model->dx[2] = 0.0;
      model->dx[pdim[p]] = d;
      model->radi = r;
      model->radj = 0.0;
      if (model->beyond_contact) model->touch = hist[0];
      if (!model->check_contact()) {
        if (touching[i] & (1 << p)) release(i, p);
        continue;
      }
      if (model->beyond_contact) hist[0] = 1;
      touching[i] |= 1 << p;

      double meff = rmass[i];
      if (fix_rigid && mass_rigid[i] > 0.0) meff = mass_rigid[i];
      model->meff = meff;
      model->vi = v[i];
      model->omegai = omega[i];
      if (use_history) model->history = hist;

      model->calculate_forces();

      const double *forces = model->forces;
      MathExtra::add3(f[i], forces, f[i]);
      MathExtra::add3(torque[i], model->torquesi, torque[i]);
      if (peratom_flag) {
        double *c = &array_atom[i][NCOL * pslot[p]];
        c[0] = 1.0;
        c[1] = forces[0];
        c[2] = forces[1];
        c[3] = forces[2];
      }
    }
  }
}

/* ----------------------------------------------------------------------
   post_force() for the fast path's model: GranularModel::check_contact()
   for a WALL contact (dx along the plane normal, radj 0 so Reff = radi,
   wall velocity and spin 0), then the law (HertzMindlinLaw::contact_force),
   so forces, torques and history are bitwise those of the generic path
   (tests/test_wall_cell.cpp, FastPath*). The saving is the virtual
   sub-model calls and the model object's loads and stores.
------------------------------------------------------------------------- */

void FixWallCell::post_force_fast()
{
  const double history_update = (update->setupflag == 0) ? 1.0 : 0.0;    // not in setup
  const double dt = model->dt;
  const double kn = law.kn, dampc = law.damp, kt = law.kt, mu = law.mu;

  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  double *radius = atom->radius, *rmass = atom->rmass;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double *rigid = fix_rigid ? mass_rigid : nullptr;
  const int np = nplanes, peratom = peratom_flag;
  // the planes in locals: the compiler cannot keep members in registers
  // across the stores into f, torque and history
  int pd[NSLOT];
  double pp[NSLOT];
  for (int p = 0; p < np; p++) {
    pd[p] = pdim[p];
    pp[p] = ppos[p];
  }

  // Between neighbor list builds (neigh_modify delay 0 every 1 check yes)
  // no atom moves more than skin/2, so one further than radius + skin from
  // every plane at a build cannot touch one before the next: after each
  // build, all atoms are visited (contacts ended are released then) and
  // those within reach are listed; the steps in between visit the list only.
  // With other neighbor settings every atom is visited every step.
  const bool full = !near_exact || neighbor->ago == 0 || update->setupflag || nlocal != near_nlocal;
  const double reach = neighbor->skin;
  if (full) {
    near.clear();
    near_nlocal = nlocal;
  }
  const int nvisit = full ? nlocal : static_cast<int>(near.size());

  for (int k = 0; k < nvisit; k++) {
    const int i = full ? k : near[k];
    if (!(mask[i] & groupbit)) continue;
    const double radi = radius[i];
    const double *xi = x[i];
    if (full)
      for (int p = 0; p < np; p++)
        if (std::fabs(xi[pd[p]] - pp[p]) < radi + reach) {
          near.push_back(i);
          break;
        }
    // fix sleep: a sleeper stays listed (it may wake before the next
    // build), but its wall contacts wait, history kept
    if (mask[i] & sleepbit) continue;
    const int touched = touching[i];
    int now = touched;
    for (int p = 0; p < np; p++) {
      const int dim = pd[p];
      const double d = xi[dim] - pp[p];
      const int bit = 1 << p;

      // check_contact(), WALL: rsq = lensq3(dx) with dx = d along the
      // normal, i.e. d*d plus two +0.0 (exact: d*d is never -0.0),
      // radsum = radi, Reff = radi (radj 0); touch() is rsq < radsum^2
      const double rsq = d * d;
      const double radsum = radi;
      if (!(rsq < radsum * radsum)) {
        if (now & bit) {    // release(): zero what fix wall/gran would have
          now &= ~bit;
          double *h = &history[i][3 * p];
          h[0] = h[1] = h[2] = 0.0;
          if (peratom)
            for (int c = 0; c < NCOL; c++) array_atom[i][NCOL * pslot[p] + c] = 0.0;
        }
        continue;
      }
      now |= bit;
      double dx[3] = {0.0, 0.0, 0.0};
      dx[dim] = d;

      double meff = rmass[i];
      if (rigid && rigid[i] > 0.0) meff = rigid[i];
      double *h = &history[i][3 * p];
      const double *vi = v[i], *wi = omega[i];

      // WALL: radsum = Reff = radi; vr = vi - 0 is vi exactly; wr = radi
      // omegai + radj omegaj with radj omegaj = 0.0*0.0 = +0.0 (kept: it
      // turns a -0.0 product into +0.0, as the stock sum does)
      const double wr0 = radi * wi[0] + 0.0, wr1 = radi * wi[1] + 0.0, wr2 = radi * wi[2] + 0.0;
      double F0, F1, F2, t0, t1, t2, delta;
      HertzMindlinLaw::contact_force(dx[0], dx[1], dx[2], rsq, radsum, radi, meff, vi[0], vi[1], vi[2], wr0, wr1,
                                     wr2, kn, dampc, kt, mu, dt, history_update, h[0], h[1], h[2], F0, F1, F2, t0, t1,
                                     t2, delta);
      // torquesi = radi * (-1 * (n x fs))
      const double T0 = t0 * radi, T1 = t1 * radi, T2 = t2 * radi;
      f[i][0] += F0;
      f[i][1] += F1;
      f[i][2] += F2;
      torque[i][0] += T0;
      torque[i][1] += T1;
      torque[i][2] += T2;
      if (peratom) {
        double *c = &array_atom[i][NCOL * pslot[p]];
        c[0] = 1.0;
        c[1] = F0;
        c[2] = F1;
        c[3] = F2;
      }
    }
    if (now != touched) touching[i] = now;
  }
}

/* ---------------------------------------------------------------------- */

double FixWallCell::memory_usage()
{
  double bytes = (double) atom->nmax * sizeof(int);
  if (use_history) bytes += (double) atom->nmax * nplanes * size_history * sizeof(double);
  if (peratom_flag) bytes += (double) atom->nmax * size_peratom_cols * sizeof(double);
  bytes += (double) nmax * sizeof(double);
  return bytes;
}

/* ---------------------------------------------------------------------- */

void FixWallCell::grow_arrays(int n)
{
  if (use_history) memory->grow(history, n, nplanes * size_history, "wall/cell:history");
  memory->grow(touching, n, "wall/cell:touching");
  if (peratom_flag) memory->grow(array_atom, n, size_peratom_cols, "wall/cell:array_atom");
}

/* ---------------------------------------------------------------------- */

void FixWallCell::copy_arrays(int i, int j, int /*delflag*/)
{
  if (use_history)
    for (int m = 0; m < nplanes * size_history; m++) history[j][m] = history[i][m];
  touching[j] = touching[i];
  if (peratom_flag)
    for (int m = 0; m < size_peratom_cols; m++) array_atom[j][m] = array_atom[i][m];
}

/* ---------------------------------------------------------------------- */

void FixWallCell::set_arrays(int i)
{
  if (use_history)
    for (int m = 0; m < nplanes * size_history; m++) history[i][m] = 0.0;
  touching[i] = 0;
  if (peratom_flag)
    for (int m = 0; m < size_peratom_cols; m++) array_atom[i][m] = 0.0;
}

/* ---------------------------------------------------------------------- */

int FixWallCell::pack_exchange(int i, double *buf)
{
  int n = 0;
  buf[n++] = touching[i];
  if (use_history)
    for (int m = 0; m < nplanes * size_history; m++) buf[n++] = history[i][m];
  if (peratom_flag)
    for (int m = 0; m < size_peratom_cols; m++) buf[n++] = array_atom[i][m];
  return n;
}

/* ---------------------------------------------------------------------- */

int FixWallCell::unpack_exchange(int nlocal, double *buf)
{
  int n = 0;
  touching[nlocal] = static_cast<int>(buf[n++]);
  if (use_history)
    for (int m = 0; m < nplanes * size_history; m++) history[nlocal][m] = buf[n++];
  if (peratom_flag)
    for (int m = 0; m < size_peratom_cols; m++) array_atom[nlocal][m] = buf[n++];
  return n;
}

/* ----------------------------------------------------------------------
   restart: count (read by other fixes to skip), touch bits, history
------------------------------------------------------------------------- */

int FixWallCell::pack_restart(int i, double *buf)
{
  if (!use_history) return 0;
  int n = 0;
  buf[n++] = maxsize_restart();
  buf[n++] = touching[i];
  for (int m = 0; m < nplanes * size_history; m++) buf[n++] = history[i][m];
  return n;
}

/* ---------------------------------------------------------------------- */

void FixWallCell::unpack_restart(int nlocal, int nth)
{
  if (!use_history) return;
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  if (static_cast<int>(extra[nlocal][m]) != maxsize_restart())
    error->one(FLERR,
               "Fix wall/cell {}: the restart file holds history of another plane set or model "
               "({} values per atom, expected {}): re-specify the fix as it was written",
               id, static_cast<int>(extra[nlocal][m]), maxsize_restart());
  m++;
  touching[nlocal] = static_cast<int>(extra[nlocal][m++]);
  for (int k = 0; k < nplanes * size_history; k++) history[nlocal][k] = extra[nlocal][m++];
}

/* ---------------------------------------------------------------------- */

int FixWallCell::maxsize_restart()
{
  if (!use_history) return 0;
  return 2 + nplanes * size_history;
}

/* ---------------------------------------------------------------------- */

int FixWallCell::size_restart(int /*nlocal*/)
{
  return maxsize_restart();
}

/* ---------------------------------------------------------------------- */

void FixWallCell::reset_dt()
{
  model->dt = update->dt;
}
