# The ContinuumArm FMU: build/ContinuumArm.fmu (and build/asan/ContinuumArm.fmu).
set(ARM_FMU_SOURCES vars.c integrator.c checks.c state.c fmi2_arm.c)
set(ARM_FMU_HEADERS arm_fmu.h integrator.h variables.h)

# modelDescription.xml and documentation/index.html from the variable table
add_executable(gen_model_description gen_model_description.c ${ARM_FMU_SOURCES}
               ${FMU_COMMON_SOURCES})
target_include_directories(gen_model_description PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${FMU_COMMON_DIR} ${FMI_HEADERS_DIR})
target_compile_options(gen_model_description PRIVATE ${FMU_WARNINGS})
target_link_libraries(gen_model_description PRIVATE arm_core ${SUNDIALS_CVODE_LIBS} m)
set_target_properties(gen_model_description PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

set(_gen "${CMAKE_BINARY_DIR}/generated/ContinuumArm")
add_custom_command(
  OUTPUT "${_gen}/modelDescription.xml" "${_gen}/index.html"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${_gen}"
  COMMAND gen_model_description xml "${_gen}/modelDescription.xml"
  COMMAND gen_model_description html "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in"
          "${_gen}/index.html"
  DEPENDS gen_model_description "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in"
  COMMENT "Generating ContinuumArm modelDescription.xml and index.html" VERBATIM)
add_custom_target(ContinuumArm_generated DEPENDS "${_gen}/modelDescription.xml"
                  "${_gen}/index.html")

add_fmu(NAME ContinuumArm
        SOURCES ${ARM_FMU_SOURCES}
        HEADERS ${ARM_FMU_HEADERS}
        MODEL_DESCRIPTION "${_gen}/modelDescription.xml"
        DOCUMENTATION "${_gen}/index.html"
        LINK_LIBRARIES arm_core ${SUNDIALS_CVODE_LIBS}
        LICENSES ${SUNDIALS_LICENSE_FILES}
        EXTERNAL_LIBRARIES "sundials_cvode ${SUNDIALS_VERSION_FOUND}"
        DEPENDS ContinuumArm_generated "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in")
