/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   pair granular/hertz/mindlin

   pair_style granular/hertz/mindlin [cutoff]
   pair_coeff I J hertz/material E e nu tangential mindlin kt|NULL 1.0 mu
              damping coeff_restitution [cutoff c]

   pair granular (LAMMPS 4Feb2025) for exactly this model. Everything but
   compute() is PairGranular's: coefficient parsing and mixing, the neighbor
   history fix (same ID, same 3 values per pair: the Mindlin displacement),
   rigid-body and frozen masses, restart files, single(). So the two styles
   read each other's restart files and a deck switches by one word.

   compute() is pair granular's loop with GranularModel::calculate_forces()
   and its hertz/material, coeff_restitution and mindlin sub-models inlined:
   the same floating-point operations in the same order, so forces, torques
   and history agree bit for bit (tests/test_pair_hertz_mindlin.cpp). What
   it saves: the virtual sub-model calls, the copies into and out of the
   model object, the per-pair model lookup and the work pair granular does
   for non-touching neighbours (Reff, zeroing history already zero) and
   for features this model lacks (rolling, twisting, heat, svector).

   The loop runs in four passes over blocks of atoms: each atom's touching
   neighbours are listed without a branch (one on it is mispredicted
   often) and their inputs gathered into lanes (an array per quantity);
   once a block holds up to BLOCK contacts, the contact model runs lane by
   lane over all of them, vectorised and branch-free (an atom alone has
   two or three contacts, too few to fill a vector); then the forces,
   torques and history are added back atom by atom in neighbour order, so
   every sum is added up as in the stock loop. Atoms without neighbours
   (a rigid body's, their pairs excluded) are skipped.

   Any other model is refused at pair_coeff with the reason; init checks
   every type pair's model again (a guard: mixing accepted models, or
   reading this style's restart file, gives accepted models only).
------------------------------------------------------------------------- */

#include "pair_granular_hertz_mindlin.h"

#include "hertz_mindlin_law.h"

#include "rigid_body_masses.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "gran_sub_mod.h"
#include "gran_sub_mod_damping.h"
#include "gran_sub_mod_normal.h"
#include "gran_sub_mod_tangential.h"
#include "granular_model.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;
using namespace Granular_NS;


// the contact model over lanes, two builds (defined after compute())
// lanes per block: a block's 33 arrays (25 kB) stay in the L1 and L2 caches; measured
// on the 4000-grain bed (perf samples, busy machine): 96 lanes beat 32 and 256
static constexpr int BLOCK = 96;
// x86-64 builds add an AVX2 kernel, chosen at run time where the CPU has it;
// elsewhere (aarch64, ...), or with HELESHAW_PORTABLE_ONLY (the test of the
// portable build), only the plain kernel exists
#if (defined(__x86_64__) || defined(__i386__)) && !defined(HELESHAW_PORTABLE_ONLY)
#define HELESHAW_X86_KERNELS 1
static void kernel_avx2(int, PairGranularHertzMindlin::Lanes &, double, bool);
#endif
static void kernel_plain(int, PairGranularHertzMindlin::Lanes &, double, bool);

/* ---------------------------------------------------------------------- */

PairGranularHertzMindlin::PairGranularHertzMindlin(LAMMPS *lmp) :
    PairGranular(lmp), sleep_bit(0), fix_sleep(nullptr), contact(nullptr), ncontact(0), touched(nullptr), maxtouched(0), kernel(nullptr)
{
}

PairGranularHertzMindlin::~PairGranularHertzMindlin()
{
  delete[] contact;
  memory->destroy(touched);
  memory->destroy(lanes.block);
}

/* ---------------------------------------------------------------------- */

void PairGranularHertzMindlin::coeff(int narg, char **arg)
{
  PairGranular::coeff(narg, arg);

  // the model just assigned to these type pairs
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const int i = ilo, j = (jlo > ilo) ? jlo : ilo;
  if (i > ihi || j > jhi) return;    // no pair: PairGranular::coeff has refused already
  const std::string why = HertzMindlinLaw::unsupported(models_list[types_indices[i][j]]);
  if (!why.empty())
    error->all(FLERR, "Pair granular/hertz/mindlin does not compute {}; use pair_style granular", why);
}

/* ---------------------------------------------------------------------- */

void PairGranularHertzMindlin::init_style()
{
  PairGranular::init_style();

  // AVX2 where the CPU has it; HELESHAW_PAIR_KERNEL=plain (or sse2) forces
  // the plain kernel (the tests run both: they must agree with pair granular alike)
#ifdef HELESHAW_X86_KERNELS
  __builtin_cpu_init();    // needed before __builtin_cpu_supports outside main()
  const char *want = getenv("HELESHAW_PAIR_KERNEL");
  const bool plain = want && (strcmp(want, "sse2") == 0 || strcmp(want, "plain") == 0);
  kernel = (!plain && __builtin_cpu_supports("avx2")) ? &kernel_avx2 : &kernel_plain;
#else
  kernel = &kernel_plain;
#endif

  // the sleeping group of fix sleep (0: none)
  sleep_bit = 0;
  fix_sleep = nullptr;
  const auto sleepers = modify->get_fix_by_style("^sleep$");
  if (!sleepers.empty()) {
    int dim;
    fix_sleep = sleepers[0];
    sleep_bit = *static_cast<int *>(fix_sleep->extract("sleepbit", dim));
  }

  const int n = atom->ntypes + 1;
  if (n != ncontact) {
    delete[] contact;
    contact = new HertzMindlinLaw::Constants[n * n];
    ncontact = n;
  }
}

/* ----------------------------------------------------------------------
   after PairGranular::init_one (which mixes missing pairs): check the
   pair's model and keep its constants
------------------------------------------------------------------------- */

double PairGranularHertzMindlin::init_one(int i, int j)
{
  const double cutoff = PairGranular::init_one(i, j);
  GranularModel *m = models_list[types_indices[i][j]];

  const std::string why = HertzMindlinLaw::unsupported(m);
  if (!why.empty())
    error->all(FLERR, "Pair granular/hertz/mindlin does not compute {} (types {} {}); use pair_style granular",
               why, i, j);
  // compute() assumes the stock layout for this model: 3 Mindlin values from 0
  if (get_size_history() != 3 || m->tangential_model->history_index != 0)
    error->all(FLERR, "Pair granular/hertz/mindlin: unexpected history layout (size {}, index {})",
               get_size_history(), m->tangential_model->history_index);

  contact[i * ncontact + j] = contact[j * ncontact + i] = HertzMindlinLaw::constants(m, HertzMindlinLaw::PARTICLE, error);
  return cutoff;
}

/* ----------------------------------------------------------------------
   PairGranular::compute() with GranularModel::check_contact() inlined and
   calculate_forces() in contact_lanes(), four passes per atom (see top)
------------------------------------------------------------------------- */

void PairGranularHertzMindlin::compute(int eflag, int vflag)
{
  // stock: models_list[i]->history_update; no history update in setup
  const bool history_update = update->setupflag == 0;
  const double dt = update->dt;

  ev_init(eflag, vflag);

  // rigid body masses of owned and ghost atoms, as pair granular
  if (fix_rigid && neighbor->ago == 0) {
    rigid_body_masses(lmp, fix_rigid, mass_rigid, nmax, "pair:mass_rigid");
    comm->forward_comm(this);
  }

  // the per-atom 3-vectors through their contiguous storage (x[i] is
  // x[0] + 3 i, as LAMMPS allocates them): one load per access instead of
  // a row pointer and then the value, in loops bound by memory latency
  const double *x = atom->x ? atom->x[0] : nullptr;
  const double *v = atom->v ? atom->v[0] : nullptr;
  int *type = atom->type;
  const double *omega = atom->omega ? atom->omega[0] : nullptr;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  double *special_lj = force->special_lj;
  const double *rigid = fix_rigid ? mass_rigid : nullptr;
  const int freeze = freeze_group_bit;
  const int sleepbit = sleep_bit;
  // fix sleep's quiet rows: sleepers with no awake neighbour, every pair
  // of their rows a pair of sleepers (null: none known at this step)
  int dim;
  const int *quiet = fix_sleep ? static_cast<int *>(fix_sleep->extract("quiet", dim)) : nullptr;
  const int nc = ncontact;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  // Atoms go in blocks: their touching contacts are gathered into one set
  // of lanes (an atom has only a few, too few to fill vector registers),
  // the kernel runs once per block, and the results are added back atom by
  // atom in list order. Exact: a contact's inputs (positions, velocities,
  // its own history) are not written by the other contacts' results
  // (forces, torques, their own histories), so only the order of the sums
  // into f and torque matters, and that is the stock loop's.
  if (maxtouched < BLOCK) grow_lanes(BLOCK);
  pending.clear();
  int base = 0;
  Lanes &L = lanes;
  auto flush = [&]() {
    kernel(base, L, dt, history_update);
    for (const Pending &p : pending) scatter(p, newton_pair, nlocal);
    pending.clear();
    base = 0;
  };

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    // no neighbours (most of a rigid body's atoms, their pairs excluded),
    // or a quiet sleeper's: nothing to do, and nothing to load
    const int jnum = numneigh[i];
    if (jnum == 0 || (quiet && quiet[i])) continue;
    if (base + jnum > maxtouched) {
      flush();
      if (jnum > maxtouched) grow_lanes(jnum);
    }
    const double xi0 = x[3 * i], xi1 = x[3 * i + 1], xi2 = x[3 * i + 2];
    const double radi = radius[i];
    const HertzMindlinLaw::Constants *crow = contact + type[i] * nc;
    // fix sleep: a pair of two sleepers is not computed, its history kept
    const bool i_asleep = mask[i] & sleepbit;
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];
    const int *jlist = firstneigh[i];

    // Pass 1: which neighbours touch (about half in a dense bed), listed
    // without a branch: one on it would be mispredicted often.
    int *tlist = touched + base;
    int n = 0;
    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      if (special_lj[sbmask(j)] == 0) continue;
      j &= NEIGHMASK;
      if (i_asleep && (mask[j] & sleepbit)) continue;

      // check_contact(): dx = xi - xj, rsq, radsum; touch() is rsq < radsum^2
      const double dx0 = xi0 - x[3 * j], dx1 = xi1 - x[3 * j + 1], dx2 = xi2 - x[3 * j + 2];
      const double rsq = dx0 * dx0 + dx1 * dx1 + dx2 * dx2;
      const double radsum = radi + radius[j];
      const int now = rsq < radsum * radsum;

      // stock zeroes every non-touching pair's history each step; a pair
      // with touch 0 has zero history already (fix neigh/history sets it
      // so on rebuilds, this loop when a contact ends)
      if (touch[jj] && !now) {
        double *history = &allhistory[3 * jj];
        history[0] = history[1] = history[2] = 0.0;
      }
      touch[jj] = now;
      tlist[n] = jj;
      n += now;
    }
    if (n == 0) continue;

    // Pass 2: gather the touching pairs' inputs into lanes
    double mi = rmass[i];
    if (rigid && rigid[i] > 0.0) mi = rigid[i];
    const double frozen_i = (mask[i] & freeze) ? 1.0 : 0.0;
    const double wi0 = omega[3 * i], wi1 = omega[3 * i + 1], wi2 = omega[3 * i + 2];
    for (int k = 0; k < n; k++) {
      const int jj = tlist[k];
      const int j = jlist[jj] & NEIGHMASK;
      const int l = base + k;
      L.dx0[l] = xi0 - x[3 * j];
      L.dx1[l] = xi1 - x[3 * j + 1];
      L.dx2[l] = xi2 - x[3 * j + 2];
      L.radi[l] = radi;
      L.radj[l] = radius[j];
      double mj = rmass[j];
      if (rigid && rigid[j] > 0.0) mj = rigid[j];
      L.mi[l] = mi;
      L.mj[l] = mj;
      L.fi[l] = frozen_i;
      L.fj[l] = (mask[j] & freeze) ? 1.0 : 0.0;
      const HertzMindlinLaw::Constants &c = crow[type[j]];
      L.kn[l] = c.kn;
      L.damp[l] = c.damp;
      L.kt[l] = c.kt;
      L.mu[l] = c.mu;
      L.vr0[l] = v[3 * i] - v[3 * j];
      L.vr1[l] = v[3 * i + 1] - v[3 * j + 1];
      L.vr2[l] = v[3 * i + 2] - v[3 * j + 2];
      L.wi0[l] = wi0;
      L.wi1[l] = wi1;
      L.wi2[l] = wi2;
      L.wj0[l] = omega[3 * j];
      L.wj1[l] = omega[3 * j + 1];
      L.wj2[l] = omega[3 * j + 2];
      const double *history = &allhistory[3 * jj];
      L.h0[l] = history[0];
      L.h1[l] = history[1];
      L.h2[l] = history[2];
    }
    pending.push_back({i, base, n, jlist, allhistory});
    base += n;
  }
  // Pass 3 (the contact model, vectorised) and 4 (sums) for the last block
  flush();
}

