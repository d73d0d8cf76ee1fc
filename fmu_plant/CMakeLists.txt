# The plant's model library: Table 1 parameters and Eq. (1)-(2). No FMI, no SUNDIALS.
add_library(flm_plant_model STATIC src/state_space.cpp)
target_include_directories(flm_plant_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_plant_model PUBLIC Eigen3::Eigen PRIVATE flm_warnings)

include(cvode.cmake)
include(fmu.cmake)
