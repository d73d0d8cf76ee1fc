# The controller FMUs (build/fmus/<id>.fmu) and their shared code.
add_library(flm_controller_common STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/controller_model.cpp
                                         ${CMAKE_CURRENT_SOURCE_DIR}/src/controller_info.cpp)
target_include_directories(flm_controller_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(flm_controller_common PUBLIC flm_fmu_core flm_paper_designs PRIVATE flm_table1_variables flm_warnings)
set_target_properties(flm_controller_common PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

set(dir ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(doc ${CMAKE_CURRENT_SOURCE_DIR}/doc) # each FMU's documentation text
flm_add_fmu(NAME flm_lqr SOURCES ${dir}/lqr_controller.cpp LIBS flm_controller_common
            PROTOCOL q_1=100 theta=0.1 alpha=0.01 r=1
            DOC ${doc}/flm_lqr.html)
flm_add_fmu(NAME flm_pd SOURCES ${dir}/pd_controller.cpp LIBS flm_controller_common
            PROTOCOL K_p=50 theta=0.1 r=1
            DOC ${doc}/flm_pd.html)
flm_add_fmu(NAME flm_hinf_paper SOURCES ${dir}/hinf_paper_controller.cpp LIBS flm_controller_common
            PROTOCOL D_k=0.5 alpha=0.01
            DOC ${doc}/flm_hinf_paper.html)
flm_add_fmu(NAME flm_pd_hinf SOURCES ${dir}/pd_hinf_controller.cpp LIBS flm_controller_common
            PROTOCOL K_p=50 theta=0.1 alpha=0.01 r=1
            DOC ${doc}/flm_pd_hinf.html)
flm_add_fmu(NAME flm_hinf_designed SOURCES ${dir}/hinf_designed_controller.cpp LIBS flm_controller_common
            PROTOCOL w_theta=2 theta=0.1 alpha=0.01 r=1
            DOC ${doc}/flm_hinf_designed.html)
flm_add_fmu(NAME flm_step SOURCES ${dir}/step_reference.cpp LIBS flm_controller_common
            PROTOCOL t_step=0.005
            DOC ${doc}/flm_step.html)
