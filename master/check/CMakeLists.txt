# flm_check: the FMI 2.0 co-simulation validator behind `flm-cosim check`. Reuses the master's
# archive and XML layers (flm_master); links no model code.
add_library(flm_check STATIC
  src/catalogue.cpp
  src/check.cpp
  src/check_model_description.cpp
  src/check_binary.cpp
  src/output.cpp
  src/cmd_check.cpp)
target_include_directories(flm_check
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  # The master's internal safe XML reader (src/xml_document.hpp) and the CLI's argument parser:
  # cmd_check.cpp is linked into flm-cosim, which provides arguments.cpp.
  PRIVATE ${PROJECT_SOURCE_DIR}/master/src ${PROJECT_SOURCE_DIR}/master/app)
target_link_libraries(flm_check PUBLIC flm_master PRIVATE flm_warnings)
target_compile_features(flm_check PUBLIC cxx_std_20)

target_link_libraries(flm-cosim PRIVATE flm_check)
target_compile_definitions(flm-cosim PRIVATE FLM_HAVE_CHECK)
