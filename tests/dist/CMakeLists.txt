# The distribution tests' programs: the protocol suites of tests/protocol (call-sequence table,
# arguments, FMU state) and the paper's closed loops, from the same sources for linux64 and, with
# cmake/toolchains/x86_64-w64-mingw32-posix.cmake, for win64 (run under wine). A project of its own:
# it builds no model code, it tests the FMUs of build-dist/fmus (tests/dist/run.sh configures it
# twice, build-dist/tests-linux64 and build-dist/tests-win64).
cmake_minimum_required(VERSION 3.18...3.25)
project(flm-fmu-dist-tests LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(protocol ${root}/tests/protocol)
set(FLM_SANITIZE "")
set(FLM_WARNINGS_AS_ERRORS ON CACHE BOOL "Treat warnings as errors")
include(${root}/cmake/flm_compile_options.cmake)
set(FLM_SHARED_DIR "${root}/../shared" CACHE PATH "Read-only shared material (FMI 2.0 XSD); optional")

add_library(flm_dist_fmi2_headers INTERFACE)
target_include_directories(flm_dist_fmi2_headers INTERFACE ${root}/modelDescription/fmi2/include)

if(WIN32)
  # GoogleTest from Debian's sources (package googletest), built with the cross compiler.
  set(gtest_force_shared_crt OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  set(loader ${protocol}/fmu_loader_win32.cpp)
  set(platform_libs "")
  # One self-contained .exe: no libstdc++-6.dll or libwinpthread-1.dll to find under wine.
  add_link_options(-static -static-libstdc++ -static-libgcc)
else()
  find_package(GTest REQUIRED)
  find_package(LibXml2 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
  find_package(Threads REQUIRED)
  set(loader ${protocol}/fmu_loader_posix.cpp)
  set(platform_libs LibXml2::LibXml2 PkgConfig::LIBZIP Threads::Threads ${CMAKE_DL_LIBS})
endif()

# The list of FMUs the suites run over is given at run time (FLM_PROTOCOL_FMU_LIST).
add_library(flm_dist_harness STATIC ${protocol}/fmu_harness.cpp ${loader})
target_include_directories(flm_dist_harness PUBLIC ${protocol})
target_link_libraries(flm_dist_harness PUBLIC flm_dist_fmi2_headers GTest::gtest ${platform_libs} PRIVATE flm_warnings)
target_compile_definitions(flm_dist_harness PRIVATE FLM_PROTOCOL_FMU_LIST="")

foreach(suite protocol state_replay)
  add_executable(dist_${suite}_test ${protocol}/${suite}_test.cpp)
  target_link_libraries(dist_${suite}_test PRIVATE flm_dist_harness GTest::gtest_main flm_warnings)
endforeach()
target_compile_definitions(dist_protocol_test PRIVATE FLM_SHARED_DIR="${FLM_SHARED_DIR}")
add_executable(dist_closed_loop_test closed_loop_test.cpp)
target_link_libraries(dist_closed_loop_test PRIVATE flm_dist_harness GTest::gtest_main flm_warnings)

if(NOT WIN32)
  add_executable(flm_unpack_fmu unpack_fmu.cpp)
  target_link_libraries(flm_unpack_fmu PRIVATE flm_dist_harness flm_warnings)
  add_executable(flm_fmu_driver fmu_driver.c)
  set_target_properties(flm_fmu_driver PROPERTIES C_STANDARD 99)
  target_link_libraries(flm_fmu_driver PRIVATE flm_dist_fmi2_headers flm_warnings ${CMAKE_DL_LIBS})
endif()
