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

# ---- the stage's tests (linux64 tree only; the win64 programs come from FLM_DIST_WIN64_TESTS) ----
if(WIN32)
  return()
endif()
enable_testing()
set(FLM_DIST_DIR "${root}/build-dist" CACHE PATH "The distribution build (examples/build-dist.sh)")
set(FLM_HOST_BUILD "${root}/build" CACHE PATH "The host tree whose build/fmus the distribution packs")
set(FLM_DIST_WIN64_TESTS "${FLM_DIST_DIR}/tests-win64" CACHE PATH "This project built for win64")
set(FLM_DIST_GLIBC_FLOOR "2.17" CACHE STRING "Highest GLIBC_x.y a linux64 binary may need")
set(here ${CMAKE_CURRENT_SOURCE_DIR})
set(fmus ${FLM_DIST_DIR}/fmus)
set(out ${CMAKE_BINARY_DIR}/run)
set(wine_prefix ${CMAKE_BINARY_DIR}/wineprefix)

function(dist_test name)
  cmake_parse_arguments(T "" "SETUP;REQUIRES" "COMMAND;ENV" ${ARGN})
  add_test(NAME ${name} COMMAND ${T_COMMAND})
  set_tests_properties(${name} PROPERTIES LABELS dist SKIP_RETURN_CODE 77 TIMEOUT 1200)
  if(T_ENV)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${T_ENV}")
  endif()
  if(T_SETUP)
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${T_SETUP})
  endif()
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED "dist_unpacked;${T_REQUIRES}")
endfunction()

add_test(NAME dist.unpack COMMAND bash ${here}/prepare.sh $<TARGET_FILE:flm_unpack_fmu> ${FLM_DIST_DIR}
         ${FLM_HOST_BUILD} ${out})
set_tests_properties(dist.unpack PROPERTIES LABELS dist FIXTURES_SETUP dist_unpacked)

dist_test(dist.win64_pe_tables COMMAND bash -c "bash ${here}/check_pe.sh ${fmus}/*.fmu")
dist_test(dist.linux64_glibc_floor COMMAND bash -c "bash ${here}/check_glibc.sh ${FLM_DIST_GLIBC_FLOOR} ${fmus}/*.fmu")
dist_test(dist.licenses COMMAND bash -c "bash ${here}/check_licenses.sh ${root} ${fmus}/*.fmu")
dist_test(dist.old_glibc_root COMMAND bash ${here}/run_in_old_root.sh ${FLM_DIST_DIR}/bullseye-root ${out}/unpacked
          ${FLM_HOST_BUILD} $<TARGET_FILE:flm_fmu_driver>)

# The same suites on both platforms: win64 under wine first (its closed loops are compared after).
set(win_env "FLM_PROTOCOL_FMU_LIST=Z:${out}/fmus-win64.txt;FLM_DIST_RESULTS=Z:${out}/results/win64")
set(linux_env "FLM_PROTOCOL_FMU_LIST=${out}/fmus-linux64.txt")
foreach(suite protocol state_replay)
  dist_test(dist.win64.${suite} COMMAND bash ${here}/wine_run.sh ${wine_prefix}
            ${FLM_DIST_WIN64_TESTS}/dist_${suite}_test.exe ENV ${win_env})
  dist_test(dist.linux64.${suite} COMMAND dist_${suite}_test ENV ${linux_env})
endforeach()
dist_test(dist.win64.closed_loops COMMAND bash ${here}/wine_run.sh ${wine_prefix}
          ${FLM_DIST_WIN64_TESTS}/dist_closed_loop_test.exe ENV ${win_env} SETUP win64_results)
dist_test(dist.linux64.closed_loops_vs_win64 COMMAND dist_closed_loop_test REQUIRES win64_results
          ENV "${linux_env};FLM_DIST_RESULTS=${out}/results/linux64;FLM_DIST_COMPARE_WITH=${out}/results/win64")
# wine runs one test program at a time in its prefix: no two wine tests side by side.
set_tests_properties(dist.win64.protocol dist.win64.state_replay dist.win64.closed_loops PROPERTIES RESOURCE_LOCK wine)
