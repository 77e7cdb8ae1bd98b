/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// fix sleep: sleepers do not move, keep their pair history, wake when
// touched or loaded, survive restart files, whether the integrator and
// gravity act on every grain or on the awake ones (group sleep_awake); the
// pair style skips only rows of sleepers among sleepers; with no sleeper
// the run is the run without the fix, bit for bit; bad keywords are refused.

#include "lammps_fixture.h"

#include "fix.h"
#include "group.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "neigh_list.h"
#include "pair.h"

#include <map>
#include <utility>

namespace {

class SleepTest : public LammpsTest {
 protected:
  // 40 grains (radius 1.5-2 mm, density 14) rained into a 2 cm square column
  // with walls and a floor, settled for 0.35 s: a small pile with loaded
  // contacts (tangential history non-zero). moving: the group of the
  // integrator and gravity, all or sleep_awake (fix sleep's awake grains,
  // all of them until the fix is defined)
  void pile(const std::string &sleep_fix = "", const std::string &moving = "all")
  {
    cmds({"units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
          "comm_modify vel yes", "newton off", "region box block 0 0.02 0 0.02 0 0.08 units box",
          "create_box 1 box", "region fill block 0.002 0.018 0.002 0.018 0.002 0.078 units box",
          "create_atoms 1 random 40 4711 fill overlap 0.004 units box",
          "variable d atom 0.003+0.001*(id%5)/4", "set type 1 diameter v_d", "set type 1 density 14",
          "neighbor 0.001 bin", "neigh_modify delay 0 every 1 check yes", "pair_style granular/hertz/mindlin",
          "pair_coeff * * " + CONTACT, "group sleep_awake union all",
          "fix cell all wall/cell granular " + CONTACT + " xplane 0 0.02 yplane 0 0.02 zplane 0 NULL",
          "fix integrate " + moving + " nve/sphere", "fix gravity " + moving + " gravity 9.81 vector 0 0 -1"});
    if (!sleep_fix.empty()) lammps_commands_string(lmp, sleep_fix.c_str());
    cmds({"timestep 2e-6", "run 175000"});
  }
  double sleeping() { return evaluate("f_sleep[1]"); }
  // the pile with a per-atom load (variable fz; fix addforce before fix
  // sleep, as it requires), settled: its first sleeper's index and weight
  std::pair<int, double> loaded_pile()
  {
    pile("variable fz atom 0*id\nfix load all addforce 0 0 v_fz\nfix sleep all sleep");
    cmd("run 25000");
    const int k = first_sleeper();
    return {k, k < 0 ? 0.0 : evaluate("mass[" + std::to_string(k + 1) + "]*9.81")};
  }
  void expect_sleepers_still();
  void expect_restart_keeps_state(const std::string &moving);
  void expect_couple_wakes(const std::string &moving);

