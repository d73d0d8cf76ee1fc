# CVODE (SUNDIALS 6.4) integration of the plant's ODE, Eq. (1). SUNDIALS is linked statically so that an
# FMU carries no libsundials dependency and can hide its symbols (STYLE 6.3, symbol hygiene). The Debian
# static archives are PIC, so flm_cvode can go into a MODULE library.
add_library(flm_cvode STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/cvode_integrator.cpp)
set_target_properties(flm_cvode PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(flm_cvode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_cvode
  PUBLIC flm_plant_model
  PRIVATE SUNDIALS::cvode_static SUNDIALS::nvecserial_static SUNDIALS::sunmatrixdense_static
          SUNDIALS::sunlinsoldense_static SUNDIALS::sunnonlinsolfixedpoint_static flm_warnings)
