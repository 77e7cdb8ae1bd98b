/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   fix ID group rigid/single keyword value ...

   LAMMPS's fix rigid with bodystyle single: the group's atoms are one rigid
   body; every keyword of fix rigid (infile, force, torque, gravity, ...) is
   accepted and means the same. Only the three per-atom loops of each step
   differ: fix rigid's set_xv(), set_v() and compute_forces_and_torques()
   walk all local atoms, look up each one's body and re-read the body's
   axes, velocities and centre from memory for every atom (the compiler
   cannot keep them in registers across the stores into x and v). Here the
   body's atoms are listed once per reneighboring (in index order, so sums
   are taken in fix rigid's order), the body's values are loaded once per
   step, and the extended-particle pass is folded into the same loop. The
   arithmetic is fix rigid's, operation for operation (compiled without
   floating-point contraction), so positions, velocities, forces and torques
   are bitwise those of fix rigid single (tests/test_rigid_single.cpp),
   with one correction: with the gravity keyword, a run's first step also
   feels the body's weight (setup(), below), which fix rigid leaves out.

   The specialised loops apply to 3d orthogonal boxes whose atoms are
   spheres or points (atom_style sphere); on steps that tally the virial,
   and in any other case, fix rigid's own loops run. extract("fast") says
   which (1: specialised).
------------------------------------------------------------------------- */

#include "fix_rigid_single.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "math_extra.h"
#include "neighbor.h"
#include "rigid_const.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace RigidConst;

namespace {
// fix rigid's arguments with bodystyle single inserted after the style
std::vector<char *> with_single(LAMMPS *lmp, int narg, char **arg)
{
  static char single[] = "single";
  if (narg < 3) lmp->error->all(FLERR, "Illegal fix rigid/single command: fix ID group rigid/single [keywords]");
  if (narg > 3) {
    for (const char *style : {"single", "molecule", "group", "custom"})
      if (strcmp(arg[3], style) == 0)
        lmp->error->all(FLERR,
                        "Fix rigid/single: the body is the whole group (fix rigid's bodystyle single); "
                        "drop '{}', or use fix rigid {} for several bodies",
                        arg[3], arg[3]);
  }
  std::vector<char *> out(arg, arg + 3);
  out.push_back(single);
  out.insert(out.end(), arg + 3, arg + narg);
  return out;
}
}    // namespace

FixRigidSingle::FixRigidSingle(LAMMPS *lmp, int narg, char **arg) :
    FixRigid(lmp, narg + 1, with_single(lmp, narg, arg).data()), fast(0), members_nlocal(-1), members_step(-1)
{
}

/* ---------------------------------------------------------------------- */

void FixRigidSingle::init()
{
  FixRigid::init();
  fast = fast_possible() ? 1 : 0;
  members_nlocal = -1;
}

bool FixRigidSingle::fast_possible() const
{
  // extended particles other than spheres take fix rigid's branches on
  // orientation, angular momentum and dipoles: not specialised
  return nbody == 1 && !triclinic && domain->dimension == 3 && !avec_ellipsoid && !avec_line &&
      !avec_tri && !atom->mu_flag;
}

void *FixRigidSingle::extract(const char *str, int &dim)
{
  dim = 0;
  if (strcmp(str, "fast") == 0) return &fast;
  return FixRigid::extract(str, dim);
}

/* ----------------------------------------------------------------------
   the body's local atoms; atoms change places only when they are
   exchanged, sorted, added or deleted, which the step number of the last
   neighbor list build and the local count reveal
------------------------------------------------------------------------- */

void FixRigidSingle::list_members()
{
  const bigint built = neighbor->lastcall;
  if (atom->nlocal == members_nlocal && built == members_step) return;
  members.clear();
  for (int i = 0; i < atom->nlocal; i++)
    if (body[i] >= 0) members.push_back(i);
  members_nlocal = atom->nlocal;
  members_step = built;
}

/* ----------------------------------------------------------------------
   fix rigid's setup sums the atoms' forces into fcm but leaves out the
   gravity keyword's weight, which compute_forces_and_torques adds on every
   later step: each run would start with half a step of weight missing
   (g dt/2 in vcm), and a run resumed from a restart file, or split in two,
   would differ from one run through. Add it here, as those steps do.
------------------------------------------------------------------------- */

void FixRigidSingle::setup(int vflag)
{
  FixRigid::setup(vflag);
  if (id_gravity) {
    fcm[0][0] += gvec[0] * masstotal[0];
    fcm[0][1] += gvec[1] * masstotal[0];
    fcm[0][2] += gvec[2] * masstotal[0];
  }
}

/* ----------------------------------------------------------------------
   fix rigid's initial_integrate(), with set_xv_fast()
------------------------------------------------------------------------- */

