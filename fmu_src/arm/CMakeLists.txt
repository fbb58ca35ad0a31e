# The dynamics core: plain C99, no FMI, no SUNDIALS. Its parameter table uses
# the FMI-free row helpers of fmu_src/common/param_rows.[ch].
set(ARM_CORE_SOURCES
    params.c quadrature.c shape_functions.c kinematics.c
    inertia.c velocity_terms.c planar_slice.c potential.c fluid.c linalg.c dynamics.c
    chain.c chain_general.c chain_recursive.c chain_slice.c)
list(TRANSFORM ARM_CORE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(ARM_ROWS_DIR ${CMAKE_SOURCE_DIR}/fmu_src/common)
list(APPEND ARM_CORE_SOURCES ${ARM_ROWS_DIR}/param_rows.c)
set(ARM_CORE_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${ARM_ROWS_DIR})

set(ARM_CORE_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wshadow -Wstrict-prototypes)
# -O3 whatever the build type: the integrand loops gain ~30 % fewer instructions
# from it (bench/bench_core.c); IEEE semantics are kept (no -ffast-math).
# -fno-math-errno: sqrt need not set errno, so loops that call it (the fluid
# forces) can be vectorised; no result changes (IEEE sqrt is exact either way).
set(ARM_CORE_OPT -O3 -fno-math-errno)

# Linked into the FMU: static, position independent, hidden.
add_library(arm_core STATIC ${ARM_CORE_SOURCES})
target_include_directories(arm_core PUBLIC ${ARM_CORE_INCLUDES})
set_target_properties(arm_core PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_compile_options(arm_core PRIVATE ${ARM_CORE_WARNINGS} ${ARM_CORE_OPT})
target_link_libraries(arm_core PUBLIC m)

# For the Python tests (ctypes) and the core benchmark.
add_library(arm_core_shared SHARED ${ARM_CORE_SOURCES})
target_include_directories(arm_core_shared PUBLIC ${ARM_CORE_INCLUDES})
set_target_properties(arm_core_shared PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    OUTPUT_NAME arm_core LIBRARY_OUTPUT_DIRECTORY ${CMAKE_SOURCE_DIR}/build/lib)
target_compile_options(arm_core_shared PRIVATE ${ARM_CORE_WARNINGS} ${ARM_CORE_OPT})
target_link_libraries(arm_core_shared PUBLIC m)

# The same without the AVX2 clones: a test checks both give bit-identical results.
add_library(arm_core_baseline SHARED ${ARM_CORE_SOURCES})
target_include_directories(arm_core_baseline PUBLIC ${ARM_CORE_INCLUDES})
target_compile_definitions(arm_core_baseline PRIVATE ARM_NO_CLONES)
set_target_properties(arm_core_baseline PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_SOURCE_DIR}/build/lib)
target_compile_options(arm_core_baseline PRIVATE ${ARM_CORE_WARNINGS} ${ARM_CORE_OPT})
target_link_libraries(arm_core_baseline PUBLIC m)

# C-level tests of the core under AddressSanitizer and UBSan: one section, and the chain.
find_package(Threads REQUIRED)
foreach(_test arm_core arm_chain)
  add_executable(${_test}_ctest ${CMAKE_SOURCE_DIR}/tests/c/test_${_test}.c ${ARM_CORE_SOURCES})
  target_include_directories(${_test}_ctest PRIVATE ${ARM_CORE_INCLUDES})
  set_target_properties(${_test}_ctest PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_SOURCE_DIR}/build/bin)
  target_compile_options(${_test}_ctest PRIVATE ${ARM_CORE_WARNINGS}
      -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(${_test}_ctest PRIVATE -fsanitize=address,undefined)
  target_link_libraries(${_test}_ctest PRIVATE m Threads::Threads)
endforeach()

# ns per qddot evaluation; run through `python -m contarm.bench_core`.
add_executable(arm_core_bench ${CMAKE_SOURCE_DIR}/bench/bench_core.c)
target_link_libraries(arm_core_bench PRIVATE arm_core)
set_target_properties(arm_core_bench PROPERTIES C_STANDARD 99
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_SOURCE_DIR}/build/bin)
target_compile_options(arm_core_bench PRIVATE ${ARM_CORE_WARNINGS} ${ARM_CORE_OPT})
