// fix dem/guard: the largest overlap it reports, and the stop past its bound.

#include "lammps_fixture.h"

namespace {

class GuardTest : public LammpsTest {
 protected:
  // two 1 mm spheres whose centres are 1.4 mm apart: overlap 0.6 mm = 0.6 r
  void pair_of_spheres()
  {
    cmds({"units si", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
          "region box block 0 0.01 0 0.01 0 0.01 units box", "create_box 1 box",
          "create_atoms 1 single 0.004 0.005 0.005 units box",
          "create_atoms 1 single 0.0054 0.005 0.005 units box", "set type 1 diameter 0.002",
          "set type 1 density 14", "pair_style granular", "pair_coeff * * " + CONTACT,
          "fix integrate all nve/sphere", "timestep 1e-7"});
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

TEST_F(GuardTest, BadInput)
{
  pair_of_spheres();
  EXPECT_NE(error_of(lmp, {"fix guard all dem/guard 0 overlap 0.3"}).find("N must be >= 1"),
            std::string::npos);
  EXPECT_NE(error_of(lmp, {"fix guard all dem/guard 10 overlap 1.5"}).find("overlap must be in (0, 1)"),
            std::string::npos);
  EXPECT_NE(error_of(lmp, {"fix guard all dem/guard 10 lap 0.3"}).find("expected keyword overlap"),
            std::string::npos);
}

}    // namespace
