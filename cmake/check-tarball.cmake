# cmake -DTARBALL=FILE -P cmake/check-tarball.cmake
# Checks a file against the pinned LAMMPS tarball's sha256 (as the build does).
include(${CMAKE_CURRENT_LIST_DIR}/PinnedLammps.cmake)
if(NOT TARBALL)
  message(FATAL_ERROR "usage: cmake -DTARBALL=FILE -P check-tarball.cmake")
endif()
lammps_verify_pinned_tarball("${TARBALL}")
message(STATUS "${TARBALL}: sha256 matches the pinned LAMMPS ${LAMMPS_PIN_VERSION}")
