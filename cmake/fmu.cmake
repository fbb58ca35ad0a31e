# add_fmu(): builds an FMI 2.0 FMU (Co-Simulation and Model Exchange) for linux64 from C sources.
#
#   add_fmu(NAME JointPID
#           SOURCES fmu_src/pid/pid_fmu.c ...          # the FMU's own .c files
#           HEADERS fmu_src/pid/pid.h ...              # copied into sources/ too
#           MODEL_DESCRIPTION path/to/modelDescription.xml   # from fmu_generated(NAME ...)
#           [INCLUDE_DIRS dir ...]
#           [LINK_LIBRARIES arm_core SUNDIALS::cvode_static ...]
#           [DOCUMENTATION path/to/index.html]         # default: a stub page
#           [LICENSES file ...]                        # into documentation/licenses/
#           [DEPENDS target-or-file ...]               # the target that generates
#                                                      # the XML, if it is generated
#           [CO_SIMULATION_ONLY])                      # without the model-exchange glue
#
# Every FMU gets fmu_src/common/ (the shared FMI glue), the FMI headers of
# fmpy (FMI_HEADERS_DIR), -std=c99 -Wall -Wextra -Wpedantic -Werror,
# -fvisibility=hidden and -Wl,--exclude-libs,ALL, so that only fmi2* is
# exported. The result is ${FMU_OUTPUT_DIR}/NAME.fmu (build/NAME.fmu) with
#   modelDescription.xml, binaries/linux64/NAME.so,
#   binaries/win64/NAME.dll (cross-compiled with MinGW-w64 where it is installed:
#     cmake/win64.cmake),
#   sources/ (FMI 2.0: the .c files listed in <SourceFiles> of
#     modelDescription.xml, which compile with sources/ alone on the include
#     path besides the importer's FMI headers: every .c and .h of the FMU and
#     of its in-tree libraries flat, and the sources of the SUNDIALS it links,
#     cmake/sundials.cmake),
#   documentation/index.html, documentation/licenses/.
# The <SourceFiles> list is this function's list of files: it is compiled into
# the FMU's generator program (fmu_generated) as fmu_md_source_files (md_writer.h).
# With FMU_ASAN_VARIANTS=ON (default) a second FMU, built with
# AddressSanitizer and with the sources of linked in-tree libraries compiled
# in, lands in ${FMU_OUTPUT_DIR}/asan/NAME.fmu (load it with LD_PRELOAD of
# libasan).

set(FMU_COMMON_DIR "${CMAKE_SOURCE_DIR}/fmu_src/common")
# the parameter rows (plain C, shared with the dynamics core and the PID law)
set(FMU_ROWS_DIR "${CMAKE_SOURCE_DIR}/fmu_src/rows")
set(FMU_COMMON_SOURCES "${FMU_COMMON_DIR}/fmu_common.c" "${FMU_COMMON_DIR}/fmu_common_fmi2.c"
    "${FMU_COMMON_DIR}/fmu_common_me.c"
    "${FMU_COMMON_DIR}/fmu_vars.c" "${FMU_COMMON_DIR}/fmu_state.c"
    "${FMU_ROWS_DIR}/param_rows.c")
set(FMU_COMMON_HEADERS "${FMU_COMMON_DIR}/fmu_common.h" "${FMU_COMMON_DIR}/fmu_vars.h"
    "${FMU_COMMON_DIR}/fmu_state.h" "${FMU_ROWS_DIR}/param_rows.h")
# Build-time writers of modelDescription.xml, documentation and Python mirrors
# from the variable tables (not part of any FMU).
set(FMU_WRITER_SOURCES "${FMU_COMMON_DIR}/generator.c" "${FMU_COMMON_DIR}/md_writer.c"
    "${FMU_COMMON_DIR}/py_writer.c"
    "${FMU_COMMON_DIR}/fmu_common.c" "${FMU_COMMON_DIR}/fmu_vars.c"
    "${FMU_ROWS_DIR}/param_rows.c")
