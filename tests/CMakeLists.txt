# Tests: GoogleTest executables with LAMMPS in-process, deck runs, and the
# Python analysis tests, all under CTest (`ctest --test-dir build`).
find_package(GTest REQUIRED)
include(GoogleTest)

# Open MPI refuses root unless told; more ranks than cores need oversubscribe
set(MPI_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    OMPI_MCA_rmaps_base_oversubscribe=1)

function(heleshaw_gtest name)
  add_executable(${name} ${name}.cpp mpi_main.cpp)
  target_include_directories(${name} PRIVATE ${LAMMPS_HEADER_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE LAMMPS::lammps GTest::gtest MPI::MPI_CXX)
  target_compile_definitions(${name} PRIVATE
    HELESHAW_PLUGIN="$<TARGET_FILE:heleshawplugin>"
    HELESHAW_INPUTS="${PROJECT_SOURCE_DIR}/inputs")
  add_dependencies(${name} heleshawplugin)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${MPI_TEST_ENV}")
endfunction()

heleshaw_gtest(test_pour_uniform)
