/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// fix dem/guard: the largest overlap it reports, and the stop past its bound.

#include "lammps_fixture.h"

#include <cmath>

namespace {

class GuardTest : public LammpsTest {
 protected:
  // two 1 mm grains (density 14) at the given centres in a box [0, hi]
  void two_grains(const std::string &hi, const std::string &a, const std::string &b)
  {
    cmds({"units si", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
          "region box block 0 " + hi + " units box", "create_box 1 box",
          "create_atoms 1 single " + a + " units box", "create_atoms 1 single " + b + " units box",
          "set type 1 diameter 0.002", "set type 1 density 14", "pair_style granular",
          "pair_coeff * * " + CONTACT, "fix integrate all nve/sphere"});
  }
  // centres 1.4 mm apart: overlap 0.6 mm = 0.6 r
  void pair_of_spheres()
  {
    two_grains("0.01 0 0.01 0 0.01", "0.004 0.005 0.005", "0.0054 0.005 0.005");
    cmd("timestep 1e-7");
  }
};

TEST_F(GuardTest, ReportsTheLargestOverlapBelowTheBound)
{
  pair_of_spheres();
  cmds({"fix guard all dem/guard 10 overlap 0.9", "run 0"});
  // (r1 + r2 - d) / min(r) = (2 - 1.4) / 1 to round-off of the positions
  EXPECT_NEAR(evaluate("f_guard"), 0.6, 1e-9);
  EXPECT_NEAR(evaluate("f_guard[2]"), 0.6, 1e-9);
}

TEST_F(GuardTest, StopsPastTheBoundNamingTheRemedy)
{
  pair_of_spheres();
  auto msg = error_of(lmp, {"fix guard all dem/guard 10 overlap 0.3", "run 0"});
  EXPECT_NE(msg.find("overlaps 0.6 of the smaller radius"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lower the timestep"), std::string::npos) << msg;
  // it names the pair and where it is (halfway between the centres)
  EXPECT_NE(msg.find("atoms 1 (type 1) and 2 (type 1) at (0.0047, 0.005, 0.005)"), std::string::npos) << msg;
}

// A grain flying out of a closed box (no walls: boundary f) is lost; LAMMPS
// says so only at thermo output, and write_restart then refuses naming no
// cause. The guard stops at its next check, counting and saying what to change.
TEST_F(GuardTest, StopsWhenAtomsAreLostNamingTheRemedy)
{
  two_grains("0.02 0 0.02 0 0.02", "0.005 0.01 0.01", "0.0195 0.01 0.01");
  cmds({"velocity all set 1.0 0 0 units box", "timestep 1e-5", "thermo_modify lost ignore"});
  // the second grain crosses x = 0.02 within 50 steps (0.5 mm at 1 m/s)
  auto msg = error_of(lmp, {"fix guard all dem/guard 100 overlap 0.9", "run 200"});
  EXPECT_NE(msg.find("1 of 2 atoms lost by step 100"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lower the timestep or enlarge the box"), std::string::npos) << msg;
}

// Two grains 3 cm above a floor, under gravity: energy m g z + m v^2 / 2
class EnergyGuardTest : public GuardTest {
 protected:
  void falling_grains()
  {
    two_grains("0.02 0 0.02 0 0.05", "0.005 0.01 0.03", "0.015 0.01 0.03");
    cmds({"fix floor all wall/gran granular " + CONTACT + " zplane 0 NULL",
          "fix gravity all gravity 9.81 vector 0 0 -1", "timestep 1e-6"});
  }
};

TEST_F(EnergyGuardTest, FreeFallAndABounceKeepTheEnergy)
{
  falling_grains();
  // 0.1 s: 3 cm of free fall, then bounces on the floor (e = 0.1): energy
  // only lost. Bound 0.01: 1 % of lifting the grains by one radius, 3 orders
  // of magnitude above Verlet's round-off on this fall
  cmds({"fix guard all dem/guard 100 overlap 0.9 energy 0.01", "run 100000"});
  const double m = 2 * 4.0 / 3.0 * M_PI * 1e-9 * 14;
  // the energy lost in the bounces: below m g 0.03 at the start
  EXPECT_LT(evaluate("f_guard[3]"), m * 9.81 * 0.03);
  EXPECT_GE(evaluate("f_guard[4]"), 0.0);
  EXPECT_LT(evaluate("f_guard[4]"), 0.01 * m * 9.81 * 1e-3);
}

TEST_F(EnergyGuardTest, StopsWhenEnergyIsCreated)
{
  falling_grains();
  // an upward push the guard knows nothing about: 2x the weight lifts the
  // grains, the energy rises past lifting them by one radius within ms
  const double weight = 4.0 / 3.0 * M_PI * 1e-9 * 14 * 9.81;
  auto msg = error_of(lmp, {"fix push all addforce 0 0 " + num(2 * weight),
                            "fix guard all dem/guard 100 overlap 0.9 energy 1", "run 100000"});
  EXPECT_NE(msg.find("mechanical energy (kinetic + gravitational + elastic) of group all rose by"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("lower the timestep"), std::string::npos) << msg;
  // m g r for the two grains: 2 x 5.86e-8 kg x 9.81 x 1e-3 m = 1.15e-9 J
  EXPECT_NE(msg.find("past the bound 1.151e-09 (energy 1"), std::string::npos) << msg;
}

// The elastic energy of a Hertz contact, (2/5) Fn delta = (8/15) E* sqrt(Reff)
// delta^(5/2), E* = E / (2 (1 - nu^2)) for like grains: two 1 mm grains at rest
// overlapping 0.6 mm, 5 mm above the floor of the gravity's potential.
TEST_F(GuardTest, CountsTheElasticEnergyOfAContact)
{
  pair_of_spheres();
  cmds({"fix gravity all gravity 9.81 vector 0 0 -1", "fix guard all dem/guard 10 overlap 0.9 energy 1",
        "run 0"});
  const double m = 4.0 / 3.0 * M_PI * 1e-9 * 14;
  const double estar = 5e6 / (2 * (1 - 0.2857 * 0.2857)), delta = 0.6e-3, reff = 0.5e-3;
  const double elastic = 8.0 / 15.0 * estar * std::sqrt(reff) * std::pow(delta, 2.5);
  // round-off of a sum of three terms of 1e-7 J
  EXPECT_NEAR(evaluate("f_guard[3]"), 2 * m * 9.81 * 0.005 + elastic, 1e-12 * elastic);
}

// Two grains meeting head on with an undamped contact (e = 1): at the deepest
// compression their kinetic energy is all stored in the contact, and the
// guard's energy, kinetic + gravitational + elastic, stays what it was.
TEST_F(GuardTest, AnUndampedCollisionKeepsTheEnergy)
{
  two_grains("0.01 0 0.01 0 0.01", "0.004 0.005 0.005", "0.0062 0.005 0.005");
  cmds({"pair_coeff * * hertz/material 5e6 1.0 0.2857 tangential mindlin NULL 1.0 0.5 damping coeff_restitution",
        "velocity all set 0 0 0 units box", "group left id 1", "group right id 2",
        "velocity left set 0.5 0 0 units box", "velocity right set -0.5 0 0 units box",
        "fix gravity all gravity 9.81 vector 0 0 -1", "compute ke all ke", "timestep 1e-8",
        "fix guard all dem/guard 1 overlap 0.99 energy 1", "thermo_style custom step c_ke f_guard[3]", "run 0"});
  const double e0 = evaluate("f_guard[3]"), ke0 = evaluate("c_ke");
  // the 0.2 mm gap closes in 2e-4 s, the contact lasts about 5e-5 s: 3e-4 s
  // in steps of 1e-6 s, each 100 of 1e-8 s
  double ke_min = ke0, drift = 0.0;
  for (int k = 0; k < 300; k++) {
    cmd("run 100 pre no post no");
    ke_min = std::min(ke_min, evaluate("c_ke"));
    drift = std::max(drift, std::fabs(evaluate("f_guard[3]") - e0));
  }
  EXPECT_LT(ke_min, 0.05 * ke0);    // the contact held nearly all of it at once
  // velocity Verlet at 1/5000 of the contact time: its error is far below 1e-4
  EXPECT_LT(drift, 1e-4 * ke0);
  EXPECT_GT(evaluate("c_ke"), 0.99 * ke0);    // and gave it back
}

// The energy in a unit style whose kinetic energy needs its conversion factor
// (metal: mvv2e = 1.04e-4 eV per amu (A/ps)^2): a free fall keeps the energy.
// Without mvv2e the kinetic part would be 9649x too large and the fall would
// look like a rise of that much past any bound.
TEST_F(GuardTest, FreeFallKeepsTheEnergyInMetalUnits)
{
  cmds({"units metal", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
        "region box block 0 100 0 100 0 100 units box", "create_box 1 box",
        "create_atoms 1 single 20 50 80 units box", "create_atoms 1 single 60 50 80 units box",
        "set type 1 diameter 2.0", "set type 1 density 1.0", "pair_style granular",
        "pair_coeff * * hertz/material 1e6 0.1 0.3 tangential mindlin NULL 1.0 0.5 damping coeff_restitution",
        "fix integrate all nve/sphere", "fix gravity all gravity 0.01 vector 0 0 -1", "timestep 0.001",
        "fix guard all dem/guard 100 overlap 0.9 energy 0.01", "run 1000"});
  // 1 ps of fall at 0.01 eV/A/amu (96.5 A/ps^2): 48 A; velocity Verlet keeps
  // the energy of a fall under a constant force to round-off
  EXPECT_GT(evaluate("f_guard[4]"), -1e-12);
  EXPECT_LT(evaluate("f_guard[4]"), 1e-6 * std::fabs(evaluate("f_guard[3]")) + 1e-12);
}

TEST_F(EnergyGuardTest, ATooLargeTimestepIsStopped)
{
  falling_grains();
  // the grains start 1.6 um into the floor and dt is 5x the contact's
  // duration: the contact throws them up with more energy than they had
  cmds({"set type 1 z 0.0009984", "velocity all set 0 0 0", "timestep 1.5e-4"});
  auto msg = error_of(lmp, {"fix guard all dem/guard 1 overlap 0.99 energy 1", "run 20000"});
  EXPECT_NE(msg.find("rose by"), std::string::npos) << msg;
}

TEST_F(EnergyGuardTest, NeedsGravity)
{
  falling_grains();
  cmd("unfix gravity");
  auto msg = error_of(lmp, {"fix guard all dem/guard 100 overlap 0.9 energy 1", "run 0"});
  EXPECT_NE(msg.find("energy needs fix gravity"), std::string::npos) << msg;
}

TEST_F(GuardTest, BadInput)
{
  pair_of_spheres();
  EXPECT_NE(error_of(lmp, {"fix guard all dem/guard 0 overlap 0.3"}).find("N must be >= 1"),
            std::string::npos);
  EXPECT_NE(error_of(lmp, {"fix guard all dem/guard 10 overlap 1.5"}).find("overlap must be in (0, 1)"),
            std::string::npos);
  EXPECT_NE(error_of(lmp, {"fix guard all dem/guard 10 lap 0.3"}).find("expected keyword overlap"),
            std::string::npos);
  EXPECT_NE(error_of(lmp, {"fix guard all dem/guard 10 overlap 0.3 energy 0"}).find("energy must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of(lmp, {"fix guard all dem/guard 10 overlap 0.3 enrgy 1"}).find("expected keyword energy"),
            std::string::npos);
}

}    // namespace
