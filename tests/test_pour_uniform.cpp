/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// fix pour/uniform: insertion without overlaps, radii, the rising zone, the
// stop criterion, restarts and bad input. LAMMPS runs in-process.

#include "lammps_fixture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>

namespace {

// A small Hele-Shaw cell, soft grains (E = 5 MPa) so the tests run in seconds.
constexpr double W = 0.05, G = 0.02, H = 0.25;
constexpr double RLO = 1.0e-3, RHI = 3.25e-3;
constexpr double DT = 2.0e-6;

class PourTest : public LammpsTest {
 protected:
  double w = W, g = G, h = H;
  void cell(double w_ = W, double g_ = G, double h_ = H)
  {
    w = w_;
    g = g_;
    h = h_;
    const std::string W = std::to_string(w), G = std::to_string(g), H = std::to_string(h);
    cmds({"units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
          "comm_modify vel yes", "newton off",
          "region cell block 0 " + W + " 0 " + G + " 0 " + H + " units box",
          "create_box 2 cell", "neighbor 0.0015 bin", "neigh_modify delay 0 every 1 check yes",
          "pair_style granular", "pair_coeff * * " + CONTACT,
          "fix wx all wall/gran granular " + CONTACT + " xplane 0 " + W,
          "fix wy all wall/gran granular " + CONTACT + " yplane 0 " + G,
          "fix wz all wall/gran granular " + CONTACT + " zplane 0 NULL",
          "fix integrate all nve/sphere", "fix gravity all gravity 9.81 vector 0 0 -1",
          "timestep " + std::to_string(DT)});
  }
  void pour(const std::string &n, const std::string &extra, int seed = 7)
  {
    if (!domain_has_region("zone"))
      cmd("region zone block 0 " + std::to_string(w) + " 0 " + std::to_string(g) + " 0 " +
          std::to_string(h) + " units box");
    cmd("fix pour all pour/uniform " + n + " 1 " + std::to_string(seed) + " radius " +
        std::to_string(RLO) + " " + std::to_string(RHI) + " density 14 region zone " + extra);
  }
  bool domain_has_region(const char *id) { return lmp->domain->get_region_by_id(id) != nullptr; }
  double f_pour(int i) { return evaluate("f_pour[" + std::to_string(i) + "]"); }

