/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The decks' contact law, once: GranularModel::calculate_forces() of
   LAMMPS 4Feb2025 with hertz/material, coeff_restitution (Tsuji form) and
   tangential mindlin (xt = 1), no rolling, twisting or heat. pair
   granular/hertz/mindlin runs it over lanes of particle contacts, fix
   wall/cell over wall contacts; both are bitwise equal to the stock
   styles (tests/test_pair_hertz_mindlin.cpp, tests/test_wall_cell.cpp).

   HertzMindlinLaw::unsupported() says why a GranularModel is not this law,
   constants() reads its constants as the sub-models hold them, and
   contact_force() is the law for one touching contact, statement by
   statement in the stock order. Its branches (damping's guard, the frame
   update, the Coulomb cap) are selects, so the pair's loop over lanes
   vectorises: IEEE sqrt and divide round alike in vector and scalar
   registers, and the value a select keeps is the one the stock branch
   computes. Callers compile it with -ffp-contract=off (no fused
   multiply-add: LAMMPS has none) and -fno-math-errno (inline sqrt).
------------------------------------------------------------------------- */

#ifndef HELESHAW_HERTZ_MINDLIN_LAW_H
#define HELESHAW_HERTZ_MINDLIN_LAW_H

#include <cmath>
#include <string>

namespace LAMMPS_NS {
class Error;
namespace Granular_NS {
  class GranularModel;
}

class HertzMindlinLaw {
 public:
  // the constants of one model, bitwise as its sub-models hold them
  struct Constants {
    double kn;      // Hertz stiffness: Fn = kn a delta, a = sqrt(delta Reff)
    double damp;    // coeff_restitution prefactor: Fdamp = -damp sqrt(meff Fn / delta) vn
    double kt;      // Mindlin stiffness: Ft = -kt a xi
    double mu;      // Coulomb friction
  };
  enum Partner { PARTICLE, WALL };

  // why model m is not this law ("" if it is)
  static std::string unsupported(Granular_NS::GranularModel *m);
  // m's constants for a contact with a particle or with a wall (the Mindlin
  // stiffness mixes differently); error: where a probe that disagrees stops
  static Constants constants(Granular_NS::GranularModel *m, Partner partner, Error *error);

  // the elastic energy a contact of overlap delta stores: the work of the
  // Hertz force kn sqrt(delta Reff) delta from 0 to delta, (2/5) Fn delta
  static inline double elastic_energy(double kn, double delta, double Reff)
  {
    return 0.4 * kn * sqrt(delta * Reff) * delta * delta;
  }

  // the frame-update threshold of gran_sub_mod_tangential.cpp
  static constexpr double EPSILON = 1e-10;

