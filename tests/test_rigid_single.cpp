/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// fix rigid/single against fix rigid single: the same scene run with each in
// two LAMMPS instances, compared atom by atom (positions, velocities,
// forces, torques, angular velocities) and body by body (fix rigid's global
// array: centre, velocity, force, torque, ...). Tolerance: none. rigid/single
// does fix rigid's floating-point operations in the same order (sums over
// the body's atoms in index order, the atoms' own torques after all forces),
// so any difference is a bug; a difference in one step spreads to the whole
// scene within a few hundred.
//
// The scene: a hollow body (a 7 x 6 x 7 box of 1 mm spheres with its inside
// removed, like the decks' shell intruder) thrown down at 2 m/s, tumbling,
// onto ~150 grains on a wall/gran floor between wall/gran plates; lists
// rebuilt as the body moves (the body's atoms change places on each
// rebuild and sort). Variants: the body crossing a periodic boundary (its
// atoms' image flags differ from the centre's), gravity on the body's
// centre (fix rigid's gravity keyword), the virial tallied on some steps
// (fix rigid's own loops run then), a restart, 2 ranks (mpi2.rigid_single).
//
// One deliberate difference: fix rigid's setup() leaves the gravity keyword's
// weight out of the first half step of every run; rigid/single puts it in
// (SplitRunKeepsTheWeight). The gravity variant therefore runs in one piece,
// its gravity switched on after step 0, where the two agree bitwise.

#include "lammps_fixture.h"

#include "fix.h"
#include "neighbor.h"

#include <cmath>

namespace {

struct Variant {
  const char *name;
  bool periodic;     // boundary p f f, the body crossing x = 0
  bool gravity_com;  // fix rigid ... gravity (the body's atoms feel no fix gravity)
  bool virial;       // thermo with pressure every 7 steps
};

void PrintTo(const Variant &v, std::ostream *os) { *os << v.name; }

const std::vector<std::string> QUANTITIES = {"x", "v", "f", "torque", "omega"};

class RigidSingleTest : public LammpsTest {
 protected:
  void scene(const Variant &v, const std::string &rigid)
  {
    cmds({"units si", "atom_style sphere", std::string("boundary ") + (v.periodic ? "p" : "f") + " f f",
          "atom_modify map array", "comm_modify vel yes", "newton off", "processors * 1 1",
          "region box block 0 0.03 0 0.012 0 0.06 units box", "create_box 2 box",
          "neighbor 0.0005 bin", "neigh_modify delay 0 every 1 check yes exclude type 2 2",
          "pair_style granular", "pair_coeff * * " + CONTACT,
          "region low block 0.002 0.028 0.0015 0.0105 0.0015 0.02 units box",
          "create_atoms 1 random 150 7731 low overlap 0.0031 maxtry 200",
          "variable d atom 0.002+0.001*random(0,1,4413)", "set type 1 diameter v_d",
          "set type 1 density 1000", "group grains type 1",
          // the body: a hollow 7 x 6 x 7 box of 1 mm spheres above the grains
          // (near x = L when periodic, moving across it); region bounds
          // between lattice planes
          "lattice sc 0.001 origin 0.5 0.5 0.5",
          std::string("region shell block ") + (v.periodic ? "0.0222 0.0288" : "0.0112 0.0178") +
              " 0.0032 0.0088 0.0252 0.0318 units box",
          std::string("region core block ") + (v.periodic ? "0.0232 0.0278" : "0.0122 0.0168") +
              " 0.0042 0.0078 0.0262 0.0308 units box",
          "create_atoms 2 region shell", "group inner region core", "delete_atoms group inner",
          "group body type 2", "set type 2 diameter 0.001",
          "set type 2 density 3000",
          std::string("velocity body set ") + (v.periodic ? "1.0" : "0.2") + " 0.05 -2.0 units box",
          // gravity at the centre: none at step 0, the only setup (see above)
          "variable gmag equal 9.81*(step>0)",
          std::string("fix g ") + (v.gravity_com ? "grains gravity v_gmag" : "all gravity 9.81") + " vector 0 0 -1",
          "fix floor all wall/gran granular " + CONTACT + " zplane 0 NULL",
          "fix plates all wall/gran granular " + CONTACT + " yplane 0 0.012"});
    if (!v.periodic) cmd("fix sides all wall/gran granular " + CONTACT + " xplane 0 0.03");
    cmds({"fix n grains nve/sphere",
          "fix body body " + rigid + (v.gravity_com ? " gravity g" : ""),
          "timestep 2e-6", "thermo_modify lost error"});
    // fix rigid takes 6 dof from each finite-size sphere: no temperature in
    // thermo; the virial alone (compute pressure NULL virial) makes fix
    // rigid tally it on thermo steps
    if (v.virial) cmds({"compute p all pressure NULL virial", "thermo_style custom step c_p", "thermo 7"});
    else cmds({"thermo_style custom step", "thermo 0"});
  }