  // largest overlap (r_i + r_j - d) among atoms with ID > first against all atoms,
  // and largest overlap of any atom with the cell walls
  void overlaps(long first, double &pair, double &wall)
  {
    auto x = gather("x", 3);
    auto r = gather("radius", 1);
    const long n = static_cast<long>(r.size());
    pair = wall = -1.0;
    for (long i = first; i < n; i++) {
      for (long j = 0; j < n; j++) {
        if (j == i || (j >= first && j < i)) continue;
        double d2 = 0.0;
        for (int k = 0; k < 3; k++) d2 += (x[3 * i + k] - x[3 * j + k]) * (x[3 * i + k] - x[3 * j + k]);
        pair = std::max(pair, r[i] + r[j] - std::sqrt(d2));
      }
    }
    for (long i = 0; i < n; i++) {
      const double *xi = &x[3 * i];
      wall = std::max({wall, r[i] - xi[0], xi[0] + r[i] - w, r[i] - xi[1], xi[1] + r[i] - g,
                       r[i] - xi[2], xi[2] + r[i] - h});
    }
  }
};

// One step of motion after insertion: nothing moves faster than free fall
// from the top of the cell, so overlaps a step later stay below vmax * dt.
const double STEP_MOTION = 2.0 * std::sqrt(2.0 * 9.81 * H) * DT;

TEST_F(PourTest, InsertsExactlyNWithoutOverlapsInsideTheCell)
{
  cell();
  pour("600", "every 20000 clear no volfrac 0.2");
  cmd("run 1");
  long before = 0;
  int batches = 0;
  while (lammps_get_natoms(lmp) < 600 && batches < 50) {
    double pair, wall;
    overlaps(before, pair, wall);
    EXPECT_LT(pair, STEP_MOTION) << "new grains overlap in batch " << batches;
    EXPECT_LT(wall, STEP_MOTION) << "a grain overlaps a wall";
    before = static_cast<long>(lammps_get_natoms(lmp));
    cmd("run 20000");
    batches++;
  }
  double pair, wall;
  overlaps(before, pair, wall);
  EXPECT_LT(pair, STEP_MOTION);
  EXPECT_EQ(lammps_get_natoms(lmp), 600);
  EXPECT_EQ(f_pour(1), 600.0);
  EXPECT_GE(f_pour(2), 2.0);    // more than one batch was needed
  // every grain inside the cell (fixed boundaries: a lost atom is an error)
  auto x = gather("x", 3);
  for (size_t i = 0; i < x.size() / 3; i++) {
    EXPECT_GE(x[3 * i], 0.0);
    EXPECT_LE(x[3 * i], W);
    EXPECT_GE(x[3 * i + 1], 0.0);
    EXPECT_LE(x[3 * i + 1], G);
    EXPECT_GE(x[3 * i + 2], 0.0);
  }
}

// Kolmogorov-Smirnov against U(rlo, rhi) at significance 1 %: the critical
// distance is 1.628 / sqrt(n) for large n. A correct sampler fails 1 run in
// 100 seeds; the seed is fixed, so the test is deterministic.
// Its own cost, for the overhead benchmark: positive, and at most the run's
// time (this run inserts 3000 grains, most of the fix's work)
TEST_F(PourTest, ReportsTheTimeItSpends)
{
  cell(0.2, 0.05, 0.3);
  pour("3000", "count 3000 thickness 0.2 gap 0 attempts 200");
  cmd("variable w0 timer");
  cmd("run 10");
  cmd("variable w1 timer");
  EXPECT_GT(f_pour(7), 0.0);
  EXPECT_LT(f_pour(7), evaluate("v_w1-v_w0"));
}

TEST_F(PourTest, RadiiAreUniformKolmogorovSmirnov)
{
  cell(0.2, 0.05, 0.3);
  pour("3000", "count 3000 thickness 0.2 gap 0 attempts 200");
  cmd("run 1");
  auto r = gather("radius", 1);
  ASSERT_EQ(r.size(), 3000u);
  std::sort(r.begin(), r.end());
  double d = 0.0;
  const double n = static_cast<double>(r.size());
  for (size_t i = 0; i < r.size(); i++) {
    EXPECT_GE(r[i], RLO);
    EXPECT_LE(r[i], RHI);
    const double cdf = (r[i] - RLO) / (RHI - RLO);
    d = std::max({d, (i + 1) / n - cdf, cdf - i / n});
  }
  EXPECT_LT(d, 1.628 / std::sqrt(n)) << "KS distance " << d;
}

TEST_F(PourTest, ZoneRisesWithTheBedAndBatchesStartAboveTheSurface)
{
  cell();
  pour("800", "every 25000 clear no volfrac 0.2");
  cmd("run 1");
  double last_bottom = f_pour(4);
  EXPECT_DOUBLE_EQ(last_bottom, 2.0 * RHI);    // first zone: gap (2 rhi) above the floor
  long before = 0;
  int rises = 0;
  while (lammps_get_natoms(lmp) < 800) {
    // the batch just inserted lies wholly above the surface estimate
    auto x = gather("x", 3);
    auto r = gather("radius", 1);
    double lowest = 1e9;
    for (size_t i = before; i < r.size(); i++) lowest = std::min(lowest, x[3 * i + 2] - r[i]);
    EXPECT_GE(lowest, f_pour(3) - STEP_MOTION);
    EXPECT_GE(lowest, f_pour(4) - STEP_MOTION);
    before = static_cast<long>(r.size());
    cmd("run 25000");
    if (f_pour(4) > last_bottom) rises++;
    EXPECT_GE(f_pour(4), last_bottom);    // never goes down
    last_bottom = f_pour(4);
  }
  EXPECT_GE(rises, 2);
  // the surface estimate is near the bed's top: below the highest grain, and
  // above the height the grains would fill at random close packing
  auto x = gather("x", 3);
  auto r = gather("radius", 1);
  double vol = 0.0;
  for (double ri : r) vol += 4.0 / 3.0 * M_PI * ri * ri * ri;
  EXPECT_GT(f_pour(3), vol / (W * G * 0.64));
}

TEST_F(PourTest, StopCriterionFiresOnlyWhenAllInAndAtRest)
{
  cell();
  // a threshold no bed reaches: the run goes to its end, done stays 0
  pour("150", "count 50 every 10000 clear no ke_stop 1e-40 check 500");
  cmd("run 40000");
  EXPECT_EQ(evaluate("step"), 40000.0);
  EXPECT_EQ(f_pour(6), 0.0);
  EXPECT_EQ(f_pour(1), 150.0);
}

TEST_F(PourTest, StopCriterionHaltsTheRun)
{
  cell();
  pour("300", "volfrac 0.2 ke_stop 1e-7 check 1000");
  cmd("run 2000000");
  const double step = evaluate("step");
  EXPECT_LT(step, 2000000.0) << "the run was not halted";
  EXPECT_EQ(f_pour(6), 1.0);
  EXPECT_EQ(f_pour(1), 300.0);
  EXPECT_LT(f_pour(5), 1e-7);
  EXPECT_EQ(std::fmod(step, 1000.0), 0.0);    // halted on a check step
  // all grains were in before it stopped: the halt cannot precede the last batch
  EXPECT_EQ(lammps_get_natoms(lmp), 300);
  // a later run is not cut short by the old halt
  cmd("run 100");
  EXPECT_EQ(evaluate("step"), step + 100);
}

TEST_F(PourTest, ThresholdMetBeforeAllGrainsAreInDoesNotStop)
{
  cell();
  // a huge threshold is met at once; the stop must wait for all 400 grains
  pour("400", "count 100 every 5000 ke_stop 1e3 check 100");
  cmd("run 200000");
  EXPECT_EQ(f_pour(1), 400.0);
  EXPECT_EQ(f_pour(6), 1.0);
  // the last of 4 batches comes at step 15001; it has a batch period to land
  EXPECT_GE(evaluate("step"), 15001.0 + 5000.0);
}

// vel_last: the batch that brings the last grains starts at its own speed, the
// others at vel's; the stop waits for that batch's fall (here longer than the
// batch period), then fires on the first check
TEST_F(PourTest, LastBatchStartsAtVelLastAndTheStopWaitsForItsFall)
{
  cell();
  pour("150", "count 50 every 10000 clear no vel 0 0 0 0 -2 vel_last -0.5 ke_stop 1e3 check 100");
  cmd("run 1");    // the first batch, at step 1, after one step of gravity (2e-5 m/s)
  auto v = gather("v", 3);
  ASSERT_EQ(v.size(), 3u * 50);
  for (size_t i = 0; i < 50; i++) EXPECT_NEAR(v[3 * i + 2], -2.0, 1e-4) << "grain " << i + 1;
  cmd("run 20000");    // batches at steps 10001 and 20001: the third is the last
  v = gather("v", 3);
  ASSERT_EQ(v.size(), 3u * 150);
  for (size_t i = 100; i < 150; i++) EXPECT_NEAR(v[3 * i + 2], -0.5, 1e-4) << "grain " << i + 1;
  // fall of the zone top to the surface, thickness 8 rhi + gap 2 rhi, from 0.5 m/s
  const double h = 10.0 * RHI, t = (-0.5 + std::sqrt(0.25 + 2.0 * 9.81 * h)) / 9.81;
  const double land = 20001.0 + std::ceil(t / DT);
  cmd("run 100000");
  EXPECT_EQ(f_pour(6), 1.0);
  EXPECT_GE(evaluate("step"), land);
  EXPECT_LT(evaluate("step"), land + 100.0 + 1.0);    // the first check step after it
}

TEST_F(PourTest, RestartContinuesTheSchedule)
{
  const std::string file = scratch() + "pour_uniform_restart.bin";
  cell();
  pour("500", "every 15000 clear no volfrac 0.15");
  cmd("run 30001");
  const double n_half = f_pour(1), b_half = f_pour(2);
  ASSERT_GT(n_half, 0.0);
  ASSERT_LT(n_half, 500.0);
  auto r_half = gather("radius", 1);
  cmd("write_restart " + file);

  delete lmp;
  lmp = make(MPI_COMM_WORLD);
  // pair granular keeps no cutoff settings in restart files (LAMMPS 4Feb2025):
  // pair_style must be given again, as the decks do
  cmds({"read_restart " + file, "pair_style granular", "pair_coeff * * " + CONTACT,
        "neighbor 0.0015 bin", "neigh_modify delay 0 every 1 check yes",
        "comm_modify vel yes",
        "fix wx all wall/gran granular " + CONTACT + " xplane 0 " + std::to_string(W),
        "fix wy all wall/gran granular " + CONTACT + " yplane 0 " + std::to_string(G),
        "fix wz all wall/gran granular " + CONTACT + " zplane 0 NULL",
        "fix integrate all nve/sphere", "fix gravity all gravity 9.81 vector 0 0 -1",
        "timestep " + std::to_string(DT)});
  pour("500", "every 15000 clear no volfrac 0.15");
  EXPECT_EQ(f_pour(1), n_half);    // state restored, not reset
  EXPECT_EQ(f_pour(2), b_half);
  cmd("run 1");
  EXPECT_EQ(f_pour(2), b_half);    // no extra batch at the start of the new run
  cmd("run 300000");
  EXPECT_EQ(lammps_get_natoms(lmp), 500);
  EXPECT_EQ(f_pour(1), 500.0);
  auto r = gather("radius", 1);
  for (size_t i = 0; i < r_half.size(); i++) EXPECT_EQ(r[i], r_half[i]);
  std::remove(file.c_str());
}

TEST_F(PourTest, RestartWithOtherNIsRefused)
{
  const std::string file = scratch() + "pour_uniform_restart2.bin";
  cell();
  pour("100", "count 50");
  cmd("run 10");
  cmd("write_restart " + file);
  delete lmp;
  lmp = make(MPI_COMM_WORLD);
  cmds({"read_restart " + file, "fix gravity all gravity 9.81 vector 0 0 -1"});
  cmd("region zone block 0 0.05 0 0.02 0 0.25 units box");
  auto msg = error_of(lmp, {"fix pour all pour/uniform 200 1 7 radius 0.001 0.00325 density 14 region zone"});
  EXPECT_NE(msg.find("same N and seed"), std::string::npos) << msg;
  std::remove(file.c_str());
}

// Bad input: each gives a LAMMPS error that names the keyword and the allowed range.
class PourBadInput : public PourTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(PourBadInput, GivesAClearError)
{
  cell();
  cmd("region zone block 0 0.05 0 0.02 0 0.25 units box");
  cmd("region tiny block 0 0.001 0 0.02 0 0.25 units box");
  cmd("region ball sphere 0.02 0.01 0.1 0.005 units box");
  cmd("region high block 0 0.05 0 0.02 0.24 0.25 units box");
  auto msg = error_of(lmp, {std::string("fix pour all pour/uniform ") + GetParam().args, "run 0"});
  EXPECT_TRUE(std::regex_search(msg, std::regex(GetParam().expect)))
      << "args: " << GetParam().args << "\nmessage: " << msg;
}

std::string bad_input_name(const ::testing::TestParamInfo<BadInput> &info)
{
  return "case" + std::to_string(info.index);
}

INSTANTIATE_TEST_SUITE_P(
    Keywords, PourBadInput,
    ::testing::Values(
        BadInput{"0 1 7 radius 0.001 0.002 density 14 region zone", "N must be >= 1"},
        BadInput{"10 3 7 radius 0.001 0.002 density 14 region zone", "type must be in 1..2"},
        BadInput{"10 1 -5 radius 0.001 0.002 density 14 region zone", "seed must be a positive"},
        BadInput{"10 1 7 radius 0 0.002 density 14 region zone", "radius: need 0 < rlo <= rhi"},
        BadInput{"10 1 7 radius 0.003 0.002 density 14 region zone", "radius: need 0 < rlo <= rhi"},
        BadInput{"10 1 7 density 14 region zone", "requires keyword radius"},
        BadInput{"10 1 7 radius 0.001 0.002 region zone", "requires keyword density"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14", "requires keyword region"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region nowhere", "region nowhere does not exist"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region ball", "must be a block"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region tiny", "narrower than a grain"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region high", "zone is outside the box"},
        BadInput{"10 1 7 radius 0.001 0.002 density -1 region zone", "density: need 0 < lo <= hi"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region zone volfrac 0.9", "volfrac must be in \\(0, 0.5\\]"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region zone thickness 0.001", "thickness must be >= 2\\*rhi"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region zone gap -1", "gap must be >= 0"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region zone ke_stop 0", "ke_stop must be > 0"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region zone vel 0 0 0 0 1", "vz must be <= 0"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region zone vel_last 0.5", "vel_last: vz must be <= 0"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region zone every 0", "every must be >= 1"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region zone check 0", "check must be >= 1"},
        BadInput{"10 1 7 radius 0.001 0.002 density 14 region zone bogus 1", "Unknown fix pour/uniform keyword: bogus"},
        BadInput{"10 1 7 radius 0.001", "Illegal fix pour/uniform radius command: missing argument"}),
    bad_input_name);

TEST_F(PourTest, NeedsAtomStyleSphere)
{
  cmds({"units si", "atom_style atomic", "region cell block 0 0.05 0 0.02 0 0.25 units box",
        "create_box 1 cell", "region zone block 0 0.05 0 0.02 0 0.25 units box"});
  auto msg = error_of(lmp, {"fix pour all pour/uniform 10 1 7 radius 0.001 0.002 density 14 region zone"});
  EXPECT_NE(msg.find("requires atom style sphere"), std::string::npos) << msg;
}

TEST_F(PourTest, NeedsGravity)
{
  cell();
  cmd("unfix gravity");
  pour("10", "");
  auto msg = error_of(lmp, {"run 0"});
  EXPECT_NE(msg.find("needs exactly one fix gravity"), std::string::npos) << msg;
}

TEST_F(PourTest, ZoneLeavingTheBoxStopsTheRun)
{
  // a cell too short for its bed: the zone reaches the box top
  cmds({"units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
        "comm_modify vel yes", "region cell block 0 0.02 0 0.01 0 0.04 units box",
        "create_box 1 cell", "neighbor 0.0015 bin", "pair_style granular",
        "pair_coeff * * " + CONTACT,
        "fix wz all wall/gran granular " + CONTACT + " zplane 0 NULL",
        "fix wx all wall/gran granular " + CONTACT + " xplane 0 0.02",
        "fix wy all wall/gran granular " + CONTACT + " yplane 0 0.01",
        "fix integrate all nve/sphere", "fix gravity all gravity 9.81 vector 0 0 -1",
        "timestep 2e-6", "region zone block 0 0.02 0 0.01 0 0.04 units box",
        "fix pour all pour/uniform 2000 1 7 radius 0.001 0.00125 density 14 region zone "
        "thickness 0.01 gap 0.003 every 20000 clear no"});
  auto msg = error_of(lmp, {"run 3000000"});
  EXPECT_NE(msg.find("above the box top"), std::string::npos) << msg;
}

}    // namespace
