# Finds SUNDIALS CVODE (>= 6.4, static, PIC) or builds it.
#   -DSUNDIALS_DIR=<prefix>/lib/cmake/sundials   an installed SUNDIALS
#   -DSUNDIALS_SOURCE=<tarball>                  else: CVODE alone is built from
#                                                this tarball into the build tree
# Defines SUNDIALS_CVODE_LIBS (targets to link), SUNDIALS_VERSION_FOUND and
# SUNDIALS_LICENSE_FILES (for documentation/licenses/ of the FMUs).
set(SUNDIALS_SOURCE "" CACHE FILEPATH "SUNDIALS source tarball, built when no SUNDIALS is found")

find_package(SUNDIALS 6.4 CONFIG QUIET)
if(SUNDIALS_FOUND AND NOT TARGET SUNDIALS::cvode_static)
  message(STATUS "SUNDIALS ${SUNDIALS_VERSION} at ${SUNDIALS_DIR} has no static CVODE: ignored")
  set(SUNDIALS_FOUND FALSE)
endif()
if(NOT SUNDIALS_FOUND)
  if(NOT SUNDIALS_SOURCE)
    message(FATAL_ERROR
      "SUNDIALS CVODE >= 6.4 (static) not found. Give -DSUNDIALS_DIR=<prefix>/lib/cmake/sundials "
      "or -DSUNDIALS_SOURCE=<sundials tarball> (scripts/fetch_sundials.sh gets one; "
      "scripts/setup.sh does both).")
  endif()
  set(_prefix "${CMAKE_BINARY_DIR}/sundials")
  if(NOT EXISTS "${_prefix}/lib/cmake/sundials/SUNDIALSConfig.cmake")
    execute_process(COMMAND "${CMAKE_COMMAND}" "-DSUNDIALS_SOURCE=${SUNDIALS_SOURCE}"
                            "-DSUNDIALS_PREFIX=${_prefix}" -P
                            "${CMAKE_CURRENT_LIST_DIR}/build_sundials.cmake"
                    RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "building SUNDIALS from ${SUNDIALS_SOURCE} failed")
    endif()
  endif()
  find_package(SUNDIALS 6.4 CONFIG REQUIRED PATHS "${_prefix}/lib/cmake/sundials" NO_DEFAULT_PATH)
endif()
message(STATUS "SUNDIALS ${SUNDIALS_VERSION} from ${SUNDIALS_DIR}")
set(SUNDIALS_VERSION_FOUND "${SUNDIALS_VERSION}")
set(SUNDIALS_CVODE_LIBS SUNDIALS::cvode_static)
foreach(_t nvecserial sunmatrixdense sunlinsoldense sunnonlinsolnewton sunnonlinsolfixedpoint)
  if(TARGET SUNDIALS::${_t}_static)
    list(APPEND SUNDIALS_CVODE_LIBS SUNDIALS::${_t}_static)
  endif()
endforeach()

# the licence text: next to an install of ours, else in a doc directory
get_filename_component(_sroot "${SUNDIALS_DIR}/../../.." ABSOLUTE)
file(GLOB SUNDIALS_LICENSE_FILES "${_sroot}/share/licenses/sundials/*"
     "${_sroot}/share/doc/sundials*/LICENSE*" "${_sroot}/share/doc/libsundials*/copyright")
if(NOT SUNDIALS_LICENSE_FILES)
  set(SUNDIALS_LICENSE_FILES "${CMAKE_CURRENT_LIST_DIR}/SUNDIALS-LICENSE-NOTE.txt")
endif()

# ---- CVODE's sources for the FMUs' sources/ (buildable from the archive alone) ----
# The subset the FMUs link (cvode with its dense linear and Newton/fixed-point
# nonlinear solvers, serial vectors, the generic core), taken from the SUNDIALS
# source tarball of the same version, with the sundials_config.h and
# sundials_export.h generated when that SUNDIALS was built. Defines
#   SUNDIALS_FMU_SOURCES   the .c files (flat in sources/)
#   SUNDIALS_FMU_FILES     "<file>|<path in sources/>": private headers (flat),
#                          public headers (in their folders: <cvode/cvode.h>
#                          resolves with sources/ on the include path), licence
# The tarball: SUNDIALS_SOURCE, else the one scripts/fetch_sundials.sh leaves in
# build/deps/src/ of this tree or next to the SUNDIALS install (its ../src).
set(SUNDIALS_TARBALL "${SUNDIALS_SOURCE}")
if(NOT SUNDIALS_TARBALL)
  file(GLOB _found "${CMAKE_SOURCE_DIR}/build/deps/src/sundials_*.orig.tar.*"
       "${_sroot}/../src/sundials_*.orig.tar.*")
  if(_found)
    list(GET _found 0 SUNDIALS_TARBALL)
  endif()
