# flm_check: the FMI 2.0 and FMI 3.0 co-simulation validator behind `flm-cosim check`, on the public headers of
# the master's archive, model-description reader and library layers (flm_master); links no model
# code. flm_check_app: the subcommand.
add_library(flm_check STATIC
  src/catalogue.cpp
  src/catalogue_fmi3.cpp
  src/check.cpp
  src/check_model_description.cpp
  src/check_binary.cpp
  src/check_binary_fmi3.cpp
  src/output.cpp)
target_include_directories(flm_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_check PUBLIC flm_master PRIVATE flm_warnings)
target_compile_features(flm_check PUBLIC cxx_std_20)

add_library(flm_check_app STATIC app/cmd_check.cpp)
target_include_directories(flm_check_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_link_libraries(flm_check_app PUBLIC flm_cli PRIVATE flm_check flm_warnings)