  // the history of every touching pair, by the pair's atom IDs (lower first)
  std::map<std::pair<int, int>, std::vector<double>> pair_history()
  {
    auto fh = dynamic_cast<LAMMPS_NS::FixNeighHistory *>(lmp->modify->get_fix_by_id("NEIGH_HISTORY_GRANULAR"));
    std::map<std::pair<int, int>, std::vector<double>> h;
    auto list = lmp->force->pair->list;
    auto tag = lmp->atom->tag;
    for (int ii = 0; ii < list->inum; ii++) {
      const int i = list->ilist[ii];
      for (int jj = 0; jj < list->numneigh[i]; jj++) {
        const int j = list->firstneigh[i][jj] & NEIGHMASK;
        if (!fh->firstflag[i][jj]) continue;
        const double *v = &fh->firstvalue[i][3 * jj];
        h[{std::min(tag[i], tag[j]), std::max(tag[i], tag[j])}] = {v[0], v[1], v[2]};
      }
    }
    return h;
  }
  // the index (atom ID - 1) of the sleeper with the lowest ID, -1 if none
  int first_sleeper()
  {
    const auto s = state();
    for (size_t i = 0; i < s.size(); i++)
      if (s[i] == 1.0) return static_cast<int>(i);
    return -1;
  }
  // 1 asleep, 0 awake, by atom ID (fix sleep's per-atom vector)
  std::vector<double> state()
  {
    std::vector<double> data(static_cast<size_t>(lammps_get_natoms(lmp)));
    lammps_gather(lmp, "f_sleep", 1, 1, data.data());
    return data;
  }
};

// Without a sleeper (a sleep time longer than the run) the fix changes
// nothing: positions, velocities and spins equal a run without it, bit for bit.
TEST_F(SleepTest, NoSleeperLeavesTheRunAsItWas)
{
  pile();
  auto x0 = gather("x", 3), v0 = gather("v", 3), w0 = gather("omega", 3);
  delete lmp;
  lmp = make(MPI_COMM_WORLD);
  pile("fix sleep all sleep time 10");
  EXPECT_EQ(sleeping(), 0.0);
  expect_bitwise_equal({x0, v0, w0}, {gather("x", 3), gather("v", 3), gather("omega", 3)}, "after 0.35 s",
                       {"x", "v", "omega"});
}

// The settled pile falls asleep; while nothing disturbs it its sleepers keep
// their positions to the bit and have zero velocity and spin.
TEST_F(SleepTest, ASleeperNeverMoves)
{
  pile("fix sleep all sleep");
  expect_sleepers_still();
}

// The same with the integrator and gravity on the awake grains only: the
// sleepers are out of their loops, and sleep_awake holds the others.
TEST_F(SleepTest, ASleeperLeftOutOfTheIntegratorNeverMoves)
{
  pile("fix sleep all sleep", "sleep_awake");
  expect_sleepers_still();
  EXPECT_EQ(evaluate("count(sleep_awake)"), 40.0 - sleeping());
  auto s = state();
  const int awakebit = lmp->group->bitmask[lmp->group->find("sleep_awake")];
  for (int i = 0; i < lmp->atom->nlocal; i++)
    EXPECT_EQ((lmp->atom->mask[i] & awakebit) != 0, s[lmp->atom->tag[i] - 1] == 0.0) << "atom " << lmp->atom->tag[i];
}

void SleepTest::expect_sleepers_still()
{
  cmd("run 25000");
  const double n = sleeping();
  EXPECT_GE(n, 20.0) << "most of a settled pile sleeps within 0.4 s";
  auto s0 = state();
  auto x0 = gather("x", 3);
  const double woke0 = evaluate("f_sleep[3]+f_sleep[4]");
  cmd("run 5000");
  auto s1 = state();
  auto x1 = gather("x", 3), v1 = gather("v", 3), w1 = gather("omega", 3);
  int checked = 0;
  for (size_t i = 0; i < s0.size(); i++) {
    if (s0[i] != 1.0 || s1[i] != 1.0) continue;
    checked++;
    for (int c = 0; c < 3; c++) {
      EXPECT_EQ(x0[3 * i + c], x1[3 * i + c]) << "atom " << i + 1;
      EXPECT_EQ(v1[3 * i + c], 0.0) << "atom " << i + 1;
      EXPECT_EQ(w1[3 * i + c], 0.0) << "atom " << i + 1;
    }
  }
  EXPECT_GT(checked, 0);
  // a sleeper that stayed asleep through both snapshots may still have woken
  // and slept again in between; the count says whether any did
  if (evaluate("f_sleep[3]+f_sleep[4]") == woke0) EXPECT_EQ(checked, static_cast<int>(n));
}

// A grain dropped onto the sleeping pile wakes what it hits before the
// contact is computed, and a pair of sleepers keeps its history untouched,
// step by step, until one of them wakes.
TEST_F(SleepTest, PairHistoryIsKeptWhileAsleepAndTouchWakes)
{
  pile("fix sleep all sleep");
  cmd("run 25000");
  ASSERT_GE(sleeping(), 20.0);
  // a 4 mm grain 2 mm above the pile's top (highest centre + 2 rmax), falling at 0.5 m/s
  const double top = evaluate("bound(all,zmax)");
  cmds({"create_atoms 1 single 0.01 0.01 " + num(top + 0.006) + " units box", "set atom 41 diameter 0.004",
        "set atom 41 density 14", "group dropped id 41", "velocity dropped set 0 0 -0.5"});
  cmd("run 0 post no");
  auto prev_state = state();
  auto prev_hist = pair_history();
  int kept = 0;
  for (int step = 0; step < 4000; step++) {
    cmd("run 1 pre no post no");
    auto s = state();
    auto h = pair_history();
    // both asleep before and after the step: not computed, history as it was
    for (const auto &kv : h) {
      const int a = kv.first.first - 1, b = kv.first.second - 1;
      if (prev_state[a] == 1.0 && prev_state[b] == 1.0 && s[a] == 1.0 && s[b] == 1.0) {
        auto old = prev_hist.find(kv.first);
        ASSERT_NE(old, prev_hist.end());
        for (int c = 0; c < 3; c++) EXPECT_EQ(kv.second[c], old->second[c]) << "pair " << a + 1 << " " << b + 1;
        kept++;
      }
    }
    prev_state = s;
    prev_hist = h;
  }
  EXPECT_GT(kept, 1000);
  EXPECT_GT(evaluate("f_sleep[3]"), 0.0) << "the dropped grain woke the grains it hit";
  // no sleeper overlaps the dropped grain: it was woken before the contact
  auto x = gather("x", 3), r = gather("radius", 1), s = state();
  for (size_t i = 0; i + 1 < s.size(); i++) {
    if (s[i] != 1.0) continue;
    double d2 = 0.0;
    for (int c = 0; c < 3; c++) d2 += (x[3 * i + c] - x[3 * 40 + c]) * (x[3 * i + c] - x[3 * 40 + c]);
    const double rs = r[i] + r[40];
    EXPECT_GE(d2, rs * rs * (1 - 1e-6)) << "sleeper " << i + 1 << " overlaps the dropped grain";
  }
}

// A load on a sleeper wakes it once it departs from its reference by more
// than the force fraction of its weight (here 0.1): 0.05 weights leave it
// asleep, 0.5 weights wake it, without anything touching it.
TEST_F(SleepTest, ALoadWakesASleeper)
{
  const auto [k, w] = loaded_pile();
  ASSERT_GE(k, 0);
  const std::string id = std::to_string(k + 1);
  cmds({"variable fz atom -(id==" + id + ")*0.05*" + num(w), "run 10"});
  EXPECT_EQ(state()[k], 1.0) << "0.05 of its weight";
  cmds({"variable fz atom -(id==" + id + ")*0.5*" + num(w), "run 10"});
  EXPECT_EQ(state()[k], 0.0) << "0.5 of its weight";
  EXPECT_GE(evaluate("f_sleep[4]"), 1.0);
}

// A sleeper's load is tested against what it carried when it fell asleep,
// however often its neighbours change state: a neighbour's change moves the
// reference by the jump of the contact that starts or stops being computed,
// and the departure the sleeper had carries over. A sleeper takes 0.07 of its
// weight (below force 0.1), a touching sleeper wakes (loaded for one step, so
// that it hardly moves), and 0.07 more (0.14 in all) wake the first; a
// reference taken anew at the neighbour's change would have forgiven the
// first 0.07 and left it asleep.
TEST_F(SleepTest, ADepartureCarriesOverANeighboursChange)
{
  loaded_pile();
  const auto s = state();
  int k = 0, j = 0;    // atom IDs of two touching sleepers
  for (const auto &contact : pair_history())
    if (s[contact.first.first - 1] == 1.0 && s[contact.first.second - 1] == 1.0) {
      k = contact.first.first;
      j = contact.first.second;
      break;
    }
  ASSERT_GT(k, 0) << "two touching sleepers";
  const std::string idk = std::to_string(k), idj = std::to_string(j);
  const double wk = evaluate("mass[" + idk + "]*9.81"), wj = evaluate("mass[" + idj + "]*9.81");
  const std::string on_k = "-(id==" + idk + ")*" + num(wk);
  cmds({"variable fz atom " + on_k + "*0.07", "run 10"});
  ASSERT_EQ(state()[k - 1], 1.0) << "0.07 of its weight";
  cmds({"variable fz atom " + on_k + "*0.07-(id==" + idj + ")*" + num(wj), "run 1"});
  cmds({"variable fz atom " + on_k + "*0.07", "run 10"});
  ASSERT_EQ(state()[j - 1], 0.0) << "the neighbour woke";
  ASSERT_EQ(state()[k - 1], 1.0) << "the neighbour's change alone does not wake it";
  const double woke = evaluate("f_sleep[4]");
  cmds({"variable fz atom " + on_k + "*0.14", "run 10"});
  EXPECT_EQ(state()[k - 1], 0.0) << "0.14 of its weight since it fell asleep";
  EXPECT_GT(evaluate("f_sleep[4]"), woke);
}

// A grain woken by load starts from rest with its whole load: the half kick
// and the force it keeps for the next step are what all its contacts put on
// it, not the computed ones alone (its contacts with sleepers, skipped, hold
// up its weight). A sleeper loaded past force (0.1) wakes at the step's end;
// the force it keeps is compared with its whole force at the same position,
// all contacts computed (a run 0). They differ by its balance when it fell
// asleep, below steady (0.1 of its weight), and by one step's change of its
// load: 0.2 of its weight bounds both. The computed load alone is off by the
// support of its sleeping neighbours, about its weight.
TEST_F(SleepTest, AGrainWokenByLoadStartsWithItsWholeLoad)
{
  const auto [k, w] = loaded_pile();
  ASSERT_GE(k, 0);
  const std::string id = std::to_string(k + 1);
  cmds({"variable fz atom -(id==" + id + ")*0.5*" + num(w), "run 1"});
  ASSERT_EQ(state()[k], 0.0) << "woken by 0.5 of its weight";
  const auto kept = gather("f", 3);
  cmd("run 0");
  const auto whole = gather("f", 3);
  double d2 = 0.0;
  for (int c = 0; c < 3; c++) d2 += (kept[3 * k + c] - whole[3 * k + c]) * (kept[3 * k + c] - whole[3 * k + c]);
  EXPECT_LT(std::sqrt(d2), 0.2 * w) << "force kept " << kept[3 * k + 2] << ", whole " << whole[3 * k + 2]
                                     << " (z), weight " << w;
}

// A torque on one atom, set from the test (LAMMPS has no per-atom torque
// fix): a couple on a grain, no net force.
class FixTorqueOnAtom : public LAMMPS_NS::Fix {
 public:
  FixTorqueOnAtom(LAMMPS_NS::LAMMPS *l, int narg, char **arg) : Fix(l, narg, arg) {}
  int setmask() override { return LAMMPS_NS::FixConst::POST_FORCE; }
  void setup(int vflag) override { post_force(vflag); }
  void post_force(int) override
  {
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->tag[i] == target) atom->torque[i][1] += ty;
  }
  LAMMPS_NS::tagint target = 0;
  double ty = 0.0;
};

