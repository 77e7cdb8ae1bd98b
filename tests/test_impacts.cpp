/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// Verification of the contact model at the project's timestep rule
// (inputs/material.in, included as the decks include it): single impacts of
// the smallest grain (the shortest contact the rule is built on) against
// another grain, against the rigid intruder and against each wall of the cell.
// - restitution: outgoing / incoming normal speed within 2 % of e (the issue's
//   target) for e = 0.05-0.95 and E = 5 MPa-50 GPa;
// - duration: for e near 1, within 5 % of Hertz theory;
// - friction: tangential impulse <= mu x normal impulse, and equal to it
//   when the grain slides through the whole contact.

#include "lammps_fixture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace {

constexpr double RG = 1.0e-3;      // grain radius: the smallest (rlo)
constexpr double RHO = 14.0;       // grain density (paper)
constexpr double NU = 2.0 / 7.0;
constexpr double V = 1.0;          // impact speed = the rule's vimpact
constexpr double YSITE = 0.5e-3;   // the shell's rows sit at y = +-0.5 mm, +-1.5 mm, ...
constexpr double RSITE = 0.5e-3;   // radius of the shell's spheres (a / 2)

enum class Target { Grain, Intruder, WallX, WallY, WallZ };

const char *name_of(Target t)
{
  switch (t) {
    case Target::Grain: return "grain";
    case Target::Intruder: return "intruder";
    case Target::WallX: return "wallx";
    case Target::WallY: return "wally";
    default: return "wallz";
  }
}

class ImpactTest : public LammpsTest {
 protected:
  // the intruder (as in.release builds it): centre, radius, height, mass
  const double CX = 0.0, CY = 0.0, CZ = 0.0, R = 0.0375, H = 0.052, M = 0.255;

  // The scene: the project's material and timestep for E, e, mu; one grain
  // (atom 1, type 1) just off the target, moving at it with normal speed V
  // and tangential speed vt. The target's contact normal is +z for the
  // intruder (its top lattice site) and the walls' own axis; -x for a grain.
  void scene(Target target, double E, double e, double mu, double vt = 0.0)
  {
    cmds({"variable E index " + num(E), "variable e index " + num(e), "variable mu index " + num(mu),
          "include " HELESHAW_INPUTS "/material.in", "units si", "atom_style sphere",
          "boundary f f f", "atom_modify map array", "comm_modify vel yes",
          "region box block -0.06 0.06 -0.06 0.06 -0.06 0.06 units box", "create_box 2 box",
          "pair_style granular", "pair_coeff * * ${contact}", "neighbor 0.0005 bin",
          "neigh_modify delay 0 every 1 check yes exclude type 2 2"});
    // initial clearance: a tenth of a contact time at V
    gap = 0.1 * V * evaluate("v_t_hertz");
    const double d = RG + gap;
    switch (target) {
      case Target::Grain:
        // the other grain at the origin; ours comes from -x
        cmds({"create_atoms 1 single " + num(-2 * RG - gap) + " 0 0 units box",
              "create_atoms 1 single 0 0 0 units box"});
        break;
      case Target::Intruder:
        // onto the top site of the shell, straight down its lattice column
        cmds({"create_atoms 1 single 0 " + num(CY + YSITE) + " " + num(CZ + R + d) + " units box"});
        break;
      case Target::WallX:
        cmds({"create_atoms 1 single " + num(d) + " 0.01 0.01 units box",
              "fix wall all wall/gran granular ${contact} xplane 0 NULL"});
        break;
      case Target::WallY:
        cmds({"create_atoms 1 single 0.01 " + num(d) + " 0.01 units box",
              "fix wall all wall/gran granular ${contact} yplane 0 NULL"});
        break;
      case Target::WallZ:
        cmds({"create_atoms 1 single 0.01 0.01 " + num(d) + " units box",
              "fix wall all wall/gran granular ${contact} zplane 0 NULL"});
        break;
    }
    cmds({"group grains type 1", "set group grains diameter " + num(2 * RG),
          "set group grains density " + num(RHO), "velocity all set 0 0 0"});
    if (target == Target::Intruder) {
      const std::string dir = scratch();
      cmds({"variable R equal " + num(R), "variable h equal " + num(H), "variable M equal " + num(M),
            "variable a equal 0.001", "variable cx equal " + num(CX), "variable cy equal " + num(CY),
            "variable cz equal " + num(CZ), "variable out string " + dir,
            "include " HELESHAW_INPUTS "/intruder.in",
            // fix rigid takes 6 dof from each finite-size sphere: keep temp out of thermo
            "thermo_style custom step"});
    }
    // normal speed V towards the target, tangential vt along y (x for walls in y)
    switch (target) {
      case Target::Grain: cmd("set atom 1 vx " + num(V) + " vy " + num(vt)); break;
      case Target::Intruder: cmd("set atom 1 vz " + num(-V) + " vx " + num(vt)); break;
      case Target::WallX: cmd("set atom 1 vx " + num(-V) + " vy " + num(vt)); break;
      case Target::WallY: cmd("set atom 1 vy " + num(-V) + " vx " + num(vt)); break;
      case Target::WallZ: cmd("set atom 1 vz " + num(-V) + " vx " + num(vt)); break;
    }
    cmds({"fix integrate grains nve/sphere", "timestep ${dt}"});
    dt = evaluate("v_dt");
    thertz = evaluate("v_t_hertz");
    cmd("run 0 post no");
  }

