/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// Run under mpirun with 2 ranks: the same scene on all ranks (MPI_COMM_WORLD)
// and on one rank (MPI_COMM_SELF, a second LAMMPS instance in each process)
// must give the same grains and the same intruder trajectory.

#include "lammps_fixture.h"

#include "domain.h"

#include <cmath>
#include <cstdio>

namespace {


void run(LAMMPS_NS::LAMMPS *l, const std::vector<std::string> &lines)
{
  for (const auto &s : lines) l->input->one(s);
}

std::vector<double> gather(LAMMPS_NS::LAMMPS *l, const char *name, int count)
{
  std::vector<double> d(static_cast<size_t>(lammps_get_natoms(l)) * count);
  lammps_gather_atoms(l, name, 1, count, d.data());
  return d;
}

std::vector<std::string> cell(double w, double g, double h)
{
  return {"units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
          "comm_modify vel yes", "processors * 1 1",
          "region cell block 0 " + num(w) + " 0 " + num(g) + " 0 " + num(h) + " units box",
          "create_box 2 cell", "neighbor 0.001 bin", "neigh_modify delay 0 every 1 check yes exclude type 2 2",
          "pair_style granular", "pair_coeff * * " + CONTACT,
          "fix wx all wall/gran granular " + CONTACT + " xplane 0 " + num(w) + " contacts",
          "fix wy all wall/gran granular " + CONTACT + " yplane 0 " + num(g),
          "fix wz all wall/gran granular " + CONTACT + " zplane 0 NULL",
          "fix gravity all gravity 9.81 vector 0 0 -1", "timestep 2e-6"};
}

// a layer of 2.4 mm grains on the floor, across the whole cell (x split: on both ranks)
const std::vector<std::string> LAYER = {
    "lattice sc 0.0025 origin 0.5 0.5 0.5", "region layer block 0.0 0.04 0.0 0.02 0.0 0.0075 units box",
    "create_atoms 1 region layer", "set type 1 diameter 0.0024", "set type 1 density 14",
    "group grains type 1", "fix integrate grains nve/sphere"};

// a shell cylinder of 1 mm spheres above the layer, axis y, and its compute
const std::vector<std::string> SHELL = {
    "lattice sc 0.001 origin 0.0 0.0 0.0",
    "region outer cylinder y 0.0183 0.014 0.0050000001 0.007 0.013 units box",
    "region inner cylinder y 0.0183 0.014 0.0040000001 0.007 0.013 units box side out",
    "region shell intersect 2 outer inner", "create_atoms 2 region shell", "group intruder type 2",
    "set group intruder diameter 0.001", "set group intruder mass 2.0e-5", "fix body intruder rigid single",
    "compute intr intruder intruder/wall wall xlo axis y radius 0.0055 walls wx",
    "compute_modify thermo_temp extra/dof 0"};

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string> &b)
{
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

class Parallel : public ::testing::Test {
 protected:
  LAMMPS_NS::LAMMPS *all = nullptr, *one = nullptr;
  void SetUp() override
  {
    int n;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    if (n < 2) GTEST_SKIP() << "needs mpirun -np 2 (or more)";
    all = LammpsTest::make(MPI_COMM_WORLD);
    one = LammpsTest::make_second(MPI_COMM_SELF);
  }
  void TearDown() override
  {
    delete all;
    delete one;
  }
};

TEST_F(Parallel, PourInsertsTheSameGrainsOnOneAndTwoRanks)
{
  // four batches, none landed yet (a 3 cm fall takes 40000 steps here), so
  // positions agree to round-off, not just statistically
  std::vector<std::string> deck = cell(0.08, 0.02, 0.2);
  deck.insert(deck.end(),
              {"fix integrate all nve/sphere", "region zone block 0 0.08 0 0.02 0 0.2 units box",
               "fix pour all pour/uniform 400 1 11 radius 0.001 0.00325 density 14 region zone "
               "count 100 every 10000 clear no",
               "run 30001"});
  run(all, deck);
  run(one, deck);
  // (a grain with no free place in 100 tries waits for a later batch)
  ASSERT_GT(lammps_get_natoms(one), 300);
  ASSERT_EQ(lammps_get_natoms(all), lammps_get_natoms(one));
  // grains were created on both ranks: each owns some
  int nlocal = all->atom->nlocal, nmin;
  MPI_Allreduce(&nlocal, &nmin, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  EXPECT_GT(nmin, 0);
  auto ra = gather(all, "radius", 1), r1 = gather(one, "radius", 1);
  auto xa = gather(all, "x", 3), x1 = gather(one, "x", 3);
  for (size_t i = 0; i < ra.size(); i++) EXPECT_EQ(ra[i], r1[i]) << "grain " << i + 1;
  double dmax = 0.0;
  for (size_t i = 0; i < xa.size(); i++) dmax = std::max(dmax, std::fabs(xa[i] - x1[i]));
  EXPECT_LT(dmax, 1e-12) << "positions differ by " << dmax;
}

TEST_F(Parallel, IntruderTrajectoryIsTheSameOnOneAndTwoRanks)
{
  // a shell cylinder dropped onto a layer of grains that straddles the
  // rank boundary; the body itself spans both ranks
  const std::vector<std::string> deck =
      cell(0.04, 0.02, 0.06) + LAYER + SHELL +
      std::vector<std::string>{"thermo_style custom step c_intr[1] c_intr[5] c_intr[9] c_intr[18]",
                               "thermo 500", "run 12000"};
  run(all, deck);
  run(one, deck);
  auto get = [](LAMMPS_NS::LAMMPS *l, int i) {
    return l->input->variable->compute_equal("c_intr[" + std::to_string(i) + "]");
  };
  // by now the body has hit the grains (contacts), so forces enter the test
  EXPECT_GT(get(one, 5), 0.001);
  EXPECT_GT(get(one, 18) + std::fabs(get(one, 17)), 0.0);
  // Sums in another order: round-off of 1e-16 grows through a few thousand
  // contact steps. Kinematics (1-11) agree to 1e-8 relative. Forces (12-17)
  // are Hertzian, F ~ overlap^1.5: a position difference dx changes them by
  // 1.5 dx / overlap, and overlaps are ~1e-6 m, so 1e-6 relative. Any real
  // difference (a contact or grain counted twice or missed) is far larger.
  for (int i = 1; i <= 19; i++) {
    const double a = get(all, i), b = get(one, i);
    const double rel = (i >= 12 && i <= 17) ? 1e-6 : 1e-8;
    EXPECT_NEAR(a, b, rel * std::max(1.0, std::fabs(b))) << "value " << i << ": " << a << " " << b;
  }
}

// fix sleep on 1 and 2 ranks: a layer of grains on the floor falls asleep,
// then a shell cylinder dropped onto it wakes what it hits (the layer
// straddles the rank boundary, so sleepers and wakers are ghosts of each
// other's ranks); the same sleepers, wakes and intruder trajectory. The
// touch test runs over the wakers' or the sleepers' neighbor lists (scan):
// the same pairs either way, so each pairing of scans gives the same run.
// With newton on a contact with a ghost is computed on one of its ranks,
// with it off (the decks') on both: both are run. As in the decks, the
// integrator and gravity may act on the awake grains only (group
// sleep_awake, the walls one fix wall/cell, the intruder's weight through
// fix rigid's gravity keyword): sleepers are then out of their loops.
struct ScanPair {
  const char *two_ranks, *one_rank;    // fix sleep's scan on 2 ranks, on 1 rank
  const char *newton;
  bool awake_group;                    // integrator and gravity on sleep_awake
};
class ParallelSleep : public Parallel, public ::testing::WithParamInterface<ScanPair> {};

TEST_P(ParallelSleep, SleepingGrainsAreTheSameOnOneAndTwoRanks)
{
  std::vector<std::string> deck =
      std::vector<std::string>{std::string("newton ") + GetParam().newton} + cell(0.04, 0.02, 0.06);
  for (auto &l : deck)
    if (l == "pair_style granular") l = "pair_style granular/hertz/mindlin";
  std::vector<std::string> layer = LAYER, shell = SHELL;
  if (GetParam().awake_group) {
    std::vector<std::string> d;
    for (const auto &l : deck)
      if (l.rfind("fix wx ", 0) == 0)
        d.push_back("fix wx all wall/cell granular " + CONTACT + " xplane 0 0.04 yplane 0 0.02 zplane 0 NULL contacts");
      else if (l.rfind("fix wy ", 0) == 0 || l.rfind("fix wz ", 0) == 0)
        continue;
      else if (l.rfind("fix gravity ", 0) == 0)
        d.insert(d.end(), {"group sleep_awake empty", "fix gravity sleep_awake gravity 9.81 vector 0 0 -1"});
      else
        d.push_back(l);
    deck = d;
    layer.back() = "group sleep_awake union grains";
    layer.push_back("fix integrate sleep_awake nve/sphere");
    for (auto &l : shell)
      if (l == "fix body intruder rigid single") l += " gravity gravity";
  }
  auto with_scan = [&](const char *scan) {
    const std::string sleep = std::string("fix sleep grains sleep scan ") + scan;
    return deck + layer + std::vector<std::string>{sleep, "run 15000"} + shell +
           std::vector<std::string>{"thermo_style custom step c_intr[1] c_intr[5] f_sleep[1]", "thermo 500",
                                    "run 12000"};
  };
  run(all, with_scan(GetParam().two_ranks));
  run(one, with_scan(GetParam().one_rank));
  auto get = [](LAMMPS_NS::LAMMPS *l, const std::string &v) {
    return l->input->variable->compute_equal(v);
  };
  // the layer slept and the cylinder woke some of it by touch
  EXPECT_GT(get(one, "f_sleep[2]"), 100.0);
  EXPECT_GT(get(one, "f_sleep[3]"), 0.0);
  EXPECT_GT(get(one, "c_intr[5]"), 0.001);
  // sleep decisions are thresholds: one flipped by round-off would change
  // the counts and move the trajectory far more than the round-off bounds
  // of the test above, which therefore hold
  for (int k = 1; k <= 4; k++) {
    const std::string v = "f_sleep[" + std::to_string(k) + "]";
    EXPECT_EQ(get(all, v), get(one, v)) << v;
  }
  for (int i = 1; i <= 19; i++) {
    const std::string v = "c_intr[" + std::to_string(i) + "]";
    const double a = get(all, v), b = get(one, v);
    const double rel = (i >= 12 && i <= 17) ? 1e-6 : 1e-8;
    EXPECT_NEAR(a, b, rel * std::max(1.0, std::fabs(b))) << v << ": " << a << " " << b;
  }
}

// 2 ranks, 1 rank: the choice by work, and each fixed side against the other
INSTANTIATE_TEST_SUITE_P(Scan, ParallelSleep,
                         ::testing::Values(ScanPair{"auto", "auto", "on", false},
                                           ScanPair{"auto", "auto", "off", false},
                                           ScanPair{"sleepers", "wakers", "on", false},
                                           ScanPair{"wakers", "sleepers", "off", false},
                                           ScanPair{"auto", "auto", "on", true},
                                           ScanPair{"sleepers", "wakers", "off", true}),
                         [](const ::testing::TestParamInfo<ScanPair> &p) {
                           return std::string(p.param.two_ranks) + "_" + p.param.one_rank + "_newton_" +
                               p.param.newton + (p.param.awake_group ? "_awake_group" : "");
                         });

}    // namespace