LAMMPS_NS::Fix *create_torque_on_atom(LAMMPS_NS::LAMMPS *l, int narg, char **arg)
{
  return new FixTorqueOnAtom(l, narg, arg);
}

// A couple on a sleeper (a torque and no net force, as on a grain sheared
// between neighbours moving apart) wakes it once it departs from its
// reference by more than the force fraction of its weight times its radius
// (here 0.1): 0.05 leave it asleep, 0.5 wake it.
TEST_F(SleepTest, ACoupleWakesASleeper)
{
  // the torque added before fix sleep, as it requires
  expect_couple_wakes("all");
}

// The same on the pile integrated on sleep_awake: the torque fix, on
// sleep_awake too, reaches the sleeper all the same (it ignores its group),
// so the fix leaves sleepers out of its zeroing; the couple wakes it (each
// run's first step visits every sleeper, quiet or not).
TEST_F(SleepTest, ACoupleWakesASleeperLeftOutOfTheIntegrator)
{
  expect_couple_wakes("sleep_awake");
}

void SleepTest::expect_couple_wakes(const std::string &moving)
{
  (*lmp->modify->fix_map)["torque/on/atom"] = &create_torque_on_atom;
  pile("fix twist " + moving + " torque/on/atom\nfix sleep all sleep", moving);
  cmd("run 25000");
  const int k = first_sleeper();
  ASSERT_GE(k, 0);
  const std::string id = std::to_string(k + 1);
  const double wr = evaluate("mass[" + id + "]*9.81*radius[" + id + "]");
  auto twist = dynamic_cast<FixTorqueOnAtom *>(lmp->modify->get_fix_by_id("twist"));
  twist->target = k + 1;
  twist->ty = 0.05 * wr;
  cmd("run 10");
  EXPECT_EQ(state()[k], 1.0) << "0.05 of its weight times its radius";
  twist->ty = 0.5 * wr;
  cmd("run 10");
  EXPECT_EQ(state()[k], 0.0) << "0.5 of its weight times its radius";
  EXPECT_GE(evaluate("f_sleep[4]"), 1.0);
  EXPECT_NE(gather("omega", 3)[3 * k + 1], 0.0) << "the woken grain turns under the couple";
}

