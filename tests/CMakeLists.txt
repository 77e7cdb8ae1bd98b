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
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${MPI_TEST_ENV}" LABELS fast)
endfunction()

heleshaw_gtest(test_pour_uniform)
heleshaw_gtest(test_intruder_wall)
heleshaw_gtest(test_intruder_body)
heleshaw_gtest(test_dem_guard)
heleshaw_gtest(test_impacts)
heleshaw_gtest(test_wall_cell)
heleshaw_gtest(test_pair_hertz_mindlin)
heleshaw_gtest(test_rigid_single)
heleshaw_gtest(test_sleep)

# the portable build (no x86 kernels, as on aarch64) against pair granular and
# the stock walls: the same tests, its plugin loaded instead
add_test(NAME portable.pair_hertz_mindlin COMMAND test_pair_hertz_mindlin)
add_test(NAME portable.wall_cell COMMAND test_wall_cell)
set_tests_properties(portable.pair_hertz_mindlin portable.wall_cell PROPERTIES
  ENVIRONMENT "HELESHAW_PLUGIN_FILE=$<TARGET_FILE:heleshawplugin_portable>;${MPI_TEST_ENV}" LABELS fast)
add_dependencies(test_pair_hertz_mindlin heleshawplugin_portable)

# 2 ranks against 1: one executable under mpirun, a second LAMMPS on MPI_COMM_SELF
add_executable(test_parallel test_parallel.cpp mpi_main.cpp)
target_include_directories(test_parallel PRIVATE ${LAMMPS_HEADER_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_parallel PRIVATE LAMMPS::lammps GTest::gtest MPI::MPI_CXX)
target_compile_definitions(test_parallel PRIVATE HELESHAW_PLUGIN="$<TARGET_FILE:heleshawplugin>")
add_dependencies(test_parallel heleshawplugin)
add_test(NAME mpi2.parallel_equals_serial
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
          $<TARGET_FILE:test_parallel> ${MPIEXEC_POSTFLAGS})
set_tests_properties(mpi2.parallel_equals_serial PROPERTIES ENVIRONMENT "${MPI_TEST_ENV}"
  PROCESSORS 2 TIMEOUT 600)

# fix wall/cell against the stock walls on 2 ranks (x split: grains cross the
# cut while in contact, so history moves with pack_exchange), and its restart
add_test(NAME mpi2.wall_cell
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
          $<TARGET_FILE:test_wall_cell> --gtest_filter=*SameAsStock*:*SameAsGeneric*:*RestartContinues*:*IntruderWallReads*
          ${MPIEXEC_POSTFLAGS})
set_tests_properties(mpi2.wall_cell PROPERTIES ENVIRONMENT "${MPI_TEST_ENV}" PROCESSORS 2 TIMEOUT 300)

# fix rigid/single against fix rigid single on 2 ranks: the body's atoms on both
add_test(NAME mpi2.rigid_single
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
          $<TARGET_FILE:test_rigid_single> --gtest_filter=*SameAs*:*Restart* ${MPIEXEC_POSTFLAGS})
set_tests_properties(mpi2.rigid_single PROPERTIES ENVIRONMENT "${MPI_TEST_ENV}" PROCESSORS 2 TIMEOUT 300)

# pair granular/hertz/mindlin against pair granular on 2 ranks, newton off
add_test(NAME mpi2.pair_fast_equals_stock
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pair_equal.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${MPIEXEC_EXECUTABLE} ${PROJECT_BINARY_DIR}/pair-equal)
set_tests_properties(mpi2.pair_fast_equals_stock PROPERTIES ENVIRONMENT "${MPI_TEST_ENV}"
  PROCESSORS 2 TIMEOUT 300 PASS_REGULAR_EXPRESSION "^identical: ")

# The decks, through the same `lmp` wrapper a user runs: the quick preset's
# pour, then a short release into that bed.
set(DECK_OUT ${PROJECT_BINARY_DIR}/deck-tests)
add_test(NAME deck.pour_quick
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deck_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/quick pour -var scale quick -var seed 3)
set_tests_properties(deck.pour_quick PROPERTIES FIXTURES_SETUP quick_bed TIMEOUT 2400)
add_test(NAME deck.release_quick
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deck_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/quick release -var scale quick -var maxtime 0.02)
set_tests_properties(deck.release_quick PROPERTIES FIXTURES_REQUIRED quick_bed
  FIXTURES_SETUP quick_release TIMEOUT 1500)

# Stiff and extreme scenes (stability issue): a tiny bed, switched to
# E = 50 GPa and e = 0.05 with mu = 0.9 and with mu = 0.05, relaxed 0.5 ms and
# released for 1 ms. The guards (lost atoms, overlap past 0.3 of the smaller
# radius, mechanical energy rising) stop the run, and so fail the test, if
# the step rule does not hold at this stiffness.
add_test(NAME deck.pour_tiny
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deck_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/tiny pour -var scale tiny -var seed 1)
set_tests_properties(deck.pour_tiny PROPERTIES FIXTURES_SETUP tiny_bed TIMEOUT 600)
# with sleeping grains the pour integrates and pulls group sleep_awake: each
# new grain joins it (else it would hang where it is inserted and the bed
# would never settle), and the bed settles and is written
add_test(NAME deck.pour_tiny_sleep
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deck_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/tiny_sleep pour -var scale tiny -var seed 1
          -var sleep yes -var sleep_time 1e-3 -var sleep_force 10)
set_tests_properties(deck.pour_tiny_sleep PROPERTIES TIMEOUT 600)
# a bed relaxed to another mu (in.release -var relax_only yes) is written
# with its packing and coordination, as a poured one
add_test(NAME deck.relax_only_writes_the_bed
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deck_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/relaxed relax -var mu 0.3)
set_tests_properties(deck.relax_only_writes_the_bed PROPERTIES FIXTURES_REQUIRED tiny_bed TIMEOUT 300
  ENVIRONMENT "BED_FROM=${DECK_OUT}/tiny" PASS_REGULAR_EXPRESSION "deck relax: ok")
# a short release into a copy of the tiny bed, in DECK_OUT/OUT: its output
# must match PASS; ENV: more of deck_test.sh's environment (LAUNCH for more
# ranks); then the deck's -var pairs
function(tiny_release_test name out pass env)
  add_test(NAME ${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deck_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
            ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/${out} release ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED tiny_bed TIMEOUT 300
    ENVIRONMENT "BED_FROM=${DECK_OUT}/tiny;${env}" PASS_REGULAR_EXPRESSION "${pass}")
endfunction()
# the decks make their output directory, parents included: a release into a
# folder that does not exist yet writes its trajectory there
add_test(NAME deck.release_makes_its_out_dir
  COMMAND sh -c "rm -rf '${DECK_OUT}/new_out' && '${PROJECT_BINARY_DIR}/bin/lmp' -in in.release -log none \
                 -var bed '${DECK_OUT}/tiny' -var out '${DECK_OUT}/new_out/a/b' -var maxtime 0.001 > /dev/null \
                 && test -s '${DECK_OUT}/new_out/a/b/trajectory.dat' && echo 'out dir: ok'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
set_tests_properties(deck.release_makes_its_out_dir PROPERTIES FIXTURES_REQUIRED tiny_bed TIMEOUT 300
  PASS_REGULAR_EXPRESSION "out dir: ok")
# a release ends once the intruder's bottom is within floor_gap of the floor:
# the tiny bed is 16 mm deep, so 20 mm ends it at the first check (1 ms)
tiny_release_test(deck.release_ends_on_the_floor floor "RELEASE time 0.0010 s .* on_floor 1 "
  "MIN_ROWS=2" -var floor_gap 0.02 -var maxtime 0.01)
# with sleeping grains the release balances its 2 ranks by default, a
# sleeper weighing balance_sleeper (0.12) of an awake grain
tiny_release_test(mpi2.deck_release_sleep_balances sleep_balance "deck release: ok"
  "LAUNCH=${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS};LOG_GREP=^balance 1.05 shift x 20 1.02 weight group 2 intruder 0.06 sleep_asleep 0.12;${MPI_TEST_ENV}"
  -var sleep yes -var sleep_time 1e-3 -var sleep_force 10 -var maxtime 0.01)
set_tests_properties(mpi2.deck_release_sleep_balances PROPERTIES TIMEOUT 600 PROCESSORS 2)
# with sleeping grains the release integrates and pulls group sleep_awake
# only: no other fix reaches the sleepers, so fix sleep leaves them out of
# the integrator's loop instead of zeroing them at every step
tiny_release_test(deck.release_sleep_leaves_sleepers_out sleep_awake "deck release: ok"
  "LOG_GREP=^fix sleep: no fix but those on group sleep_awake integrates or pushes the sleepers"
  -var sleep yes -var sleep_time 1e-3 -var sleep_force 10 -var maxtime 0.01)
# sleep_near keeps the grains near the intruder awake: fix sleep gets the
# region that follows the intruder (its centre, fix body's, is evaluated at
# every step), the thermo rows its wakes there
tiny_release_test(deck.release_sleep_near_keeps_a_zone_awake sleep_near "deck release: ok"
  "LOG_GREP=^fix sleep grains sleep .* awake sleep_near_zone$"
  -var sleep yes -var sleep_time 1e-3 -var sleep_force 10 -var sleep_near 0.005 -var maxtime 0.01)
# sleep_band keeps a band along the intruder's wall awake: fix sleep gets the
# region fixed in space
tiny_release_test(deck.release_sleep_band_keeps_a_band_awake sleep_band "deck release: ok"
  "LOG_GREP=^fix sleep grains sleep .* awake sleep_band_zone$"
  -var sleep yes -var sleep_time 1e-3 -var sleep_force 10 -var sleep_band 0.02 -var maxtime 0.01)
# freeze_beyond holds the grains beyond it: in the tiny cell (0.09 m wide,
# the intruder spanning x < 0.075 m) some grains lie beyond 0.08 m, and
# none of them moves by a single bit (the largest displacement prints as 0)
tiny_release_test(deck.release_freeze_holds_the_far_grains freeze "deck release: ok"
  "LOG_GREP=^frozen: [1-9][0-9]* of 600 grains held beyond x = 0.08 m, the largest moved 0 m$"
  -var freeze_beyond 0.08 -var maxtime 0.01)
# freeze_below holds the grains below it, and with freeze_beyond the union of
# the two: the tiny bed is 16 mm deep, most of it below 8 mm
tiny_release_test(deck.release_freeze_below_holds_the_deep_grains freeze_below "deck release: ok"
  "LOG_GREP=^frozen: [1-9][0-9]* of 600 grains held beyond x = 0.08 m or below z = 0.008 m, the largest moved 0 m$"
  -var freeze_beyond 0.08 -var freeze_below 0.008 -var maxtime 0.01)
# with no grain beyond it (freeze_beyond = width) the release is the release
# without, row for row to the last digit printed (balance off in both: auto
# turns it on with frozen grains)
add_test(NAME deck.release_freeze_with_no_grain_beyond_changes_nothing
  COMMAND sh -c "mkdir -p '${DECK_OUT}/freeze_none' && cp '${DECK_OUT}/tiny'/bed.restart '${DECK_OUT}/tiny'/bed.params.in '${DECK_OUT}/freeze_none/' \
                 && for f in 0 0.09; do '${PROJECT_BINARY_DIR}/bin/lmp' -in in.release -log none -var bed '${DECK_OUT}/freeze_none' \
                      -var out '${DECK_OUT}/freeze_none/'$f -var freeze_beyond $f -var balance no -var maxtime 0.01 > /dev/null || exit 1; done \
                 && grep -v '^#' '${DECK_OUT}/freeze_none/0/trajectory.dat' > '${DECK_OUT}/freeze_none/0.rows' \
                 && grep -v '^#' '${DECK_OUT}/freeze_none/0.09/trajectory.dat' > '${DECK_OUT}/freeze_none/0.09.rows' \
                 && test $(wc -l < '${DECK_OUT}/freeze_none/0.rows') -ge 10 \
                 && cmp '${DECK_OUT}/freeze_none/0.rows' '${DECK_OUT}/freeze_none/0.09.rows' && echo 'freeze none: same'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
set_tests_properties(deck.release_freeze_with_no_grain_beyond_changes_nothing PROPERTIES
  FIXTURES_REQUIRED tiny_bed TIMEOUT 300 PASS_REGULAR_EXPRESSION "freeze none: same")
# the probe counts the grains (600 in the tiny bed), not the intruder's shell
# spheres: at 1e9 m/s every grain is slower
tiny_release_test(deck.release_probe_counts_the_grains probe "deck release: ok"
  "MIN_ROWS=2;LOG_GREP=^ +[0-9]+ +[-0-9.e+]+( +[-0-9.e+]+){5} +600 +[-0-9.e+]+ *$"
  -var sleep_probe 1e9 -var maxtime 0.01)
foreach(mu 0.9 0.05)
  add_test(NAME deck.release_stiff_mu${mu}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deck_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
            ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/stiff_mu${mu} release -var scale tiny
            -var E 5e10 -var e 0.05 -var mu ${mu} -var overlap_max 0.3 -var relax_time 0.0005
            -var maxtime 0.001 -var dt_out 1e-4)
  set_tests_properties(deck.release_stiff_mu${mu} PROPERTIES FIXTURES_REQUIRED tiny_bed TIMEOUT 1200
    ENVIRONMENT "BED_FROM=${DECK_OUT}/tiny"
    PASS_REGULAR_EXPRESSION "RELEASE time 0.0010 s .* max_overlap 0\\.[0-2]")
endforeach()

# The Python tests import the packages analysis and sweeps from the source tree
set(PY_TEST_ENV PYTHONPATH=${PROJECT_SOURCE_DIR} MPLBACKEND=Agg)

# Python analysis (pytest), also on the files the deck tests wrote
add_test(NAME python.analysis
  COMMAND ${HELESHAW_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_analysis.py)
set_tests_properties(python.analysis PROPERTIES FIXTURES_REQUIRED quick_release
  ENVIRONMENT "HELESHAW_DECK_OUT=${DECK_OUT}/quick;${PY_TEST_ENV}")

# reference text carries no record: no commit hash, date or clock time outside results/
add_test(NAME python.no_history
  COMMAND ${HELESHAW_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_check_no_history.py)
set_tests_properties(python.no_history PROPERTIES LABELS fast ENVIRONMENT "${PY_TEST_ENV}")

# the pour benchmark's bed measures on beds with known answers (pytest)
add_test(NAME python.bed_quality
  COMMAND ${HELESHAW_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_bed_quality.py)
set_tests_properties(python.bed_quality PROPERTIES ENVIRONMENT "${PY_TEST_ENV}")

# the fidelity ladder's driver (the shared runner) and report on constructed ladders
add_test(NAME python.fidelity
  COMMAND ${HELESHAW_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_fidelity.py)
set_tests_properties(python.fidelity PROPERTIES TIMEOUT 300
  ENVIRONMENT "HELESHAW_LMP=${PROJECT_BINARY_DIR}/bin/lmp;${PY_TEST_ENV}")

# The sweep runner with the real LAMMPS at the tiny scale (pytest)
add_test(NAME python.sweeps
  COMMAND ${HELESHAW_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sweep.py)
set_tests_properties(python.sweeps PROPERTIES TIMEOUT 1800 PROCESSORS 2
  ENVIRONMENT "HELESHAW_LMP=${PROJECT_BINARY_DIR}/bin/lmp;${MPI_TEST_ENV};${PY_TEST_ENV}")

# `lmp -h` after the set-up lists the plugin's styles
add_test(NAME setup.lmp_help_lists_plugin_styles COMMAND ${PROJECT_BINARY_DIR}/bin/lmp -h)
set_tests_properties(setup.lmp_help_lists_plugin_styles PROPERTIES
  PASS_REGULAR_EXPRESSION "fix style plugin pour/uniform.*compute style plugin intruder/wall")

# A decks' missing plugin gives a message that says how to load it
add_test(NAME setup.deck_without_plugin_says_how_to_load_it
  COMMAND ${CMAKE_COMMAND} -E env --unset=LAMMPS_PLUGIN_PATH LD_LIBRARY_PATH=${LAMMPS_PREFIX}/lib
          ${LAMMPS_LMP} -in in.pour -log none
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
set_tests_properties(setup.deck_without_plugin_says_how_to_load_it PROPERTIES
  PASS_REGULAR_EXPRESSION "plugin.*is missing: load the plugin")

# A tarball with the wrong checksum is refused with a clear message
add_test(NAME setup.wrong_checksum_is_refused
  COMMAND ${CMAKE_COMMAND} -DTARBALL=${CMAKE_CURRENT_SOURCE_DIR}/deck_test.sh
          -P ${PROJECT_SOURCE_DIR}/cmake/check-tarball.cmake)
set_tests_properties(setup.wrong_checksum_is_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "LAMMPS tarball checksum mismatch.*expected sha256 [0-9a-f]+")

# in.pour's resume: from a restart file's path (dotted, absolute) and with
# resume yes, the schedule going on from the step it stopped at; a bad word refused
add_test(NAME deck.pour_resumes_from_a_file
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deck_resume_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/resume)
set_tests_properties(deck.pour_resumes_from_a_file PROPERTIES TIMEOUT 300
  PASS_REGULAR_EXPRESSION "^resume: ok")

# in.release's resume: a tiny release cut after its first restart file and
# resumed from it gives the release run through (the state at the restart
# exactly, the body within 5 nm for 5 ms); bad resume and restart_dt refused
add_test(NAME deck.release_resumes_from_a_file
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/release_resume_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/release_resume ${DECK_OUT}/tiny ${HELESHAW_PYTHON})
set_tests_properties(deck.release_resumes_from_a_file PROPERTIES FIXTURES_REQUIRED tiny_bed TIMEOUT 600
  PASS_REGULAR_EXPRESSION "release resume: ok")

# the same with balance yes (as sleep yes turns it on): balance initializes
# LAMMPS, which must not drop the compute's release state from the file
add_test(NAME deck.release_resumes_with_balance
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/release_resume_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/release_resume_balance ${DECK_OUT}/tiny ${HELESHAW_PYTHON}
          -var balance yes)
set_tests_properties(deck.release_resumes_with_balance PROPERTIES FIXTURES_REQUIRED tiny_bed TIMEOUT 600
  PASS_REGULAR_EXPRESSION "release resume: ok")

# the same with sleeping grains and a zone kept awake near the intruder: the
# resumed deck defines the zone's region before fix sleep reads its state
add_test(NAME deck.release_resumes_with_sleep_near
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/release_resume_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/inputs ${DECK_OUT}/release_resume_sleep_near ${DECK_OUT}/tiny ${HELESHAW_PYTHON}
          -var sleep yes -var sleep_time 1e-3 -var sleep_force 10 -var sleep_near 0.005)
set_tests_properties(deck.release_resumes_with_sleep_near PROPERTIES FIXTURES_REQUIRED tiny_bed TIMEOUT 600
  PASS_REGULAR_EXPRESSION "release resume: ok")

# scripts/cpu_samples.sh, the CPU sampler whose lines analysis.compare_runs
# and analysis.scene_choice read, on a real lmp run of a few seconds
add_test(NAME scripts.cpu_samples
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cpu_samples_test.sh ${PROJECT_BINARY_DIR}/bin/lmp
          ${PROJECT_SOURCE_DIR}/scripts ${DECK_OUT}/cpu_samples)
set_tests_properties(scripts.cpu_samples PROPERTIES TIMEOUT 300
  PASS_REGULAR_EXPRESSION "samples: [0-9]+ lines, last CPU")

# The timestep override: a number replaces the rule (and a step past the
# stability bound is warned about, by how much); a negative one is refused.
# The tiny pour runs 2e-5 s only (a few steps), then stops unsettled.
add_test(NAME deck.dt_user_overrides_the_rule
  COMMAND ${PROJECT_BINARY_DIR}/bin/lmp -in in.pour -var scale tiny -var dt_user 3e-6
          -var maxtime 2e-5 -var out ${DECK_OUT}/dt_user -log none
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
set_tests_properties(deck.dt_user_overrides_the_rule PROPERTIES
  PASS_REGULAR_EXPRESSION "chosen 3.000e-06 s.*WARNING: timestep 3.000e-06 s is 1.64 times the stability bound")
add_test(NAME deck.dt_user_negative_is_refused
  COMMAND ${PROJECT_BINARY_DIR}/bin/lmp -in in.pour -var scale tiny -var dt_user -1e-6
          -var out ${DECK_OUT}/dt_user -log none
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
set_tests_properties(deck.dt_user_negative_is_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "ERROR: dt_user = -1e-6: give a timestep > 0 s, or 0 for the rule")

# The decks refuse bad parameters before anything runs, naming the variable,
# its value and the allowed range: deck|variable|value|expected message
# (in.pour on the tiny scene; in.release on the tiny bed, its own variables)
set(BAD_DECK_VALUES
  "pour|mu|-1|ERROR: mu = -1: the friction coefficient must be >= 0"
  "pour|mu_wall|-1|ERROR: mu_wall = -1: the walls friction coefficient must be >= 0"
  "pour|E|0|ERROR: E = 0: Young modulus must be > 0 Pa"
  "pour|e|1.5|ERROR: e = 1.5: the restitution coefficient must be in .0, 1."
  "pour|e|0|ERROR: e = 0: the restitution coefficient must be in"
  "pour|nu|0.5|ERROR: nu = 0.5: Poisson ratio must be in .-1, 0.5."
  "pour|rho|0|ERROR: rho = 0: the grain density must be > 0"
  "pour|rlo|0|ERROR: rlo = 0: the smallest grain radius must be > 0"
  "pour|rhi|0.0005|ERROR: rhi = 0.0005: the largest grain radius must be >= rlo"
  "pour|N|0|ERROR: N = 0: the number of grains must be >= 1"
  "pour|width|0.001|ERROR: width = 0.001: the cell width must be >= 4 rhi = 0.013 m"
  "pour|gap|0.001|ERROR: gap = 0.001: the cell gap must be >= 2 rhi = 0.0065 m"
  "pour|safety|2|ERROR: safety = 2: the stability fraction must be in"
  "pour|sleep|maybe|ERROR: sleep = maybe: give yes or no"
  "pour|sleep_scan|both|ERROR: sleep_scan = both: give auto, wakers or sleepers"
  "pour|sleep_steady|0|ERROR: sleep_steady = 0: give a fraction of a grain weight in .0, 10."
  "pour|sleep_probe|-1|ERROR: sleep_probe = -1: give a speed > 0 m/s, or 0 for no column"
  "pour|styles|fast|ERROR: styles = fast: give plugin or stock"
  "pour|pair|stock|ERROR: -var pair, walls and rigid are not variables of the decks: -var styles plugin .the default. or stock"
  "pour|walls|cell|ERROR: -var pair, walls and rigid are not variables of the decks"
  "release|scale_tangential|maybe|ERROR: scale_tangential must be yes or no, got maybe"
  "release|rest_by|still|ERROR: rest_by = still: give drift or speed"
  "release|rest_speed|0|ERROR: rest_speed = 0, rest_time = 0.05: give both > 0"
  "release|rest_time|-1|ERROR: rest_speed = 1.0e-3, rest_time = -1: give both > 0"
  "release|balance|maybe|ERROR: balance = maybe: give yes, no or auto"
  "release|balance_dims|y|ERROR: balance_dims = y: give x, z or xz"
  "release|balance_sleeper|0|ERROR: balance_shell = 0.06, balance_sleeper = 0: give both > 0"
  "release|sleep_band|-1|ERROR: sleep_band = -1: give a distance from the wall x = 0 in .0, width = "
  "release|freeze_beyond|0.05|ERROR: freeze_beyond = 0.05: give a distance from the wall x = 0 in .2 R = 0.075, width = 0.09. m"
  "release|freeze_beyond|0.1|ERROR: freeze_beyond = 0.1: give a distance from the wall x = 0 in .2 R = 0.075, width = 0.09. m"
  "release|freeze_below|0.005|ERROR: freeze_below = 0.005: give a height above the floor in .2 rhi = 0.0065, bed surface - 2 rhi = 0.009582. m"
  "release|freeze_below|0.012|ERROR: freeze_below = 0.012: give a height above the floor in .2 rhi = 0.0065, bed surface - 2 rhi = 0.009582. m")
foreach(bad ${BAD_DECK_VALUES})
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 deck)
  list(GET parts 1 var)
  list(GET parts 2 value)
  list(GET parts 3 expect)
  if(deck STREQUAL "pour")
    set(name deck.bad_${var}_${value}_is_refused)
    set(deck_args -var scale tiny)
    set(deck_properties LABELS fast)
  else()
    set(name deck.bad_release_${var}_${value}_is_refused)
    set(deck_args -var bed ${DECK_OUT}/tiny)
    set(deck_properties FIXTURES_REQUIRED tiny_bed)
  endif()
  add_test(NAME ${name}
    COMMAND ${PROJECT_BINARY_DIR}/bin/lmp -in in.${deck} ${deck_args} -var ${var} ${value}
            -var out ${DECK_OUT}/bad -log none
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
  set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expect}" ${deck_properties})
endforeach()
# in.release refuses two options that exclude each other: its output must
# match EXPECT; then the deck's -var pairs
function(refused_release_pair_test name expect)
  add_test(NAME ${name}
    COMMAND ${PROJECT_BINARY_DIR}/bin/lmp -in in.release -var bed ${DECK_OUT}/tiny ${ARGN}
            -var out ${DECK_OUT}/bad -log none
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED tiny_bed PASS_REGULAR_EXPRESSION "${expect}")
endfunction()
# fix sleep takes one awake region: sleep_band and sleep_near together are refused
refused_release_pair_test(deck.bad_release_sleep_band_with_sleep_near_is_refused
  "ERROR: sleep_band = 0.02, sleep_near = 0.005: give one of them"
  -var sleep_band 0.02 -var sleep_near 0.005)
# frozen grains never wake: freeze_beyond or freeze_below with sleep yes is refused
refused_release_pair_test(deck.bad_release_freeze_beyond_with_sleep_is_refused
  "ERROR: freeze_beyond = 0.08, sleep = yes: give one of them"
  -var freeze_beyond 0.08 -var sleep yes)
refused_release_pair_test(deck.bad_release_freeze_below_with_sleep_is_refused
  "ERROR: freeze_below = 0.008, sleep = yes: give one of them"
  -var freeze_below 0.008 -var sleep yes)
# grains_dump.in writes a restart file's grains (the tiny bed's 600) as one dump
add_test(NAME deck.grains_dump_writes_the_grains
  COMMAND sh -c "'${PROJECT_BINARY_DIR}/bin/lmp' -in grains_dump.in -log none -var file '${DECK_OUT}/tiny/bed.restart' \
                   -var dump '${DECK_OUT}/tiny/grains.dump' > /dev/null \
                 && sed -n 4p '${DECK_OUT}/tiny/grains.dump' && sed -n 9p '${DECK_OUT}/tiny/grains.dump'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
set_tests_properties(deck.grains_dump_writes_the_grains PROPERTIES FIXTURES_REQUIRED tiny_bed
  PASS_REGULAR_EXPRESSION "^600\nITEM: ATOMS id x y z radius")
add_test(NAME deck.grains_dump_without_its_variables_says_what_to_give
  COMMAND ${PROJECT_BINARY_DIR}/bin/lmp -in grains_dump.in -log none
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
set_tests_properties(deck.grains_dump_without_its_variables_says_what_to_give PROPERTIES LABELS fast
  PASS_REGULAR_EXPRESSION "ERROR: give -var file RESTART .a restart file. and -var dump FILE")
add_test(NAME deck.release_without_a_bed_says_to_pour_first
  COMMAND ${PROJECT_BINARY_DIR}/bin/lmp -in in.release -var bed ${DECK_OUT}/no-such-bed -log none
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/inputs)
set_tests_properties(deck.release_without_a_bed_says_to_pour_first PROPERTIES LABELS fast
  PASS_REGULAR_EXPRESSION "ERROR: bed = .*no-such-bed: no bed there .*: run in.pour first")