  /* one touching contact (rsq < radsum^2): dx = xi - xj (a wall: along its
     normal only), rsq = |dx|^2, Reff (a wall: radi), meff, vr = vi - vj,
     wr = radi wi + radj wj, the Mindlin displacement h (updated in place
     when update != 0, i.e. not in setup). Out: f, the force on i; t =
     -(n x fs), the torque on i per unit lever arm; delta, the overlap. */
  static inline __attribute__((always_inline)) void contact_force(
      double dx0, double dx1, double dx2, double rsq, double radsum, double Reff, double meff, double vr0,
      double vr1, double vr2, double wr0, double wr1, double wr2, double kn, double dampc, double kt, double mu,
      double dt, double update, double &h0_io, double &h1_io, double &h2_io, double &f0, double &f1,
      double &f2, double &t0, double &t1, double &t2, double &delta_out)
  {
    // calculate_forces(): geometry
    const double r = sqrt(rsq);
    const double rinv = 1.0 / r;
    const double delta = radsum - r;
    const double dR = delta * Reff;
    const double nx0 = rinv * dx0, nx1 = rinv * dx1, nx2 = rinv * dx2;

    // relative velocity, its normal and tangential parts
    const double vnnr = vr0 * nx0 + vr1 * nx1 + vr2 * nx2;
    const double vt0 = vr0 - vnnr * nx0, vt1 = vr1 - vnnr * nx1, vt2 = vr2 - vnnr * nx2;

    // surface velocity from rotation: vtr = vt - wr x n
    const double vtr0 = vt0 - (wr1 * nx2 - wr2 * nx1);
    const double vtr1 = vt1 - (wr2 * nx0 - wr0 * nx2);
    const double vtr2 = vt2 - (wr0 * nx1 - wr1 * nx0);

    // hertz/material: contact radius, elastic normal force
    const double a = sqrt(dR);
    const double Fnormal = kn * a * delta;

    // coeff_restitution (GranSubModDampingTsuji::calculate_forces):
    // damp sqrt(meff Fn / delta) vn; sqrt1 = delta > 0 ? MAX(0.0, s) : 0.0
    const double s = meff * Fnormal / delta;
    const double sqrt1 = (delta > 0.0) & !(0.0 > s) ? s : 0.0;
    const double damp = dampc * sqrt(sqrt1);    // mindlin's damp: xt = 1
    const double Fdamp = -damp * vnnr;
    const double Fntot = Fnormal + Fdamp;

    // mindlin: Fscrit = Fncrit mu, Fncrit = |Fntot| (set_fncrit)
    const double Fscrit = fabs(Fntot) * mu;
    const double k_scaled = kt * a;
    double h0 = h0_io, h1 = h1_io, h2 = h2_io;

    // (update: not in setup) rotate the displacement into the tangent
    // plane keeping its length, then add this step's slip; every candidate
    // value is computed, then chosen (unused ones may be inf or NaN)
    const double rsht = h0 * nx0 + h1 * nx1 + h2 * nx2;
    const bool frame = (fabs(rsht) * k_scaled) > (EPSILON * Fscrit);
    const double shrmag = sqrt(h0 * h0 + h1 * h1 + h2 * h2);
    const double p0 = h0 - rsht * nx0, p1 = h1 - rsht * nx1, p2 = h2 - rsht * nx2;
    const double prjmag = sqrt(p0 * p0 + p1 * p1 + p2 * p2);
    const double ratio_p = shrmag / prjmag;
    const double scale = (prjmag > 0) ? ratio_p : 0;
    const double sp0 = scale * p0, sp1 = scale * p1, sp2 = scale * p2;
    const double q0 = frame ? sp0 : h0, q1 = frame ? sp1 : h1, q2 = frame ? sp2 : h2;
    const double u0 = q0 + dt * vtr0, u1 = q1 + dt * vtr1, u2 = q2 + dt * vtr2;
    h0 = (update != 0.0) ? u0 : h0;
    h1 = (update != 0.0) ? u1 : h1;
    h2 = (update != 0.0) ? u2 : h2;

    // fs = -damp vtr - k_scaled xi
    const double fs0 = -damp * vtr0 - k_scaled * h0;
    const double fs1 = -damp * vtr1 - k_scaled * h1;
    const double fs2 = -damp * vtr2 - k_scaled * h2;

    // Coulomb: cap fs at mu |Fn| and set the displacement to match (a zero
    // displacement: no tangential force at all)
    const double magfs = sqrt(fs0 * fs0 + fs1 * fs1 + fs2 * fs2);
    const bool cap = magfs > Fscrit;
    const bool moved = sqrt(h0 * h0 + h1 * h1 + h2 * h2) != 0.0;
    const double magfs_inv = 1.0 / magfs;
    const double ratio = Fscrit * magfs_inv;
    const double kinv = -1.0 / k_scaled;
    const double c0 = ratio * fs0, c1 = ratio * fs1, c2 = ratio * fs2;
    const bool slide = cap & moved;
    const double e0 = (c0 + damp * vtr0) * kinv, e1 = (c1 + damp * vtr1) * kinv;
    const double e2 = (c2 + damp * vtr2) * kinv;
    h0_io = slide ? e0 : h0;
    h1_io = slide ? e1 : h1;
    h2_io = slide ? e2 : h2;
    const double g0 = slide ? c0 : (cap ? 0.0 : fs0);
    const double g1 = slide ? c1 : (cap ? 0.0 : fs1);
    const double g2 = slide ? c2 : (cap ? 0.0 : fs2);

    // forces = Fntot n + fs; torques = -(n x fs) times the lever arm
    f0 = Fntot * nx0 + g0;
    f1 = Fntot * nx1 + g1;
    f2 = Fntot * nx2 + g2;
    t0 = -(nx1 * g2 - nx2 * g1);
    t1 = -(nx2 * g0 - nx0 * g2);
    t2 = -(nx0 * g1 - nx1 * g0);
    delta_out = delta;
  }
};

}    // namespace LAMMPS_NS

#endif