// The pile with the integrator and gravity on every grain (the fix zeroes
// the sleepers and visits all of them at every step's end) and on
// sleep_awake (sleepers out of both loops; a quiet sleeper, tested once,
// is not visited again until a change near it), then a grain dropped onto
// it that wakes grains by touch and by load, and the pile falling asleep
// again (time 1 ms, force and steady 1, for many changes of state in a
// short run): the same run, bit for bit
// (positions, velocities, spins, states and the fix's counts).
TEST_F(SleepTest, TheAwakeGroupRunsTheZeroedRunToTheBit)
{
  auto drop = [&](const std::string &moving) {
    pile("fix sleep all sleep time 1e-3 force 1 steady 1", moving);
    cmd("run 25000");
    const double top = evaluate("bound(all,zmax)");
    cmds({"create_atoms 1 single 0.01 0.01 " + num(top + 0.006) + " units box", "set atom 41 diameter 0.004",
          "set atom 41 density 14", "group dropped id 41", "velocity dropped set 0 0 -0.5"});
    cmd("run 40000");
    std::vector<double> counts;
    for (int n = 1; n <= 4; n++) counts.push_back(evaluate("f_sleep[" + std::to_string(n) + "]"));
    return std::vector<std::vector<double>>{gather("x", 3), gather("v", 3), gather("omega", 3), state(), counts};
  };
  const auto zeroed = drop("all");
  delete lmp;
  lmp = make(MPI_COMM_WORLD);
  const auto awake = drop("sleep_awake");
  // (30 of 41 asleep at the end, 242 wakes by touch and 273 by load here)
  EXPECT_GT(zeroed[4][2], 0.0) << "the dropped grain woke grains by touch";
  EXPECT_GT(zeroed[4][3], 0.0) << "loads woke grains";
  EXPECT_GE(zeroed[4][0], 20.0) << "most of the pile sleeps again";
  expect_bitwise_equal(zeroed, awake, "0.08 s after the drop", {"x", "v", "omega", "state", "counts"});
}

