# Windows binaries of the FMUs: binaries/win64/NAME.dll, cross-compiled with
# Debian's MinGW-w64 (gcc-mingw-w64-x86-64) through the toolchain file
# mingw-w64-x86_64.cmake, with SUNDIALS cross-built (static) from the same
# tarball as the linux64 one. Included by fmu.cmake; add_fmu() calls
# fmu_win64_dll() for each FMU when FMU_WIN64_ENABLED.
#   -DFMU_WIN64=OFF   linux64 only (scripts/build.sh passes it when MinGW is missing)
option(FMU_WIN64 "also cross-compile binaries/win64 DLLs (needs gcc-mingw-w64-x86-64)" ON)
set(FMU_WIN64_TOOLCHAIN "${CMAKE_CURRENT_LIST_DIR}/mingw-w64-x86_64.cmake")
set(FMU_WIN64_ENABLED OFF)
if(FMU_WIN64)
  find_program(FMU_MINGW_CC NAMES x86_64-w64-mingw32-gcc-win32 x86_64-w64-mingw32-gcc)
  if(NOT FMU_MINGW_CC)
    message(WARNING "binaries/win64 skipped: no x86_64-w64-mingw32-gcc "
                    "(apt-get install gcc-mingw-w64-x86-64), or give -DFMU_WIN64=OFF")
  else()
    set(SUNDIALS_WIN64_PREFIX "${CMAKE_BINARY_DIR}/sundials-win64")
    if(SUNDIALS_TARBALL AND NOT EXISTS "${SUNDIALS_WIN64_PREFIX}/lib/cmake/sundials/SUNDIALSConfig.cmake")
      message(STATUS "cross-building SUNDIALS for win64 from ${SUNDIALS_TARBALL}")
      execute_process(COMMAND "${CMAKE_COMMAND}" "-DSUNDIALS_SOURCE=${SUNDIALS_TARBALL}"
                              "-DSUNDIALS_PREFIX=${SUNDIALS_WIN64_PREFIX}"
                              "-DSUNDIALS_TOOLCHAIN=${FMU_WIN64_TOOLCHAIN}" -P
                              "${CMAKE_CURRENT_LIST_DIR}/build_sundials.cmake"
                      RESULT_VARIABLE _rc)
      if(NOT _rc EQUAL 0)
        message(FATAL_ERROR "cross-building SUNDIALS for win64 failed")
      endif()
    endif()
    set(FMU_WIN64_ENABLED ON)
  endif()
endif()

# fmu_win64_dll(NAME out_var SOURCES ... INCLUDE_DIRS ... LIBS in-tree-targets ...
#               [SUNDIALS])
# Writes the description of the FMU for cmake/win64/CMakeLists.txt; sets out_var
# to the DLL's path, out_var_COMMANDS to the COMMANDs that configure and build
# that sub-build (add_fmu runs them in the packaging rule: one rule per file, so
# no second rule for the DLL runs in parallel) and out_var_DEPENDS to its inputs.
function(fmu_win64_dll name out)
  cmake_parse_arguments(W "SUNDIALS" "" "SOURCES;INCLUDE_DIRS;LIBS" ${ARGN})
  set(_dir "${CMAKE_BINARY_DIR}/win64/${name}")
  set(_d "set(FMU_NAME ${name})\nset(FMU_OUT_DIR \"${_dir}/bin\")\n")
  string(APPEND _d "set(FMU_SOURCES \"${W_SOURCES}\")\nset(FMU_INCLUDE_DIRS \"${W_INCLUDE_DIRS}\")\n")
  string(APPEND _d "set(FMU_WARNINGS \"${FMU_WARNINGS}\")\nset(FMU_LTO ${CMAKE_INTERPROCEDURAL_OPTIMIZATION})\n")
  string(APPEND _d "set(FMU_LIBS \"${W_LIBS}\")\n")
  set(_deps ${W_SOURCES})
  foreach(_lib IN LISTS W_LIBS)
    get_target_property(_srcs ${_lib} SOURCES)
    get_target_property(_sdir ${_lib} SOURCE_DIR)
    get_target_property(_opts ${_lib} COMPILE_OPTIONS)
    get_target_property(_defs ${_lib} COMPILE_DEFINITIONS)
    set(_abs)
    foreach(_s IN LISTS _srcs)
      get_filename_component(_a "${_s}" ABSOLUTE BASE_DIR "${_sdir}")
      list(APPEND _abs "${_a}")
    endforeach()
    list(REMOVE_ITEM _abs ${W_SOURCES})  # param_rows.c: of the core and of the glue, once
    foreach(_v _opts _defs)
      if(NOT ${_v})
        set(${_v} "")
      endif()
    endforeach()
    list(APPEND _deps ${_abs})
    string(APPEND _d "set(FMU_LIB_${_lib}_SOURCES \"${_abs}\")\n"
                     "set(FMU_LIB_${_lib}_OPTIONS \"${_opts}\")\n"
                     "set(FMU_LIB_${_lib}_DEFINITIONS \"${_defs}\")\n")
  endforeach()
  if(W_SUNDIALS)
    string(APPEND _d "set(FMU_SUNDIALS_PREFIX \"${SUNDIALS_WIN64_PREFIX}\")\n"
                     "set(FMU_SUNDIALS_LIBS \"${SUNDIALS_CVODE_LIBS}\")\n")
  endif()
  _fmu_write_if_changed("${_dir}/fmu.cmake" "${_d}")
  set(${out} "${_dir}/bin/${name}.dll" PARENT_SCOPE)
  set(${out}_COMMANDS
    COMMAND "${CMAKE_COMMAND}" -S "${FMU_CMAKE_DIR}/win64" -B "${_dir}/build"
            "-DCMAKE_TOOLCHAIN_FILE=${FMU_WIN64_TOOLCHAIN}" "-DFMU_DESC=${_dir}/fmu.cmake"
            -DCMAKE_BUILD_TYPE=Release
    COMMAND "${CMAKE_COMMAND}" --build "${_dir}/build" PARENT_SCOPE)
  set(${out}_DEPENDS "${_dir}/fmu.cmake" "${FMU_CMAKE_DIR}/win64/CMakeLists.txt"
      "${FMU_WIN64_TOOLCHAIN}" ${_deps} PARENT_SCOPE)
endfunction()