set(FMU_WARNINGS -Wall -Wextra -Wpedantic -Werror)
set(FMU_CMAKE_DIR "${CMAKE_CURRENT_LIST_DIR}")
include("${CMAKE_CURRENT_LIST_DIR}/win64.cmake")

# fmu_generated(NAME JointPID GENERATOR pid_gen_md SOURCES pid_gen_md.c ...
#               [LINK_LIBRARIES ...] TEMPLATE doc/index.html.in PYTHON pid_params_table.py)
# builds the generator program (its sources plus the shared writers) into
# build/bin/ and runs it into build/generated/NAME/: modelDescription.xml,
# index.html (from TEMPLATE) and the Python rows PYTHON. Defines the target
# NAME_generated and sets NAME_GENERATED (that directory) in the caller's scope.
function(fmu_generated)
  cmake_parse_arguments(G "" "NAME;GENERATOR;TEMPLATE;PYTHON" "SOURCES;LINK_LIBRARIES" ${ARGN})
  set(_list_c "${CMAKE_BINARY_DIR}/generated/${G_NAME}/source_files.c")
  if(NOT EXISTS "${_list_c}")  # add_fmu(NAME ...) writes the list
    _fmu_write_source_list("${_list_c}")
  endif()
  set_property(GLOBAL PROPERTY FMU_SOURCE_LIST_${G_NAME} "${_list_c}")
  add_executable(${G_GENERATOR} ${G_SOURCES} ${FMU_WRITER_SOURCES} "${_list_c}")
  target_include_directories(${G_GENERATOR} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${FMU_COMMON_DIR} ${FMU_ROWS_DIR}
                             ${FMI_HEADERS_DIR})
  target_compile_options(${G_GENERATOR} PRIVATE ${FMU_WARNINGS})
  target_compile_definitions(${G_GENERATOR} PRIVATE CONTARM_VERSION="${CONTARM_VERSION}"
                             CONTARM_RELEASE_DATE="${CONTARM_RELEASE_DATE}")
  target_link_libraries(${G_GENERATOR} PRIVATE ${G_LINK_LIBRARIES} m)
  set_target_properties(${G_GENERATOR} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  set(_gen "${CMAKE_BINARY_DIR}/generated/${G_NAME}")
  get_filename_component(_template "${G_TEMPLATE}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  set(_out "${_gen}/modelDescription.xml" "${_gen}/index.html" "${_gen}/${G_PYTHON}")
  add_custom_command(
    OUTPUT ${_out}
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${_gen}"
    COMMAND ${G_GENERATOR} xml "${_gen}/modelDescription.xml"
    COMMAND ${G_GENERATOR} html "${_template}" "${_gen}/index.html"
    COMMAND ${G_GENERATOR} python "${_gen}/${G_PYTHON}"
    DEPENDS ${G_GENERATOR} "${_template}"
    COMMENT "Generating ${G_NAME} modelDescription.xml, index.html, ${G_PYTHON}" VERBATIM)
  add_custom_target(${G_NAME}_generated ALL DEPENDS ${_out})
  set(${G_NAME}_GENERATED "${_gen}" PARENT_SCOPE)
endfunction()

# Writes text to path only when it changes (no needless rebuilds).
function(_fmu_write_if_changed path text)
  file(WRITE "${path}.tmp" "${text}")
  configure_file("${path}.tmp" "${path}" COPYONLY)
endfunction()

# The C definition of fmu_md_source_files (md_writer.h) for the names given.
function(_fmu_write_source_list path)
  set(_c "/* Generated by cmake/fmu.cmake: the .c files of the FMU's sources/. */\n")
  string(APPEND _c "#include \"md_writer.h\"\n\nconst char *const fmu_md_source_files[] = {\n")
  foreach(_n IN LISTS ARGN)
    string(APPEND _c "    \"${_n}\",\n")
  endforeach()
  string(APPEND _c "    NULL};\n")
  _fmu_write_if_changed("${path}" "${_c}")
endfunction()

function(_fmu_abs out)
  set(_list)
  foreach(_f IN LISTS ARGN)
    get_filename_component(_a "${_f}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND _list "${_a}")
  endforeach()
  set(${out} "${_list}" PARENT_SCOPE)
endfunction()

function(add_fmu)
  cmake_parse_arguments(FMU "CO_SIMULATION_ONLY" "NAME;MODEL_DESCRIPTION;DOCUMENTATION"
    "SOURCES;HEADERS;INCLUDE_DIRS;LINK_LIBRARIES;LICENSES;DEPENDS" ${ARGN})
  if(NOT FMU_NAME AND FMU_UNPARSED_ARGUMENTS)  # add_fmu(JointPID SOURCES ...)
    list(POP_FRONT FMU_UNPARSED_ARGUMENTS FMU_NAME)
  endif()
  if(FMU_UNPARSED_ARGUMENTS)
    # (EXTERNAL_LIBRARIES went with buildDescription.xml: sources/ holds SUNDIALS' own sources)
    message(FATAL_ERROR "add_fmu(${FMU_NAME}): unknown arguments ${FMU_UNPARSED_ARGUMENTS}")
  endif()
  set_property(GLOBAL APPEND PROPERTY CONTARM_FMUS ${FMU_NAME})  # every FMU, for later steps
  get_property(_list_c GLOBAL PROPERTY FMU_SOURCE_LIST_${FMU_NAME})
  if(NOT _list_c)
    message(FATAL_ERROR "add_fmu(${FMU_NAME}): call fmu_generated(NAME ${FMU_NAME} ...) first: "
                        "its modelDescription.xml gets the <SourceFiles> of this FMU")
  endif()
  if(NOT FMU_NAME OR NOT FMU_SOURCES OR NOT FMU_MODEL_DESCRIPTION)
    message(FATAL_ERROR "add_fmu: NAME, SOURCES and MODEL_DESCRIPTION are required")
  endif()
  if(NOT FMI_HEADERS_DIR)
    message(FATAL_ERROR "add_fmu: FMI_HEADERS_DIR is not set")
  endif()
  _fmu_abs(_own_sources ${FMU_SOURCES})
  _fmu_abs(_own_headers ${FMU_HEADERS})
  _fmu_abs(_incs ${FMU_INCLUDE_DIRS})
  set(_common_sources ${FMU_COMMON_SOURCES})
  if(FMU_CO_SIMULATION_ONLY)  # no model exchange: no fmu_me_* hooks to call
    list(REMOVE_ITEM _common_sources "${FMU_COMMON_DIR}/fmu_common_me.c")
  endif()
  set(_all_sources ${_common_sources} ${_own_sources})
  set(_all_headers ${FMU_COMMON_HEADERS} ${_own_headers})

  # in-tree libraries: their sources travel in sources/ and into the ASan build
  set(_tree_sources)
  set(_tree_incs)
  set(_tree_libs)
  set(_ext_libs)
  set(_archive_sources)  # compiled from sources/ by an importer, linked as libraries here
  set(_archive_files)    # "<file>|<path in sources/>"
  foreach(_lib IN LISTS FMU_LINK_LIBRARIES)
    if(TARGET ${_lib})
      get_target_property(_imported ${_lib} IMPORTED)
    else()
      set(_imported TRUE)
    endif()
    if(_imported)
      list(APPEND _ext_libs ${_lib})
      if(_lib MATCHES "^SUNDIALS::" AND NOT _archive_sources)
        set(_archive_sources ${SUNDIALS_FMU_SOURCES})
        set(_archive_files ${SUNDIALS_FMU_FILES})
      elseif(TARGET ${_lib} AND NOT _lib MATCHES "^SUNDIALS::")
        message(FATAL_ERROR "add_fmu(${FMU_NAME}): ${_lib} has no sources for sources/")
      endif()
    else()
      list(APPEND _tree_libs ${_lib})
      get_target_property(_srcs ${_lib} SOURCES)
      get_target_property(_sdir ${_lib} SOURCE_DIR)
      foreach(_s IN LISTS _srcs)
        get_filename_component(_a "${_s}" ABSOLUTE BASE_DIR "${_sdir}")
        list(APPEND _tree_sources "${_a}")
        get_filename_component(_d "${_a}" DIRECTORY)
        list(APPEND _tree_incs "${_d}")
      endforeach()
    endif()
  endforeach()
  list(REMOVE_DUPLICATES _tree_incs)
  # a source both of an in-tree library and of the FMU (param_rows.c of the core) once
  list(REMOVE_ITEM _tree_sources ${_all_sources})
  foreach(_d IN LISTS _tree_incs)
    file(GLOB _h "${_d}/*.h")
    list(APPEND _all_headers ${_h})
  endforeach()
  foreach(_s IN LISTS _own_sources)
    get_filename_component(_d "${_s}" DIRECTORY)
    list(APPEND _incs "${_d}")
  endforeach()
  list(REMOVE_DUPLICATES _incs)
  list(REMOVE_DUPLICATES _all_headers)
  # the build-time writers' headers sit next to the glue but are no part of an FMU
  list(REMOVE_ITEM _all_headers "${FMU_COMMON_DIR}/md_writer.h" "${FMU_COMMON_DIR}/py_writer.h"
       "${FMU_COMMON_DIR}/generator.h")

  # sources/ is flat (one include directory); the names must not collide
  set(_flat)
  set(_source_names)
  foreach(_f IN LISTS _all_sources _tree_sources _archive_sources _all_headers)
    get_filename_component(_n "${_f}" NAME)
    list(APPEND _flat "${_f}|sources/${_n}")
    if(_n MATCHES "\\.c$")
      list(APPEND _source_names "${_n}")
    endif()
  endforeach()
  foreach(_x IN LISTS _archive_files)
    string(REGEX REPLACE "\\|" "|sources/" _x "${_x}")
    list(APPEND _flat "${_x}")
  endforeach()
  set(_seen)
  foreach(_x IN LISTS _flat)
    string(REGEX REPLACE "^.*\\|" "" _dst "${_x}")
    if(_dst IN_LIST _seen)
      message(FATAL_ERROR "add_fmu(${FMU_NAME}): two files would be ${_dst}")
    endif()
    list(APPEND _seen "${_dst}")
  endforeach()
  _fmu_write_source_list("${_list_c}" ${_source_names})

  set(_dll "")
  set(_dll_COMMANDS "")
  set(_dll_DEPENDS "")
  if(FMU_WIN64_ENABLED)
    set(_w_sundials "")
    if(_archive_sources)
      set(_w_sundials SUNDIALS)
    endif()
    fmu_win64_dll(${FMU_NAME} _dll ${_w_sundials} SOURCES ${_all_sources}
                  INCLUDE_DIRS ${FMU_COMMON_DIR} ${FMU_ROWS_DIR} ${FMI_HEADERS_DIR} ${_incs} ${_tree_incs}
                  LIBS ${_tree_libs})
  endif()

  set(_bin_dir "${CMAKE_BINARY_DIR}/fmu_bin/${FMU_NAME}")
  set(_variants "")
  if(FMU_ASAN_VARIANTS)
    set(_variants "asan")
  endif()
  foreach(_variant "" ${_variants})
    if(_variant STREQUAL "")
      set(_tgt ${FMU_NAME})
      set(_out "${FMU_OUTPUT_DIR}/${FMU_NAME}.fmu")
      set(_srcs ${_all_sources})
      set(_links ${FMU_LINK_LIBRARIES})
      set(_extra_c)
      set(_extra_l)
      set(_win_cmds ${_dll_COMMANDS})
      set(_win_deps ${_dll_DEPENDS})
    else()
      set(_tgt ${FMU_NAME}_asan)
      set(_out "${FMU_OUTPUT_DIR}/asan/${FMU_NAME}.fmu")
      set(_srcs ${_all_sources} ${_tree_sources})
      set(_links ${_ext_libs})
      set(_extra_c -fsanitize=address -fno-omit-frame-pointer -g -O1)
      set(_extra_l -fsanitize=address)
      set(_win_cmds)
      set(_win_deps)
    endif()
    add_library(${_tgt} MODULE ${_srcs})
    target_include_directories(${_tgt} PRIVATE ${FMU_COMMON_DIR} ${FMU_ROWS_DIR} ${FMI_HEADERS_DIR} ${_incs}
                               ${_tree_incs})
    target_compile_options(${_tgt} PRIVATE ${FMU_WARNINGS} ${_extra_c})
    target_link_libraries(${_tgt} PRIVATE ${_links} m)
    target_link_options(${_tgt} PRIVATE -Wl,--exclude-libs,ALL -Wl,-z,defs ${_extra_l})
    set_target_properties(${_tgt} PROPERTIES
      PREFIX "" OUTPUT_NAME ${FMU_NAME}
      LIBRARY_OUTPUT_DIRECTORY "${_bin_dir}/${_variant}"
      C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
      C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)

    # manifest of the FMU's files
    set(_m "${FMU_MODEL_DESCRIPTION}|modelDescription.xml\n")
    string(APPEND _m "$<TARGET_FILE:${_tgt}>|binaries/linux64/${FMU_NAME}.so\n")
    if(_dll AND _variant STREQUAL "")
      string(APPEND _m "${_dll}|binaries/win64/${FMU_NAME}.dll\n")
    endif()
    if(FMU_DOCUMENTATION)
      string(APPEND _m "${FMU_DOCUMENTATION}|documentation/index.html\n")
    else()
      set(_stub "${CMAKE_BINARY_DIR}/fmu_doc/${FMU_NAME}/index.html")
      file(WRITE "${_stub}" "<!DOCTYPE html><html><body><h1>${FMU_NAME}</h1></body></html>\n")
      string(APPEND _m "${_stub}|documentation/index.html\n")
    endif()
    foreach(_l IN LISTS FMU_LICENSES)
      get_filename_component(_ln "${_l}" NAME)
      string(APPEND _m "${_l}|documentation/licenses/${_ln}\n")
    endforeach()
    foreach(_x IN LISTS _flat)
      string(APPEND _m "${_x}\n")
    endforeach()
    set(_manifest "${CMAKE_BINARY_DIR}/fmu_doc/${FMU_NAME}/manifest${_variant}.txt")
    file(GENERATE OUTPUT "${_manifest}" CONTENT "${_m}")

    # the generated files too, so that a changed modelDescription.xml repackages the FMU:
    # their rule is copied into each variant's target, but DEPENDS names the target that
    # generates them, which make finishes first, so that the copies find them up to date
    set(_file_deps ${FMU_MODEL_DESCRIPTION} ${FMU_DOCUMENTATION})
    add_custom_command(OUTPUT "${_out}" ${_win_cmds}
      COMMAND "${CMAKE_COMMAND}" "-DMANIFEST=${_manifest}"
              "-DSTAGE=${CMAKE_BINARY_DIR}/fmu_stage/${FMU_NAME}${_variant}"
              "-DOUT=${_out}" -P "${FMU_CMAKE_DIR}/package_fmu.cmake"
      DEPENDS ${_tgt} "${_manifest}" ${_file_deps}
              ${FMU_LICENSES} ${_all_sources} ${_all_headers} ${_tree_sources} ${FMU_DEPENDS}
              ${_archive_sources} "${_list_c}" ${_win_deps}
              "${FMU_CMAKE_DIR}/package_fmu.cmake"
      COMMENT "Packaging ${_out}" VERBATIM)
    add_custom_target(${_tgt}_fmu ALL DEPENDS "${_out}")
  endforeach()
endfunction()
