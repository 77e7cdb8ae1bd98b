# heleshawplugin.so: the project's LAMMPS styles, loaded with `plugin load`
# or automatically from LAMMPS_PLUGIN_PATH (files ending in plugin.so).
set(HELESHAW_PLUGIN_SOURCES
  heleshaw_plugin.cpp
  fix_pour_uniform.cpp
  fix_dem_guard.cpp
  fix_wall_cell.cpp
  hertz_mindlin_law.cpp
  fix_rigid_single.cpp
  fix_sleep.cpp
  compute_intruder_wall.cpp
  pair_granular_hertz_mindlin.cpp
  rigid_body_masses.cpp
  scale_history.cpp
  sphere_bins.cpp)
add_library(heleshawplugin MODULE ${HELESHAW_PLUGIN_SOURCES})
# GRANULAR/: GranularModel (fix wall/cell shares fix wall/gran's contact model) and
# PairGranular (pair granular/hertz/mindlin derives from it)
# RIGID/: FixRigid (fix rigid/single derives from it)
target_include_directories(heleshawplugin PRIVATE ${LAMMPS_HEADER_DIR} ${LAMMPS_HEADER_DIR}/GRANULAR
  ${LAMMPS_HEADER_DIR}/RIGID)
target_link_libraries(heleshawplugin PRIVATE LAMMPS::lammps)
target_compile_options(heleshawplugin PRIVATE -Wall -Wextra)
set_target_properties(heleshawplugin PROPERTIES PREFIX "" SUFFIX ".so"
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins LINK_FLAGS "-rdynamic")
# bitwise agreement with pair granular: no fused multiply-add contraction
# (LAMMPS is built for plain x86-64, which has none). The contact loop
# vectorises with -fno-math-errno (sqrt inline) and -fno-trapping-math
# (both sides of a select computed): neither changes a result.
# fix wall/cell's fast path likewise (bitwise equal to GranularModel): no
# contraction; sqrt inline
# fix rigid/single likewise (bitwise equal to fix rigid)
set_source_files_properties(fix_wall_cell.cpp fix_rigid_single.cpp hertz_mindlin_law.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")
set_source_files_properties(pair_granular_hertz_mindlin.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno;-fno-trapping-math")

# The same styles without the x86 kernels (HELESHAW_PORTABLE_ONLY): the code
# aarch64 and other CPUs build, tested here against LAMMPS (tests/CMakeLists.txt,
# portable.*). Its own directory: LAMMPS_PLUGIN_PATH loads build/plugins only.
add_library(heleshawplugin_portable MODULE ${HELESHAW_PLUGIN_SOURCES})
target_compile_definitions(heleshawplugin_portable PRIVATE HELESHAW_PORTABLE_ONLY)
target_include_directories(heleshawplugin_portable PRIVATE ${LAMMPS_HEADER_DIR} ${LAMMPS_HEADER_DIR}/GRANULAR
  ${LAMMPS_HEADER_DIR}/RIGID)
target_link_libraries(heleshawplugin_portable PRIVATE LAMMPS::lammps)
target_compile_options(heleshawplugin_portable PRIVATE -Wall -Wextra)
set_target_properties(heleshawplugin_portable PROPERTIES PREFIX "" SUFFIX ".so" OUTPUT_NAME heleshawplugin
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins-portable LINK_FLAGS "-rdynamic")
