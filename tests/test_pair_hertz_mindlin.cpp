/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// pair granular/hertz/mindlin against pair granular: the same scene run with
// each, compared per atom (positions, velocities, angular velocities, forces,
// torques) after thousands of steps. The tolerance is zero: the style does
// pair granular's floating-point operations in the same order, so any
// difference, however small, is a bug, and a difference in one contact
// spreads to every atom of the bed within a few hundred steps.
//
// The scene (made once with pair granular): a dense random bed of ~240 grains
// with radii 1-3.25 mm, density 14 kg/m^3, settled under gravity between two
// wall/gran plates (y) on a wall/gran floor, periodic in x (so one rank has
// ghost atoms and newton off has pairs with a ghost partner), with a heavy
// rigid clump of 64 type-2 spheres (fix rigid/small) buried in it.
// Each case reads that bed, gives it the case's materials and runs on with
// neighbor lists rebuilt every 10 steps (history handed over each time).

#include "lammps_fixture.h"

#include "force.h"
#include "neighbor.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

namespace {

struct Material {
  double E, e, mu;
};

// the decks' model (inputs/material.in) for one material
std::string contact(const Material &m)
{
  return "hertz/material " + num(m.E) + " " + num(m.e) +
      " 0.2857142857142857 tangential mindlin NULL 1.0 " + num(m.mu) + " damping coeff_restitution";
}

const Material SOFT{5e6, 0.1, 0.5};    // the tests' usual contact (lammps_fixture.h)

// fix rigid/small, one body; fix rigid single as the decks' intruder (intruder.in)
const char *const RIGID_SMALL = "rigid/small custom i_body";
const char *const RIGID_SINGLE = "rigid single";

// One continuation of the bed: the materials of grains type 1, of the clump
// (type 2) and of grains type 3 (pairs across types are pair granular's
// mixture), the walls' material, step, steps, newton.
struct Case {
  const char *name;
  Material m1, m2, m3, wall;
  double dt;
  int steps;
  bool newton;
  const char *rigid = RIGID_SMALL;    // the clump's fix rigid style and body
};

void PrintTo(const Case &c, std::ostream *os) { *os << c.name; }

// the state compared: per atom by ID
struct State {
  std::vector<double> x, v, omega, f, torque;
  double touching = 0, sliding = 0, clump_contacts = 0;
  LAMMPS_NS::bigint builds = 0;
};

class PairFastTest : public LammpsTest {
 public:
  static std::string bed;    // the settled bed, a restart file

  // ~240 grains and the clump, all at 2 m/s downwards, settle 0.12 s
  // (80,000 steps of 1.5 us, 1/6 of the Rayleigh time of the smallest
  // grain at E = 5 MPa).
  static void SetUpTestSuite()
  {
    bed = scratch() + "pairfast_bed.restart";
    LAMMPS_NS::LAMMPS *l = make(MPI_COMM_WORLD);
    const std::vector<std::string> lines = {
        "units si", "atom_style sphere", "boundary p f f", "atom_modify map array",
        "comm_modify vel yes", "region box block 0 0.03 0 0.03 0 0.2 units box",
        "create_box 3 box", "pair_style granular", "pair_coeff * * " + contact(SOFT),
        "neighbor 0.0005 bin", "neigh_modify delay 0 every 1 check yes exclude type 2 2",
        // grains at random, 6.6 mm apart (more than two largest radii), radii after
        "region ins block 0.0035 0.0265 0.0035 0.0265 0.004 0.18 units box",
        "create_atoms 1 random 240 4821 ins overlap 0.0066 maxtry 500",
        "group grains type 1", "set group grains type/fraction 3 0.5 977",
        "group grains type 1 3", "variable d atom 0.002+0.0045*random(0,1,3319)",
        "set group grains diameter v_d", "set group grains density 14",
        // the clump: a 4 mm cube of 64 1 mm spheres halfway up, 8x a large
        // grain's mass, in a hole cleared of grains; it sinks to the floor
        "region clr block 0.0095 0.0205 0.0095 0.0205 0.0945 0.1055 units box",
        "delete_atoms region clr", "lattice sc 0.001 origin 0.5 0.5 0.5",
        "region cl block 0.0131 0.0171 0.0131 0.0171 0.0981 0.1021 units box",
        "create_atoms 2 region cl", "group clump type 2", "set group clump diameter 0.001",
        "set group clump density 500", "velocity all set 0 0 -2 units box",
        "fix g all gravity 9.81 vector 0 0 -1",
        "fix wy all wall/gran granular " + contact(SOFT) + " yplane 0 0.03",
        "fix wz all wall/gran granular " + contact(SOFT) + " zplane 0 NULL",
        "fix n grains nve/sphere", "fix body all property/atom i_body",
        "set group clump i_body 1", "fix clump clump rigid/small custom i_body",
        "timestep 1.5e-6", "thermo_style custom step", "run 80000", "write_restart " + bed};
    // delete the instance in any case: a second one alive would not get the plugin
    try {
      for (const auto &s : lines) l->input->one(s);
    } catch (...) {
      delete l;
      throw;
    }
    delete l;
  }

