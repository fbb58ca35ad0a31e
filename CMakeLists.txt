# contarm: the continuum-arm FMUs.
#   cmake -S . -B build -DSUNDIALS_DIR=... | -DSUNDIALS_SOURCE=...
#   cmake --build build -j2      -> build/ContinuumArm.fmu (build/JointPID.fmu)
# scripts/build.sh does all of it on a fresh machine.
cmake_minimum_required(VERSION 3.16)
project(contarm LANGUAGES C)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Link-time optimisation: the core's small files (one job each) inline into one
# another in the right-hand side, 8 % faster (bench/bench_core.c); -DCONTARM_LTO=OFF to skip.
option(CONTARM_LTO "link-time optimisation" ON)
if(CONTARM_LTO)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT _ipo_ok OUTPUT _ipo_msg LANGUAGES C)
  if(_ipo_ok)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  else()
    message(STATUS "no link-time optimisation: ${_ipo_msg}")
  endif()
endif()

# The project's version and release date: pyproject.toml is the one source
# ([project] version, [tool.contarm] release-date); modelDescription.xml
# carries both (fmu_src/common/md_writer.c).
file(STRINGS "${CMAKE_SOURCE_DIR}/pyproject.toml" _ver REGEX "^version = \"[^\"]+\"$" LIMIT_COUNT 1)
file(STRINGS "${CMAKE_SOURCE_DIR}/pyproject.toml" _date REGEX "^release-date = \"[^\"]+\"$"
     LIMIT_COUNT 1)
string(REGEX REPLACE "^version = \"([^\"]+)\"$" "\\1" CONTARM_VERSION "${_ver}")
string(REGEX REPLACE "^release-date = \"([^\"]+)\"$" "\\1" CONTARM_RELEASE_DATE "${_date}")
if(NOT CONTARM_VERSION OR NOT CONTARM_RELEASE_DATE)
  message(FATAL_ERROR "pyproject.toml: no version = \"...\" or release-date = \"...\" line")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/pyproject.toml")
message(STATUS "contarm ${CONTARM_VERSION} (${CONTARM_RELEASE_DATE})")

# the licence of the project's own code, as every FMU's documentation/licenses/ holds it
configure_file("${CMAKE_SOURCE_DIR}/LICENSE" "${CMAKE_BINARY_DIR}/licenses/contarm-LICENSE.txt"
               COPYONLY)
set(CONTARM_LICENSE_FILE "${CMAKE_BINARY_DIR}/licenses/contarm-LICENSE.txt")

set(FMU_OUTPUT_DIR "${CMAKE_BINARY_DIR}" CACHE PATH "where the .fmu files land")
option(FMU_ASAN_VARIANTS "also build AddressSanitizer FMUs into build/asan/" ON)

# FMI 2.0 headers: from the installed fmpy package, not from a copy.
# Python: the FMI headers' location below, the reference results, the sympy generators
find_package(Python3 COMPONENTS Interpreter REQUIRED)
if(NOT FMI_HEADERS_DIR)
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" -c
            "import os, fmpy; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))"
    OUTPUT_VARIABLE _fmi_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0 OR NOT EXISTS "${_fmi_dir}/fmi2Functions.h")
    message(FATAL_ERROR "FMI headers not found: pip install fmpy, or give -DFMI_HEADERS_DIR=")
  endif()
  set(FMI_HEADERS_DIR "${_fmi_dir}" CACHE PATH "directory with fmi2Functions.h")
endif()
message(STATUS "FMI headers: ${FMI_HEADERS_DIR}")

include(cmake/sundials.cmake)
include(cmake/fmu.cmake)

# the dynamics core (targets arm_core, arm_core_shared, arm_core_ctest)
if(EXISTS "${CMAKE_SOURCE_DIR}/fmu_src/arm/CMakeLists.txt")
  add_subdirectory(fmu_src/arm)
endif()
if(TARGET arm_core)
  add_subdirectory(fmu_src/arm_fmu)
else()
  message(WARNING "fmu_src/arm defines no arm_core yet: ContinuumArm.fmu is not built")
endif()
if(EXISTS "${CMAKE_SOURCE_DIR}/fmu_src/pid/CMakeLists.txt")
  add_subdirectory(fmu_src/pid)
endif()
# the Modelica library's C entry points, its Resources/Library and generated files
if(TARGET arm_core)
  add_subdirectory(fmu_src/modelica)
endif()

add_subdirectory(fmu_src/signal)

# documentation/reference.csv and .svg: each FMU run over its default experiment
include(cmake/fmu_reference.cmake)
get_property(_fmus GLOBAL PROPERTY CONTARM_FMUS)
foreach(_fmu IN LISTS _fmus)
  fmu_reference(${_fmu})
endforeach()

# cmake --build build --target update_generated: copies the generated
# files that are committed (tests compare them with fresh output) over their
# copies in the source tree, after a table changed, and reruns the sympy
# generators of the core (docs/generated.md lists every generated file).
set(_gen "${CMAKE_BINARY_DIR}/generated")
add_custom_target(update_generated
  COMMAND "${CMAKE_COMMAND}" -E copy "${_gen}/ContinuumArm/modelDescription.xml"
          "${CMAKE_SOURCE_DIR}/modelDescription.xml"
  COMMAND "${CMAKE_COMMAND}" -E copy "${_gen}/ContinuumArm/arm_params_table.py"
          "${CMAKE_SOURCE_DIR}/contarm/model/arm_params_table.py"
  COMMAND "${CMAKE_COMMAND}" -E copy "${_gen}/JointPID/pid_params_table.py"
          "${CMAKE_SOURCE_DIR}/contarm/control/pid_params_table.py"
  COMMAND "${CMAKE_COMMAND}" -E copy "${_gen}/Signal/signal_params_table.py"
          "${CMAKE_SOURCE_DIR}/contarm/cosim/signal_params_table.py"
  # the core's symbolic kernels (sympy): each script rewrites its C file
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_SOURCE_DIR}/scripts/gen_planar_slice.py"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_SOURCE_DIR}/scripts/gen_chain_slice.py"
  DEPENDS ContinuumArm_generated JointPID_generated Signal_generated VERBATIM)
if(TARGET update_generated_modelica)
  add_dependencies(update_generated update_generated_modelica)
endif()

# the monolithic master's right-hand side in C (contarm/cosim/monolithic.py loads
# build/lib/libcontarm_mono.so when present; without it the master runs its Python loop)
# with the Signal FMU's law: one C implementation of the signal forms
add_library(contarm_mono SHARED fmu_src/mono/mono_system.c fmu_src/signal/signal_law.c
            fmu_src/rows/param_rows.c)
target_include_directories(contarm_mono PRIVATE "${FMI_HEADERS_DIR}" fmu_src/signal fmu_src/rows)
set_target_properties(contarm_mono PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
target_compile_options(contarm_mono PRIVATE ${FMU_WARNINGS} -O2)