endif()
if(NOT SUNDIALS_TARBALL OR NOT EXISTS "${SUNDIALS_TARBALL}")
  message(FATAL_ERROR
    "The SUNDIALS source tarball (for the FMUs' sources/) is not found: give "
    "-DSUNDIALS_SOURCE=<sundials tarball> (scripts/fetch_sundials.sh gets Debian's into "
    "build/deps/src/, where it is found by itself).")
endif()
set(_sx "${CMAKE_BINARY_DIR}/sundials_src")
set(_stamp "${_sx}/from.txt")
if(EXISTS "${_stamp}")
  file(READ "${_stamp}" _from)
else()
  set(_from "")
endif()
if(NOT _from STREQUAL SUNDIALS_TARBALL)
  file(REMOVE_RECURSE "${_sx}")
  file(ARCHIVE_EXTRACT INPUT "${SUNDIALS_TARBALL}" DESTINATION "${_sx}"
       PATTERNS "*/LICENSE" "*/NOTICE" "*/include/*" "*/src/cvode/*" "*/src/sundials/*"
                "*/src/nvector/serial/*" "*/src/sunmatrix/dense/*" "*/src/sunmatrix/band/*"
                "*/src/sunlinsol/dense/*" "*/src/sunnonlinsol/newton/*"
                "*/src/sunnonlinsol/fixedpoint/*")
  file(WRITE "${_stamp}" "${SUNDIALS_TARBALL}")
endif()
file(GLOB _stop LIST_DIRECTORIES true "${_sx}/sundials-*")
if(NOT _stop MATCHES "/sundials-${SUNDIALS_VERSION}$")
  message(FATAL_ERROR "${SUNDIALS_TARBALL} holds ${_stop}, not SUNDIALS ${SUNDIALS_VERSION} "
                      "(the version linked): give -DSUNDIALS_SOURCE= of that version")
endif()
set(SUNDIALS_FMU_SOURCES)
foreach(_f cvode/cvode.c cvode/cvode_io.c cvode/cvode_ls.c cvode/cvode_nls.c cvode/cvode_proj.c
    sundials/sundials_band.c sundials/sundials_context.c sundials/sundials_dense.c
    sundials/sundials_direct.c sundials/sundials_iterative.c sundials/sundials_linearsolver.c
    sundials/sundials_logger.c sundials/sundials_math.c sundials/sundials_matrix.c
    sundials/sundials_memory.c sundials/sundials_nonlinearsolver.c sundials/sundials_nvector.c
    sundials/sundials_nvector_senswrapper.c sundials/sundials_version.c
    nvector/serial/nvector_serial.c sunmatrix/dense/sunmatrix_dense.c
    sunmatrix/band/sunmatrix_band.c sunlinsol/dense/sunlinsol_dense.c
    sunnonlinsol/newton/sunnonlinsol_newton.c sunnonlinsol/fixedpoint/sunnonlinsol_fixedpoint.c)
  list(APPEND SUNDIALS_FMU_SOURCES "${_stop}/src/${_f}")
endforeach()
set(SUNDIALS_FMU_FILES "${_stop}/LICENSE|SUNDIALS-LICENSE.txt" "${_stop}/NOTICE|SUNDIALS-NOTICE.txt")
foreach(_h cvode/cvode_impl.h cvode/cvode_ls_impl.h cvode/cvode_proj_impl.h
    sundials/sundials_context_impl.h sundials/sundials_debug.h sundials/sundials_hashmap.h
    sundials/sundials_iterative_impl.h sundials/sundials_logger_impl.h sundials/sundials_utils.h)
  get_filename_component(_n "${_h}" NAME)
  list(APPEND SUNDIALS_FMU_FILES "${_stop}/src/${_h}|${_n}")
endforeach()
file(GLOB _pub RELATIVE "${_stop}/include" "${_stop}/include/cvode/cvode*.h"
     "${_stop}/include/sundials/sundials_*.h")
list(APPEND _pub nvector/nvector_serial.h sunmatrix/sunmatrix_dense.h sunmatrix/sunmatrix_band.h
     sunmatrix/sunmatrix_sparse.h sunlinsol/sunlinsol_dense.h sunnonlinsol/sunnonlinsol_newton.h
     sunnonlinsol/sunnonlinsol_fixedpoint.h)
foreach(_h IN LISTS _pub)
  list(APPEND SUNDIALS_FMU_FILES "${_stop}/include/${_h}|${_h}")
endforeach()
# the two headers SUNDIALS' configure step wrote, from the SUNDIALS linked
get_target_property(_sinc SUNDIALS::cvode_static INTERFACE_INCLUDE_DIRECTORIES)
foreach(_h sundials_config.h sundials_export.h)
  set(_hp "")
  foreach(_d IN LISTS _sinc)
    if(NOT _hp AND EXISTS "${_d}/sundials/${_h}")
      set(_hp "${_d}/sundials/${_h}")
    endif()
  endforeach()
  if(NOT _hp)
    message(FATAL_ERROR "sundials/${_h} not found in ${_sinc}")
  endif()
  list(APPEND SUNDIALS_FMU_FILES "${_hp}|sundials/${_h}")
endforeach()
