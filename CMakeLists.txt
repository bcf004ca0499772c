# magpile: particle/continuum study of magnetically cohesive granular slopes.
# Layering (dependencies point one way):
#   core (parameters, HDF5, JSON, magnetism formulas)
#     <- particles, continuum   (know nothing of each other)
#     <- slipmodel              (laws and fits on plain arrays; serves both)
#     <- coupling               (knows both sides)
#     <- studies, app (CLI)
cmake_minimum_required(VERSION 3.25)
project(magpile VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAGPILE_WERROR "Treat warnings as errors" OFF)
# Off by default: the hot kernels pick the CPU's best SIMD target at run time (core/simd.hpp), so a default
# build runs on any x86-64 at the speed of a native one; ON ties the binary to CPUs like the build machine.
option(MAGPILE_NATIVE "Tune the whole build for the build machine (-march=native)" OFF)

add_library(magpile_warnings INTERFACE)
target_compile_options(magpile_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 false positives, both in library headers we do not control: -Wrestrict in std::string's
# operator+ (GCC bug 105329) and -Wmaybe-uninitialized in the AVX-512 intrinsics Eigen inlines.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(magpile_warnings INTERFACE -Wno-restrict -Wno-maybe-uninitialized)
endif()
if(MAGPILE_WERROR)
  target_compile_options(magpile_warnings INTERFACE -Werror)
endif()
if(MAGPILE_NATIVE)
  add_compile_options($<$<CONFIG:Release>:-march=native>)
endif()

# MPI must come before SUNDIALS (its config refers to MPI targets).
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(SUNDIALS REQUIRED CONFIG COMPONENTS cvode ida arkode nvecpetsc nvecserial)
find_package(Eigen3 REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Catch2 2 REQUIRED CONFIG)
find_package(hwy REQUIRED CONFIG)  # Google Highway: the portable SIMD kernels and their run-time dispatch

# Each source folder is one library; sources are globbed so that adding a file
# to a folder needs no edit here. Headers are included as "<folder>/<name>.hpp", from the source
# tree when building and from <prefix>/include/magpile once installed (cmake/install.cmake).
function(magpile_library name dir)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name} STATIC ${_src})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/magpile>)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:magpile_warnings>)
endfunction()

magpile_library(magpile_core core)
target_link_libraries(magpile_core PUBLIC PkgConfig::HDF5 MPI::MPI_C PkgConfig::TOMLPP nlohmann_json::nlohmann_json hwy::hwy)
# The Highway sources are compiled for every target Highway can reach (not only those above the
# baseline), so that one binary runs on any x86-64, MAGPILE_SIMD can pick a lesser target, and the
# tests check each one (core/simd.hpp); AVX3_DL (Ice Lake and later AVX-512) too, which a -march=native
# build there has as its baseline.
set(MAGPILE_DISPATCHED_SOURCES core/simd.cpp particles/dipole_block.cpp particles/contact_terms_many.cpp
    particles/integrator.cpp)
