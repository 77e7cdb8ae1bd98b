/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

// GoogleTest main for tests that create LAMMPS in-process: MPI is set up
// once for all tests; under mpirun only rank 0 prints results. The test
// process's scratch directory (lammps_fixture.h's scratch()) is removed when
// every test passed and kept for inspection when one failed.
#include "scratch_dir.h"

#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me != 0) {
    auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int rc = RUN_ALL_TESTS();
  // a failure on any rank fails the test
  int rc_all = rc;
  MPI_Allreduce(&rc, &rc_all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (me == 0 && rc_all == 0) {
    std::error_code ignored;    // a directory that was never made is not an error
    std::filesystem::remove_all(scratch_dir_of(getpid()), ignored);
  }
  MPI_Finalize();
  return rc_all;
}
