/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// The name of a test process's scratch directory, shared by the fixture that
// makes it (lammps_fixture.h's scratch()) and the main that removes it.
#ifndef HELESHAW_SCRATCH_DIR_H
#define HELESHAW_SCRATCH_DIR_H

#include <gtest/gtest.h>

#include <string>

// the directory of the test process whose rank 0 has this pid, with a trailing slash
inline std::string scratch_dir_of(long pid)
{
  return ::testing::TempDir() + "heleshaw-test-" + std::to_string(pid) + "/";
}

#endif