list(TRANSFORM MAGPILE_DISPATCHED_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set_property(SOURCE ${MAGPILE_DISPATCHED_SOURCES} APPEND PROPERTY COMPILE_DEFINITIONS HWY_COMPILE_ALL_ATTAINABLE HWY_WANT_AVX3_DL)
target_compile_definitions(magpile_core PUBLIC MAGPILE_VERSION="${PROJECT_VERSION}")
# Provenance (core/provenance.hpp): the git commit is read at every build, the build's flags at configure time.
set(MAGPILE_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(magpile_git_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${MAGPILE_GENERATED}/magpile_git.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/provenance.cmake
  BYPRODUCTS ${MAGPILE_GENERATED}/magpile_git.hpp
  COMMENT "magpile: recording the git commit")
add_dependencies(magpile_core magpile_git_header)
target_include_directories(magpile_core PRIVATE ${MAGPILE_GENERATED})
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}")
if(MAGPILE_NATIVE AND _bt STREQUAL "RELEASE")
  string(APPEND _flags " -march=native")
endif()
string(STRIP "${_flags}" _flags)
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/core/provenance.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  MAGPILE_BUILD_TYPE="${CMAKE_BUILD_TYPE}" MAGPILE_BUILD_FLAGS="${_flags}"
  MAGPILE_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

foreach(lib particles continuum slipmodel coupling studies)
  file(GLOB _has CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/*.cpp)
  if(_has)
    magpile_library(magpile_${lib} ${lib})
    list(APPEND MAGPILE_LIBS magpile_${lib})
  endif()
endforeach()
if(TARGET magpile_particles)
  target_link_libraries(magpile_particles PUBLIC magpile_core OpenMP::OpenMP_CXX)
  # The contact terms' loops vectorise only when sqrt has no errno side effect (never triggered there: r^2 > 0).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/particles/contact_terms_many.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
  # GCC does not schedule instructions before register allocation on x86 by default; the dipole
  # blocks' long dependency chains (square root, division, then a dozen multiplies per chunk) run
  # faster when it interleaves independent work (same bits; docs/benchmarks.md, "Compiler flags").
  set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/particles/dipole_block.cpp APPEND PROPERTY COMPILE_OPTIONS
               -fschedule-insns -fsched-pressure)
endif()
if(TARGET magpile_slipmodel)
  target_link_libraries(magpile_slipmodel PUBLIC magpile_core Eigen3::Eigen)
endif()
if(TARGET magpile_continuum)
  target_link_libraries(magpile_continuum PUBLIC magpile_core
    SUNDIALS::cvode SUNDIALS::ida SUNDIALS::arkode SUNDIALS::nvecpetsc SUNDIALS::nvecserial
    PkgConfig::PETSC MPI::MPI_C)
  if(TARGET magpile_slipmodel)
    target_link_libraries(magpile_continuum PUBLIC magpile_slipmodel)
  endif()
endif()
if(TARGET magpile_coupling)
  target_link_libraries(magpile_coupling PUBLIC magpile_core)
  foreach(dep magpile_particles magpile_continuum magpile_slipmodel)
    if(TARGET ${dep})
      target_link_libraries(magpile_coupling PUBLIC ${dep})
    endif()
  endforeach()
endif()
# The plotting scripts run with the first Python that imports matplotlib, h5py and numpy (Debian's
# python3-* packages, scripts/install-deps.sh): -DMAGPILE_PYTHON=... if given, else the system's, else the
# first python3 on the PATH.
if(NOT MAGPILE_PYTHON)
  find_program(_py_path NAMES python3)
  foreach(_py /usr/bin/python3 ${_py_path})
    if(EXISTS "${_py}")
      execute_process(COMMAND "${_py}" -c "import matplotlib, h5py, numpy" RESULT_VARIABLE _py_rc OUTPUT_QUIET ERROR_QUIET)
      if(_py_rc EQUAL 0)
        set(MAGPILE_PYTHON "${_py}" CACHE FILEPATH "Python with matplotlib, h5py and numpy for the figures")
        break()
      endif()
    endif()
  endforeach()
endif()
if(NOT MAGPILE_PYTHON)
  message(WARNING "no Python with matplotlib, h5py and numpy found: studies will run but draw no figures")
  set(MAGPILE_PYTHON "python3")
endif()
message(STATUS "magpile: figures drawn with ${MAGPILE_PYTHON}")
if(TARGET magpile_studies)
  target_link_libraries(magpile_studies PUBLIC magpile_core MPI::MPI_CXX)
  target_compile_definitions(magpile_studies PUBLIC MAGPILE_PYTHON="${MAGPILE_PYTHON}")
  foreach(dep magpile_coupling magpile_particles magpile_continuum magpile_slipmodel)
    if(TARGET ${dep})
      target_link_libraries(magpile_studies PUBLIC ${dep})
    endif()
  endforeach()
endif()

# The CLI: each subcommand lives in app/cmd_*.cpp and registers itself.
file(GLOB MAGPILE_APP_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(magpile ${MAGPILE_APP_SRC})
target_link_libraries(magpile PRIVATE magpile_core ${MAGPILE_LIBS} magpile_warnings)
# The study files: <prefix>/share/magpile/studies seen from <prefix>/bin once installed, else the source tree's.
file(RELATIVE_PATH _studies_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/magpile/studies)
target_compile_definitions(magpile PRIVATE MAGPILE_STUDIES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/studies"
                                           MAGPILE_STUDIES_FROM_BIN="${_studies_from_bin}")
if(TARGET CLI11::CLI11)
  target_link_libraries(magpile PRIVATE CLI11::CLI11)
endif()

include(cmake/install.cmake)

enable_testing()
add_subdirectory(tests)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
