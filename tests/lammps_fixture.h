/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// In-process LAMMPS for the tests: one instance per test, the project's
// plugin loaded, commands run one by one, errors caught as exceptions.
#ifndef HELESHAW_LAMMPS_FIXTURE_H
#define HELESHAW_LAMMPS_FIXTURE_H

#include "atom.h"
#include "domain.h"
#include "exceptions.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include "lammpsplugin.h"
#include "scratch_dir.h"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

// Soft grains (E = 5 MPa) so that the tests run in seconds; otherwise the paper's contact.
const std::string CONTACT =
    "hertz/material 5e6 0.1 0.2857 tangential mindlin NULL 1.0 0.5 damping coeff_restitution";

// A scratch directory of this test process (its rank 0's pid, the same on
// every rank): ctest runs tests in parallel, and files in a shared directory
// (the intruder's inertia file, restart files) would be overwritten by
// another test while this one reads them.
inline const std::string &scratch()
{
  static std::string dir;
  if (dir.empty()) {
    int me = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    long pid = me == 0 ? static_cast<long>(getpid()) : 0;
    MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    dir = scratch_dir_of(pid);
    if (me == 0) mkdir(dir.c_str(), 0755);
    MPI_Barrier(MPI_COMM_WORLD);
  }
  return dir;
}

// a number at full precision for an input line (std::to_string keeps 6 decimals)
inline std::string num(double v)
{
  char buf[32];
  snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// the plugin to load: HELESHAW_PLUGIN_FILE if set (the portable build's
// tests), else the one this test was built with
inline const char *plugin_file()
{
  const char *env = getenv("HELESHAW_PLUGIN_FILE");
  return (env && *env) ? env : HELESHAW_PLUGIN;
}

class LammpsTest : public ::testing::Test {
 public:
  // a LAMMPS instance on comm with the plugin loaded, output off
  static LAMMPS_NS::LAMMPS *make(MPI_Comm comm)
  {
    std::vector<const char *> args = {"tests", "-log", "none", "-screen", "none", "-nocite"};
    auto l = new LAMMPS_NS::LAMMPS(static_cast<int>(args.size()), const_cast<char **>(args.data()), comm);
    l->input->one(std::string("plugin load ") + plugin_file());
    return l;
  }

  // A second instance alive at the same time as one made by make(): LAMMPS
  // keeps one global plugin list, so `plugin load` would skip styles already
  // loaded; register them into this instance's style maps instead.
  static LAMMPS_NS::LAMMPS *make_second(MPI_Comm comm)
  {
    std::vector<const char *> args = {"tests", "-log", "none", "-screen", "none", "-nocite"};
    auto l = new LAMMPS_NS::LAMMPS(static_cast<int>(args.size()), const_cast<char **>(args.data()), comm);
    void *dso = dlopen(plugin_file(), RTLD_NOW | RTLD_GLOBAL);
    auto init = reinterpret_cast<void (*)(void *, void *, void *)>(dlsym(dso, "lammpsplugin_init"));
    init(l, dso, reinterpret_cast<void *>(&register_here));
    return l;
  }

 protected:
  LAMMPS_NS::LAMMPS *lmp = nullptr;

  static void register_here(lammpsplugin_t *p, void *ptr)
  {
    auto l = static_cast<LAMMPS_NS::LAMMPS *>(ptr);
    if (strcmp(p->style, "fix") == 0)
      (*l->modify->fix_map)[p->name] = (LAMMPS_NS::Modify::FixCreator) p->creator.v2;
    else if (strcmp(p->style, "compute") == 0)
      (*l->modify->compute_map)[p->name] = (LAMMPS_NS::Modify::ComputeCreator) p->creator.v2;
    else if (strcmp(p->style, "pair") == 0)
      (*l->force->pair_map)[p->name] = (LAMMPS_NS::Force::PairCreator) p->creator.v1;
  }

  void SetUp() override { lmp = make(MPI_COMM_WORLD); }
  void TearDown() override { delete lmp; }

  void cmd(const std::string &line) { lmp->input->one(line); }
  void cmds(const std::vector<std::string> &lines)
  {
    for (const auto &l : lines) cmd(l);
  }
  // an equal-style expression, evaluated now (same value on every rank)
  double evaluate(const std::string &expr) { return lmp->input->variable->compute_equal(expr); }

  // per-atom data of all atoms ordered by ID 1..N (needs atom_modify map)
  std::vector<double> gather(const char *name, int count)
  {
    const auto natoms = static_cast<size_t>(lammps_get_natoms(lmp));
    std::vector<double> data(natoms * count);
    lammps_gather_atoms(lmp, name, 1, count, data.data());
    return data;
  }
};

// Per-atom (or other) state of two runs, quantity by quantity, equal to the
// last bit; names[q] labels quantity q (3 values per atom: "atom N[c]"), a
// quantity past the names is labelled by its element
inline void expect_bitwise_equal(const std::vector<std::vector<double>> &a,
                                 const std::vector<std::vector<double>> &b, const std::string &when,
                                 const std::vector<std::string> &names)
{
  ASSERT_EQ(a.size(), b.size());
  for (size_t q = 0; q < a.size(); q++) {
    ASSERT_EQ(a[q].size(), b[q].size());
    const std::string name = q < names.size() ? names[q] : "quantity " + std::to_string(q);
    int bad = 0;
    for (size_t k = 0; k < a[q].size(); k++)
      if (a[q][k] != b[q][k] && bad++ < 5) {
        if (q < names.size())
          ADD_FAILURE() << when << ": " << name << " of atom " << k / 3 + 1 << "[" << k % 3 << "] "
                        << num(a[q][k]) << " != " << num(b[q][k]);
        else
          ADD_FAILURE() << when << ": " << name << " element " << k << " " << num(a[q][k])
                        << " != " << num(b[q][k]);
      }
    EXPECT_EQ(bad, 0) << when << ": " << name;
  }
}

// A bad-input case: the command's arguments and a fragment of the error expected.
struct BadInput {
  const char *args;
  const char *expect;
};

inline void PrintTo(const BadInput &b, std::ostream *os)
{
  *os << '"' << b.args << '"';
}

// The LAMMPS error message of running `lines`, or "" if they ran.
inline std::string error_of(LAMMPS_NS::LAMMPS *lmp, const std::vector<std::string> &lines)
{
  try {
    for (const auto &l : lines) lmp->input->one(l);
  } catch (LAMMPS_NS::LAMMPSException &e) {
    return e.what();
  }
  return "";
}

#endif