  // the grain's velocity and the target's (the other grain or the body's
  // centre of mass; zero for a wall)
  void velocities(double vg[3], double vtgt[3])
  {
    vg[0] = evaluate("vx[1]");
    vg[1] = evaluate("vy[1]");
    vg[2] = evaluate("vz[1]");
    vtgt[0] = vtgt[1] = vtgt[2] = 0.0;
    if (target_ == Target::Grain) {
      vtgt[0] = evaluate("vx[2]");
      vtgt[1] = evaluate("vy[2]");
      vtgt[2] = evaluate("vz[2]");
    } else if (target_ == Target::Intruder) {
      vtgt[0] = evaluate("vcm(intruder,x)");
      vtgt[1] = evaluate("vcm(intruder,y)");
      vtgt[2] = evaluate("vcm(intruder,z)");
    }
  }

  // from the centre of the sphere the grain hits (the other grain; the top
  // site of the shell column it falls on: x = 0, y = YSITE, z = R - a/2) to
  // the grain's centre
  void offset(double d[3])
  {
    if (target_ == Target::Grain) {
      d[0] = evaluate("x[1]-x[2]");
      d[1] = evaluate("y[1]-y[2]");
      d[2] = evaluate("z[1]-z[2]");
    } else {
      d[0] = evaluate("x[1]-xcm(intruder,x)");
      d[1] = evaluate("y[1]-xcm(intruder,y)") - YSITE;
      d[2] = evaluate("z[1]-xcm(intruder,z)") - (R - RSITE);
    }
  }
  bool hits_a_sphere() const { return target_ == Target::Grain || target_ == Target::Intruder; }
  static double length(const double d[3]) { return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]); }

  // the unit normal from the target to the grain, now
  void normal(double n[3])
  {
    n[0] = n[1] = n[2] = 0.0;
    if (hits_a_sphere()) {
      offset(n);
      const double len = length(n);
      for (int k = 0; k < 3; ++k) n[k] /= len;
    } else
      n[target_ == Target::WallX ? 0 : (target_ == Target::WallY ? 1 : 2)] = 1.0;
  }

  // the grain's surface distance to the target (negative: overlap)
  double separation()
  {
    if (hits_a_sphere()) {
      double d[3];
      offset(d);
      return length(d) - RG - (target_ == Target::Grain ? RG : RSITE);
    }
    switch (target_) {
      case Target::WallX: return evaluate("x[1]") - RG;
      case Target::WallY: return evaluate("y[1]") - RG;
      default: return evaluate("z[1]") - RG;
    }
  }

  struct Outcome {
    double restitution;    // -(relative normal velocity after) / (before)
    double duration;       // s, zero crossings of the separation interpolated
    double jn, jt;         // net normal and tangential impulse on the grain (N s)
    double jn_abs;         // sum over steps of |normal force| dt (N s)
    double worst_ratio;    // max over steps of |Ft| / (mu |Fn|)
  };

  // run step by step until the grain has left the contact
  Outcome collide(Target target, double E, double e, double mu, double vt = 0.0)
  {
    target_ = target;
    scene(target, E, e, mu, vt);
    double n[3], vg0[3], vt0[3];
    normal(n);
    velocities(vg0, vt0);
    const double mgrain = evaluate("mass[1]");
    double prev = separation(), t_in = -1.0, t_out = -1.0, jn_abs = 0.0, worst = 0.0;
    double jt_steps[3] = {0.0, 0.0, 0.0};
    const int nmax = static_cast<int>(std::ceil((gap / V + 3.0 * thertz) / dt)) + 10;
    for (int step = 1; step <= nmax && t_out < 0.0; ++step) {
      cmd("run 1 pre no post no");
      const double s = separation();
      // the contact force on the grain this step (its only force)
      double f[3] = {evaluate("fx[1]"), evaluate("fy[1]"), evaluate("fz[1]")}, nn[3];
      normal(nn);
      const double fn = f[0] * nn[0] + f[1] * nn[1] + f[2] * nn[2];
      double ft2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        ft2 += (f[k] - fn * nn[k]) * (f[k] - fn * nn[k]);
        jt_steps[k] += (f[k] - fn * nn[k]) * dt;
      }
      jn_abs += std::fabs(fn) * dt;
      if (std::fabs(fn) > 0.0) worst = std::max(worst, std::sqrt(ft2) / (mu * std::fabs(fn)));
      if (t_in < 0.0 && s < 0.0) t_in = dt * (step - 1 + prev / (prev - s));
      if (t_in >= 0.0 && s >= 0.0) t_out = dt * (step - 1 + prev / (prev - s));
      prev = s;
    }
    EXPECT_GT(t_out, 0.0) << "the grain did not leave the contact within " << nmax << " steps";
    // a few more steps clear of the contact's neighbour-list skin: nothing changes
    cmd("run 5 pre no post no");
    double vg1[3], vt1[3];
    velocities(vg1, vt1);
    Outcome o{};
    double vrel0 = 0.0, vrel1 = 0.0, jn = 0.0, j[3];
    for (int k = 0; k < 3; ++k) {
      vrel0 += (vg0[k] - vt0[k]) * n[k];
      vrel1 += (vg1[k] - vt1[k]) * n[k];
      j[k] = mgrain * (vg1[k] - vg0[k]);
      jn += j[k] * n[k];
    }
    o.restitution = -vrel1 / vrel0;
    o.duration = t_out - t_in;
    o.jn = jn;
    // the tangential impulse summed step by step, each step's force split by
    // that step's normal (a grain-grain normal turns as the grains pass)
    o.jt = std::sqrt(jt_steps[0] * jt_steps[0] + jt_steps[1] * jt_steps[1] + jt_steps[2] * jt_steps[2]);
    o.jn_abs = jn_abs;
    o.worst_ratio = worst;
    return o;
  }

  // Hertz: t = 2.868 (m*^2 / (R* E*^2 v))^(1/5), E* = E / (2 (1 - nu^2))
  double hertz_duration(Target target, double E)
  {
    const double m = 4.0 / 3.0 * M_PI * RG * RG * RG * RHO;
    double mstar = m, rstar = RG;
    if (target == Target::Grain) {
      mstar = m / 2;
      rstar = RG / 2;
    } else if (target == Target::Intruder) {
      mstar = m * M / (m + M);
      rstar = RG * RSITE / (RG + RSITE);
    }
    const double estar = E / (2 * (1 - NU * NU));
    return 2.868 * std::pow(mstar * mstar / (rstar * estar * estar * V), 0.2);
  }

  Target target_ = Target::Grain;
  double dt = 0.0, thertz = 0.0, gap = 0.0;
};