/* ---------------------------------------------------------------------- */

bigint PairGranularHertzMindlin::scale_tangential_history(double s)
{
  if (!list || !fix_history || !fix_history->firstvalue || list->inum != atom->nlocal) return -1;
  bigint n = 0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    int *touch = fix_history->firstflag[i];
    double *history = fix_history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      if (!touch[jj]) continue;
      for (int k = 0; k < 3; k++) history[3 * jj + k] *= s;
      n++;
    }
  }
  return n;
}

/* ----------------------------------------------------------------------
   Pass 4 for one atom of a block: its contacts' histories back, and the
   forces and torques added in neighbour order, as the stock loop adds them
------------------------------------------------------------------------- */

void PairGranularHertzMindlin::scatter(const Pending &p, int newton_pair, int nlocal)
{
  // contiguous storage, as in compute()
  double *f = atom->f[0];
  double *torque = atom->torque[0];
  double *special_lj = force->special_lj;
  const Lanes &L = lanes;
  const int i = p.i;
  for (int k = p.start; k < p.start + p.n; k++) {
    const int jj = touched[k];
    int j = p.jlist[jj];
    const double factor_lj = special_lj[sbmask(j)];
    j &= NEIGHMASK;
    double *history = &p.allhistory[3 * jj];
    history[0] = L.h0[k];
    history[1] = L.h1[k];
    history[2] = L.h2[k];

    double fx = L.f0[k], fy = L.f1[k], fz = L.f2[k];
    const double t0 = L.t0[k], t1 = L.t1[k], t2 = L.t2[k];
    const double di = L.di[k], dj = L.dj[k];
    double ti0 = t0 * di, ti1 = t1 * di, ti2 = t2 * di;
    double tj0 = t0 * dj, tj1 = t1 * dj, tj2 = t2 * dj;
    if (factor_lj != 1.0) {    // multiplying by 1.0 is exact: skip it
      fx *= factor_lj;
      fy *= factor_lj;
      fz *= factor_lj;
      ti0 *= factor_lj;
      ti1 *= factor_lj;
      ti2 *= factor_lj;
      tj0 *= factor_lj;
      tj1 *= factor_lj;
      tj2 *= factor_lj;
    }

    f[3 * i] += fx;
    f[3 * i + 1] += fy;
    f[3 * i + 2] += fz;
    torque[3 * i] += ti0;
    torque[3 * i + 1] += ti1;
    torque[3 * i + 2] += ti2;
    if (newton_pair || j < nlocal) {
      f[3 * j] -= fx;
      f[3 * j + 1] -= fy;
      f[3 * j + 2] -= fz;
      torque[3 * j] += tj0;
      torque[3 * j + 1] += tj1;
      torque[3 * j + 2] += tj2;
    }

    if (evflag) ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fx, fy, fz, L.dx0[k], L.dx1[k], L.dx2[k]);
  }
}

