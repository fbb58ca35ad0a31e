# CMake toolchain file: 64-bit Windows binaries with Debian's MinGW-w64 cross
# compiler (package gcc-mingw-w64-x86-64). Used for SUNDIALS (cmake/build_sundials.cmake
# with -DSUNDIALS_TOOLCHAIN=) and for the FMUs' win64 DLLs (cmake/win64/).
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(MINGW_TRIPLET x86_64-w64-mingw32)
# the win32-thread flavour: no libwinpthread-1.dll behind the C runtime
find_program(CMAKE_C_COMPILER NAMES ${MINGW_TRIPLET}-gcc-win32 ${MINGW_TRIPLET}-gcc REQUIRED)
find_program(CMAKE_RC_COMPILER NAMES ${MINGW_TRIPLET}-windres)
set(CMAKE_FIND_ROOT_PATH /usr/${MINGW_TRIPLET})
# programs from the build machine; headers and libraries only from the target's root
# (packages: explicit PATHS, e.g. the cross-built SUNDIALS)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
