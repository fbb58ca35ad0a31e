# fmu_reference(NAME): after build/NAME.fmu is packaged, runs it over its default experiment
# (python -m contarm.cosim.fmu_reference, with fmpy) and adds the result to the FMU as
# documentation/reference.csv and documentation/reference.svg; the same files land in
# build/reference/. Reruns whenever the FMU is packaged again. Skipped, with a message,
# where Python has no fmpy or matplotlib (the FMU is then built without its reference).

find_package(Python3 COMPONENTS Interpreter)
set(FMU_REFERENCE_OK FALSE)
if(Python3_Interpreter_FOUND)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import fmpy, matplotlib, numpy"
                  RESULT_VARIABLE _ref_rc OUTPUT_QUIET ERROR_QUIET)
  if(_ref_rc EQUAL 0)
    set(FMU_REFERENCE_OK TRUE)
  endif()
endif()
if(NOT FMU_REFERENCE_OK)
  message(STATUS "no fmpy/matplotlib for ${Python3_EXECUTABLE}: the FMUs get no reference result")
endif()

function(fmu_reference NAME)
  if(NOT FMU_REFERENCE_OK)
    return()
  endif()
  set(_fmu "${FMU_OUTPUT_DIR}/${NAME}.fmu")
  set(_dir "${CMAKE_BINARY_DIR}/reference")
  set(_stamp "${_dir}/${NAME}.stamp")
  add_custom_command(OUTPUT "${_stamp}"
    COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${CMAKE_SOURCE_DIR}" MPLBACKEND=Agg
            "${Python3_EXECUTABLE}" -m contarm.cosim.fmu_reference "${_fmu}" "${_dir}" --into-fmu
    COMMAND "${CMAKE_COMMAND}" -E touch "${_stamp}"
    DEPENDS "${_fmu}" ${NAME}_fmu "${CMAKE_SOURCE_DIR}/contarm/cosim/fmu_reference.py"
    COMMENT "Reference result of ${NAME}.fmu's default experiment" VERBATIM)
  add_custom_target(${NAME}_reference ALL DEPENDS "${_stamp}")
endfunction()