void FixRigidSingle::initial_integrate(int vflag)
{
  double dtfm;

  for (int ibody = 0; ibody < nbody; ibody++) {
    dtfm = dtf / masstotal[ibody];
    vcm[ibody][0] += dtfm * fcm[ibody][0] * fflag[ibody][0];
    vcm[ibody][1] += dtfm * fcm[ibody][1] * fflag[ibody][1];
    vcm[ibody][2] += dtfm * fcm[ibody][2] * fflag[ibody][2];

    xcm[ibody][0] += dtv * vcm[ibody][0];
    xcm[ibody][1] += dtv * vcm[ibody][1];
    xcm[ibody][2] += dtv * vcm[ibody][2];

    angmom[ibody][0] += dtf * torque[ibody][0] * tflag[ibody][0];
    angmom[ibody][1] += dtf * torque[ibody][1] * tflag[ibody][1];
    angmom[ibody][2] += dtf * torque[ibody][2] * tflag[ibody][2];

    MathExtra::angmom_to_omega(angmom[ibody], ex_space[ibody], ey_space[ibody], ez_space[ibody],
                               inertia[ibody], omega[ibody]);
    MathExtra::richardson(quat[ibody], angmom[ibody], omega[ibody], inertia[ibody], dtq);
    MathExtra::q_to_exyz(quat[ibody], ex_space[ibody], ey_space[ibody], ez_space[ibody]);
  }

  v_init(vflag);

  // the virial tally is fix rigid's own
  if (fast && !evflag) set_xv_fast();
  else set_xv();
}

/* ----------------------------------------------------------------------
   fix rigid's final_integrate(), with set_v_fast()
------------------------------------------------------------------------- */

void FixRigidSingle::final_integrate()
{
  double dtfm;

  if (!earlyflag) compute_forces_and_torques();
  if (domain->dimension == 2) enforce2d();

  for (int ibody = 0; ibody < nbody; ibody++) {
    dtfm = dtf / masstotal[ibody];
    vcm[ibody][0] += dtfm * fcm[ibody][0] * fflag[ibody][0];
    vcm[ibody][1] += dtfm * fcm[ibody][1] * fflag[ibody][1];
    vcm[ibody][2] += dtfm * fcm[ibody][2] * fflag[ibody][2];

    angmom[ibody][0] += dtf * torque[ibody][0] * tflag[ibody][0];
    angmom[ibody][1] += dtf * torque[ibody][1] * tflag[ibody][1];
    angmom[ibody][2] += dtf * torque[ibody][2] * tflag[ibody][2];

    MathExtra::angmom_to_omega(angmom[ibody], ex_space[ibody], ey_space[ibody], ez_space[ibody],
                               inertia[ibody], omega[ibody]);
  }

  if (fast && !evflag) set_v_fast();
  else set_v();
}

/* ----------------------------------------------------------------------
   fix rigid's p = (ex ey ez) d (MathExtra::matvec) and v = omega x p + vcm,
   operation for operation
------------------------------------------------------------------------- */

static inline void displacement_and_velocity(const double *ex, const double *ey, const double *ez,
                                             const double *w, const double *vc, const double *d,
                                             double *p, double *v)
{
  p[0] = ex[0] * d[0] + ey[0] * d[1] + ez[0] * d[2];
  p[1] = ex[1] * d[0] + ey[1] * d[1] + ez[1] * d[2];
  p[2] = ex[2] * d[0] + ey[2] * d[1] + ez[2] * d[2];
  v[0] = w[1] * p[2] - w[2] * p[1] + vc[0];
  v[1] = w[2] * p[0] - w[0] * p[2] + vc[1];
  v[2] = w[0] * p[1] - w[1] * p[0] + vc[2];
}

/* ----------------------------------------------------------------------
   fix rigid's set_xv() for one body, no virial, spheres
------------------------------------------------------------------------- */

void FixRigidSingle::set_xv_fast()
{
  list_members();
  double **x = atom->x, **v = atom->v, **omega_one = atom->omega;
  const double xprd = domain->xprd, yprd = domain->yprd, zprd = domain->zprd;
  const double ex[3] = {ex_space[0][0], ex_space[0][1], ex_space[0][2]};
  const double ey[3] = {ey_space[0][0], ey_space[0][1], ey_space[0][2]};
  const double ez[3] = {ez_space[0][0], ez_space[0][1], ez_space[0][2]};
  const double w[3] = {omega[0][0], omega[0][1], omega[0][2]};
  const double vc[3] = {vcm[0][0], vcm[0][1], vcm[0][2]};
  const double c0 = xcm[0][0], c1 = xcm[0][1], c2 = xcm[0][2];
  const bool spheres = extended;

  for (const int i : members) {
    const imageint im = xcmimage[i];
    const int xbox = (im & IMGMASK) - IMGMAX;
    const int ybox = (im >> IMGBITS & IMGMASK) - IMGMAX;
    const int zbox = (im >> IMG2BITS) - IMGMAX;

    // x = displacement from the centre of mass in the body's orientation,
    // v = vcm + omega x displacement
    double p[3];
    displacement_and_velocity(ex, ey, ez, w, vc, displace[i], p, v[i]);
    const double p0 = p[0], p1 = p[1], p2 = p[2];

    // add the centre of mass, back into the box by the atom's image
    double *xi = x[i];
    xi[0] = p0 + (c0 - xbox * xprd);
    xi[1] = p1 + (c1 - ybox * yprd);
    xi[2] = p2 + (c2 - zbox * zprd);

    if (spheres && (eflags[i] & SPHERE)) {
      omega_one[i][0] = w[0];
      omega_one[i][1] = w[1];
      omega_one[i][2] = w[2];
    }
  }
}

