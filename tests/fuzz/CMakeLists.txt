# libFuzzer targets. Only in a clang tree configured with FLM_BUILD_FUZZERS=ON
# (tests/fuzz/run.sh makes one): the targets link -fsanitize=fuzzer,address,undefined, and the
# libraries they link are compiled here with -fsanitize=fuzzer-no-link,address,undefined so that
# libFuzzer sees their coverage. Build the aggregate target `fuzzers` only: the FMU packaging and
# the other programs of this tree are not meant to link with these flags.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FLM_BUILD_FUZZERS needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14 "
                      "-DCMAKE_C_COMPILER=clang-14; this tree uses ${CMAKE_CXX_COMPILER_ID}")
endif()

set(flm_fuzz_sanitizers address,undefined)
set(flm_fuzz_flags -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

# The code under test. The master's readers are compiled here from their sources (not the whole
# flm_master), so that this tree compiles only what the targets run.
set(FLM_FUZZ_MASTER_SOURCES errors.cpp interruption.cpp number_format.cpp xml_document.cpp fmu_archive.cpp
    model_description.cpp model_description_reader.cpp model_description_rules.cpp system.cpp
    ssp_reader.cpp ssp_xml.cpp ssp_build.cpp units.cpp value_transform.cpp input_file.cpp input_csv.cpp)
list(TRANSFORM FLM_FUZZ_MASTER_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/master/src/)
add_library(flm_fuzz_master STATIC ${FLM_FUZZ_MASTER_SOURCES})
target_include_directories(flm_fuzz_master PUBLIC ${PROJECT_SOURCE_DIR}/master/include)
target_link_libraries(flm_fuzz_master PUBLIC flm_fmi2_headers flm_fmi3_headers LibXml2::LibXml2 PkgConfig::LIBZIP PRIVATE flm_warnings)
# The plant FMU's objects with the framework, instrumented in place.
foreach(lib flm_fuzz_master flm_fmu_core flm_fmu_entry flm_plant_objects flm_cvode flm_plant_model)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,${flm_fuzz_sanitizers} ${flm_fuzz_flags})
  target_link_options(${lib} INTERFACE -fsanitize=${flm_fuzz_sanitizers})
endforeach()

# The entries (shared with the regression test in regressions/).
add_library(flm_fuzz_entries STATIC
  scratch.cpp builtin_models.cpp
  entry_model_description.cpp entry_archive.cpp entry_ssp.cpp entry_input_csv.cpp)
target_link_libraries(flm_fuzz_entries PUBLIC flm_fuzz_master PRIVATE flm_warnings)
add_library(flm_fuzz_fmu_state STATIC fmu_under_test.cpp entry_fmu_state.cpp)
target_include_directories(flm_fuzz_fmu_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flm_fuzz_fmu_state PUBLIC flm_plant_objects flm_fmu_entry PRIVATE flm_warnings)
foreach(lib flm_fuzz_entries flm_fuzz_fmu_state)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,${flm_fuzz_sanitizers} ${flm_fuzz_flags})
endforeach()

set(FLM_FUZZ_TARGETS model_description archive ssp input_csv fmu_state)
add_custom_target(fuzzers)
foreach(name ${FLM_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_main.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE FLM_FUZZ_ENTRY=${name})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${flm_fuzz_sanitizers} ${flm_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${flm_fuzz_sanitizers})
  if(name STREQUAL "fmu_state")
    target_link_libraries(fuzz_${name} PRIVATE flm_fuzz_fmu_state flm_warnings)
  else()
    target_link_libraries(fuzz_${name} PRIVATE flm_fuzz_entries flm_warnings)
  endif()
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bin)
  add_dependencies(fuzzers fuzz_${name})
endforeach()

# Serialized states of the plant's code, seeds of fuzz_fmu_state (run by make_corpus.sh).
add_executable(flm_fuzz_state_seeds state_seeds.cpp)
target_link_libraries(flm_fuzz_state_seeds PRIVATE flm_fuzz_fmu_state flm_warnings)
set_target_properties(flm_fuzz_state_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bin)
add_dependencies(fuzzers flm_fuzz_state_seeds)