// --- restitution over e and E, for every kind of contact ---------------------

// test names: target, log10 E, 100 e or 100 mu
std::string exponent(double E)
{
  return std::to_string(static_cast<int>(std::lround(std::log10(E))));
}
std::string percent(double x)
{
  return std::to_string(static_cast<int>(std::lround(100 * x)));
}

class Restitution : public ImpactTest,
                    public ::testing::WithParamInterface<std::tuple<Target, double, double>> {
  void SetUp() override { ImpactTest::SetUp(); }
};

TEST_P(Restitution, WithinTwoPercentOfE)
{
  const auto [target, E, e] = GetParam();
  const Outcome o = collide(target, E, e, 0.5);
  // 2 %: the target, and the bound the rule's e_tol (0.02) is set for
  EXPECT_NEAR(o.restitution, e, 0.02 * e) << name_of(target) << " E " << E << " e " << e << " dt " << dt;
}

std::string restitution_name(const ::testing::TestParamInfo<std::tuple<Target, double, double>> &info)
{
  return std::string(name_of(std::get<0>(info.param))) + "_E" + exponent(std::get<1>(info.param)) + "_e" +
      percent(std::get<2>(info.param));
}

INSTANTIATE_TEST_SUITE_P(
    Impacts, Restitution,
    ::testing::Combine(::testing::Values(Target::Grain, Target::Intruder, Target::WallX, Target::WallY,
                                         Target::WallZ),
                       ::testing::Values(5e6, 5e8, 5e10),
                       ::testing::Values(0.05, 0.1, 0.3, 0.5, 0.7, 0.95)),
    restitution_name);

