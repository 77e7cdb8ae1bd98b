/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// The intruder of inputs/intruder.in (the deck's own commands): a shell of
// 1 mm spheres that is, for fix rigid, the paper's solid cylinder.

#include "lammps_fixture.h"

#include <cmath>

namespace {

constexpr double R = 0.0375, H = 0.052, M = 0.255, A = 0.001;
constexpr double CX = R, CY = 0.0265, CZ = 0.1;
const double IAX = M * R * R / 2, ICR = M * (3 * R * R + H * H) / 12;

class BodyTest : public LammpsTest {
 protected:
  void build(double lx = 0.0, double ly = 0.0, const std::string &body_gravity = "none")
  {
    const std::string dir = scratch();
    cmds({"units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
          "comm_modify vel yes", "region box block 0 0.15 0 0.053 0 0.2 units box",
          "create_box 2 box",
          "pair_style granular",
          "pair_coeff * * hertz/material 5e6 0.1 0.2857 tangential mindlin NULL 1.0 0.5 damping coeff_restitution",
          "neigh_modify exclude type 2 2", "variable R equal 0.0375", "variable h equal 0.052",
          "variable M equal 0.255", "variable a equal 0.001", "variable cx equal 0.0375",
          "variable cy equal 0.0265", "variable cz equal 0.1", "variable out string " + dir,
          "variable Lx string " + std::to_string(lx), "variable Ly string " + std::to_string(ly),
          "variable body_gravity string " + body_gravity,
          "include " HELESHAW_INPUTS "/intruder.in", "timestep 1e-6",
          "compute_modify thermo_temp extra/dof 0",
          "compute intr intruder intruder/wall wall xlo axis y",
          "thermo_style custom step c_intr[1] f_body[1][1] f_body[1][2] f_body[1][3]"});
  }
};

TEST_F(BodyTest, ShellIsASmallFractionOfTheLattice)
{
  build();
  const double n = evaluate("count(intruder)");
  const double full = M_PI * (R - A / 2) * (R - A / 2) * H / (A * A * A);
  EXPECT_GT(n, 11000);    // doc/scene.md: about 12,500 for a one-site shell
  EXPECT_LT(n, 13000);
  EXPECT_LT(n / full, 0.06);    // against ~230,000 for the full lattice
}

TEST_F(BodyTest, MassAndCentreAreTheCylinders)
{
  build();
  cmd("run 0");
  // sums of 12,000 equal masses: 1e-12 relative is round-off
  EXPECT_NEAR(evaluate("mass(intruder)"), M, 1e-12 * M);
  // fix rigid's centre of mass is the one given, the atoms' is the same by symmetry
  EXPECT_NEAR(evaluate("f_body[1][1]"), CX, 1e-12);
  EXPECT_NEAR(evaluate("f_body[1][2]"), CY, 1e-12);
  EXPECT_NEAR(evaluate("f_body[1][3]"), CZ, 1e-12);
  EXPECT_NEAR(evaluate("xcm(intruder,x)"), CX, 1e-12);
  EXPECT_NEAR(evaluate("xcm(intruder,y)"), CY, 1e-12);
  EXPECT_NEAR(evaluate("xcm(intruder,z)"), CZ, 1e-12);
}

// fix rigid moves the atoms with omega = I^-1 L; with L given in the infile,
// the atoms' angular velocity tells the inertia fix rigid uses.
TEST_F(BodyTest, InertiaAboutTheAxisIsTheSolidCylinders)
{
  build(0.0, 1.0e-4);
  cmd("run 0");
  EXPECT_NEAR(evaluate("c_intr[10]"), 1.0e-4 / IAX, 1e-9 * 1.0e-4 / IAX);
  EXPECT_NEAR(evaluate("omega(intruder,y)"), 1.0e-4 / IAX, 1e-9 * 1.0e-4 / IAX);
}

TEST_F(BodyTest, InertiaAcrossTheAxisIsTheSolidCylinders)
{
  build(1.0e-4, 0.0);
  cmd("run 0");
  EXPECT_NEAR(evaluate("omega(intruder,x)"), 1.0e-4 / ICR, 1e-9 * 1.0e-4 / ICR);
}

TEST_F(BodyTest, SideTouchesTheWallAndEndsFitTheGap)
{
  build();
  cmd("run 0");
  EXPECT_NEAR(evaluate("c_intr[11]"), 0.0, 1e-12);    // measured radius: zero gap
  auto x = gather("x", 3);
  auto r = gather("radius", 1);
  double xmin = 1, ylo = 1, yhi = -1;
  for (size_t i = 0; i < r.size(); i++) {
    xmin = std::min(xmin, x[3 * i] - r[i]);
    ylo = std::min(ylo, x[3 * i + 1] - r[i]);
    yhi = std::max(yhi, x[3 * i + 1] + r[i]);
  }
  EXPECT_NEAR(xmin, 0.0, 1e-12);    // touching x = 0, no overlap
  EXPECT_NEAR(ylo, CY - H / 2, 1e-12);
  EXPECT_NEAR(yhi, CY + H / 2, 1e-12);
}

// fix dem/guard's energy counts the body as fix rigid moves it: rotation with
// the solid cylinder's inertia (the shell's atoms alone carry about twice it),
// L^2 / (2 I), and its weight at its centre of mass.
TEST_F(BodyTest, GuardCountsTheBodyWithItsOwnInertia)
{
  build(0.0, 1.0e-4);
  cmds({"fix gravity all gravity 9.81 vector 0 0 -1", "fix guard all dem/guard 1 overlap 0.9 energy 1", "run 0"});
  const double rotation = 1.0e-4 * 1.0e-4 / (2 * IAX);
  // the weight term, 0.25 J, is exact to round-off (1e-16 relative)
  EXPECT_NEAR(evaluate("f_guard[3]") - M * 9.81 * CZ, rotation, 1e-9 * rotation);
}

// Gravity acts on the atoms (their masses add up to M) and fix rigid divides
// by its own M: a mismatch shows as a wrong acceleration (3e-4 g seen in a prototype).
TEST_F(BodyTest, FallsWithGravity)
{
  build();
  cmds({"fix gravity all gravity 9.81 vector 0 0 -1", "thermo 5000", "run 5000"});
  const double t = 5000 * 1e-6;
  EXPECT_NEAR(evaluate("c_intr[8]"), -9.81 * t, 9.81 * 1e-6);
  EXPECT_NEAR(evaluate("c_intr[5]"), 0.5 * 9.81 * t * t, 9.81 * 1e-6 * t);
}

// in.release's way: fix gravity on the grains only (here: none), the body's
// weight M g at its centre through fix rigid's gravity keyword (intruder.in's
// body_gravity). The same fall as above, and compute intruder/wall's force of
// the grains (total force minus walls minus gravity) stays zero in free fall:
// the per-atom forces now hold no gravity, and the compute subtracts none.
TEST_F(BodyTest, FallsWithGravityAtItsCentre)
{
  build(0.0, 0.0, "gravity");
  cmds({"group grains type 1", "fix gravity grains gravity 9.81 vector 0 0 -1", "thermo 5000",
        "run 5000"});
  const double t = 5000 * 1e-6;
  EXPECT_NEAR(evaluate("c_intr[8]"), -9.81 * t, 9.81 * 1e-6);
  EXPECT_NEAR(evaluate("c_intr[5]"), 0.5 * 9.81 * t * t, 9.81 * 1e-6 * t);
  // 1e-9 N against the weight 2.5 N: round-off of the sums over the shell
  for (int k = 15; k <= 17; k++) EXPECT_NEAR(evaluate("c_intr[" + std::to_string(k) + "]"), 0.0, 1e-9);
}

}    // namespace
