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

   Any other model is refused at pair_coeff (and again at init, for models
   that come from mixing or a restart file) with the reason.
------------------------------------------------------------------------- */

#include "pair_granular_hertz_mindlin.h"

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
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace Granular_NS;

// the frame-update threshold of gran_sub_mod_tangential.cpp
static constexpr double EPSILON = 1e-10;

/* ---------------------------------------------------------------------- */

PairGranularHertzMindlin::PairGranularHertzMindlin(LAMMPS *lmp) :
    PairGranular(lmp), contact(nullptr), ncontact(0), touched(nullptr), maxtouched(0)
{
}

PairGranularHertzMindlin::~PairGranularHertzMindlin()
{
  delete[] contact;
  memory->destroy(touched);
}

/* ----------------------------------------------------------------------
   why this style cannot compute model m ("" if it can)
------------------------------------------------------------------------- */

std::string PairGranularHertzMindlin::unsupported(GranularModel *m) const
{
  if (m->normal_model->name != "hertz/material")
    return "normal model " + m->normal_model->name + " (only hertz/material)";
  if (m->damping_model->name != "coeff_restitution")
    return "damping model " + m->damping_model->name +
        " (only coeff_restitution; viscoelastic is pair granular's default when none is given)";
  if (m->tangential_model->name != "mindlin")
    return "tangential model " + m->tangential_model->name + " (only mindlin)";
  if (m->tangential_model->coeffs[1] != 1.0)
    return "tangential mindlin damping ratio xt = " + std::to_string(m->tangential_model->coeffs[1]) +
        " (only 1.0)";
  // GranularModel::init() has made every unset sub-model "none"
  const GranSubMod *rolling = m->sub_models[ROLLING], *twisting = m->sub_models[TWISTING];
  const GranSubMod *heat = m->sub_models[HEAT];
  if (rolling && rolling->name != "none")
    return "rolling model " + rolling->name + " (no rolling resistance)";
  if (twisting && twisting->name != "none")
    return "twisting model " + twisting->name + " (no twisting resistance)";
  if (heat && heat->name != "none") return "heat model " + heat->name + " (no heat conduction)";
  if (m->limit_damping) return "limit_damping (not supported)";
  return "";
}

/* ----------------------------------------------------------------------
   the constants of model m, bitwise as its sub-models hold them. The
   normal stiffness and the damping prefactor are protected members (and
   the former depends on whether the model was mixed), so they are read
   through the sub-models' public force functions at unit arguments, which
   return them exactly: k*1*1 and damp*sqrt(1*1/1)*-(-1). The Mindlin
   stiffness is derived from public coefficients as coeffs_to_local() does.
------------------------------------------------------------------------- */

PairGranularHertzMindlin::Contact PairGranularHertzMindlin::constants_of(GranularModel *m) const
{
  Contact c;
  m->contact_radius = 1.0;
  m->delta = 1.0;
  c.kn = m->normal_model->calculate_forces();

  m->meff = 1.0;
  m->Fnormal = 1.0;
  m->vnnr = -1.0;
  c.damp = m->damping_model->calculate_forces();
  if (c.damp != m->damping_model->get_damp_prefactor())
    error->all(FLERR, "Pair granular/hertz/mindlin: damping prefactor probe disagrees");

  // GranSubModTangentialMindlin::coeffs_to_local() with mix_stiffnessG()
  c.kt = m->tangential_model->coeffs[0];
  if (c.kt == -1) {
    const double Emod = m->normal_model->get_emod();
    const double poiss = m->normal_model->get_poiss();
    const double factor1 = 2 * (2 - poiss) * (1 + poiss) / Emod;
    c.kt = 8.0 * (1 / (factor1 + factor1));
  }
  c.mu = m->tangential_model->coeffs[2];
  return c;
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
  const std::string why = unsupported(models_list[types_indices[i][j]]);
  if (!why.empty())
    error->all(FLERR, "Pair granular/hertz/mindlin does not compute {}; use pair_style granular", why);
}

/* ---------------------------------------------------------------------- */