// --- contact duration against Hertz, e near 1 -------------------------------

class Duration : public ImpactTest, public ::testing::WithParamInterface<std::tuple<Target, double>> {
  void SetUp() override { ImpactTest::SetUp(); }
};

TEST_P(Duration, WithinFivePercentOfHertz)
{
  const auto [target, E] = GetParam();
  const Outcome o = collide(target, E, 0.95, 0.5);
  const double th = hertz_duration(target, E);
  // 5 %: the target; at e = 0.95 the dashpot lengthens the contact by
  // well under 1 % (damping ratio 0.016), the rest is the step's resolution
  EXPECT_NEAR(o.duration, th, 0.05 * th) << name_of(target) << " E " << E << " dt " << dt;
}

std::string duration_name(const ::testing::TestParamInfo<std::tuple<Target, double>> &info)
{
  return std::string(name_of(std::get<0>(info.param))) + "_E" + exponent(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Impacts, Duration,
                         ::testing::Combine(::testing::Values(Target::Grain, Target::Intruder, Target::WallZ),
                                            ::testing::Values(5e6, 5e8, 5e10)),
                         duration_name);

// --- the Coulomb limit in oblique impacts -----------------------------------

class Coulomb : public ImpactTest, public ::testing::WithParamInterface<std::tuple<Target, double>> {
  void SetUp() override { ImpactTest::SetUp(); }
};

TEST_P(Coulomb, TangentialForceBoundedByMuTimesNormal)
{
  const auto [target, mu] = GetParam();
  // grazing: tangential speed 10x the normal one, so the grain slides all along
  // (sticking needs mu (1 + e) >= vt / (3.5 vn) for a sphere on a plane)
  const Outcome o = collide(target, 5e8, 0.5, mu, 10.0 * V);
  // Coulomb's law step by step: |Ft| <= mu |Fn|, to 1e-6: the intruder's
  // normal is taken from its centre of mass, blind to the body turning by
  // ~1e-7 rad during the contact
  EXPECT_LE(o.worst_ratio, 1.0 + 1e-6) << name_of(target) << " mu " << mu;
  // so the tangential impulse is bounded by mu times the integral of |Fn|,
  // and comes close to it when the grain slides throughout: within 10 %
  // (measured 4.5 % short at mu = 0.05, 0.6 % at 0.9: the stick phase at the
  // onset, while the tangential spring loads, carries less than mu |Fn|)
  EXPECT_LE(o.jt, mu * o.jn_abs * (1 + 1e-6)) << name_of(target) << " mu " << mu;
  EXPECT_GE(o.jt, 0.90 * mu * o.jn_abs) << name_of(target) << " mu " << mu;
  // Against the net normal impulse the bound holds only up to the attractive
  // tail of the damped normal force (coeff_restitution without limit_damping):
  // measured up to 7.4 % over at e = 0.5 (grain-grain, mu = 0.25); allow 10 %.
  EXPECT_LE(o.jt, 1.10 * mu * o.jn) << name_of(target) << " mu " << mu;
  std::printf("[ coulomb  ] %s mu %.2f: Jt / (mu Jn) = %.4f, Jt / (mu int|Fn|) = %.4f\n", name_of(target),
              mu, o.jt / (mu * o.jn), o.jt / (mu * o.jn_abs));
}

std::string coulomb_name(const ::testing::TestParamInfo<std::tuple<Target, double>> &info)
{
  return std::string(name_of(std::get<0>(info.param))) + "_mu" + percent(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(
    Impacts, Coulomb,
    ::testing::Combine(::testing::Values(Target::Grain, Target::Intruder, Target::WallX, Target::WallY,
                                         Target::WallZ),
                       ::testing::Values(0.05, 0.25, 0.5, 0.9)),
    coulomb_name);

}    // namespace
