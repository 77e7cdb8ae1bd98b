/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// fix wall/cell against the stock fix wall/gran walls it replaces: the same
// scene run with each, compared atom by atom; restart; compute intruder/wall
// reading it; bad input. LAMMPS runs in-process.
//
// Tolerance: none. Both run the same GranularModel code (liblammps) on the same
// dx, radius, velocities and history, and add the planes' forces in the order
// the stock fixes are defined (xlo, xhi, ylo, yhi, zlo, zhi), so positions,
// velocities, forces and torques must be bitwise equal; the tests assert that.

#include "lammps_fixture.h"

#include "comm.h"
#include "fix.h"
#include "neighbor.h"

#include <cmath>
#include <cstdlib>

namespace {

// a narrow cell: 1 mm grains in a 2.4 mm gap touch the plates often
constexpr double W = 0.02, G = 0.0024, H = 0.02, RG = 0.001;
constexpr double DT = 5.0e-6;    // about 40 steps per grain-wall contact at E = 5 MPa

// the decks' model, and two others that keep more history
const std::vector<std::string> MODELS = {
    CONTACT,
    "hertz/material 5e6 0.8 0.3 tangential mindlin NULL 1.0 0.3 damping coeff_restitution "
    "rolling sds 2e3 1e-3 0.1 twisting marshall",
    "hooke 2e3 0.5 tangential linear_history 1.5e3 0.5 0.4 damping mass_velocity",
    // cohesive: contacts last past r (touch flag in history, as fix wall/gran)
    "jkr 5e6 50 0.3 0.05 damping viscoelastic tangential mindlin NULL 1.0 0.5"};

struct Grain {
  double x, y, z, vx, vy, vz, wx, wy, wz;
};

// each touches the planes named; oblique velocities and spins so they slide
const std::vector<Grain> GRAINS = {
    {0.99e-3, 0.99e-3, 0.99e-3, -0.2, -0.1, -0.1, 0, 50, 0},          // corner xlo ylo zlo
    {W - 0.99e-3, G - 0.99e-3, 0.99e-3, 0.1, 0.2, -0.3, 30, 0, 0},    // corner xhi yhi zlo
    {0.995e-3, 1.2e-3, 8e-3, -0.05, 0.1, -0.4, 0, 0, 20},             // xlo, sliding down
    {W - 0.995e-3, 1.2e-3, 10e-3, 0.05, -0.2, 0.3, 0, 40, 0},         // xhi
    {9.0e-3, 1.2e-3, 0.995e-3, 0.4, 0.3, 0, 0, 100, 0},               // floor, sliding across x = W/2
    {12e-3, 1.2e-3, 12e-3, 0.1, 0.8, 0, 0, 0, 0},                     // bounces between the plates
    {15e-3, 1.2e-3, 3e-3, 0, 0.1, -0.5, 10, 0, 0},                    // falls onto the floor
    {5e-3, 1.3e-3, H - 0.995e-3, 0.1, 0, 0.3, 0, 0, 0},               // zhi, then falls away
    {W - 0.99e-3, 0.99e-3, H - 0.99e-3, 0.1, -0.1, 0.1, 0, 0, 0},     // corner xhi ylo zhi
};

class WallCellTest : public LammpsTest {
 protected:
  // the box, grains (type 1) and a clump of three spheres (type 2, one
  // rigid/small body) pressed against the left wall and a plate, falling
  // onto the floor; no walls yet
  void scene(const std::string &model, bool clump = true)
  {
    // on 2 ranks (mpi2.wall_cell) the cut is at x = W/2: grains cross it in contact
    cmds({"units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
          "comm_modify vel yes", "newton off", "processors * 1 1",
          "region box block 0 " + num(W) + " 0 " + num(G) + " 0 " + num(H) + " units box",
          "create_box 2 box", "neighbor 0.0005 bin", "neigh_modify delay 0 every 1 check yes",
          "pair_style granular", "pair_coeff * * " + model});
    for (const auto &g : GRAINS)
      cmd("create_atoms 1 single " + num(g.x) + " " + num(g.y) + " " + num(g.z) + " units box");
    cmds({"set type 1 diameter " + num(2 * RG), "set type 1 density 1000", "group grains type 1"});
    int id = 1;
    for (const auto &g : GRAINS) {
      cmd("set atom " + num(id) + " vx " + num(g.vx) + " vy " + num(g.vy) + " vz " + num(g.vz) +
          " omega " + num(g.wx) + " " + num(g.wy) + " " + num(g.wz));
      id++;
    }
    if (clump) {
      for (int k = 0; k < 3; k++)
        cmd("create_atoms 2 single " + num(0.98e-3 + 1.9e-3 * k) + " 0.95e-3 " +
            num(3e-3 + 0.9e-3 * k) + " units box");
      cmds({"group clump type 2", "set type 2 diameter " + num(2 * RG), "set type 2 density 1000",
            "fix prop all property/atom i_body", "set group clump i_body 1",
            "velocity clump set -0.2 0.1 -0.8 units box"});
    }
  }