void PairGranularHertzMindlin::init_style()
{
  PairGranular::init_style();

  const int n = atom->ntypes + 1;
  if (n != ncontact) {
    delete[] contact;
    contact = new Contact[n * n];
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

  const std::string why = unsupported(m);
  if (!why.empty())
    error->all(FLERR, "Pair granular/hertz/mindlin does not compute {} (types {} {}); use pair_style granular",
               why, i, j);
  // compute() assumes the stock layout for this model: 3 Mindlin values from 0
  if (get_size_history() != 3 || m->tangential_model->history_index != 0)
    error->all(FLERR, "Pair granular/hertz/mindlin: unexpected history layout (size {}, index {})",
               get_size_history(), m->tangential_model->history_index);

  contact[i * ncontact + j] = contact[j * ncontact + i] = constants_of(m);
  return cutoff;
}

/* ----------------------------------------------------------------------
   PairGranular::compute() with GranularModel::check_contact(),
   calculate_forces() and the three sub-models inlined. Comments name the
   stock statements each block reproduces; keep their operation order.
------------------------------------------------------------------------- */

void PairGranularHertzMindlin::compute(int eflag, int vflag)
{
  // stock: models_list[i]->history_update; no history update in setup
  const bool history_update = update->setupflag == 0;
  const double dt = update->dt;

  ev_init(eflag, vflag);

  // rigid body masses of owned and ghost atoms, as pair granular
  if (fix_rigid && neighbor->ago == 0) {
    int tmp;
    int *body = (int *) fix_rigid->extract("body", tmp);
    auto mass_body = (double *) fix_rigid->extract("masstotal", tmp);
    if (atom->nmax > nmax) {
      memory->destroy(mass_rigid);
      nmax = atom->nmax;
      memory->create(mass_rigid, nmax, "pair:mass_rigid");
    }
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; i++)
      if (body[i] >= 0) mass_rigid[i] = mass_body[body[i]];
      else mass_rigid[i] = 0.0;
    comm->forward_comm(this);
  }

  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  int *type = atom->type;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  double *special_lj = force->special_lj;
  const double *rigid = fix_rigid ? mass_rigid : nullptr;
  const int freeze = freeze_group_bit;
  const int nc = ncontact;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi0 = x[i][0], xi1 = x[i][1], xi2 = x[i][2];
    const double radi = radius[i];
    const Contact *crow = contact + type[i] * nc;
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    // Pass 1: which neighbours touch (about half in a dense bed). The
    // branch on it would be mispredicted often and would cut the overlap of
    // one contact's long sqrt/divide chain with the next one's, so the
    // touching ones are listed without a branch and done in pass 2, in the
    // same order, so every force and torque sum is added up as in the stock loop.
    if (jnum > maxtouched) {
      maxtouched = jnum;
      memory->destroy(touched);
      memory->create(touched, maxtouched, "pair:touched");
    }
    int ntouched = 0;
    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      if (special_lj[sbmask(j)] == 0) continue;
      j &= NEIGHMASK;

      // check_contact(): dx = xi - xj, rsq, radsum; touch() is rsq < radsum^2
      const double dx0 = xi0 - x[j][0], dx1 = xi1 - x[j][1], dx2 = xi2 - x[j][2];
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
      touched[ntouched] = jj;
      ntouched += now;
    }

    // Pass 2: the touching pairs
    for (int k = 0; k < ntouched; k++) {
      const int jj = touched[k];
      int j = jlist[jj];
      const double factor_lj = special_lj[sbmask(j)];
      j &= NEIGHMASK;

      const double dx0 = xi0 - x[j][0], dx1 = xi1 - x[j][1], dx2 = xi2 - x[j][2];
      const double rsq = dx0 * dx0 + dx1 * dx1 + dx2 * dx2;
      const double radj = radius[j];
      const double radsum = radi + radj;
      double *history = &allhistory[3 * jj];
      const double Reff = radi * radj / radsum;

      // effective mass: rigid bodies count whole, a frozen partner is a wall
      double mi = rmass[i], mj = rmass[j];
      if (rigid) {
        if (rigid[i] > 0.0) mi = rigid[i];
        if (rigid[j] > 0.0) mj = rigid[j];
      }
      double meff = mi * mj / (mi + mj);
      if (mask[i] & freeze) meff = mj;
      if (mask[j] & freeze) meff = mi;

      const Contact &c = crow[type[j]];

      // calculate_forces(): geometry
      const double r = sqrt(rsq);
      const double rinv = 1.0 / r;
      const double delta = radsum - r;
      const double dR = delta * Reff;
      const double nx0 = rinv * dx0, nx1 = rinv * dx1, nx2 = rinv * dx2;

      // relative velocity, its normal and tangential parts
      const double *vi = v[i], *vj = v[j];
      const double vr0 = vi[0] - vj[0], vr1 = vi[1] - vj[1], vr2 = vi[2] - vj[2];
      const double vnnr = vr0 * nx0 + vr1 * nx1 + vr2 * nx2;
      const double vt0 = vr0 - vnnr * nx0, vt1 = vr1 - vnnr * nx1, vt2 = vr2 - vnnr * nx2;

      // surface velocity from rotation: vtr = vt - (radi wi + radj wj) x n
      const double *wi = omega[i], *wj = omega[j];
      const double wr0 = radi * wi[0] + radj * wj[0];
      const double wr1 = radi * wi[1] + radj * wj[1];
      const double wr2 = radi * wi[2] + radj * wj[2];
      const double vtr0 = vt0 - (wr1 * nx2 - wr2 * nx1);
      const double vtr1 = vt1 - (wr2 * nx0 - wr0 * nx2);
      const double vtr2 = vt2 - (wr0 * nx1 - wr1 * nx0);

      // hertz/material: contact radius, elastic normal force
      const double a = sqrt(dR);
      const double Fnormal = c.kn * a * delta;

      // coeff_restitution (Tsuji form): damp sqrt(meff Fn / delta) vn
      double sqrt1;
      if (delta > 0.0) {
        const double s = meff * Fnormal / delta;
        sqrt1 = (0.0 > s) ? 0.0 : s;    // MAX(0.0, s)
      } else
        sqrt1 = 0.0;
      const double damp_prefactor = c.damp * sqrt(sqrt1);
      const double Fdamp = -damp_prefactor * vnnr;
      const double Fntot = Fnormal + Fdamp;

      // mindlin, xt = 1 (damp = 1.0 * prefactor is the prefactor)
      const double damp = damp_prefactor;
      const double Fscrit = fabs(Fntot) * c.mu;
      const double k_scaled = c.kt * a;
      double h0 = history[0], h1 = history[1], h2 = history[2];

      if (history_update) {
        // rotate the displacement into the tangent plane, keep its length
        const double rsht = h0 * nx0 + h1 * nx1 + h2 * nx2;
        if ((fabs(rsht) * k_scaled) > (EPSILON * Fscrit)) {
          const double shrmag = sqrt(h0 * h0 + h1 * h1 + h2 * h2);
          h0 = h0 - rsht * nx0;
          h1 = h1 - rsht * nx1;
          h2 = h2 - rsht * nx2;
          const double prjmag = sqrt(h0 * h0 + h1 * h1 + h2 * h2);
          const double scale = (prjmag > 0) ? shrmag / prjmag : 0;
          h0 = scale * h0;
          h1 = scale * h1;
          h2 = scale * h2;
        }
        h0 = h0 + dt * vtr0;
        h1 = h1 + dt * vtr1;
        h2 = h2 + dt * vtr2;
      }

      // fs = -damp vtr - k_scaled xi
      double fs0 = -damp * vtr0 - k_scaled * h0;
      double fs1 = -damp * vtr1 - k_scaled * h1;
      double fs2 = -damp * vtr2 - k_scaled * h2;

      // Coulomb: cap fs at mu |Fn|, set the displacement to match
      const double magfs = sqrt(fs0 * fs0 + fs1 * fs1 + fs2 * fs2);
      if (magfs > Fscrit) {
        const double shrmag = sqrt(h0 * h0 + h1 * h1 + h2 * h2);
        if (shrmag != 0.0) {
          const double magfs_inv = 1.0 / magfs;
          const double ratio = Fscrit * magfs_inv;
          const double kinv = -1.0 / k_scaled;
          h0 = (ratio * fs0 + damp * vtr0) * kinv;
          h1 = (ratio * fs1 + damp * vtr1) * kinv;
          h2 = (ratio * fs2 + damp * vtr2) * kinv;
          fs0 = ratio * fs0;
          fs1 = ratio * fs1;
          fs2 = ratio * fs2;
        } else
          fs0 = fs1 = fs2 = 0.0;
      }
      history[0] = h0;
      history[1] = h1;
      history[2] = h2;

      // forces = Fntot n + fs; torques = -(n x fs) (r - delta/2) on each
      double fx = Fntot * nx0 + fs0;
      double fy = Fntot * nx1 + fs1;
      double fz = Fntot * nx2 + fs2;
      const double t0 = -(nx1 * fs2 - nx2 * fs1);
      const double t1 = -(nx2 * fs0 - nx0 * fs2);
      const double t2 = -(nx0 * fs1 - nx1 * fs0);
      const double di = radi - 0.5 * delta, dj = radj - 0.5 * delta;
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

      f[i][0] += fx;
      f[i][1] += fy;
      f[i][2] += fz;
      torque[i][0] += ti0;
      torque[i][1] += ti1;
      torque[i][2] += ti2;
      if (newton_pair || j < nlocal) {
        f[j][0] -= fx;
        f[j][1] -= fy;
        f[j][2] -= fz;
        torque[j][0] += tj0;
        torque[j][1] += tj1;
        torque[j][2] += tj2;
      }

      if (evflag) ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fx, fy, fz, dx0, dx1, dx2);
    }
  }
}
