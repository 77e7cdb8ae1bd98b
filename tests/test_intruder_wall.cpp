/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// compute intruder/wall against LAMMPS's own group functions, on bodies moved
// by known amounts, in free fall, and with bad input. LAMMPS runs in-process.

#include "lammps_fixture.h"

#include <cmath>

namespace {

constexpr double R = 0.0045, HALF = 0.003;    // sites up to R - 0.5 mm from the axis    // a small shell cylinder, axis y
constexpr double CX = 0.0101, CY = 0.01, CZ = 0.03;
constexpr double DT = 1.0e-6;

class IntruderTest : public LammpsTest {
 protected:
  // a box with a left wall at x = 0, a cylindrical shell body of 0.5 mm
  // spheres (type 2) whose side is 0.1 mm from the wall
  void scene(bool rigid = true)
  {
    cmds({"units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
          "comm_modify vel yes", "region box block 0 0.04 0 0.02 0 0.06 units box",
          "create_box 2 box", "neighbor 0.0005 bin",
          "neigh_modify delay 0 every 1 check yes exclude type 2 2", "pair_style granular",
          "pair_coeff * * " + CONTACT, "lattice sc 0.001 origin 0.1 0.0 0.0",
          "region outer cylinder y " + num(CX) + " " + num(CZ) + " " +
              num(R - 0.0005 + 1e-9) + " " + num(CY - HALF) + " " +
              num(CY + HALF) + " units box",
          "region inner cylinder y " + num(CX) + " " + num(CZ) + " " +
              num(R - 0.0015 + 1e-9) + " " + num(CY - HALF) + " " +
              num(CY + HALF) + " units box side out",
          "region shell intersect 2 outer inner", "create_atoms 2 region shell",
          "group intruder type 2", "set group intruder diameter 0.001",
          "set group intruder mass 1.0e-4", "timestep " + num(DT),
          "thermo_style custom step", "compute_modify thermo_temp extra/dof 0"});
    if (rigid) cmd("fix body intruder rigid single");
  }
  double c(int i) { return evaluate("c_intr[" + num(i) + "]"); }
};

// Sums of a few thousand terms: round-off ~1e-15 relative; 1e-12 leaves room.
constexpr double TIGHT = 1.0e-12;

TEST_F(IntruderTest, AgreesWithLammpsGroupFunctions)
{
  scene();
  cmds({"fix gravity all gravity 9.81 vector 0 0 -1",
        "velocity intruder set 0.01 0 -0.02", "compute intr intruder intruder/wall wall xlo axis y",
        "thermo_style custom step c_intr[1]", "run 200", "variable dummy equal c_intr[1]", "run 0"});
  EXPECT_NEAR(c(1), evaluate("xcm(intruder,x)"), TIGHT);
  EXPECT_NEAR(c(2), evaluate("xcm(intruder,y)"), TIGHT);
  EXPECT_NEAR(c(3), evaluate("xcm(intruder,z)"), TIGHT);
  EXPECT_NEAR(c(6), evaluate("vcm(intruder,x)"), TIGHT);
  EXPECT_NEAR(c(8), evaluate("vcm(intruder,z)"), TIGHT);
  EXPECT_NEAR(c(10), evaluate("omega(intruder,y)"), TIGHT);
  // no grains, no walls: the grain force is what is left of the total force
  // once gravity is taken off, i.e. zero to round-off of M g
  const double mg = evaluate("mass(intruder)") * 9.81;
  EXPECT_NEAR(c(15), 0.0, TIGHT * mg);
  EXPECT_NEAR(c(17), 0.0, TIGHT * mg);
  EXPECT_NEAR(evaluate("fcm(intruder,z)"), -mg, TIGHT * mg);
}

TEST_F(IntruderTest, DisplacementAngleAndGapExactForKnownMoves)
{
  scene();
  cmd("compute intr intruder intruder/wall wall xlo axis y radius " + num(R));
  cmds({"thermo_style custom step c_intr[1]", "run 0"});
  const double gap0 = c(11);
  EXPECT_NEAR(gap0, CX - R, 1e-12);    // COM on the lattice-symmetric centre
  EXPECT_NEAR(c(4), 0.0, TIGHT);
  EXPECT_NEAR(c(5), 0.0, TIGHT);
  EXPECT_NEAR(c(9), 0.0, TIGHT);

  // 3 mm away from the wall and 2 mm down: +3 mm horizontal, +2 mm penetration
  cmds({"displace_atoms intruder move 0.003 0 -0.002 units box", "run 0"});
  EXPECT_NEAR(c(4), 0.003, TIGHT);
  EXPECT_NEAR(c(5), 0.002, TIGHT);
  EXPECT_NEAR(c(11), gap0 + 0.003, TIGHT);

  // a right-handed turn about +y, four times 100 degrees: 400 degrees unwrapped
  for (int k = 1; k <= 4; k++) {
    cmds({"variable px equal xcm(intruder,x)", "variable pz equal xcm(intruder,z)",
          "displace_atoms intruder rotate ${px} 0.01 ${pz} 0 1 0 100 units box", "run 0"});
    EXPECT_NEAR(c(9), k * 100.0 * M_PI / 180.0, 1e-9) << "after turn " << k;
  }
  // and back the other way by 50 degrees
  cmds({"displace_atoms intruder rotate ${px} 0.01 ${pz} 0 1 0 -50 units box", "run 0"});
  EXPECT_NEAR(c(9), 350.0 * M_PI / 180.0, 1e-9);
  // rotation about the centre of mass leaves the displacement alone
  EXPECT_NEAR(c(4), 0.003, 1e-12);
  EXPECT_NEAR(c(5), 0.002, 1e-12);
}

// a restart file carries the release state: read back, and the compute
// defined again with the same ID, displacement and the unwrapped angle go on
// from the release, not from the restart (in.release -var resume)
TEST_F(IntruderTest, RestartKeepsTheReleaseState)
{
  scene();
  cmd("compute intr intruder intruder/wall wall xlo axis y radius " + num(R));
  cmds({"thermo_style custom step c_intr[1]", "run 0",
        "displace_atoms intruder move 0.003 0 -0.002 units box",
        "variable px equal xcm(intruder,x)", "variable pz equal xcm(intruder,z)"});
  for (int k = 1; k <= 4; k++)    // 400 degrees about +y, unwrapped
    cmds({"displace_atoms intruder rotate ${px} 0.01 ${pz} 0 1 0 100 units box", "run 0"});
  ASSERT_NEAR(c(9), 400.0 * M_PI / 180.0, 1e-9);
  const std::string file = scratch() + "intruder_state.restart";
  cmd("write_restart " + file);
  const std::vector<std::string> again = {
      "read_restart " + file, "comm_modify vel yes", "neighbor 0.0005 bin",
      "neigh_modify delay 0 every 1 check yes exclude type 2 2", "pair_style granular",
      "pair_coeff * * " + CONTACT, "fix body intruder rigid single"};
  delete lmp;
  lmp = make(MPI_COMM_WORLD);
  cmds(again);
  cmds({"compute intr intruder intruder/wall wall xlo axis y radius " + num(R),
        "thermo_style custom step c_intr[1]", "run 0"});
  // moves of 1e-3 m from sums over the body's atoms: round-off ~1e-15 of them
  EXPECT_NEAR(c(4), 0.003, TIGHT);
  EXPECT_NEAR(c(5), 0.002, TIGHT);
  EXPECT_NEAR(c(9), 400.0 * M_PI / 180.0, 1e-9);
  cmds({"variable px equal xcm(intruder,x)", "variable pz equal xcm(intruder,z)",
        "displace_atoms intruder rotate ${px} 0.01 ${pz} 0 1 0 100 units box", "run 0"});
  EXPECT_NEAR(c(9), 500.0 * M_PI / 180.0, 1e-9) << "the angle does not go on unwrapping";
  // a compute of another axis does not take the state: refused with the reason
  delete lmp;
  lmp = make(MPI_COMM_WORLD);
  cmds(again);
  const std::string msg = error_of(lmp, {"compute intr intruder intruder/wall wall xlo axis z"});
  EXPECT_NE(msg.find("release state is for wall normal x and axis y, this compute has x and z"),
            std::string::npos) << msg;
}

// A free body spinning at about 40 rad/s about +y for 0.2 s turns by 8 rad: the
// compute must say so whether it is invoked every step or only at the start
// and the end (1.27 turns apart, far past the half turn that unwrapping by
// the nearest turn needs).
TEST_F(IntruderTest, AngleIsRightAtAnyCallInterval)
{
  for (int every : {1, 0}) {
    SCOPED_TRACE(every ? "invoked every step" : "invoked at the start and the end only");
    delete lmp;
    lmp = make(MPI_COMM_WORLD);
    scene();
    cmds({"compute intr intruder intruder/wall wall xlo axis y radius " + num(R),
          "variable px equal xcm(intruder,x)", "variable pz equal xcm(intruder,z)",
          "variable wvx atom 40*(z-${pz})", "variable wvz atom -40*(x-${px})",
          "velocity intruder set v_wvx 0 v_wvz", "thermo_style custom step c_intr[9]",
          "thermo " + std::to_string(every), "run 200000"});
    // a free body about a principal axis keeps its spin: slightly below 40,
    // since fix rigid counts the spheres' own inertia (2/5 m r^2) besides
    // their positions; the angle is that spin times 0.2 s. It comes from
    // positions integrated over 2e5 steps: 1e-6 rad leaves room for the
    // integrator's round-off and nothing for a lost turn (6.28 rad)
    EXPECT_NEAR(c(10), 40.0, 0.5);
    EXPECT_NEAR(c(9), 0.2 * c(10), 1e-6);
    EXPECT_GT(c(9), 7.5);
  }
}

TEST_F(IntruderTest, WallOnTheHighSideCountsAwayFromIt)
{
  scene();
  cmd("compute intr intruder intruder/wall wall x 0.04 axis y radius " + num(R));
  cmds({"thermo_style custom step c_intr[1]", "run 0"});
  EXPECT_NEAR(c(11), 0.04 - CX - R, 1e-12);
  cmds({"displace_atoms intruder move -0.002 0 0 units box", "run 0"});
  EXPECT_NEAR(c(4), 0.002, TIGHT);    // moved towards -x: away from the wall at x = 0.04
}

// Free fall: z(t) = z0 - g t^2 / 2. Constant acceleration is integrated
// exactly but for fix rigid's half-kick start, an offset of g dt t in z
// (2e-7 m here, 1e-4 of the 2 mm fall); any wrong force would show at once.
TEST_F(IntruderTest, FreeFallBeforeAnyContact)
{
  scene();
  cmds({"fix gravity all gravity 9.81 vector 0 0 -1",
        "compute intr intruder intruder/wall wall xlo axis y",
        "thermo_style custom step c_intr[5]", "thermo 20000", "run 20000"});
  const double t = 20000 * DT;
  // fix rigid starts its velocity half a kick (g dt / 2) behind velocity
  // Verlet's; otherwise constant acceleration is integrated exactly
  EXPECT_NEAR(c(5), 0.5 * 9.81 * t * t, 9.81 * DT * t);
  EXPECT_NEAR(c(8), -9.81 * t, 9.81 * DT);
  EXPECT_NEAR(c(4), 0.0, 1e-12);
  EXPECT_EQ(c(18), 0.0);
}

TEST_F(IntruderTest, WallForceAndContactsAreCounted)
{
  scene();
  // the body pressed 0.05 mm into the left wall, and one grain pressed onto its top
  cmds({"fix wall_left all wall/gran granular " + CONTACT + " xplane 0 NULL contacts",
        "displace_atoms intruder move " + num(-(CX - R + 5e-5)) + " 0 0 units box",
        "create_atoms 1 single " + num(R - 5e-5) + " 0.01 0.03545 units box",
        "set type 1 diameter 0.002", "set type 1 density 14", "group grains type 1",
        "fix integrate grains nve/sphere",
        "compute wf all reduce sum f_wall_left[2] f_wall_left[3] f_wall_left[4]",
        "compute intr intruder intruder/wall wall xlo axis y walls wall_left",
        "thermo_style custom step c_intr[1]", "run 0"});
  EXPECT_GT(c(12), 0.0);    // the wall pushes the body towards +x
  // the only wall contacts are the body's: the grain is far from the wall
  EXPECT_NEAR(c(12), evaluate("c_wf[1]"), TIGHT * std::fabs(c(12)));
  EXPECT_EQ(c(18), 1.0);    // one grain touches the body
  EXPECT_LT(c(17), 0.0);    // and pushes it down
  // the grain force equals minus the force on the grain (Newton's third law)
  EXPECT_NEAR(c(17), -evaluate("fcm(grains,z)"), 1e-9 * std::fabs(c(17)));
  // total force = wall + grains (no gravity here)
  EXPECT_NEAR(evaluate("fcm(intruder,x)"), c(12) + c(15), 1e-12);
}

TEST_F(IntruderTest, AtRestFlagNeedsTheWholeWindow)
{
  scene();
  cmds({"compute intr intruder intruder/wall wall xlo axis y rest 1e-3 0.001",
        "thermo_style custom step c_intr[19]", "thermo 100", "run 500"});
  EXPECT_EQ(c(19), 0.0);    // at rest for 0.5 ms of the 1 ms window
  cmd("run 600");
  EXPECT_EQ(c(19), 1.0);
  // set moving (fix rigid takes its velocity from its own state, not from `velocity`)
  cmds({"fix gravity all gravity 9.81 vector 0 0 -1", "run 200"});
  EXPECT_EQ(c(19), 0.0);
}

// By drift the flag asks where the body is, not how fast it goes: a body
// spinning in place (centre still) is moving, and a creeping one is at rest
// only while its creep over the window stays below dmax.
TEST_F(IntruderTest, AtRestByDriftCountsRotationAndCreep)
{
  // 100 rad/s about +y (v = omega x r, two ramps summed): the surface moves
  // R * 100 * 1 ms = 0.45 mm per window, 4.5x dmax; the centre stays still
  scene();
  const double w = 100.0;
  cmds({"velocity intruder ramp vx " + num(-w * R) + " " + num(w * R) + " z " + num(CZ - R) +
            " " + num(CZ + R) + " units box",
        "velocity intruder ramp vz " + num(w * R) + " " + num(-w * R) + " x " + num(CX - R) +
            " " + num(CX + R) + " sum yes units box",
        "compute intr intruder intruder/wall wall xlo axis y rest drift 1e-4 0.001",
        "compute speed intruder intruder/wall wall xlo axis y rest speed 1e-3 0.001",
        "thermo_style custom step c_intr[19] c_speed[19]", "thermo 100", "run 1500"});
  // the spin is about the one set: the atoms' own inertia (0.5 mm spheres)
  // counts in the body's, their spin (zero) in its angular momentum: -0.8 %
  ASSERT_NEAR(c(10), w, 0.02 * w);
  EXPECT_EQ(evaluate("c_speed[19]"), 1.0);    // centre still: at rest by speed
  EXPECT_EQ(c(19), 0.0);

  // creeping at 0.5 mm/s, below vrest: 0.5 um per 1 ms window
  delete lmp;
  lmp = make(MPI_COMM_WORLD);
  scene();
  cmds({"velocity intruder set 5e-4 0 0 units box",
        "compute intr intruder intruder/wall wall xlo axis y rest drift 1e-7 0.001",
        "compute loose intruder intruder/wall wall xlo axis y rest drift 1e-6 0.001",
        "compute speed intruder intruder/wall wall xlo axis y rest 1e-3 0.001",
        "thermo_style custom step c_intr[19] c_loose[19] c_speed[19]", "thermo 100", "run 1500"});
  ASSERT_NEAR(c(6), 5e-4, 1e-12);
  EXPECT_EQ(evaluate("c_speed[19]"), 1.0);
  EXPECT_EQ(c(19), 0.0);                     // 0.5 um > 0.1 um: moving
  EXPECT_EQ(evaluate("c_loose[19]"), 1.0);   // 0.5 um < 1 um: at rest
}

// The drift window goes on across a restart file: its start and anchor are
// part of the release state
TEST_F(IntruderTest, RestartKeepsTheDriftWindow)
{
  scene();
  cmds({"compute intr intruder intruder/wall wall xlo axis y rest drift 1e-7 0.001",
        "thermo_style custom step c_intr[19]", "thermo 100", "run 600"});
  ASSERT_EQ(c(19), 0.0);    // still for 0.6 ms of the 1 ms window
  const std::string file = scratch() + "intruder_drift.restart";
  cmd("write_restart " + file);
  delete lmp;
  lmp = make(MPI_COMM_WORLD);
  cmds({"read_restart " + file, "comm_modify vel yes", "neighbor 0.0005 bin",
        "neigh_modify delay 0 every 1 check yes exclude type 2 2", "pair_style granular",
        "pair_coeff * * " + CONTACT, "fix body intruder rigid single",
        "compute intr intruder intruder/wall wall xlo axis y rest drift 1e-7 0.001",
        "thermo_style custom step c_intr[19]", "thermo 100", "run 500"});
  EXPECT_EQ(c(19), 1.0);    // 1.1 ms since the window began (0.5 ms since the restart)
}

// Its own cost, for the overhead benchmark: positive, and at most the run's time
TEST_F(IntruderTest, ReportsTheTimeItSpends)
{
  scene();
  cmds({"compute intr intruder intruder/wall wall xlo axis y",
        "thermo_style custom step c_intr[20]", "thermo 1"});
  cmd("variable w0 timer");
  cmd("run 200");
  cmd("variable w1 timer");
  const double spent = c(20), run = evaluate("v_w1-v_w0");
  EXPECT_GT(spent, 0.0);
  EXPECT_LT(spent, run);
}

// Periodic along the axis: a body across the y boundary is one body, not two
// halves a box apart (the compute unwraps with image flags, as xcm() does).
TEST_F(IntruderTest, BodyAcrossAPeriodicBoundary)
{
  cmds({"units si", "atom_style sphere", "boundary f p f", "atom_modify map array",
        "comm_modify vel yes", "region box block 0 0.04 0 0.02 0 0.06 units box",
        "create_box 2 box", "neighbor 0.0005 bin",
        "neigh_modify delay 0 every 1 check yes exclude type 2 2", "pair_style granular",
        "pair_coeff * * " + CONTACT, "lattice sc 0.001 origin 0.1 0.5 0.0",
        "region outer cylinder y 0.0101 0.03 0.0040000001 0.0085 0.0195 units box",
        "region inner cylinder y 0.0101 0.03 0.0030000001 0.0085 0.0195 units box side out",
        "region shell intersect 2 outer inner", "create_atoms 2 region shell",
        "group intruder type 2", "set group intruder diameter 0.001",
        "set group intruder mass 1.0e-4", "timestep 1e-6", "thermo_style custom step",
        "compute_modify thermo_temp extra/dof 0", "fix body intruder rigid single",
        "compute intr intruder intruder/wall wall xlo axis y",
        "thermo_style custom step c_intr[2]", "run 0"});
  EXPECT_NEAR(c(2), 0.014, TIGHT);
  // 8 mm in +y: two thirds of the atoms wrap to y < 0.008 with image flag 1
  cmds({"displace_atoms intruder move 0 0.008 0 units box", "run 0"});
  EXPECT_NEAR(c(2), evaluate("xcm(intruder,y)"), TIGHT);
  EXPECT_NEAR(c(2), 0.022, TIGHT);
  EXPECT_NEAR(c(4), 0.0, 1e-12);
  EXPECT_NEAR(c(9), 0.0, 1e-9);
}

class IntruderBadInput : public IntruderTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(IntruderBadInput, GivesAClearError)
{
  scene();
  cmds({"fix nocontacts all wall/gran granular " + CONTACT + " zplane 0 NULL",
        "group nobody type 1"});
  auto msg = error_of(lmp, {std::string("compute intr ") + GetParam().args,
                            "thermo_style custom step c_intr[1]", "run 0"});
  EXPECT_NE(msg.find(GetParam().expect), std::string::npos)
      << "args: " << GetParam().args << "\nmessage: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Keywords, IntruderBadInput,
    ::testing::Values(
        BadInput{"intruder intruder/wall axis y", "requires keyword wall"},
        BadInput{"intruder intruder/wall wall xlo", "requires keyword axis"},
        BadInput{"intruder intruder/wall wall zlo axis y", "wall must be xlo, xhi, ylo, yhi, x POS or y POS"},
        BadInput{"intruder intruder/wall wall xlo axis x", "axis must lie in the wall plane"},
        BadInput{"intruder intruder/wall wall xlo axis q", "axis must be x, y or z"},
        BadInput{"nobody intruder/wall wall xlo axis y", "group nobody is empty"},
        BadInput{"intruder intruder/wall wall xlo axis y radius -1", "radius must be > 0"},
        BadInput{"intruder intruder/wall wall xlo axis y walls nosuchfix", "no fix with ID nosuchfix"},
        BadInput{"intruder intruder/wall wall xlo axis y walls body", "is rigid, not wall/gran"},
        BadInput{"intruder intruder/wall wall xlo axis y walls nocontacts", "needs the keyword contacts"},
        BadInput{"intruder intruder/wall wall xlo axis y rest 0 1", "rest: need vrest > 0"},
        BadInput{"intruder intruder/wall wall xlo axis y rest drift 0 1", "rest drift: need dmax > 0"},
        BadInput{"intruder intruder/wall wall xlo axis y rest drift 1e-4 0", "rest drift: need dmax > 0 and trest > 0"},
        BadInput{"intruder intruder/wall wall xlo axis y rest drift 1e-4", "Illegal compute intruder/wall rest"},
        BadInput{"intruder intruder/wall wall xlo axis y frobnicate", "Unknown compute intruder/wall keyword"}),
    [](const ::testing::TestParamInfo<BadInput> &info) { return "case" + num(info.index); });

TEST_F(IntruderTest, GroupThatIsNoRigidBodyIsRefused)
{
  scene(false);
  cmds({"fix integrate intruder nve/sphere"});
  auto msg = error_of(lmp, {"compute intr intruder intruder/wall wall xlo axis y",
                            "thermo_style custom step c_intr[1]", "run 0"});
  EXPECT_NE(msg.find("is not a rigid body"), std::string::npos) << msg;
}

}    // namespace