  // the walls of the decks: stock fixes as in.release defines them (left
  // and right walls apart, plates and floor/ceiling as one fix each), or wall/cell
  void walls(bool cell, const std::string &model, const std::string &id = "cell")
  {
    if (cell) {
      cmd("fix " + id + " all wall/cell granular " + model + " xplane 0 " + num(W) + " yplane 0 " +
          num(G) + " zplane 0 " + num(H) + " contacts");
    } else {
      cmds({"fix wall_left all wall/gran granular " + model + " xplane 0 NULL contacts",
            "fix wall_right all wall/gran granular " + model + " xplane NULL " + num(W) + " contacts",
            "fix plates all wall/gran granular " + model + " yplane 0 " + num(G) + " contacts",
            "fix floor all wall/gran granular " + model + " zplane 0 " + num(H) + " contacts"});
    }
  }

  // a new instance (as the project's other restart tests do)
  void fresh()
  {
    delete lmp;
    lmp = make(MPI_COMM_WORLD);
  }

  std::string body_fix = "rigid/small custom i_body";    // or "rigid single"

  void motion(bool clump = true)
  {
    cmds({"fix gravity all gravity 9.81 vector 0 0 -1", "fix integrate grains nve/sphere"});
    if (clump) cmd("fix body clump " + body_fix);
    cmds({"timestep " + num(DT), "thermo 0"});
  }

