# The plant FMU: build/fmus/flm_plant.fmu
flm_add_fmu(NAME flm_plant SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/flexible_link_plant.cpp
            LIBS flm_cvode PROTOCOL L=0.75 V_m=1)
