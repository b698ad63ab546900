# Installs the built tree into a scratch prefix, then configures, builds and runs a
# downstream project that uses find_package(flatflight CONFIG REQUIRED) to build the README's
# C++ example (examples/cpp/main_job.cpp) and run it: plan, check, fly, write the outputs.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${WORK_DIR}/prefix
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/downstream
  -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
  -DFLATFLIGHT_EXAMPLE=${SOURCE_DIR}/examples/cpp/main_job.cpp
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "downstream configure failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "downstream build failed: ${rc}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/downstream WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "downstream printed: ${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "downstream program failed: ${rc}")
endif()
foreach(name trajectory.json log.csv summary.json)
  if(NOT EXISTS ${WORK_DIR}/flight-out/${name})
    message(FATAL_ERROR "the example did not write flight-out/${name}")
  endif()
endforeach()
