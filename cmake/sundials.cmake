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