// At every step's forces, a row the pair style skips (fix sleep's quiet)
// is a sleeper's whose every neighbour in the pair's list sleeps, so that
// skipping it skips only pairs of sleepers: checked after the forces
// (post_force, while the quiet rows are current; on group sleep_awake,
// which it ignores, so that fix sleep needs it neither first nor zeroing).
class FixCheckQuiet : public LAMMPS_NS::Fix {
 public:
  FixCheckQuiet(LAMMPS_NS::LAMMPS *l, int narg, char **arg) : Fix(l, narg, arg) {}
  int setmask() override { return LAMMPS_NS::FixConst::POST_FORCE; }
  void post_force(int) override
  {
    auto sleep = modify->get_fix_by_id("sleep");
    int dim;
    const int *quiet = static_cast<int *>(sleep->extract("quiet", dim));
    if (!quiet) return;
    steps++;
    const int sleepbit = *static_cast<int *>(sleep->extract("sleepbit", dim));
    const int *mask = atom->mask;
    auto list = force->pair->list;
    for (int ii = 0; ii < list->inum; ii++) {
      const int i = list->ilist[ii];
      int awake_neighbours = 0;
      for (int jj = 0; jj < list->numneigh[i]; jj++)
        awake_neighbours += !(mask[list->firstneigh[i][jj] & NEIGHMASK] & sleepbit);
      if (quiet[i]) {
        rows++;
        if (!(mask[i] & sleepbit) || awake_neighbours) wrong++;
      } else if ((mask[i] & sleepbit) && !awake_neighbours && list->numneigh[i])
        missed++;
    }
  }
  long steps = 0, rows = 0, wrong = 0, missed = 0;
};

