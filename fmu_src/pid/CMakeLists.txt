# The JointPID FMU: build/JointPID.fmu (and build/asan/JointPID.fmu), packaged
# by add_fmu() of cmake/fmu.cmake with the common glue of fmu_src/common/.
#
# modelDescription.xml, documentation/index.html and the Python mirror of the
# law's parameter table are generated from the tables (pid_variables.h,
# pid_params_table.h) by pid_gen_md through the shared writer.

set(PID_SOURCES pid_law.c pid_vars.c pid_state.c pid_fmu.c)
set(PID_HEADERS pid_law.h pid_params_table.h pid_variables.h pid_fmu.h)

add_executable(pid_gen_md pid_gen_md.c pid_law.c pid_vars.c ${FMU_WRITER_SOURCES})
target_include_directories(pid_gen_md PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${FMU_COMMON_DIR}
                           ${FMI_HEADERS_DIR})
target_compile_options(pid_gen_md PRIVATE ${FMU_WARNINGS})
target_link_libraries(pid_gen_md PRIVATE m)
set_target_properties(pid_gen_md PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

set(_gen "${CMAKE_BINARY_DIR}/generated/JointPID")
add_custom_command(
  OUTPUT "${_gen}/modelDescription.xml" "${_gen}/index.html" "${_gen}/pid_params_table.py"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${_gen}"
  COMMAND pid_gen_md xml "${_gen}/modelDescription.xml"
  COMMAND pid_gen_md html "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in" "${_gen}/index.html"
  COMMAND pid_gen_md python "${_gen}/pid_params_table.py"
  DEPENDS pid_gen_md "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in"
  COMMENT "Generating JointPID modelDescription.xml, index.html, pid_params_table.py"
  VERBATIM)
add_custom_target(JointPID_generated ALL DEPENDS "${_gen}/modelDescription.xml"
                  "${_gen}/index.html" "${_gen}/pid_params_table.py")
add_fmu(NAME JointPID
        SOURCES ${PID_SOURCES}
        HEADERS ${PID_HEADERS}
        MODEL_DESCRIPTION "${_gen}/modelDescription.xml"
        DOCUMENTATION "${_gen}/index.html"
        DEPENDS JointPID_generated "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in")