 protected:
  // Read the bed and run `c` with pair style `style`; from `from` (a
  // restart file) instead of the bed if given.
  void continue_bed(const std::string &style, const Case &c, const std::string &from = "")
  {
    cmds({"read_restart " + (from.empty() ? bed : from),
          std::string("newton ") + (c.newton ? "on" : "off") + " on", "comm_modify vel yes",
          // a new pair style object: pairs across types are mixed, not the
          // bed's (read_restart restores its models; the history is the
          // neighbor history fix's and survives)
          "pair_style none", "pair_style " + style, "pair_coeff 1 1 " + contact(c.m1), "pair_coeff 2 2 " + contact(c.m2),
          "pair_coeff 3 3 " + contact(c.m3), "neighbor 0.0005 bin",
          // rebuild every 10 steps whether needed or not: history changes hands
          "neigh_modify delay 0 every 10 check no exclude type 2 2",
          "fix g all gravity 9.81 vector 0 0 -1",
          "fix wy all wall/gran granular " + contact(c.wall) + " yplane 0 0.03",
          "fix wz all wall/gran granular " + contact(c.wall) + " zplane 0 NULL",
          "fix n grains nve/sphere", "fix body all property/atom i_body",
          "set group clump i_body 1", std::string("fix clump clump ") + c.rigid,
          "timestep " + num(c.dt),
          "thermo_style custom step", "thermo 0",
          // per-contact output (pair granular's single(), the same for both
          // styles): |Fn| = |force|, |Ft| = p4
          "compute pl all pair/local force p4 cutoff radius",
          "compute cc clump contact/atom grains", "compute ncc clump reduce sum c_cc"});
  }

  void run_case(const std::string &style, const Case &c, int steps)
  {
    continue_bed(style, c);
    cmd("run " + std::to_string(steps));
  }

  State state()
  {
    State s;
    s.x = gather("x", 3);
    s.v = gather("v", 3);
    s.omega = gather("omega", 3);
    s.f = gather("f", 3);
    s.torque = gather("torque", 3);
    s.builds = lmp->neighbor->ncalls;
    return s;
  }

  // contacts now: touching, sliding (|Ft| within 1 % of the cap mu |Fn|:
  // single() uses the velocities of the step's end, half a kick after the
  // force), grain-clump; mu of the pair is passed in (one mu per case)
  void count_contacts(State &s, double mu)
  {
    const auto rows = *static_cast<int *>(lammps_extract_compute(lmp, "pl", LMP_STYLE_LOCAL, LMP_SIZE_ROWS));
    auto a = static_cast<double **>(lammps_extract_compute(lmp, "pl", LMP_STYLE_LOCAL, LMP_TYPE_ARRAY));
    for (int r = 0; r < rows; ++r) {
      const double fn = std::fabs(a[r][0]), ft = a[r][1];
      if (fn == 0.0 && ft == 0.0) continue;
      s.touching += 1;
      if (ft > 0.99 * mu * fn) s.sliding += 1;
    }
    s.clump_contacts = evaluate("c_ncc");
  }

  // every value identical; the first few differences printed
  static void expect_same(const std::vector<double> &a, const std::vector<double> &b, const char *what)
  {
    ASSERT_EQ(a.size(), b.size()) << what;
    size_t differ = 0;
    double worst = 0.0;
    for (size_t k = 0; k < a.size(); ++k)
      if (a[k] != b[k]) {
        const double rel = std::fabs(a[k] - b[k]) / std::max(std::fabs(a[k]), 1e-300);
        worst = std::max(worst, rel);
        if (differ++ < 3)
          ADD_FAILURE() << what << " of atom " << k / 3 + 1 << " [" << k % 3 << "]: " << num(a[k])
                        << " vs " << num(b[k]);
      }
    EXPECT_EQ(differ, 0u) << what << ": " << differ << " of " << a.size()
                          << " values differ, worst relative " << worst;
  }

  static void expect_same(const State &a, const State &b)
  {
    expect_same(a.x, b.x, "position");
    expect_same(a.v, b.v, "velocity");
    expect_same(a.omega, b.omega, "angular velocity");
    expect_same(a.f, b.f, "force");
    expect_same(a.torque, b.torque, "torque");
  }