LAMMPS_NS::Fix *create_check_quiet(LAMMPS_NS::LAMMPS *l, int narg, char **arg)
{
  return new FixCheckQuiet(l, narg, arg);
}

// The settled pile, then a grain dropped onto it: grains wake and fall
// asleep again, the lists are rebuilt, and at every step the quiet rows
// hold only sleepers among sleepers. Rows of sleepers among sleepers that
// are not quiet cost time, not correctness; few are expected (a sleeper's
// full list holds every atom within the largest cutoff, its half list only
// those within the pair's own): at most a tenth of the quiet ones.
TEST_F(SleepTest, QuietRowsHoldOnlySleepers)
{
  (*lmp->modify->fix_map)["check/quiet"] = &create_check_quiet;
  pile("fix sleep all sleep", "sleep_awake");
  cmd("run 25000");
  ASSERT_GE(sleeping(), 20.0);
  const double top = evaluate("bound(all,zmax)");
  cmds({"create_atoms 1 single 0.01 0.01 " + num(top + 0.006) + " units box", "set atom 41 diameter 0.004",
        "set atom 41 density 14", "group dropped id 41", "group sleep_awake union dropped",
        "velocity dropped set 0 0 -0.5", "fix check sleep_awake check/quiet", "run 5000"});
  auto check = dynamic_cast<FixCheckQuiet *>(lmp->modify->get_fix_by_id("check"));
  EXPECT_EQ(check->steps, 5000);
  EXPECT_GT(check->rows, 5000) << "sleepers among sleepers are skipped";
  EXPECT_EQ(check->wrong, 0) << "a skipped row with an awake atom";
  EXPECT_LE(check->missed, check->rows / 10);
  EXPECT_GT(evaluate("f_sleep[3]"), 0.0) << "the dropped grain woke the grains it hit";
}

// A grain thrown up at 4 mm/s stays slower than 1 cm/s for 1.4 ms, over the
// top of its flight until it falls back at 1 cm/s ((0.004 + 0.01) / g),
// longer than time 1 ms: counted steady while its net force (its weight) is
// below steady 10 weights, it falls asleep in the air; with the default
// steady 0.1 it is not in balance and stays awake, whatever force.
TEST_F(SleepTest, SteadyKeepsAGrainInFlightAwake)
{
  auto fell = [&](const std::string &keywords) {
    // a fresh instance per case (clear would drop the plugin's styles)
    delete lmp;
    lmp = make_second(MPI_COMM_WORLD);
    cmds({"units si", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
          "region box block 0 0.02 0 0.02 0 0.02 units box",
          "create_box 1 box", "create_atoms 1 single 0.01 0.01 0.01 units box", "set type 1 diameter 0.003",
          "set type 1 density 14", "velocity all set 0 0 0.004 units box", "pair_style granular/hertz/mindlin",
          "pair_coeff * * " + CONTACT, "fix integrate all nve/sphere", "fix gravity all gravity 9.81 vector 0 0 -1",
          "fix sleep all sleep speed 0.01 time 1e-3 " + keywords, "timestep 2e-6", "run 1000"});
    return evaluate("f_sleep[2]");
  };
  EXPECT_GE(fell("force 10 steady 10"), 1.0) << "steady 10: asleep at the top of its flight";
  EXPECT_EQ(fell("force 10"), 0.0) << "the default steady 0.1: awake in flight";
}