  // everything that must agree, per atom in ID order
  std::vector<std::vector<double>> state()
  {
    return {gather("x", 3), gather("v", 3), gather("f", 3), gather("torque", 3),
            gather("omega", 3)};
  }
};

const std::vector<std::string> QUANTITIES = {"x", "v", "f", "torque", "omega"};


// per atom: 6 plane slots of (flag, fx, fy, fz) from wall/cell, or the same
// assembled from the stock fixes (plates and floor hold two slots each)
std::vector<double> slots(LAMMPS_NS::LAMMPS *lmp, bool cell)
{
  const int n = static_cast<int>(lammps_get_natoms(lmp));
  std::vector<double> out(n * 24, 0.0);
  auto a = lmp->atom;
  for (int i = 0; i < a->nlocal; i++) {
    double *o = &out[(a->tag[i] - 1) * 24];
    if (cell) {
      double *c = lmp->modify->get_fix_by_id("cell")->array_atom[i];
      for (int m = 0; m < 24; m++) o[m] = c[m];
      continue;
    }
    const char *ids[4] = {"wall_left", "wall_right", "plates", "floor"};
    for (int w = 0; w < 4; w++) {
      double *c = lmp->modify->get_fix_by_id(ids[w])->array_atom[i];
      if (c[0] == 0.0) continue;
      int slot = w;    // xlo, xhi
      // the side from the contact point (column 5-7: on the plane)
      if (w >= 2) slot = 2 * (w - 1) + (c[4 + (w - 1)] > 0.5 * (w == 2 ? G : H) ? 1 : 0);
      for (int m = 0; m < 4; m++) o[4 * slot + m] = c[m];
    }
  }
  // each atom is owned by one rank
  MPI_Allreduce(MPI_IN_PLACE, out.data(), n * 24, MPI_DOUBLE, MPI_SUM, lmp->world);
  return out;
}

class WallCellModels : public WallCellTest, public ::testing::WithParamInterface<int> {};

// 2000 steps in runs of 20: state and per-plane contacts agree bitwise at
// every check; the scene has corners, sliding, leaving and re-entering contacts
TEST_P(WallCellModels, SameAsStockWallGran)
{
  // case 3: the decks' model with the clump as a fix rigid body (the decks' intruder)
  const int imodel = GetParam() == 3 ? 0 : (GetParam() == 4 ? 3 : GetParam());
  if (GetParam() == 3) body_fix = "rigid single";
  const std::string model = MODELS[imodel];
  auto stock = make_second(MPI_COMM_WORLD);
  std::swap(stock, lmp);
  scene(model);
  walls(false, model);
  motion();
  std::swap(stock, lmp);
  scene(model);
  walls(true, model);
  motion();

  // the decks' model takes the inlined fast path, the others the generic one
  int dim = -1;
  auto fast = static_cast<int *>(lmp->modify->get_fix_by_id("cell")->extract("fast", dim));
  ASSERT_NE(fast, nullptr);

  const int n = static_cast<int>(lammps_get_natoms(lmp));
  std::vector<double> prev(n * 6, 0.0);
  int entries = 0, reentries = 0, multi = 0, triple = 0, sliding = 0, body_contacts = 0, beyond = 0;
  const double plane_at[6] = {0.0, W, 0.0, G, 0.0, H};
  std::vector<int> entered(n * 6, 0);
  // on 2 ranks: atoms that changed owner while touching a plane (history moved)
  std::vector<int> owner_prev(n, -1);
  int crossings = 0;
  std::vector<int> touched_prev(n, 0);
  for (int chunk = 0; chunk <= 100; chunk++) {
    const std::string run = chunk == 0 ? "run 0 post no" : "run 20 post no";
    stock->input->one(run);
    cmd(run);
    if (chunk == 0) EXPECT_EQ(*fast, imodel == 0 ? 1 : 0) << "model " << imodel;    // chosen in init()
    const std::string when = "model " + num(GetParam()) + " step " + num(20 * chunk);
    expect_bitwise_equal(state(), [&] {
      std::swap(stock, lmp);
      auto s = state();
      std::swap(stock, lmp);
      return s;
    }(), when, QUANTITIES);
    const auto sc = slots(lmp, true), ss = slots(stock, false);
    for (size_t k = 0; k < sc.size(); k++) ASSERT_EQ(sc[k], ss[k]) << when << " column " << k;
    // what the scene exercised, from wall/cell's columns
    std::vector<int> owner(n, 0);
    for (int i = 0; i < lmp->atom->nlocal; i++) owner[lmp->atom->tag[i] - 1] = lmp->comm->me;
    MPI_Allreduce(MPI_IN_PLACE, owner.data(), n, MPI_INT, MPI_MAX, lmp->world);
    const auto xs = gather("x", 3), rs = gather("radius", 1);
    for (int i = 0; i < n; i++) {
      int touching = 0;
      for (int s = 0; s < 6; s++) {
        const double *c = &sc[i * 24 + 4 * s];
        touching += c[0] > 0.0;
        if (c[0] > 0.0 && prev[i * 6 + s] == 0.0) {
          entries++;
          if (entered[i * 6 + s]++) reentries++;
        }
        prev[i * 6 + s] = c[0];
        // a contact at a distance of r or more: only beyond-contact models
        if (c[0] > 0.0 && std::fabs(xs[3 * i + s / 2] - plane_at[s]) >= rs[i]) beyond++;
        // a force with a component along the plane: friction, so history
        const int dim = s / 2;
        if (c[0] > 0.0 && std::hypot(c[1 + (dim + 1) % 3], c[1 + (dim + 2) % 3]) > 1e-3 * std::fabs(c[1 + dim]))
          sliding++;
        if (c[0] > 0.0 && i >= static_cast<int>(GRAINS.size())) body_contacts++;
      }
      if (touching >= 2) multi++;
      if (owner[i] != owner_prev[i] && owner_prev[i] >= 0 && touching && touched_prev[i]) crossings++;
      owner_prev[i] = owner[i];
      touched_prev[i] = touching;
      if (touching >= 3) triple++;
    }
  }
  delete stock;
  if (lmp->comm->me == 0)
    printf("[ counts   ] entries %d reentries %d two+ planes %d three %d sliding %d body %d "
           "rank changes in contact %d past r %d\n",
           entries, reentries, multi, triple, sliding, body_contacts, crossings, beyond);
  EXPECT_GT(entries, 10);
  EXPECT_GT(reentries, 3);    // contacts left and made again with the same plane
  EXPECT_GE(multi, 5);    // atoms touching two or three planes at once
  EXPECT_GE(triple, 1);
  EXPECT_GT(sliding, 50);
  EXPECT_GT(body_contacts, 5);    // the rigid clump's spheres touch walls
  // on 2 ranks, with the decks' model, grain 5 slides on the floor across the cut
  if (lmp->comm->nprocs > 1 && imodel == 0) EXPECT_GT(crossings, 0);
  if (imodel == 3) EXPECT_GT(beyond, 0);    // JKR: contacts followed past r
  else EXPECT_EQ(beyond, 0);
}

// the fast path (the decks' model inlined) against the generic GranularModel
// path of the same fix (HELESHAW_WALL_GENERIC=1 when it is defined): soft and
// stiff grains, little and much friction, kt derived or given; the scene as
// above (corners, sliding, the rigid clump). Bitwise at every check.
struct FastCase {
  const char *name;
  double E, mu;
  const char *kt;
  double dt;
};
const FastCase FAST_CASES[] = {
    {"E5e6_mu0_05", 5e6, 0.05, "NULL", DT},
    {"E5e6_mu0_9", 5e6, 0.9, "NULL", DT},
    {"E5e9_mu0_05", 5e9, 0.05, "NULL", 2e-7},
    {"E5e9_mu0_9", 5e9, 0.9, "NULL", 2e-7},
    {"E5e6_mu0_3_kt3e6", 5e6, 0.3, "3e6", DT},
};

class WallCellFastPath : public WallCellTest, public ::testing::WithParamInterface<int> {};

TEST_P(WallCellFastPath, SameAsGenericPath)
{
  const FastCase &fc = FAST_CASES[GetParam()];
  const std::string model = "hertz/material " + num(fc.E) + " 0.1 0.2857 tangential mindlin " +
                            fc.kt + " 1.0 " + num(fc.mu) + " damping coeff_restitution";
  auto generic = make_second(MPI_COMM_WORLD);
  std::swap(generic, lmp);
  scene(model);
  setenv("HELESHAW_WALL_GENERIC", "1", 1);
  walls(true, model);
  unsetenv("HELESHAW_WALL_GENERIC");
  motion();
  cmd("timestep " + num(fc.dt));
  std::swap(generic, lmp);
  scene(model);
  walls(true, model);
  motion();
  cmd("timestep " + num(fc.dt));

  int dim = -1;
  auto flag = [&](LAMMPS_NS::LAMMPS *l) {
    return *static_cast<int *>(l->modify->get_fix_by_id("cell")->extract("fast", dim));
  };
  const int n = static_cast<int>(lammps_get_natoms(lmp));
  int contacts = 0, capped = 0, sticking = 0;
  for (int chunk = 0; chunk <= 100; chunk++) {
    const std::string run = chunk == 0 ? "run 0 post no" : "run 20 post no";
    generic->input->one(run);
    cmd(run);
    if (chunk == 0) {
      ASSERT_EQ(flag(lmp), 1) << "the fast path is not taken";
      ASSERT_EQ(flag(generic), 0) << "HELESHAW_WALL_GENERIC=1 did not force the generic path";
    }
    const std::string when = std::string(fc.name) + " step " + num(20 * chunk);
    expect_bitwise_equal(state(), [&] {
      std::swap(generic, lmp);
      auto s = state();
      std::swap(generic, lmp);
      return s;
    }(), when, QUANTITIES);
    const auto sf = slots(lmp, true);
    std::swap(generic, lmp);
    const auto sg = slots(lmp, true);
    std::swap(generic, lmp);
    for (size_t k = 0; k < sf.size(); k++) ASSERT_EQ(sf[k], sg[k]) << when << " column " << k;
    // contacts at the Coulomb cap (|ft| = mu |fn|) and below it
    for (int i = 0; i < n; i++)
      for (int s = 0; s < 6; s++) {
        const double *c = &sf[i * 24 + 4 * s];
        if (c[0] == 0.0) continue;
        contacts++;
        const int d = s / 2;
        const double ft = std::hypot(c[1 + (d + 1) % 3], c[1 + (d + 2) % 3]);
        if (std::fabs(ft - fc.mu * std::fabs(c[1 + d])) <= 1e-6 * ft) capped++;
        else if (ft > 0.0) sticking++;
      }
  }
  delete generic;
  if (lmp->comm->me == 0)
    printf("[ counts   ] %s: contacts %d at the Coulomb cap %d below it %d\n", fc.name, contacts,
           capped, sticking);
  EXPECT_GT(contacts, 100);
  EXPECT_GT(capped, 10);    // sliding: the cap branch of mindlin
  EXPECT_GT(sticking, 5);    // and sticking: the history kept
}

std::string fast_name(const ::testing::TestParamInfo<int> &info)
{
  return FAST_CASES[info.param].name;
}

INSTANTIATE_TEST_SUITE_P(Models, WallCellFastPath, ::testing::Values(0, 1, 2, 3, 4), fast_name);

std::string model_name(const ::testing::TestParamInfo<int> &info)
{
  const char *names[] = {"decks", "rolling_twisting", "hooke", "decks_fix_rigid", "jkr"};
  return names[info.param];
}

INSTANTIATE_TEST_SUITE_P(Models, WallCellModels, ::testing::Values(0, 1, 2, 3, 4), model_name);

// The fast path visits, between neighbor list builds, only the atoms that
// were within radius + skin of a plane at the last build. Here grains start
// far from every plane (well beyond radius + skin) and fly at 1 m/s at each
// of the six, in one run with lists rebuilt every ~50 steps: a contact
// begins and ends between two builds (it lasts ~40 steps). A grain the list
// missed would fly through its plane; the run must instead equal the stock
// walls bit for bit, and every grain must have bounced back.
TEST_F(WallCellTest, SameAsStockWithContactsBetweenBuilds)
{
  const double L = 0.02, V = 1.0;    // a 20 mm cube; grains 1 mm, skin 0.5 mm
  auto stock = make_second(MPI_COMM_WORLD);
  for (int pass = 0; pass < 2; pass++) {
    std::swap(stock, lmp);
    cmds({"units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
          "comm_modify vel yes", "newton off", "processors * 1 1",
          "region box block 0 " + num(L) + " 0 " + num(L) + " 0 " + num(L) + " units box",
          "create_box 1 box", "neighbor 0.0005 bin", "neigh_modify delay 0 every 1 check yes",
          "pair_style granular", "pair_coeff * * " + CONTACT});
    // one grain per plane, 4-6 mm from it, flying at it slightly obliquely
    const double c = 0.5 * L;
    const double at[6][3] = {{5e-3, c, c}, {L - 6e-3, c + 2e-3, c}, {c, 4e-3, c - 2e-3},
                             {c - 3e-3, L - 5e-3, c + 3e-3}, {c + 4e-3, c - 4e-3, 5.5e-3},
                             {c + 2e-3, c + 4e-3, L - 4.5e-3}};
    for (const auto &a : at)
      cmd("create_atoms 1 single " + num(a[0]) + " " + num(a[1]) + " " + num(a[2]) + " units box");
    cmds({"set type 1 diameter " + num(2 * RG), "set type 1 density 1000", "group grains type 1"});
    for (int g = 0; g < 6; g++) {
      double v[3] = {0.1 * V, -0.05 * V, 0.08 * V};
      v[g / 2] = (g % 2 == 0) ? -V : V;
      cmd("set atom " + num(g + 1) + " vx " + num(v[0]) + " vy " + num(v[1]) + " vz " + num(v[2]));
    }
    if (pass == 1)
      cmd("fix cell all wall/cell granular " + CONTACT + " xplane 0 " + num(L) + " yplane 0 " + num(L) +
          " zplane 0 " + num(L) + " contacts");
    else
      cmds({"fix wall_left all wall/gran granular " + CONTACT + " xplane 0 NULL contacts",
            "fix wall_right all wall/gran granular " + CONTACT + " xplane NULL " + num(L) + " contacts",
            "fix plates all wall/gran granular " + CONTACT + " yplane 0 " + num(L) + " contacts",
            "fix floor all wall/gran granular " + CONTACT + " zplane 0 " + num(L) + " contacts"});
    cmds({"fix integrate grains nve/sphere", "timestep " + num(DT), "thermo 0"});
  }
  // 2500 steps: 6 mm at 1 m/s and back in part
  stock->input->one("run 2500");
  cmd("run 2500");
  int dim = -1;
  ASSERT_EQ(*static_cast<int *>(lmp->modify->get_fix_by_id("cell")->extract("fast", dim)), 1);
  const auto builds = lmp->neighbor->ncalls;    // this run's
  EXPECT_GE(builds, 20) << "lists rebuilt only " << builds << " times";
  expect_bitwise_equal(state(), [&] {
    std::swap(stock, lmp);
    auto s = state();
    std::swap(stock, lmp);
    return s;
  }(), "after 2500 steps", QUANTITIES);
  // every grain bounced: its velocity along its plane's normal reversed
  const auto v = gather("v", 3);
  for (int g = 0; g < 6; g++) {
    const double vn = v[3 * g + g / 2] * ((g % 2 == 0) ? 1.0 : -1.0);
    EXPECT_GT(vn, 0.0) << "grain " << g + 1 << " did not bounce off its plane";
  }
  delete stock;
}

TEST_F(WallCellTest, RestartContinuesIdentically)
{
  const std::string model = CONTACT;
  const std::string dir = scratch();
  // the restart in the middle of rolling contacts, whose friction is static
  constexpr int HALF = 200;
  // wall/cell through a restart, and the same with stock walls
  std::vector<std::vector<std::vector<double>>> results;
  for (bool cell : {true, false}) {
    scene(model);
    walls(cell, model);
    motion();
    const std::string file = dir + "/wall_cell_" + (cell ? "cell" : "stock") + ".restart";
    cmds({"run " + num(HALF) + " post no", "write_restart " + file});
    fresh();
    cmds({"read_restart " + file, "comm_modify vel yes", "neighbor 0.0005 bin", "neigh_modify delay 0 every 1 check yes",
          "pair_style granular", "pair_coeff * * " + model, "fix prop all property/atom i_body"});
    walls(cell, model);
    motion();
    cmd("run " + num(HALF) + " post no");
    results.push_back(state());
    fresh();
  }
  expect_bitwise_equal(results[0], results[1], "after restart, wall/cell vs stock", QUANTITIES);

  // wall/cell without the restart: the same two runs in one instance (a
  // run's setup computes forces without updating history, so two runs of
  // HALF are the reference, not one of 2 HALF). Grains only, no clump: fix
  // rigid/small rebuilds its body from the atoms on read_restart.
  auto grains_only = [](std::vector<std::vector<double>> s) {
    for (auto &q : s) q.resize(3 * GRAINS.size());
    return s;
  };
  scene(model, false);
  walls(true, model);
  motion(false);
  cmds({"run " + num(HALF) + " post no", "run " + num(HALF) + " post no"});
  const auto straight = state();

  fresh();
  scene(model, false);
  walls(true, model);
  motion(false);
  const std::string file = dir + "/wall_cell_grains.restart";
  cmds({"run " + num(HALF) + " post no", "write_restart " + file});
  fresh();
  cmds({"read_restart " + file, "comm_modify vel yes", "neighbor 0.0005 bin", "neigh_modify delay 0 every 1 check yes",
        "pair_style granular", "pair_coeff * * " + model});
  walls(true, model);
  motion(false);
  cmd("run " + num(HALF) + " post no");
  expect_bitwise_equal(grains_only(state()), grains_only(straight), "restart vs straight run", QUANTITIES);

  // and the check can fail: a new fix ID starts without history
  fresh();
  cmds({"read_restart " + file, "comm_modify vel yes", "neighbor 0.0005 bin",
        "neigh_modify delay 0 every 1 check yes", "pair_style granular", "pair_coeff * * " + model});
  walls(true, model, "fresh");
  motion(false);
  cmd("run " + num(HALF) + " post no");
  const auto fresh = state();
  double diff = 0.0;
  for (size_t k = 0; k < 3 * GRAINS.size(); k++)
    diff = std::max(diff, std::fabs(fresh[2][k] - straight[2][k]));
  if (lmp->comm->me == 0) printf("[ counts   ] largest force change without history %g N\n", diff);
  EXPECT_GT(diff, 1e-9) << "lost history should change the forces";
}

TEST_F(WallCellTest, RestartOfAnotherPlaneSetIsRefused)
{
  scene(CONTACT, false);
  walls(true, CONTACT);
  motion(false);
  const std::string file = scratch() + "/wall_cell_planes.restart";
  cmds({"run 20 post no", "write_restart " + file});
  fresh();
  cmd("read_restart " + file);
  auto msg = error_of(lmp, {"fix cell all wall/cell granular " + CONTACT + " zplane 0 NULL"});
  EXPECT_NE(msg.find("restart file holds history of another plane set"), std::string::npos) << msg;
}

// compute intruder/wall: the wall force (its xlo plane) and the grain force
// are the same as with the stock fixes, wall_left listed first
TEST_F(WallCellTest, IntruderWallReadsTheWallPlane)
{
  std::vector<std::vector<double>> c;
  for (bool cell : {false, true}) {
    scene(CONTACT);
    walls(cell, CONTACT);
    motion();
    cmds({std::string("compute intr clump intruder/wall wall xlo axis y walls ") +
              (cell ? "cell" : "wall_left plates floor wall_right"),
          "thermo_style custom step c_intr[1]"});
    // wall/cell: `wall x 0` (a plane by position) picks the same plane as `wall xlo`
    if (cell)
      cmds({"compute byplane clump intruder/wall wall x 0 axis y walls cell",
            "thermo_style custom step c_intr[1] c_byplane[1]"});
    double fx_max = 0.0;
    for (int chunk = 0; chunk < 40; chunk++) {
      cmd("run 10 post no");
      if (cell)
        for (int k = 12; k <= 17; k++)
          EXPECT_EQ(evaluate("c_byplane[" + num(k) + "]"), evaluate("c_intr[" + num(k) + "]"));
      fx_max = std::max(fx_max, evaluate("c_intr[12]"));
      c.push_back({});
      for (int k = 12; k <= 17; k++) c.back().push_back(evaluate("c_intr[" + num(k) + "]"));
    }
    EXPECT_GT(fx_max, 0.0) << "the clump must reach the left wall";
    fresh();
  }
  const size_t half = c.size() / 2;
  for (size_t r = 0; r < half; r++)
    for (size_t k = 0; k < 6; k++)
      EXPECT_EQ(c[r][k], c[half + r][k]) << "check " << r << " element " << 12 + k;
}

class WallCellBadInput : public WallCellTest, public ::testing::WithParamInterface<BadInput> {};

// a box periodic in x: walls there are refused
TEST_P(WallCellBadInput, GivesAClearError)
{
  cmds({"units si", "atom_style sphere", "boundary p f f", "region box block 0 0.01 0 0.01 0 0.01",
        "create_box 1 box"});
  // MODEL: the decks' contact model (a "$" in a parameter would upset CTest's test names)
  std::string args = GetParam().args;
  const auto at = args.find("MODEL");
  if (at != std::string::npos) args.replace(at, 5, CONTACT);
  auto msg = error_of(lmp, {"fix w all " + args});
  EXPECT_NE(msg.find(GetParam().expect), std::string::npos)
      << "args: " << GetParam().args << "\nmessage: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Keywords, WallCellBadInput,
    ::testing::Values(
        BadInput{"wall/cell granular", "Illegal fix wall/cell command: missing argument"},
        BadInput{"wall/cell hooke 1000 50 0.5 0.5 0 zplane 0 NULL", "granular model syntax only"},
        BadInput{"wall/cell granular MODEL", "needs at least one plane"},
        BadInput{"wall/cell granular MODEL contacts", "needs at least one plane"},
        BadInput{"wall/cell granular MODEL zplane 0.01 0.005", "zplane needs lo < hi, got 0.01 0.005"},
        BadInput{"wall/cell granular MODEL yplane 0.01 0.01", "yplane needs lo < hi"},
        BadInput{"wall/cell granular MODEL zplane NULL NULL", "defines no wall"},
        BadInput{"wall/cell granular MODEL zplane 0", "zplane needs two values: lo hi"},
        BadInput{"wall/cell granular MODEL zplane 0 NULL zplane 0 NULL", "zplane given twice"},
        BadInput{"wall/cell granular MODEL xplane 0 NULL", "periodic in x"},
        BadInput{"wall/cell granular MODEL zplane 0 NULL wiggle z 1 1",
                 "Unknown fix wall/cell keyword wiggle: after the model allowed are xplane"},
        BadInput{"wall/cell granular MODEL frobnicate zplane 0 NULL",
                 "Unknown fix wall/cell model keyword frobnicate: allowed are damping"},
        BadInput{"wall/cell granular MODEL heat area 1 zplane 0 NULL", "does not support the heat model"},
        BadInput{"wall/cell granular MODEL zcylinder 0.01", "Unknown fix wall/cell model keyword zcylinder"},
        BadInput{"wall/cell granular MODEL region r", "Unknown fix wall/cell model keyword region"},
        BadInput{"wall/cell granular MODEL zplane 0 NULL shear x 1", "Unknown fix wall/cell keyword shear"},
        BadInput{"wall/cell granular MODEL zplane 0 NULL temperature 300",
                 "Unknown fix wall/cell keyword temperature"}),
    [](const ::testing::TestParamInfo<BadInput> &info) { return "case" + num(info.index); });

TEST_F(WallCellTest, RespaIsRefused)
{
  scene(CONTACT, false);
  walls(true, CONTACT);
  auto msg = error_of(lmp, {"fix integrate grains nve/sphere", "run_style respa 2 2", "run 0"});
  EXPECT_NE(msg.find("Fix wall/cell supports run_style verlet only"), std::string::npos) << msg;
}

// compute intruder/wall with a wall/cell that cannot give the wall's force
TEST_F(WallCellTest, IntruderWallRefusesACellWithoutTheWallPlane)
{
  scene(CONTACT);
  cmds({"fix cell all wall/cell granular " + CONTACT + " xplane NULL " + num(W) + " zplane 0 NULL contacts",
        "fix nocontacts all wall/cell granular " + CONTACT + " yplane 0 " + num(G)});
  motion();
  auto msg = error_of(lmp, {"compute intr clump intruder/wall wall xlo axis y walls cell",
                            "thermo_style custom step c_intr[1]", "run 0"});
  EXPECT_NE(msg.find("fix wall/cell cell has no x plane at the wall (wall xlo)"), std::string::npos) << msg;
  cmd("uncompute intr");
  msg = error_of(lmp, {"compute intr clump intruder/wall wall xlo axis y walls nocontacts",
                       "thermo_style custom step c_intr[1]", "run 0"});
  EXPECT_NE(msg.find("fix nocontacts needs the keyword contacts"), std::string::npos) << msg;
  cmd("uncompute intr");
  msg = error_of(lmp, {"fix full all wall/cell granular " + CONTACT + " xplane 0 " + num(W) + " contacts",
                       "compute intr clump intruder/wall wall x 0.005 axis y walls full",
                       "thermo_style custom step c_intr[1]", "run 0"});
  EXPECT_NE(msg.find("fix wall/cell full has no x plane at the wall (wall x 0.005"), std::string::npos) << msg;
}

}    // namespace
