# The win64 DLL of one FMU, cross-compiled with MinGW-w64: a sub-build that
# add_fmu() (cmake/fmu.cmake, cmake/win64.cmake) configures with the toolchain
# cmake/mingw-w64-x86_64.cmake and a description FMU_DESC of the FMU it writes
# (its sources, include directories, in-tree libraries with their compile
# options, the cross-built SUNDIALS). Output: FMU_OUT_DIR/NAME.dll, exporting the
# fmi2 functions only (FMI2_Export is __declspec(dllexport) on Windows, and
# nothing else is), with libgcc linked in: it needs only Windows' own DLLs and
# the C runtime (msvcrt.dll).
cmake_minimum_required(VERSION 3.16)
project(contarm_win64 LANGUAGES C)
if(NOT FMU_DESC)
  message(FATAL_ERROR "give -DFMU_DESC=<description written by add_fmu>")
endif()
include("${FMU_DESC}")
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
if(FMU_LTO)  # as the linux64 build (top-level CMakeLists.txt)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT _ipo_ok LANGUAGES C)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ${_ipo_ok})
endif()

set(_objects)
foreach(_lib IN LISTS FMU_LIBS)
  add_library(${_lib} OBJECT ${FMU_LIB_${_lib}_SOURCES})
  target_include_directories(${_lib} PRIVATE ${FMU_INCLUDE_DIRS})
  target_compile_options(${_lib} PRIVATE ${FMU_LIB_${_lib}_OPTIONS})
  target_compile_definitions(${_lib} PRIVATE ${FMU_LIB_${_lib}_DEFINITIONS})
  set_target_properties(${_lib} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  list(APPEND _objects $<TARGET_OBJECTS:${_lib}>)
endforeach()

add_library(${FMU_NAME} SHARED ${FMU_SOURCES} ${_objects})
target_include_directories(${FMU_NAME} PRIVATE ${FMU_INCLUDE_DIRS})
target_compile_options(${FMU_NAME} PRIVATE ${FMU_WARNINGS})
if(FMU_SUNDIALS_PREFIX)
  find_package(SUNDIALS CONFIG REQUIRED PATHS "${FMU_SUNDIALS_PREFIX}/lib/cmake/sundials"
               NO_DEFAULT_PATH)
  target_link_libraries(${FMU_NAME} PRIVATE ${FMU_SUNDIALS_LIBS})
endif()
target_link_options(${FMU_NAME} PRIVATE -static-libgcc -s -Wl,--no-insert-timestamp)
set_target_properties(${FMU_NAME} PROPERTIES
  PREFIX "" OUTPUT_NAME ${FMU_NAME} RUNTIME_OUTPUT_DIRECTORY "${FMU_OUT_DIR}"
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
