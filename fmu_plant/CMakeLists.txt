# The plant's model library: Table 1 (parameters, units, admitted ranges), Eq. (1)-(2) and the exact
# held-input solution. No FMI, no SUNDIALS; the zero-order hold comes from the design library.
add_library(flm_plant_model STATIC src/table1.cpp src/state_space.cpp src/exact_hold.cpp)
target_include_directories(flm_plant_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_plant_model PUBLIC Eigen3::Eigen PRIVATE flm_design flm_warnings)

# Table 1 as FMU parameters (the plant FMU and the controllers' design plants declare it through this).
add_library(flm_table1_variables STATIC variables/table1_variables.cpp)
target_include_directories(flm_table1_variables PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/variables/include)
target_link_libraries(flm_table1_variables PUBLIC flm_fmu_core flm_plant_model PRIVATE flm_warnings)
set_target_properties(flm_table1_variables PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

include(cvode.cmake)
include(fmu.cmake)
