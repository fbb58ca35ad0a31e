# Assembles an FMU: copies the files of a manifest into a staging directory
# and zips it. Run at build time by add_fmu (cmake/fmu.cmake):
#
#   cmake -DMANIFEST=m.txt -DSTAGE=dir -DOUT=NAME.fmu -P package_fmu.cmake
#
# Each manifest line is "<source path>|<path inside the FMU>".
cmake_minimum_required(VERSION 3.16)

file(REMOVE_RECURSE "${STAGE}")
file(MAKE_DIRECTORY "${STAGE}")
file(STRINGS "${MANIFEST}" _lines)
foreach(_line IN LISTS _lines)
  string(FIND "${_line}" "|" _bar)
  if(_bar LESS 0)
    continue()
  endif()
  string(SUBSTRING "${_line}" 0 ${_bar} _src)
  math(EXPR _start "${_bar} + 1")
  string(SUBSTRING "${_line}" ${_start} -1 _dst)
  if(NOT EXISTS "${_src}")
    message(FATAL_ERROR "package_fmu: missing ${_src}")
  endif()
  get_filename_component(_dir "${STAGE}/${_dst}" DIRECTORY)
  file(MAKE_DIRECTORY "${_dir}")
  file(COPY_FILE "${_src}" "${STAGE}/${_dst}")
endforeach()
file(GLOB _top RELATIVE "${STAGE}" "${STAGE}/*")
list(SORT _top)
get_filename_component(_out_dir "${OUT}" DIRECTORY)
file(MAKE_DIRECTORY "${_out_dir}")
file(REMOVE "${OUT}")
execute_process(COMMAND "${CMAKE_COMMAND}" -E tar cf "${OUT}" --format=zip ${_top}
                WORKING_DIRECTORY "${STAGE}" RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "package_fmu: zip failed")
endif()
