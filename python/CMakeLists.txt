# The Python module `flatflight`, built against Debian's own interpreter (/usr/bin/python3)
# and pybind11. Tests: python/tests, run with that interpreter by ctest.
set(PYBIND11_FINDPYTHON ON)
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(flatflight_python flatflight_module.cpp)
set_target_properties(flatflight_python PROPERTIES OUTPUT_NAME flatflight
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(flatflight_python PRIVATE flatflight)
target_compile_options(flatflight_python PRIVATE ${FLATFLIGHT_WARNINGS} -Wno-shadow)
if(FLATFLIGHT_BUILD_TESTS)
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FLATFLIGHT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300)
endif()
