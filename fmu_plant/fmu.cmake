# The plant FMU: build/fmus/flm_plant.fmu
flm_add_fmu(NAME flm_plant SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/flexible_link_plant.cpp
            LIBS flm_cvode flm_table1_variables PROTOCOL L=0.75 V_m=1
            DOC ${CMAKE_CURRENT_SOURCE_DIR}/doc/flm_plant.html)
