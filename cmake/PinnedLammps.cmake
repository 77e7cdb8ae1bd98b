# Provide the LAMMPS this project is built, tested and run against.
#
# One LAMMPS, built once per machine as a shared library with its `lmp`
# executable, and cached outside the clone, keyed by its source and the build
# options below. A second configure on the same machine finds it and reuses it.
#
# Where the source comes from (first that is set wins):
#   LAMMPS_SOURCE          (cache or environment variable) a LAMMPS source tree
#                          or tarball you already have; its src/version.h must
#                          say 4 Feb 2025 or later.
#   LAMMPS_PINNED_TARBALL  (cache or environment variable) a copy of Debian's
#                          lammps_20250204+dfsg.1.orig.tar.xz; its sha256 is checked.
#   otherwise              the pinned tarball is fetched from Debian's source
#                          package with cmake/fetch-lammps-source.sh and checked.
# Where the build is cached:
#   LAMMPS_CACHE_DIR       (cache or environment variable), default
#                          $XDG_CACHE_HOME/hele-shaw-lammps or ~/.cache/hele-shaw-lammps.
#
# Result: LAMMPS::lammps (imported target), LAMMPS_LMP (the executable),
# LAMMPS_HEADER_DIR (full src/ tree, which plugins need), LAMMPS_VERSION_STRING.

set(LAMMPS_PIN_VERSION "4 Feb 2025")
set(LAMMPS_PIN_FILE "lammps_20250204+dfsg.1.orig.tar.xz")
set(LAMMPS_PIN_SHA256 "3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7")

# The build options. Changing any of them gives a new cache key, so a new build.
# KSPACE is off (no scene needs it); FFT=FFTW3 makes a user who turns it on get FFTW.
set(LAMMPS_BUILD_OPTIONS
  -DCMAKE_BUILD_TYPE=Release
  -DBUILD_SHARED_LIBS=ON
  -DBUILD_MPI=ON
  -DBUILD_OMP=OFF
  -DLAMMPS_EXCEPTIONS=ON
  -DPKG_GRANULAR=ON
  -DPKG_RIGID=ON
  -DPKG_PLUGIN=ON
  -DPKG_KSPACE=OFF
  -DFFT=FFTW3
  -DWITH_JPEG=OFF
  -DWITH_PNG=ON
  -DWITH_FFMPEG=OFF
  -DWITH_GZIP=ON)

function(_lammps_cache_root out)
  if(DEFINED LAMMPS_CACHE_DIR AND NOT LAMMPS_CACHE_DIR STREQUAL "")
    set(root "${LAMMPS_CACHE_DIR}")
  elseif(DEFINED ENV{LAMMPS_CACHE_DIR} AND NOT "$ENV{LAMMPS_CACHE_DIR}" STREQUAL "")
    set(root "$ENV{LAMMPS_CACHE_DIR}")
  elseif(DEFINED ENV{XDG_CACHE_HOME} AND NOT "$ENV{XDG_CACHE_HOME}" STREQUAL "")
    set(root "$ENV{XDG_CACHE_HOME}/hele-shaw-lammps")
  else()
    set(root "$ENV{HOME}/.cache/hele-shaw-lammps")
  endif()
  set(${out} "${root}" PARENT_SCOPE)
endfunction()

# Check a tarball against the pinned sha256; stop with a message that says what to do.
function(lammps_verify_pinned_tarball file)
  file(SHA256 "${file}" have)
  if(NOT have STREQUAL LAMMPS_PIN_SHA256)
    message(FATAL_ERROR
      "LAMMPS tarball checksum mismatch: ${file}\n"
      "  expected sha256 ${LAMMPS_PIN_SHA256}\n"
      "  found    sha256 ${have}\n"
      "This is not the pinned ${LAMMPS_PIN_FILE} (LAMMPS ${LAMMPS_PIN_VERSION}). "
      "Delete it and configure again to fetch it anew, or give your own LAMMPS "
      "with -DLAMMPS_SOURCE=PATH (a source tree or tarball).")
  endif()
