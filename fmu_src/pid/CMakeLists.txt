# JointPID FMU (issue 4). Included from the top-level CMakeLists.txt with
# add_subdirectory(fmu_src/pid); needs FMI2_INCLUDE_DIR (fmpy/c-code) and the
# common glue in fmu_src/common/.
#
# modelDescription.xml is generated from the C variable table pid_variables.h
# by pid_gen_md (one source of truth), then packaged with add_fmu() of
# cmake/fmu.cmake when the top level provides it.

set(PID_COMMON_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../common)
if(FMI_HEADERS_DIR)
  set(FMI2_INCLUDE_DIR ${FMI_HEADERS_DIR})
endif()
if(NOT FMI2_INCLUDE_DIR)
  execute_process(
    COMMAND python3 -c "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))"
    OUTPUT_VARIABLE FMI2_INCLUDE_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()

set(PID_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/pid_law.c
  ${CMAKE_CURRENT_SOURCE_DIR}/pid_fmu.c
  ${PID_COMMON_DIR}/fmu_common.c
  ${PID_COMMON_DIR}/fmu_common_fmi2.c)

# the law alone, no FMI (for C-level tests and reuse)
add_library(pid_law STATIC ${CMAKE_CURRENT_SOURCE_DIR}/pid_law.c)
target_include_directories(pid_law PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(pid_law PROPERTIES POSITION_INDEPENDENT_CODE ON C_STANDARD 99)
target_compile_options(pid_law PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(pid_law PUBLIC m)

add_executable(pid_gen_md ${CMAKE_CURRENT_SOURCE_DIR}/pid_gen_md.c ${PID_COMMON_DIR}/fmu_common.c)
target_include_directories(pid_gen_md PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PID_COMMON_DIR}
                           ${FMI2_INCLUDE_DIR})
target_compile_options(pid_gen_md PRIVATE -Wall -Wextra -Wpedantic -Werror)
set_target_properties(pid_gen_md PROPERTIES C_STANDARD 99)

set(PID_MD ${CMAKE_CURRENT_BINARY_DIR}/modelDescription.xml)
add_custom_command(OUTPUT ${PID_MD}
  COMMAND pid_gen_md ${PID_MD}
  DEPENDS pid_gen_md ${CMAKE_CURRENT_SOURCE_DIR}/pid_variables.h
  COMMENT "JointPID: modelDescription.xml from pid_variables.h")
add_custom_target(pid_model_description DEPENDS ${PID_MD})

if(COMMAND add_fmu)
  add_fmu(NAME JointPID
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/pid_law.c ${CMAKE_CURRENT_SOURCE_DIR}/pid_fmu.c
    HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/pid_law.h ${CMAKE_CURRENT_SOURCE_DIR}/pid_variables.h
    INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
    MODEL_DESCRIPTION ${PID_MD}
    DOCUMENTATION ${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html
    DEPENDS pid_model_description)
else()
  # stand-alone packaging (used until cmake/fmu.cmake exists)
  add_library(JointPID SHARED ${PID_SOURCES})
  target_include_directories(JointPID PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PID_COMMON_DIR}
                             ${FMI2_INCLUDE_DIR})
  set_target_properties(JointPID PROPERTIES PREFIX "" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
  target_compile_options(JointPID PRIVATE -Wall -Wextra -Wpedantic -Werror)
  target_link_options(JointPID PRIVATE -Wl,--exclude-libs,ALL)
  target_link_libraries(JointPID PRIVATE m)
  set(PID_STAGE ${CMAKE_CURRENT_BINARY_DIR}/JointPID_fmu)
  if(NOT FMU_OUTPUT_DIR)
    set(FMU_OUTPUT_DIR ${CMAKE_SOURCE_DIR}/build)
  endif()
  set(PID_FMU_OUT ${FMU_OUTPUT_DIR}/JointPID.fmu)
  add_custom_command(OUTPUT ${PID_FMU_OUT}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${FMU_OUTPUT_DIR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${PID_STAGE}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PID_STAGE}/binaries/linux64
    COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:JointPID> ${PID_STAGE}/binaries/linux64/JointPID.so
    COMMAND ${CMAKE_COMMAND} -E copy ${PID_MD} ${PID_STAGE}/modelDescription.xml
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PID_STAGE}/sources
    COMMAND ${CMAKE_COMMAND} -E copy ${PID_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/pid_law.h
            ${CMAKE_CURRENT_SOURCE_DIR}/pid_variables.h ${PID_COMMON_DIR}/fmu_common.h
            ${PID_STAGE}/sources/
    COMMAND ${CMAKE_COMMAND} -E chdir ${PID_STAGE} ${CMAKE_COMMAND} -E tar cf ${PID_FMU_OUT}
            --format=zip modelDescription.xml binaries sources
    DEPENDS JointPID ${PID_MD}
    COMMENT "JointPID: packaging ${PID_FMU_OUT}")
  add_custom_target(JointPID_fmu ALL DEPENDS ${PID_FMU_OUT})
endif()