/* ----------------------------------------------------------------------
   check_contact()'s radsum and Reff, the effective mass and the contact
   law (HertzMindlinLaw::contact_force) for n contacts of atom i, one lane
   each, branch-free so the loop vectorises (every lane is the scalar
   result to the bit). Inlined into two kernels, plain (the build's target:
   SSE2, 2 lanes, on x86-64; NEON on aarch64) and, on x86, AVX2 (4 lanes;
   FMA is not part of it, and -ffp-contract=off), chosen in init_style().
------------------------------------------------------------------------- */

static inline __attribute__((always_inline)) void contact_lanes(int n, PairGranularHertzMindlin::Lanes &L,
                                                                double dt, bool history_update)
{
  const double update = history_update ? 1.0 : 0.0;    // a bool select would not vectorise
  const double *__restrict dx0 = L.dx0, *__restrict dx1 = L.dx1, *__restrict dx2 = L.dx2;
  const double *__restrict radi_ = L.radi, *__restrict radj_ = L.radj;
  const double *__restrict mi_ = L.mi, *__restrict mj_ = L.mj;
  const double *__restrict fi_ = L.fi, *__restrict fj_ = L.fj;
  const double *__restrict kn = L.kn, *__restrict dampc = L.damp, *__restrict kt = L.kt;
  const double *__restrict mu = L.mu;
  const double *__restrict vr0 = L.vr0, *__restrict vr1 = L.vr1, *__restrict vr2 = L.vr2;
  const double *__restrict wi0_ = L.wi0, *__restrict wi1_ = L.wi1, *__restrict wi2_ = L.wi2;
  const double *__restrict wj0 = L.wj0, *__restrict wj1 = L.wj1, *__restrict wj2 = L.wj2;
  double *__restrict h0_ = L.h0, *__restrict h1_ = L.h1, *__restrict h2_ = L.h2;
  double *__restrict f0 = L.f0, *__restrict f1 = L.f1, *__restrict f2 = L.f2;
  double *__restrict t0 = L.t0, *__restrict t1 = L.t1, *__restrict t2 = L.t2;
  double *__restrict di_ = L.di, *__restrict dj_ = L.dj;

#pragma GCC ivdep
  for (int k = 0; k < n; k++) {
    // check_contact(): radsum, Reff
    const double radi = radi_[k], radj = radj_[k];
    const double rsq = dx0[k] * dx0[k] + dx1[k] * dx1[k] + dx2[k] * dx2[k];
    const double radsum = radi + radj;
    const double Reff = radi * radj / radsum;

    // effective mass: rigid bodies count whole (gathered), a frozen partner is a wall
    const double mi = mi_[k], mj = mj_[k];
    double meff = mi * mj / (mi + mj);
    meff = (fi_[k] != 0.0) ? mj : meff;
    meff = (fj_[k] != 0.0) ? mi : meff;

    // surface velocity of the contact from rotation: radi wi + radj wj
    const double wr0 = radi * wi0_[k] + radj * wj0[k];
    const double wr1 = radi * wi1_[k] + radj * wj1[k];
    const double wr2 = radi * wi2_[k] + radj * wj2[k];

    double delta;
    HertzMindlinLaw::contact_force(dx0[k], dx1[k], dx2[k], rsq, radsum, Reff, meff, vr0[k], vr1[k], vr2[k], wr0,
                                   wr1, wr2, kn[k], dampc[k], kt[k], mu[k], dt, update, h0_[k], h1_[k], h2_[k],
                                   f0[k], f1[k], f2[k], t0[k], t1[k], t2[k], delta);
    // lever arms r - delta/2 of the torques on i and j
    di_[k] = radi - 0.5 * delta;
    dj_[k] = radj - 0.5 * delta;
  }
}

