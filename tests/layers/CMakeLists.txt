# The target graph is one-way (check_layers.cmake says which edges are forbidden). One test reads the
# graph of this source tree (a scratch configure with --graphviz); one feeds a known-bad graph to the
# same rules, which must name each forbidden edge.
add_test(NAME layers.target_graph
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DSCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/graph
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
add_test(NAME layers.rules_catch_a_bad_graph
         COMMAND ${CMAKE_COMMAND} -DDOT_FILE=${CMAKE_CURRENT_SOURCE_DIR}/bad_graph.dot
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(layers.rules_catch_a_bad_graph PROPERTIES
  PASS_REGULAR_EXPRESSION "flm_master reaches flm_plant_model.*flm_sweep reaches flm_plant_model.*flm_fmu_core reaches Eigen3::Eigen.*library flm_sweep_app links the executable flm-cosim")
set_tests_properties(layers.target_graph layers.rules_catch_a_bad_graph PROPERTIES LABELS layers TIMEOUT 300)