endfunction()

# "4 Feb 2025" -> 20250204, so that versions compare as numbers.
function(_lammps_version_number version out)
  string(REGEX MATCH "^([0-9]+) ([A-Za-z]+) ([0-9]+)$" ok "${version}")
  if(NOT ok)
    set(${out} 0 PARENT_SCOPE)
    return()
  endif()
  set(months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
  list(FIND months "${CMAKE_MATCH_2}" m)
  math(EXPR n "${CMAKE_MATCH_3} * 10000 + (${m} + 1) * 100 + ${CMAKE_MATCH_1}")
  set(${out} ${n} PARENT_SCOPE)
endfunction()

# Read LAMMPS_VERSION from a source tree and refuse one older than the pin.
function(lammps_check_source_version srcdir out)
  set(vh "${srcdir}/src/version.h")
  if(NOT EXISTS "${vh}")
    message(FATAL_ERROR "LAMMPS_SOURCE: ${srcdir} is not a LAMMPS source tree (no src/version.h)")
  endif()
  file(STRINGS "${vh}" line REGEX "define LAMMPS_VERSION ")
  string(REGEX REPLACE ".*\"(.*)\".*" "\\1" version "${line}")
  _lammps_version_number("${version}" have)
  _lammps_version_number("${LAMMPS_PIN_VERSION}" want)
  if(have LESS want)
    message(FATAL_ERROR "LAMMPS_SOURCE: ${srcdir} is LAMMPS '${version}'; "
      "this project needs LAMMPS ${LAMMPS_PIN_VERSION} or later (plugin API, granular models).")
  elseif(have GREATER want)
    message(WARNING "LAMMPS_SOURCE is LAMMPS '${version}', newer than the pinned "
      "${LAMMPS_PIN_VERSION}: it should work, but the project is tested against the pin.")
  endif()
  set(${out} "${version}" PARENT_SCOPE)
endfunction()

# The top directory of an extracted tarball (the one holding src/version.h).
function(_lammps_find_tree dir out)
  file(GLOB cands LIST_DIRECTORIES true "${dir}/*/src/version.h" "${dir}/src/version.h")
  list(LENGTH cands n)
  if(n EQUAL 0)
    message(FATAL_ERROR "No LAMMPS source tree (src/version.h) found in ${dir}")
  endif()
  list(GET cands 0 vh)
  get_filename_component(tree "${vh}" DIRECTORY)
  get_filename_component(tree "${tree}" DIRECTORY)
  set(${out} "${tree}" PARENT_SCOPE)
endfunction()

function(lammps_provide)
  _lammps_cache_root(root)
  file(MAKE_DIRECTORY "${root}")
  # One configure at a time builds into the cache.
  file(LOCK "${root}/.lock" GUARD FUNCTION TIMEOUT 3600)

  set(user_source "${LAMMPS_SOURCE}")
  if(user_source STREQUAL "" AND DEFINED ENV{LAMMPS_SOURCE})
    set(user_source "$ENV{LAMMPS_SOURCE}")
  endif()
  set(pinned "${LAMMPS_PINNED_TARBALL}")
  if(pinned STREQUAL "" AND DEFINED ENV{LAMMPS_PINNED_TARBALL})
    set(pinned "$ENV{LAMMPS_PINNED_TARBALL}")
  endif()

  # 1. Identify the source and derive the cache key from it and the options.
  set(tarball "")
  set(tree "")
  if(NOT user_source STREQUAL "")
    get_filename_component(user_source "${user_source}" ABSOLUTE)
    if(IS_DIRECTORY "${user_source}")
      set(tree "${user_source}")
      lammps_check_source_version("${tree}" version)
      set(identity "tree:${tree}:${version}")
    elseif(EXISTS "${user_source}")
      set(tarball "${user_source}")
      file(SHA256 "${tarball}" identity)
    else()
      message(FATAL_ERROR "LAMMPS_SOURCE=${user_source}: no such file or directory")
    endif()
  else()
    if(NOT pinned STREQUAL "")
      set(tarball "${pinned}")
      if(NOT EXISTS "${tarball}")
        message(FATAL_ERROR "LAMMPS_PINNED_TARBALL=${tarball}: no such file")
      endif()
    else()
      set(tarball "${root}/downloads/${LAMMPS_PIN_FILE}")
      if(NOT EXISTS "${tarball}")
        message(STATUS "Fetching ${LAMMPS_PIN_FILE} from Debian's source package")
        execute_process(
          COMMAND bash "${PROJECT_SOURCE_DIR}/cmake/fetch-lammps-source.sh" "${root}/downloads"
          RESULT_VARIABLE rc)
        if(NOT EXISTS "${tarball}")
          message(FATAL_ERROR "Could not fetch ${LAMMPS_PIN_FILE} (exit ${rc}); see the messages above. "
            "Download it yourself and pass -DLAMMPS_PINNED_TARBALL=PATH, or bring your own LAMMPS "
            "with -DLAMMPS_SOURCE=PATH.")
        endif()
      endif()
    endif()
    lammps_verify_pinned_tarball("${tarball}")
    set(identity "${LAMMPS_PIN_SHA256}")
  endif()
  string(SHA256 key "${identity};${LAMMPS_BUILD_OPTIONS};${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}")
  string(SUBSTRING "${key}" 0 12 key)
  set(prefix "${root}/lammps-${key}")
  set(stamp "${prefix}/install/.complete")

  # 2. Build it unless the cache has it.
  if(NOT EXISTS "${stamp}")
    file(REMOVE_RECURSE "${prefix}")
    file(MAKE_DIRECTORY "${prefix}/src")
    if(tree STREQUAL "")
      message(STATUS "Extracting ${tarball}")
      file(ARCHIVE_EXTRACT INPUT "${tarball}" DESTINATION "${prefix}/src")
      _lammps_find_tree("${prefix}/src" tree)
      lammps_check_source_version("${tree}" version)
    endif()
    cmake_host_system_information(RESULT ncores QUERY NUMBER_OF_LOGICAL_CORES)
    message(STATUS "Building LAMMPS ${version} into ${prefix} (about 5 minutes on 2 cores)")
    execute_process(
      COMMAND ${CMAKE_COMMAND} -S "${tree}/cmake" -B "${prefix}/build" -G "${CMAKE_GENERATOR}"
              -DCMAKE_INSTALL_PREFIX=${prefix}/install -DCMAKE_INSTALL_LIBDIR=lib
              -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${LAMMPS_BUILD_OPTIONS}
      OUTPUT_FILE "${prefix}/configure.log" ERROR_FILE "${prefix}/configure.log"
      RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "LAMMPS configure failed; see ${prefix}/configure.log")
    endif()
    execute_process(
      COMMAND ${CMAKE_COMMAND} --build "${prefix}/build" --parallel ${ncores} --target install
      OUTPUT_FILE "${prefix}/build.log" ERROR_FILE "${prefix}/build.log"
      RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "LAMMPS build failed; see ${prefix}/build.log")
    endif()
    file(WRITE "${prefix}/tree" "${tree}")
    file(WRITE "${prefix}/version" "${version}")
    file(WRITE "${stamp}" "${identity}\n${LAMMPS_BUILD_OPTIONS}\n")
  else()
    message(STATUS "Reusing cached LAMMPS in ${prefix}")
  endif()
  file(READ "${prefix}/tree" tree)
  file(READ "${prefix}/version" version)

  set(LAMMPS_PREFIX "${prefix}/install" PARENT_SCOPE)
  set(LAMMPS_HEADER_DIR "${tree}/src" PARENT_SCOPE)
  set(LAMMPS_LMP "${prefix}/install/bin/lmp" PARENT_SCOPE)
  set(LAMMPS_VERSION_STRING "${version}" PARENT_SCOPE)
endfunction()