// A grain a waker touches does not fall asleep: its contact is not steady
// (asleep, it would be woken at the next step with its velocity and spin
// zeroed, a drag on what moves it). In the settled pile the grain with the
// most contacts is left out of the fix's group, so it is a waker however
// slow; at no step's end is a grain that touches it asleep, while the rest
// of the pile falls asleep.
TEST_F(SleepTest, AGrainTouchingAWakerStaysAwake)
{
  pile();
  auto x = gather("x", 3), r = gather("radius", 1);
  const int n = static_cast<int>(r.size());
  auto touching = [&](int i, int j) {
    double d2 = 0.0;
    for (int c = 0; c < 3; c++) d2 += (x[3 * i + c] - x[3 * j + c]) * (x[3 * i + c] - x[3 * j + c]);
    return d2 < (r[i] + r[j]) * (r[i] + r[j]);
  };
  int k = 0, most = 0;
  for (int i = 0; i < n; i++) {
    int m = 0;
    for (int j = 0; j < n; j++) m += j != i && touching(i, j);
    if (m > most) most = m, k = i;
  }
  ASSERT_GE(most, 2);
  // time 1 ms (500 steps): without the rule a neighbour of atom k would fall
  // asleep and be woken again every 500 steps, asleep for one step's end;
  // 0.02 s first, for the pile to slow below speed
  cmds({"group waker id " + std::to_string(k + 1), "group grains subtract all waker",
        "fix sleep grains sleep time 1e-3 force 1 steady 1", "run 10000"});
  int checked = 0;
  for (int step = 0; step < 1500; step++) {
    cmd("run 1 pre no post no");
    auto s = state();
    x = gather("x", 3);
    for (int i = 0; i < n; i++) {
      if (i == k || !touching(i, k)) continue;
      checked++;
      ASSERT_EQ(s[i], 0.0) << "atom " << i + 1 << " touches the waker asleep, step " << step + 1;
    }
  }
  EXPECT_GE(checked, 1500 * 2) << "the waker touches the pile throughout";
  EXPECT_GE(sleeping(), 20.0) << "the rest of the pile sleeps";
}

// Keyword awake: no grain inside the region is asleep at a step's end, and
// a sleeper the region reaches wakes. The region covers the pile's half
// x < 1 cm while the pile settles and 0.05 s on (the other half falls asleep), then moves
// onto the other half: at the next step every sleeper is inside it and
// wakes, and the grains it left cannot fall asleep in that one step (their
// slow count starts at the step they leave it).
TEST_F(SleepTest, TheAwakeRegionKeepsItsGrainsAwakeAndWakesWhatItReaches)
{
  pile("variable shift equal 0.0\n"
       "region zone block -0.01 0.01 -1 1 -1 1 units box move v_shift NULL NULL\n"
       "fix sleep all sleep awake zone");
  cmd("run 25000");
  auto x = gather("x", 3);
  auto s = state();
  int inside = 0;
  for (size_t i = 0; i < s.size(); i++)
    if (x[3 * i] < 0.01) {
      inside++;
      EXPECT_EQ(s[i], 0.0) << "atom " << i + 1 << " asleep inside the region";
    }
  const double asleep = sleeping();
  EXPECT_GE(inside, 10) << "the region holds grains";
  EXPECT_GE(asleep, 5.0) << "the half outside it falls asleep";
  EXPECT_EQ(evaluate("f_sleep[5]"), 0.0);
  cmds({"variable shift equal 0.02", "run 1"});
  EXPECT_EQ(sleeping(), 0.0);
  EXPECT_EQ(evaluate("f_sleep[5]"), asleep) << "every sleeper woken by the region";
}

// A restart file keeps who sleeps: read back with the fix re-specified,
// the same atoms sleep and the pile goes on as it would have, bit for bit.
TEST_F(SleepTest, RestartKeepsTheSleepState)
{
  expect_restart_keeps_state("all");
}

TEST_F(SleepTest, RestartKeepsTheSleepStateLeftOutOfTheIntegrator)
{
  expect_restart_keeps_state("sleep_awake");
}

