# The ContinuumArm FMU: build/ContinuumArm.fmu (and build/asan/ContinuumArm.fmu).
set(ARM_FMU_SOURCES vars.c outputs.c integrator.c checks.c state.c fmi2_arm.c fmi2_arm_me.c)
set(ARM_FMU_HEADERS arm_fmu.h integrator.h variables.h)

# modelDescription.xml, documentation/index.html and the Python mirror of the
# core's parameter table, from the tables (vars.c holds the rows)
fmu_generated(NAME ContinuumArm GENERATOR gen_model_description
              SOURCES gen_model_description.c vars.c LINK_LIBRARIES arm_core
              TEMPLATE doc/index.html.in PYTHON arm_params_table.py)
set(_gen "${ContinuumArm_GENERATED}")

add_fmu(NAME ContinuumArm
        SOURCES ${ARM_FMU_SOURCES}
        HEADERS ${ARM_FMU_HEADERS}
        MODEL_DESCRIPTION "${_gen}/modelDescription.xml"
        DOCUMENTATION "${_gen}/index.html"
        LINK_LIBRARIES arm_core ${SUNDIALS_CVODE_LIBS}
        LICENSES ${SUNDIALS_LICENSE_FILES}
        EXTERNAL_LIBRARIES "sundials_cvode ${SUNDIALS_VERSION_FOUND}"
        DEPENDS ContinuumArm_generated "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in")
