# The flexible-link manipulator's own designs on the plant model: the paper's LQR and PD/H-infinity
# loops, the Eq. 16 data and flm-fmu's designed H-infinity controller (flm/design/flm_designs.hpp).
# Apart from flm_design so that the generic design library links no plant code.
add_library(flm_paper_designs STATIC src/flm_designs.cpp)
target_include_directories(flm_paper_designs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_paper_designs PUBLIC flm_design flm_plant_model PRIVATE flm_warnings)