  void restart_lmp()
  {
    delete lmp;
    lmp = make(MPI_COMM_WORLD);
  }
};

std::string PairFastTest::bed;

class PairFastCase : public PairFastTest, public ::testing::WithParamInterface<Case> {
};

// The same run with both styles: every value identical, and the run did
// exercise what it is meant to (contacts, sliding, the clump, rebuilds).
TEST_P(PairFastCase, SameAsPairGranular)
{
  const Case &c = GetParam();
  run_case("granular", c, c.steps);
  State stock = state();
  count_contacts(stock, c.m1.mu);
  restart_lmp();
  run_case("granular/hertz/mindlin", c, c.steps);
  State fast = state();
  count_contacts(fast, c.m1.mu);

  expect_same(stock, fast);
  EXPECT_EQ(stock.touching, fast.touching);
  EXPECT_EQ(stock.sliding, fast.sliding);

  // the plain x86-64 kernel (the one above is AVX2 where the CPU has it)
  setenv("HELESHAW_PAIR_KERNEL", "sse2", 1);
  restart_lmp();
  run_case("granular/hertz/mindlin", c, c.steps);
  unsetenv("HELESHAW_PAIR_KERNEL");
  SCOPED_TRACE("SSE2 kernel");
  expect_same(stock, state());

  // coverage: a dense bed, the clump in it, history handed over many times
  EXPECT_GT(stock.touching, 200) << "a dense bed has more than one contact per grain";
  EXPECT_GT(stock.clump_contacts, 0) << "the clump touches grains";
  EXPECT_GE(stock.builds, c.steps / 10);
  printf("[ %s ] %d steps: %g contacts, %g at the Coulomb cap (mu %g), %g grain-clump, %lld builds\n",
         c.name, c.steps, stock.touching, stock.sliding, c.m1.mu, stock.clump_contacts,
         static_cast<long long>(stock.builds));
}

// E 5 MPa-5 GPa, e 0.1-0.9, mu 0.05-0.9. dt: 1/6 of the Rayleigh time of the
// smallest grain for the stiffest material present. The 5 GPa grains start
// from a bed settled at 5 MPa, so they push apart at once: collisions, new
// contacts and contacts ending, on top of the persistent ones.
const Material STIFF{5e9, 0.9, 0.05};
const Material SLIPPY{5e6, 0.1, 0.05};
const Material ROUGH{5e6, 0.1, 0.9};
INSTANTIATE_TEST_SUITE_P(
    Beds, PairFastCase,
    ::testing::Values(Case{"soft_newton_on", SOFT, SOFT, SOFT, SOFT, 1.5e-6, 4000, true},
                      Case{"soft_rigid_single", SOFT, SOFT, SOFT, SOFT, 1.5e-6, 4000, true, RIGID_SINGLE},
                      Case{"soft_newton_off", SOFT, SOFT, SOFT, SOFT, 1.5e-6, 4000, false},
                      Case{"sliding_mu0.05", SLIPPY, SLIPPY, SLIPPY, SLIPPY, 1.5e-6, 4000, true},
                      Case{"rough_mu0.9_newton_off", ROUGH, ROUGH, ROUGH, ROUGH, 1.5e-6, 4000, false},
                      Case{"two_materials", ROUGH, ROUGH, STIFF, SOFT, 5e-8, 3000, true},
                      Case{"two_materials_newton_off", ROUGH, SLIPPY, STIFF, STIFF, 5e-8, 3000, false}),
    [](const ::testing::TestParamInfo<Case> &p) {
      std::string n = p.param.name;
      for (auto &ch : n)
        if (ch == '.') ch = '_';
      return n;
    });

// Sliding: at mu 0.05 a good share of the bed's contacts sit at the cap, so
// the Coulomb branch (history rescaled to the capped force) is exercised.
TEST_F(PairFastTest, SlidingBedHasContactsAtTheCap)
{
  const Case c{"slippy", SLIPPY, SLIPPY, SLIPPY, SLIPPY, 1.5e-6, 2000, true};
  run_case("granular/hertz/mindlin", c, c.steps);
  State s = state();
  count_contacts(s, c.m1.mu);
  EXPECT_GT(s.sliding, 0.05 * s.touching) << s.sliding << " of " << s.touching;
}

// A restart in the middle: N steps, write_restart, clear, read_restart
// (the decks give pair_style and pair_coeff again), M more. Both styles
// give the same state after it, and a restart file written with pair
// granular continued with the fast style gives that state too (history
// is interchangeable).
TEST_F(PairFastTest, RestartContinuesIdentically)
{
  const Case c{"restart", ROUGH, SOFT, SLIPPY, SOFT, 1.5e-6, 0, true};
  const std::string file[2] = {scratch() + "pairfast_mid_stock.restart",
                               scratch() + "pairfast_mid_fast.restart"};
  const std::string style[2] = {"granular", "granular/hertz/mindlin"};
  State end[3];
  for (int k = 0; k < 2; ++k) {
    if (k) restart_lmp();
    run_case(style[k], c, 1500);
    cmds({"write_restart " + file[k], "clear", std::string("plugin load ") + plugin_file()});
    continue_bed(style[k], c, file[k]);
    cmd("run 1500");
    end[k] = state();
  }
  restart_lmp();
  continue_bed(style[1], c, file[0]);
  cmd("run 1500");
  end[2] = state();

  expect_same(end[0], end[1]);
  expect_same(end[0], end[2]);
}

// Models this style does not compute are refused at pair_coeff, naming why.
class PairFastBadInput : public LammpsTest, public ::testing::WithParamInterface<BadInput> {
};

TEST_P(PairFastBadInput, IsRefused)
{
  const BadInput &b = GetParam();
  const std::string err = error_of(
      lmp, {"units si", "atom_style sphere", "region box block 0 1 0 1 0 1 units box", "create_box 1 box",
            "pair_style granular/hertz/mindlin", std::string("pair_coeff * * ") + b.args});
  EXPECT_NE(err.find(b.expect), std::string::npos) << "error was: " << err;
  EXPECT_NE(err.find("use pair_style granular"), std::string::npos) << "error was: " << err;
}

INSTANTIATE_TEST_SUITE_P(
    Models, PairFastBadInput,
    ::testing::Values(
        BadInput{"hertz 1e5 0.1 tangential mindlin 1e3 1.0 0.5 damping coeff_restitution",
                 "normal model hertz (only hertz/material)"},
        BadInput{"hooke 1e5 0.1 tangential mindlin 1e3 1.0 0.5 damping coeff_restitution",
                 "normal model hooke"},
        BadInput{"dmt 5e6 0.1 0.3 0.0 tangential mindlin NULL 1.0 0.5 damping viscoelastic",
                 "normal model dmt"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential mindlin NULL 1.0 0.5",
                 "damping model viscoelastic (only coeff_restitution; viscoelastic is pair granular's default"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji",
                 "damping model tsuji"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential linear_history 1e3 1.0 0.5 damping coeff_restitution",
                 "tangential model linear_history (only mindlin)"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential mindlin_rescale NULL 1.0 0.5 damping coeff_restitution",
                 "tangential model mindlin_rescale"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential mindlin/force NULL 1.0 0.5 damping coeff_restitution",
                 "tangential model mindlin/force"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential mindlin NULL 0.5 0.5 damping coeff_restitution",
                 "xt = 0.5"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential mindlin NULL 1.0 0.5 damping coeff_restitution "
                 "rolling sds 1e3 1.0 0.1",
                 "rolling model sds"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential mindlin NULL 1.0 0.5 damping coeff_restitution "
                 "twisting marshall",
                 "twisting model marshall"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential mindlin NULL 1.0 0.5 damping coeff_restitution "
                 "heat area 1.0",
                 "heat model area"},
        BadInput{"hertz/material 5e6 0.1 0.3 tangential mindlin NULL 1.0 0.5 damping coeff_restitution "
                 "limit_damping",
                 "limit_damping"}));

// The model it does compute is accepted with a given kt as with NULL, and
// a per-type pair_coeff refused for one pair leaves no doubt which.
TEST_F(PairFastTest, AcceptsGivenKtAndNamesTheRefusedPair)
{
  EXPECT_EQ(error_of(lmp, {"units si", "atom_style sphere", "region box block 0 1 0 1 0 1 units box",
                           "create_box 2 box", "pair_style granular/hertz/mindlin",
                           "pair_coeff 1 1 hertz/material 5e6 0.1 0.3 tangential mindlin 2e6 1.0 0.5 "
                           "damping coeff_restitution"}),
            "");
  const std::string err = error_of(lmp, {"pair_coeff 2 2 hertz/material 5e6 0.1 0.3 tangential mindlin "
                                         "NULL 1.0 0.5 damping viscoelastic"});
  EXPECT_NE(err.find("damping model viscoelastic"), std::string::npos) << err;
}

// A given kt gives the same run as pair granular with that kt (the
// constant is taken from the coefficient, not derived).
TEST_F(PairFastTest, GivenKtSameAsPairGranular)
{
  Material m = SOFT;
  State s[2];
  const std::string style[2] = {"granular", "granular/hertz/mindlin"};
  for (int k = 0; k < 2; ++k) {
    if (k) restart_lmp();
    const Case c{"kt", m, m, m, m, 1.5e-6, 0, true};
    continue_bed(style[k], c);
    cmds({"pair_coeff * * hertz/material 5e6 0.1 0.3 tangential mindlin 1.5e6 1.0 0.7 damping coeff_restitution",
          "run 1000"});
    s[k] = state();
  }
  expect_same(s[0], s[1]);
}

}    // namespace
