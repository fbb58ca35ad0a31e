# The dynamics core: plain C99, no FMI, no SUNDIALS. Its parameter table uses
# the FMI-free row helpers of fmu_src/rows/param_rows.[ch].
set(ARM_CORE_SOURCES
    params.c quadrature.c shape_functions.c kinematics.c
    inertia.c velocity_terms.c planar_slice.c potential.c fluid.c linalg.c dynamics.c
    chain.c chain_general.c chain_recursive.c chain_slice.c)
list(TRANSFORM ARM_CORE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(ARM_ROWS_DIR ${CMAKE_SOURCE_DIR}/fmu_src/rows)
list(APPEND ARM_CORE_SOURCES ${ARM_ROWS_DIR}/param_rows.c)
set(ARM_CORE_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${ARM_ROWS_DIR})

set(ARM_CORE_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wshadow -Wstrict-prototypes)
# -O3 whatever the build type: the integrand loops gain ~30 % fewer instructions
# from it (bench/bench_core.c); IEEE semantics are kept (no -ffast-math).
# -fno-math-errno: sqrt need not set errno, so loops that call it (the fluid
# forces) can be vectorised; no result changes (IEEE sqrt is exact either way).
set(ARM_CORE_OPT -O3 -fno-math-errno)

# One function makes every build of the core: the flags that set its numbers (C99, the
# warnings, ARM_CORE_OPT) are the same in each, and only what a build is for differs.
#   arm_core_build(name STATIC|SHARED [OUTPUT_NAME n] [DEFINITIONS d...] [HIDDEN])
function(arm_core_build name kind)
  cmake_parse_arguments(B "HIDDEN" "OUTPUT_NAME" "DEFINITIONS" ${ARGN})
  add_library(${name} ${kind} ${ARM_CORE_SOURCES})
  target_include_directories(${name} PUBLIC ${ARM_CORE_INCLUDES})
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
      POSITION_INDEPENDENT_CODE ON LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
  if(B_HIDDEN)
    set_target_properties(${name} PROPERTIES C_VISIBILITY_PRESET hidden)
  endif()
  if(B_OUTPUT_NAME)
    set_target_properties(${name} PROPERTIES OUTPUT_NAME ${B_OUTPUT_NAME})
  endif()
  if(B_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${B_DEFINITIONS})
  endif()
  target_compile_options(${name} PRIVATE ${ARM_CORE_WARNINGS} ${ARM_CORE_OPT})
  target_link_libraries(${name} PUBLIC m)
endfunction()

# Three builds, because each differs in a flag that matters (one build cannot serve two):
# linked into the FMUs, static with hidden symbols (an FMU exports fmi2* only);
arm_core_build(arm_core STATIC HIDDEN)
# for the Python tests (ctypes) and the core benchmark, with its symbols exported;
arm_core_build(arm_core_shared SHARED OUTPUT_NAME arm_core)
# without the AVX2 clones: a test checks that both give bit-identical results.
arm_core_build(arm_core_baseline SHARED DEFINITIONS ARM_NO_CLONES)

# C-level tests of the core under AddressSanitizer and UBSan (one section, and the chain):
# one instrumented build of the core, linked into both.
find_package(Threads REQUIRED)
set(ARM_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
add_library(arm_core_sanitized OBJECT ${ARM_CORE_SOURCES})
target_include_directories(arm_core_sanitized PUBLIC ${ARM_CORE_INCLUDES})
set_target_properties(arm_core_sanitized PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(arm_core_sanitized PRIVATE ${ARM_CORE_WARNINGS} ${ARM_SANITIZE})
foreach(_test arm_core arm_chain)
  add_executable(${_test}_ctest ${CMAKE_SOURCE_DIR}/tests/c/test_${_test}.c
                 $<TARGET_OBJECTS:arm_core_sanitized>)
  target_include_directories(${_test}_ctest PRIVATE ${ARM_CORE_INCLUDES})
  set_target_properties(${_test}_ctest PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_compile_options(${_test}_ctest PRIVATE ${ARM_CORE_WARNINGS} ${ARM_SANITIZE})
  target_link_options(${_test}_ctest PRIVATE -fsanitize=address,undefined)
  target_link_libraries(${_test}_ctest PRIVATE m Threads::Threads)
endforeach()

# ns per qddot evaluation; run through `python -m contarm bench core`.
add_executable(arm_core_bench ${CMAKE_SOURCE_DIR}/bench/bench_core.c)
target_link_libraries(arm_core_bench PRIVATE arm_core)
set_target_properties(arm_core_bench PROPERTIES C_STANDARD 99
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_options(arm_core_bench PRIVATE ${ARM_CORE_WARNINGS} ${ARM_CORE_OPT})
