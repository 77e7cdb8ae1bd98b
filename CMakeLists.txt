# Hele-Shaw intruder study: a LAMMPS plugin, its decks, sweeps and analysis.
cmake_minimum_required(VERSION 3.16)
project(HeleShawIntruder VERSION 0.1.0 LANGUAGES C CXX)

if(PROJECT_SOURCE_DIR STREQUAL PROJECT_BINARY_DIR)
  message(FATAL_ERROR "Configure in a separate build directory: cmake -S . -B build")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(LAMMPS_SOURCE "" CACHE PATH "Your own LAMMPS source tree or tarball (4 Feb 2025 or later)")
set(LAMMPS_PINNED_TARBALL "" CACHE FILEPATH "A local copy of the pinned Debian tarball")
set(LAMMPS_CACHE_DIR "" CACHE PATH "Where the LAMMPS build is cached (default ~/.cache/hele-shaw-lammps)")

find_package(MPI REQUIRED COMPONENTS C CXX)
include(cmake/PinnedLammps.cmake)
lammps_provide()
find_package(LAMMPS CONFIG REQUIRED PATHS "${LAMMPS_PREFIX}" NO_DEFAULT_PATH)
message(STATUS "LAMMPS ${LAMMPS_VERSION_STRING}: ${LAMMPS_LMP}")

include(cmake/FindAnalysisPython.cmake)

add_subdirectory(lammps-plugin)

enable_testing()
add_subdirectory(tests)

# `lmp` on PATH after `. build/env.sh`: the pinned LAMMPS with the plugin path set
set(PLUGIN_DIR ${PROJECT_BINARY_DIR}/plugins)
configure_file(cmake/lmp.in ${PROJECT_BINARY_DIR}/bin/lmp
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE @ONLY)
configure_file(cmake/env.sh.in ${PROJECT_BINARY_DIR}/env.sh @ONLY)
