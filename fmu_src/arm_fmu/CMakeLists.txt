# The arm FMUs, all from these sources and the one variable table:
#   build/ContinuumArm.fmu    one section (docs/model.md section 9)
#   build/ContinuumArm3.fmu   three sections (section 10), built by default
#   build/ContinuumArm<N>.fmu for each N of -DCONTARM_EXTRA_SECTIONS="5;8" (2..8)
# and their AddressSanitizer variants in build/asan/. The section count is a
# compile-time constant, ARM_FMU_NSEC, in a header arm_fmu_config.h written
# per FMU (it travels in the FMU's sources/).
set(CONTARM_EXTRA_SECTIONS "" CACHE STRING
    "section counts (2..8) of further arm FMUs ContinuumArm<N>, besides 1 and 3")
set(ARM_FMU_SOURCES vars.c outputs.c integrator.c checks.c state.c fmi2_arm.c fmi2_arm_me.c)
set(ARM_FMU_HEADERS arm_fmu.h arm_fmu_sections.h integrator.h variables.h)

function(arm_fmu nsec)
  if(NOT nsec MATCHES "^[1-8]$")
    message(FATAL_ERROR "arm FMU: section count '${nsec}' is not in 1..8")
  endif()
  if(nsec EQUAL 1)
    set(ARM_FMU_NAME ContinuumArm)
    set(_gen_exe gen_model_description)
  else()
    set(ARM_FMU_NAME ContinuumArm${nsec})
    set(_gen_exe gen_model_description${nsec})
  endif()
  set(ARM_FMU_NSEC ${nsec})
  set(_cfg "${CMAKE_CURRENT_BINARY_DIR}/config/${ARM_FMU_NAME}")
  configure_file(arm_fmu_config.h.in "${_cfg}/arm_fmu_config.h" @ONLY)
  # the documentation page: the one-section text, and for N sections how they chain
  set(ARM_FMU_CHAIN_TEXT "")
  if(nsec GREATER 1)
    math(EXPR _nq "3 * ${nsec}")
    set(ARM_FMU_CHAIN_TEXT "<p>This FMU chains ${nsec} such sections (docs/model.md section 10): \
the base of section j is the top plate of section j - 1, section 1 stands on the base frame. \
The joint space is <code>l[1..${_nq}]</code>, actuator i of section j being element 3 (j - 1) + i \
(also of <code>tau_e</code>, <code>ldot</code>, <code>l_start</code>, <code>ldot_start</code>); \
each section has its own <code>L0 r l_min l_max m0 r_h k1 k2 K_b d</code> (arrays \
<code>[1..${nsec}]</code>, every element Table I by default), the other parameters hold for the \
whole arm. Outputs per section: <code>phi[j]</code>, <code>theta[j]</code> (in the section's own \
base frame), <code>s[j]</code>; <code>p_tip</code> is the tip of section ${nsec}; the energies \
are the arm's. Fluid forces act on every section, the top-plate drag only at the last tip; \
limit events are located at each section's own <code>l_min[j]</code>, <code>l_max[j]</code>.</p>\n")
  endif()
  configure_file(doc/index.html.in "${_cfg}/index.html.in" @ONLY)

  # modelDescription.xml, documentation/index.html and the Python mirror of the
  # core's parameter table, from the tables (vars.c holds the rows)
  fmu_generated(NAME ${ARM_FMU_NAME} GENERATOR ${_gen_exe}
                SOURCES gen_model_description.c vars.c LINK_LIBRARIES arm_core
                TEMPLATE "${_cfg}/index.html.in" PYTHON arm_params_table.py)
  target_include_directories(${_gen_exe} PRIVATE "${_cfg}")
  set(_gen "${${ARM_FMU_NAME}_GENERATED}")

  add_fmu(NAME ${ARM_FMU_NAME}
          SOURCES ${ARM_FMU_SOURCES}
          HEADERS ${ARM_FMU_HEADERS} "${_cfg}/arm_fmu_config.h"
          INCLUDE_DIRS "${_cfg}"
          MODEL_DESCRIPTION "${_gen}/modelDescription.xml"
          DOCUMENTATION "${_gen}/index.html"
          LINK_LIBRARIES arm_core ${SUNDIALS_CVODE_LIBS}
          LICENSES ${CONTARM_LICENSE_FILE} ${SUNDIALS_LICENSE_FILES}
          DEPENDS ${ARM_FMU_NAME}_generated "${CMAKE_CURRENT_SOURCE_DIR}/doc/index.html.in")
endfunction()

set(_arm_sections 1 3 ${CONTARM_EXTRA_SECTIONS})
list(REMOVE_DUPLICATES _arm_sections)
foreach(_n IN LISTS _arm_sections)
  arm_fmu(${_n})
endforeach()