/* ----------------------------------------------------------------------
   fix rigid's set_v() for one body, no virial, spheres
------------------------------------------------------------------------- */

void FixRigidSingle::set_v_fast()
{
  list_members();
  double **v = atom->v, **omega_one = atom->omega;
  const double ex[3] = {ex_space[0][0], ex_space[0][1], ex_space[0][2]};
  const double ey[3] = {ey_space[0][0], ey_space[0][1], ey_space[0][2]};
  const double ez[3] = {ez_space[0][0], ez_space[0][1], ez_space[0][2]};
  const double w[3] = {omega[0][0], omega[0][1], omega[0][2]};
  const double vc[3] = {vcm[0][0], vcm[0][1], vcm[0][2]};
  const bool spheres = extended;

  for (const int i : members) {
    double p[3];
    displacement_and_velocity(ex, ey, ez, w, vc, displace[i], p, v[i]);
    if (spheres && (eflags[i] & SPHERE)) {
      omega_one[i][0] = w[0];
      omega_one[i][1] = w[1];
      omega_one[i][2] = w[2];
    }
  }
}

/* ----------------------------------------------------------------------
   fix rigid's compute_forces_and_torques() for one body: the same sums in
   the same order (atoms by index; the atoms' own torques after all forces)
------------------------------------------------------------------------- */

void FixRigidSingle::compute_forces_and_torques()
{
  if (!fast) {
    FixRigid::compute_forces_and_torques();
    return;
  }
  list_members();
  double **x = atom->x, **f = atom->f;
  const double xprd = domain->xprd, yprd = domain->yprd, zprd = domain->zprd;
  const double c0 = xcm[0][0], c1 = xcm[0][1], c2 = xcm[0][2];
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0, s5 = 0.0;

  for (const int i : members) {
    const double *fi = f[i], *xi = x[i];
    s0 += fi[0];
    s1 += fi[1];
    s2 += fi[2];

    // Domain::unmap() for an orthogonal box
    const imageint im = xcmimage[i];
    const int xbox = (im & IMGMASK) - IMGMAX;
    const int ybox = (im >> IMGBITS & IMGMASK) - IMGMAX;
    const int zbox = (im >> IMG2BITS) - IMGMAX;
    const double dx = (xi[0] + xbox * xprd) - c0;
    const double dy = (xi[1] + ybox * yprd) - c1;
    const double dz = (xi[2] + zbox * zprd) - c2;

    s3 += dy * fi[2] - dz * fi[1];
    s4 += dz * fi[0] - dx * fi[2];
    s5 += dx * fi[1] - dy * fi[0];
  }

  if (extended) {
    double **torque_one = atom->torque;
    for (const int i : members)
      if (eflags[i] & TORQUE) {
        s3 += torque_one[i][0];
        s4 += torque_one[i][1];
        s5 += torque_one[i][2];
      }
  }

  sum[0][0] = s0;
  sum[0][1] = s1;
  sum[0][2] = s2;
  sum[0][3] = s3;
  sum[0][4] = s4;
  sum[0][5] = s5;
  MPI_Allreduce(sum[0], all[0], 6 * nbody, MPI_DOUBLE, MPI_SUM, world);

  // fix rigid's Langevin terms and gravity at the centre of mass
  fcm[0][0] = all[0][0] + fflag[0][0] * langextra[0][0];
  fcm[0][1] = all[0][1] + fflag[0][1] * langextra[0][1];
  fcm[0][2] = all[0][2] + fflag[0][2] * langextra[0][2];
  torque[0][0] = all[0][3] + tflag[0][0] * langextra[0][3];
  torque[0][1] = all[0][4] + tflag[0][1] * langextra[0][4];
  torque[0][2] = all[0][5] + tflag[0][2] * langextra[0][5];
  if (id_gravity) {
    fcm[0][0] += gvec[0] * masstotal[0];
    fcm[0][1] += gvec[1] * masstotal[0];
    fcm[0][2] += gvec[2] * masstotal[0];
  }
}