#ifdef HELESHAW_X86_KERNELS
__attribute__((target("avx2"))) static void kernel_avx2(int n, PairGranularHertzMindlin::Lanes &L, double dt,
                                                        bool history_update)
{
  contact_lanes(n, L, dt, history_update);
}

#endif

static void kernel_plain(int n, PairGranularHertzMindlin::Lanes &L, double dt, bool history_update)
{
  contact_lanes(n, L, dt, history_update);
}

/* ---------------------------------------------------------------------- */

void PairGranularHertzMindlin::grow_lanes(int n)
{
  maxtouched = n;
  memory->destroy(touched);
  memory->create(touched, n, "pair:touched");
  memory->destroy(lanes.block);
  memory->create(lanes.block, Lanes::NARRAY * n, "pair:lanes");
  double **arrays[Lanes::NARRAY] = {&lanes.dx0, &lanes.dx1, &lanes.dx2, &lanes.radi, &lanes.radj,
                                    &lanes.mi,  &lanes.mj,  &lanes.fi,  &lanes.fj,   &lanes.kn,
                                    &lanes.damp, &lanes.kt, &lanes.mu,  &lanes.vr0,  &lanes.vr1,
                                    &lanes.vr2, &lanes.wi0, &lanes.wi1, &lanes.wi2,  &lanes.wj0,
                                    &lanes.wj1, &lanes.wj2, &lanes.h0,  &lanes.h1,   &lanes.h2,
                                    &lanes.f0,  &lanes.f1,  &lanes.f2,  &lanes.t0,   &lanes.t1,
                                    &lanes.t2,  &lanes.di,  &lanes.dj};
  for (int a = 0; a < Lanes::NARRAY; a++) *arrays[a] = lanes.block + a * n;
}