  std::vector<std::vector<double>> state()
  {
    std::vector<std::vector<double>> s = {gather("x", 3), gather("v", 3), gather("f", 3),
                                          gather("torque", 3), gather("omega", 3)};
    // fix rigid's global array, row 1: xcm vcm fcm torque image
    std::vector<double> b;
    for (int c = 1; c <= 15; c++) b.push_back(evaluate("f_body[1][" + num(c) + "]"));
    s.push_back(b);
    return s;
  }
};


class RigidSingleVariants : public RigidSingleTest, public ::testing::WithParamInterface<Variant> {};

// 3000 steps in runs of 300 (the gravity variant: in one run): the body
// lands, tumbles and pushes grains
TEST_P(RigidSingleVariants, SameAsFixRigidSingle)
{
  const Variant v = GetParam();
  auto stock = make_second(MPI_COMM_WORLD);
  std::swap(stock, lmp);
  scene(v, "rigid single");
  std::swap(stock, lmp);
  scene(v, "rigid/single");
  int dim = -1;
  auto fast = static_cast<int *>(lmp->modify->get_fix_by_id("body")->extract("fast", dim));
  ASSERT_NE(fast, nullptr);

  LAMMPS_NS::bigint builds = 0;    // ncalls counts a run's builds
  double image_seen = 0.0, contacts = 0.0;
  cmds({"compute cb body contact/atom grains", "compute nc body reduce sum c_cb"});
  stock->input->one("compute cb body contact/atom grains");
  stock->input->one("compute nc body reduce sum c_cb");
  const int chunks = v.gravity_com ? 1 : 10;
  for (int chunk = 0; chunk <= chunks; chunk++) {
    const std::string run = chunk == 0 ? "run 0 post no" : "run " + num(3000 / chunks) + " post no";
    stock->input->one(run);
    cmd(run);
    if (chunk == 0) EXPECT_EQ(*fast, 1);    // chosen in init()
    builds += lmp->neighbor->ncalls;
    if (chunk == chunks) printf("[ info     ] %s: %d grains, body z %g, %g contacts, %ld builds\n", v.name,
                            static_cast<int>(evaluate("count(grains)")), evaluate("f_body[1][3]"),
                            evaluate("c_nc"), static_cast<long>(builds));
    expect_bitwise_equal(state(), [&] {
      std::swap(stock, lmp);
      auto s = state();
      std::swap(stock, lmp);
      return s;
    }(), std::string(v.name) + " step " + num(3000 / chunks * chunk), QUANTITIES);
    contacts = std::max(contacts, evaluate("c_nc"));
    // atoms on the other side of x = 0 than the centre: image flags differ
    if (v.periodic) {
      const auto x = gather("x", 3);
      const double xc = evaluate("f_body[1][1]");
      for (int i = 0; i < static_cast<int>(x.size() / 3); i++)
        if (std::fabs(x[3 * i] - xc) > 0.015) image_seen = 1.0;
    }
  }
  // what the scene exercised
  EXPECT_GE(builds, 20) << "lists rebuilt too rarely";
  // the body ploughs through the grains (gravity alone gives them 0.06 m/s)
  EXPECT_GE(contacts, 2.0) << "the body barely touched the grains";
  const auto vel = gather("v", 3);
  int hit = 0;
  for (int i = 0; i < static_cast<int>(evaluate("count(grains)")); i++)    // grains: IDs 1..n
    if (std::sqrt(vel[3 * i] * vel[3 * i] + vel[3 * i + 1] * vel[3 * i + 1] + vel[3 * i + 2] * vel[3 * i + 2]) > 0.3)
      hit++;
  EXPECT_GE(hit, 10) << "few grains were hit";
  if (v.periodic) EXPECT_EQ(image_seen, 1.0) << "the body never straddled x = 0";
  delete stock;
}

const Variant VARIANTS[] = {
    {"closed_box", false, false, false},
    {"periodic_x", true, false, false},
    {"gravity_at_centre", false, true, false},
    {"virial_every_7_steps", false, false, true},
};
INSTANTIATE_TEST_SUITE_P(Scenes, RigidSingleVariants, ::testing::ValuesIn(VARIANTS),
                         [](const ::testing::TestParamInfo<Variant> &i) { return std::string(i.param.name); });

// a restart halfway: both styles read it and go on identically (fix rigid
// rebuilds its body from the atoms; rigid/single does the same)
TEST_F(RigidSingleTest, RestartContinuesIdentically)
{
  const Variant v{"restart", false, false, false};
  const std::string file = scratch() + "rigid_single.restart";
  scene(v, "rigid single");
  cmds({"run 1000 post no", "write_restart " + file});
  std::vector<std::vector<double>> after[2];
  for (int k = 0; k < 2; k++) {
    delete lmp;
    lmp = make(MPI_COMM_WORLD);
    cmds({"read_restart " + file, "comm_modify vel yes", "neighbor 0.0005 bin",
          "neigh_modify delay 0 every 1 check yes exclude type 2 2", "pair_style granular",
          "pair_coeff * * " + CONTACT, "fix g all gravity 9.81 vector 0 0 -1",
          "fix floor all wall/gran granular " + CONTACT + " zplane 0 NULL",
          "fix plates all wall/gran granular " + CONTACT + " yplane 0 0.012",
          "fix sides all wall/gran granular " + CONTACT + " xplane 0 0.03", "fix n grains nve/sphere",
          std::string("fix body body ") + (k == 0 ? "rigid single" : "rigid/single"),
          "timestep 2e-6", "thermo_style custom step", "thermo 0", "run 1000 post no"});
    after[k] = state();
  }
  expect_bitwise_equal(after[0], after[1], "1000 steps after the restart", QUANTITIES);
}

// with the gravity keyword, a run split in two is one run: the second run's
// first half step feels the weight too. Stock fix rigid misses g dt/2 there.
TEST_F(RigidSingleTest, SplitRunKeepsTheWeight)
{
  const Variant v{"split", false, true, false};
  const double dt = 2e-6, kick = 0.5 * 9.81 * dt;
  for (const char *rigid : {"rigid/single", "rigid single"}) {
    double vz[2];
    for (int k = 0; k < 2; k++) {
      delete lmp;
      lmp = make(MPI_COMM_WORLD);
      scene(v, rigid);
      // past step 0 (gravity on), then one step in a new run or in the same
      cmds(k == 0 ? std::vector<std::string>{"run 300 post no", "run 1 post no"}
                  : std::vector<std::string>{"run 301 post no"});
      vz[k] = evaluate("f_body[1][6]");
    }
    // the two differ by round-off only: forces summed in another order after the
    // second run's rebuild, ~1e-15 N of the ~1 N on the body, over dt / M (M = 0.3 g)
    if (std::string(rigid) == "rigid/single")
      EXPECT_NEAR(vz[0], vz[1], 1e-9) << "split run differs from one run: " << vz[0] - vz[1];
    else    // LAMMPS's fix rigid: half a step of weight missing (to 0.1 %)
      EXPECT_NEAR(vz[0] - vz[1], kick, 1e-3 * kick) << "stock: " << vz[0] - vz[1];
  }
}

// bad input: a body style is refused (the body is the group), other
// keywords are fix rigid's and get its errors
TEST_F(RigidSingleTest, BodyStyleIsRefused)
{
  cmds({"units si", "atom_style sphere", "region box block 0 1 0 1 0 1 units box", "create_box 1 box",
        "create_atoms 1 single 0.5 0.5 0.5 units box", "create_atoms 1 single 0.6 0.5 0.5 units box"});
  for (const char *style : {"single", "molecule", "group 1 all", "custom i_body"}) {
    const std::string msg = error_of(lmp, {std::string("fix b all rigid/single ") + style});
    EXPECT_NE(msg.find("the body is the whole group"), std::string::npos) << style << ": " << msg;
  }
  std::string msg = error_of(lmp, {"fix b all rigid/single torque * on on"});
  EXPECT_NE(msg.find("rigid/single"), std::string::npos) << msg;
  msg = error_of(lmp, {"fix b all rigid/single infile /nonexistent/body.inertia", "run 0"});
  EXPECT_NE(msg.find("/nonexistent/body.inertia"), std::string::npos) << msg;
}

}    // namespace