void SleepTest::expect_restart_keeps_state(const std::string &moving)
{
  pile("fix sleep all sleep", moving);
  cmd("run 25000");
  const std::string file = scratch() + "sleep.restart";
  cmd("write_restart " + file);
  cmd("run 2000");
  auto s_run = state();
  auto x_run = gather("x", 3), v_run = gather("v", 3);
  delete lmp;
  lmp = make(MPI_COMM_WORLD);
  cmds({"read_restart " + file, "neighbor 0.001 bin", "neigh_modify delay 0 every 1 check yes",
        "comm_modify vel yes", "pair_style granular/hertz/mindlin", "pair_coeff * * " + CONTACT,
        "fix cell all wall/cell granular " + CONTACT + " xplane 0 0.02 yplane 0 0.02 zplane 0 NULL",
        "fix integrate " + moving + " nve/sphere", "fix gravity " + moving + " gravity 9.81 vector 0 0 -1",
        "fix sleep all sleep", "timestep 2e-6", "run 2000"});
  expect_bitwise_equal({s_run, x_run, v_run}, {state(), gather("x", 3), gather("v", 3)}, "2000 steps on",
                       {"state", "x", "v"});
}

// Beside a compute with a neighbor list of its own (contact/atom, as in.pour's
// bed summary uses) the fix's full list leaves LAMMPS a list it can build, and
// the contacts counted are the overlapping pairs of the settled pile.
TEST_F(SleepTest, WorksBesideAComputeWithItsOwnNeighborList)
{
  pile("fix sleep all sleep");
  cmds({"compute contacts all contact/atom", "compute ncontacts all reduce sum c_contacts", "run 0 post no"});
  auto x = gather("x", 3), r = gather("radius", 1);
  int overlapping = 0;
  for (size_t i = 0; i < r.size(); i++)
    for (size_t j = i + 1; j < r.size(); j++) {
      double d2 = 0.0;
      for (int c = 0; c < 3; c++) d2 += (x[3 * i + c] - x[3 * j + c]) * (x[3 * i + c] - x[3 * j + c]);
      if (d2 <= (r[i] + r[j]) * (r[i] + r[j])) overlapping++;    // contact/atom's test
    }
  EXPECT_GT(overlapping, 0);
  // each contact counted at both of its grains
  EXPECT_EQ(evaluate("c_ncontacts"), 2.0 * overlapping);
}

class SleepErrorTest : public LammpsTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(SleepErrorTest, BadInputIsRefusedNamingTheKeyword)
{
  cmds({"units si", "atom_style sphere", "region box block 0 0.01 0 0.01 0 0.01 units box", "create_box 1 box"});
  auto msg = error_of(lmp, {std::string("fix sleep all sleep ") + GetParam().args});
  EXPECT_NE(msg.find(GetParam().expect), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(Keywords, SleepErrorTest,
                         ::testing::Values(BadInput{"speed 0", "speed must be > 0"},
                                           BadInput{"speed -1", "speed must be > 0"},
                                           BadInput{"time 0", "time must be > 0"},
                                           BadInput{"force 0", "force must be in (0, 10]"},
                                           BadInput{"force 11", "force must be in (0, 10]"},
                                           BadInput{"steady 0", "steady must be in (0, 10]"},
                                           BadInput{"steady 11", "steady must be in (0, 10]"},
                                           BadInput{"speed", "keyword speed needs a value"},
                                           BadInput{"scan both", "scan must be auto, wakers or sleepers"},
                                           BadInput{"awake nozone", "region nozone does not exist"},
                                           BadInput{"awake", "keyword awake needs a value"},
                                           BadInput{"sleepy 1", "unknown keyword sleepy"}));

// The scene's requirements: the pair style that skips sleepers, gravity for the weight
TEST_F(LammpsTest, SleepNeedsItsPairStyleAndGravity)
{
  cmds({"units si", "atom_style sphere", "comm_modify vel yes", "region box block 0 0.01 0 0.01 0 0.01 units box",
        "create_box 1 box", "create_atoms 1 single 0.005 0.005 0.005 units box", "pair_style granular", "pair_coeff * * " + CONTACT,
        "fix sleep all sleep"});
  auto msg = error_of(lmp, {"run 0"});
  EXPECT_NE(msg.find("needs pair_style granular/hertz/mindlin"), std::string::npos) << msg;
  cmds({"pair_style granular/hertz/mindlin", "pair_coeff * * " + CONTACT});
  msg = error_of(lmp, {"run 0"});
  EXPECT_NE(msg.find("needs fix gravity"), std::string::npos) << msg;
}

}    // namespace
