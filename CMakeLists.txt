# 3.18 is enough for the FMU-only configure (FLM_FMU_BINARIES_ONLY), which the old-glibc root of the
# distribution build runs with Debian bullseye's CMake; the whole tree needs 3.25.
cmake_minimum_required(VERSION 3.18...3.25)
project(flm-fmu VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Flexible-link manipulator study as FMI 2.0 co-simulation FMUs and a C++ master")
# Only the FMU binaries, for the trees of the distribution build (win64 cross tree, old-glibc root):
# no libxml2, libzip or GoogleTest, no modelDescription.xml, master, tests or examples. The XML and
# the documentation of each FMU come from the host tree (examples/build-dist.sh puts them together).
option(FLM_FMU_BINARIES_ONLY "Build only the FMU binaries (distribution trees)" OFF)
if(NOT FLM_FMU_BINARIES_ONLY AND CMAKE_VERSION VERSION_LESS 3.25)
  message(FATAL_ERROR "flm-fmu needs CMake 3.25 or newer (3.18 with -DFLM_FMU_BINARIES_ONLY=ON)")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLM_WARNINGS_AS_ERRORS "Treat warnings in flm-fmu's own code as errors" ON)
set(FLM_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
# A plain configure builds what the main command runs (the FMUs, flm-cosim, the paper's systems);
# the test command turns the tests and benchmarks on (CMakePresets.json: release-tests, asan, ...).
option(FLM_BUILD_TESTS "Build the test suites" OFF)
option(FLM_BUILD_BENCHMARKS "Build the Google Benchmark programs (needs FLM_BUILD_TESTS)" OFF)
option(FLM_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (needs clang; see tests/fuzz)" OFF)
set(FLM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Read-only shared material (paper, FMI 2.0 XSD); optional")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(flm_compile_options)

# Debian 12 packages only; nothing is downloaded at configure time.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
flm_eigen_sanitize(Eigen3::Eigen)
find_package(SUNDIALS 6 REQUIRED)
if(FLM_FMU_BINARIES_ONLY)
  set(FLM_FMU_OUTPUT_DIR "${PROJECT_BINARY_DIR}/fmus")
  add_subdirectory(modelDescription)
  add_subdirectory(fmu_plant)
  add_subdirectory(fmu_controllers)
  return()
endif()
find_package(LibXml2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(Threads REQUIRED)
if(FLM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(FLM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

set(FLM_FMU_OUTPUT_DIR "${PROJECT_BINARY_DIR}/fmus")

# The version, from project(VERSION) only: flm/version.hpp for the programs.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/flm/version.hpp @ONLY)
add_library(flm_version INTERFACE)
target_include_directories(flm_version INTERFACE ${PROJECT_BINARY_DIR}/generated)

add_subdirectory(modelDescription)
add_subdirectory(fmu_plant)
add_subdirectory(fmu_controllers)
flm_add_docs_variables() # docs/variables.md from every FMU above
add_subdirectory(master)
add_subdirectory(examples)
if(FLM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FLM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

include(flm_install)
