# The JointPID FMU: build/JointPID.fmu (and build/asan/JointPID.fmu), packaged
# by add_fmu() of cmake/fmu.cmake with the common glue of fmu_src/common/.
#
# modelDescription.xml, documentation/index.html and the Python mirror of the
# law's parameter table are generated from the tables (pid_variables.h,
# pid_params_table.h) by pid_gen_md through the shared writer.

set(PID_SOURCES pid_law.c pid_vars.c pid_state.c pid_fmu.c pid_me.c)
set(PID_HEADERS pid_law.h pid_params_table.h pid_variables.h pid_fmu.h)

fmu_generated(NAME JointPID GENERATOR pid_gen_md SOURCES pid_gen_md.c pid_law.c pid_vars.c
              TEMPLATE doc/index.html.in PYTHON pid_params_table.py)
set(_gen "${JointPID_GENERATED}")

add_fmu(NAME JointPID
        SOURCES ${PID_SOURCES}
        HEADERS ${PID_HEADERS}
        MODEL_DESCRIPTION "${_gen}/modelDescription.xml"
        DOCUMENTATION "${_gen}/index.html"
        LICENSES ${CONTARM_LICENSE_FILE}
        DEPENDS JointPID_generated "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in")
