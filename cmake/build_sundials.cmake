# Builds CVODE alone (static, PIC) from a SUNDIALS source tarball and installs
# it into a prefix. Run as a script:
#
#   cmake -DSUNDIALS_SOURCE=path/to/sundials-x.y.z.tar.gz \
#         -DSUNDIALS_PREFIX=path/to/install [-DSUNDIALS_WORK=dir] \
#         [-DSUNDIALS_TOOLCHAIN=cmake/mingw-w64-x86_64.cmake] \
#         -P cmake/build_sundials.cmake
#
# SUNDIALS_TOOLCHAIN: a CMake toolchain file, to cross-build (the win64 DLLs).
# The top-level CMakeLists.txt runs this same script when it is configured
# with -DSUNDIALS_SOURCE=... and no installed SUNDIALS is found.
cmake_minimum_required(VERSION 3.16)

if(NOT SUNDIALS_SOURCE OR NOT EXISTS "${SUNDIALS_SOURCE}")
  message(FATAL_ERROR "build_sundials: SUNDIALS_SOURCE='${SUNDIALS_SOURCE}' is not a file")
endif()
if(NOT SUNDIALS_PREFIX)
  message(FATAL_ERROR "build_sundials: SUNDIALS_PREFIX is not set")
endif()
if(NOT SUNDIALS_WORK)
  set(SUNDIALS_WORK "${SUNDIALS_PREFIX}-work")
endif()
if(NOT SUNDIALS_JOBS)
  set(SUNDIALS_JOBS 2)
endif()

file(REMOVE_RECURSE "${SUNDIALS_WORK}")
file(MAKE_DIRECTORY "${SUNDIALS_WORK}/src")
file(ARCHIVE_EXTRACT INPUT "${SUNDIALS_SOURCE}" DESTINATION "${SUNDIALS_WORK}/src")
file(GLOB _top LIST_DIRECTORIES true "${SUNDIALS_WORK}/src/*")
list(LENGTH _top _n)
if(NOT _n EQUAL 1)
  message(FATAL_ERROR "build_sundials: expected one top directory in ${SUNDIALS_SOURCE}")
endif()

set(_args
  -S "${_top}" -B "${SUNDIALS_WORK}/build"
  -DCMAKE_BUILD_TYPE=Release
  "-DCMAKE_INSTALL_PREFIX=${SUNDIALS_PREFIX}"
  -DCMAKE_INSTALL_LIBDIR=lib
  -DCMAKE_POSITION_INDEPENDENT_CODE=ON
  -DBUILD_STATIC_LIBS=ON -DBUILD_SHARED_LIBS=OFF
  -DBUILD_CVODE=ON -DBUILD_CVODES=OFF -DBUILD_ARKODE=OFF
  -DBUILD_IDA=OFF -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF
  -DBUILD_FORTRAN_MODULE_INTERFACE=OFF
  -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF
  -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF -DENABLE_PTHREAD=OFF
  -DSUNDIALS_BUILD_WITH_MONITORING=OFF -DSUNDIALS_BUILD_WITH_PROFILING=OFF
  -DSUNDIALS_INDEX_SIZE=64 -DSUNDIALS_PRECISION=double)
if(SUNDIALS_TOOLCHAIN)
  get_filename_component(_tc "${SUNDIALS_TOOLCHAIN}" ABSOLUTE)
  list(APPEND _args "-DCMAKE_TOOLCHAIN_FILE=${_tc}")
endif()

message(STATUS "build_sundials: configuring CVODE from ${_top}")
execute_process(COMMAND "${CMAKE_COMMAND}" ${_args}
                RESULT_VARIABLE _rc OUTPUT_FILE "${SUNDIALS_WORK}/configure.log"
                ERROR_FILE "${SUNDIALS_WORK}/configure.err")
if(NOT _rc EQUAL 0)
  file(READ "${SUNDIALS_WORK}/configure.err" _err)
  message(FATAL_ERROR "build_sundials: configure failed:\n${_err}")
endif()
message(STATUS "build_sundials: building and installing into ${SUNDIALS_PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${SUNDIALS_WORK}/build"
                        --target install -j ${SUNDIALS_JOBS}
                RESULT_VARIABLE _rc OUTPUT_FILE "${SUNDIALS_WORK}/build.log"
                ERROR_FILE "${SUNDIALS_WORK}/build.err")
if(NOT _rc EQUAL 0)
  file(READ "${SUNDIALS_WORK}/build.err" _err)
  message(FATAL_ERROR "build_sundials: build failed:\n${_err}")
endif()
# the licence travels with the binaries (documentation/licenses/ of the FMUs)
file(MAKE_DIRECTORY "${SUNDIALS_PREFIX}/share/licenses/sundials")
foreach(_f LICENSE NOTICE)
  if(EXISTS "${_top}/${_f}")
    file(COPY_FILE "${_top}/${_f}" "${SUNDIALS_PREFIX}/share/licenses/sundials/SUNDIALS-${_f}.txt")
  endif()
endforeach()
file(REMOVE_RECURSE "${SUNDIALS_WORK}")
message(STATUS "build_sundials: done")
