# The Modelica library modelica/ContinuumArm: its C entry points built with
# the core as one static library into Resources/Library/<platform>/ (where
# Modelica tools look for Library="contarm_modelica"), the generated Modelica
# files of the core's parameter table, and the entry points' C test.
# The core's sources, include directories and options, from its target (the
# variables of fmu_src/arm/CMakeLists.txt do not reach this directory).
get_target_property(MO_CORE_SOURCES arm_core SOURCES)
get_target_property(MO_CORE_INCLUDES arm_core INCLUDE_DIRECTORIES)
get_target_property(MO_CORE_OPTIONS arm_core COMPILE_OPTIONS)
set(MO_LIB_DIR "${CMAKE_SOURCE_DIR}/modelica/ContinuumArm")
set(MO_INCLUDE_DIR "${MO_LIB_DIR}/Resources/Include")
if(CMAKE_SIZEOF_VOID_P EQUAL 8)
  set(_bits 64)
else()
  set(_bits 32)
endif()
if(WIN32)
  set(MO_PLATFORM win${_bits})
elseif(APPLE)
  set(MO_PLATFORM darwin${_bits})
else()
  set(MO_PLATFORM linux${_bits})
endif()

# Static and position independent: a tool links it into its simulation
# executable or into the FMU it exports. No link-time optimisation: the archive
# must hold machine code that any linker reads, not GCC's intermediate form.
add_library(contarm_modelica STATIC contarm_modelica.c ${MO_CORE_SOURCES})
target_include_directories(contarm_modelica PUBLIC ${MO_INCLUDE_DIR} ${MO_CORE_INCLUDES})
set_target_properties(contarm_modelica PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    POSITION_INDEPENDENT_CODE ON INTERPROCEDURAL_OPTIMIZATION OFF
    ARCHIVE_OUTPUT_DIRECTORY "${MO_LIB_DIR}/Resources/Library/${MO_PLATFORM}")
target_compile_options(contarm_modelica PRIVATE ${MO_CORE_OPTIONS})

# The generated Modelica files (tests compare the committed copies with these).
add_executable(gen_modelica gen_modelica.c)
target_include_directories(gen_modelica PRIVATE ${MO_INCLUDE_DIR})
target_link_libraries(gen_modelica PRIVATE arm_core m)
target_compile_options(gen_modelica PRIVATE ${MO_CORE_OPTIONS})
set_target_properties(gen_modelica PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(_gen "${CMAKE_BINARY_DIR}/generated/modelica")
set(MO_GENERATED "${_gen}/Types.mo" "${_gen}/ArmParameters.mo")
add_custom_command(
  OUTPUT ${MO_GENERATED}
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${_gen}"
  COMMAND gen_modelica types "${_gen}/Types.mo"
  COMMAND gen_modelica parameters "${_gen}/ArmParameters.mo"
  DEPENDS gen_modelica COMMENT "Generating the Modelica parameter declarations" VERBATIM)
add_custom_target(modelica_generated ALL DEPENDS ${MO_GENERATED})
add_custom_target(update_generated_modelica
  COMMAND "${CMAKE_COMMAND}" -E copy "${_gen}/Types.mo" "${MO_LIB_DIR}/Types.mo"
  COMMAND "${CMAKE_COMMAND}" -E copy "${_gen}/ArmParameters.mo"
          "${MO_LIB_DIR}/Components/BaseClasses/ArmParameters.mo"
  DEPENDS modelica_generated VERBATIM)

# The entry points against the core, under AddressSanitizer and UBSan.
add_executable(contarm_modelica_ctest ${CMAKE_SOURCE_DIR}/tests/c/test_contarm_modelica.c
               contarm_modelica.c ${MO_CORE_SOURCES})
target_include_directories(contarm_modelica_ctest PRIVATE ${MO_INCLUDE_DIR} ${MO_CORE_INCLUDES})
set_target_properties(contarm_modelica_ctest PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_options(contarm_modelica_ctest PRIVATE ${MO_CORE_OPTIONS}
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
target_link_options(contarm_modelica_ctest PRIVATE -fsanitize=address,undefined)
target_link_libraries(contarm_modelica_ctest PRIVATE m)
