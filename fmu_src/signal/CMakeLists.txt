# The Signal FMU: build/Signal.fmu (and build/asan/Signal.fmu), a reference-signal source for
# co-simulation tools (the SSP packages of contarm/cosim/ssp.py), packaged by add_fmu() of
# cmake/fmu.cmake with the common glue of fmu_src/common/.
#
# modelDescription.xml, documentation/index.html and the Python mirror of the signal's
# parameter table are generated from the tables (signal_variables.h, signal_params_table.h)
# by signal_gen_md through the shared writer.

set(SIG_SOURCES signal_law.c signal_vars.c signal_fmu.c)
set(SIG_HEADERS signal_law.h signal_params_table.h signal_variables.h)

fmu_generated(NAME Signal GENERATOR signal_gen_md SOURCES signal_gen_md.c signal_law.c
              signal_vars.c TEMPLATE doc/index.html.in PYTHON signal_params_table.py)
set(_gen "${Signal_GENERATED}")

add_fmu(NAME Signal CO_SIMULATION_ONLY
        SOURCES ${SIG_SOURCES}
        HEADERS ${SIG_HEADERS}
        MODEL_DESCRIPTION "${_gen}/modelDescription.xml"
        DOCUMENTATION "${_gen}/index.html"
        LICENSES ${CONTARM_LICENSE_FILE}
        DEPENDS Signal_generated "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in")
