# The Python package `flatflight`: the compiled extension flatflight._core (pybind11, one
# python/src/bind_<module>.cpp per library module) and the pure-Python layer
# (python/flatflight/), assembled into ${FLATFLIGHT_PYTHON_PACKAGE_DIR} so that the build
# tree is importable with PYTHONPATH=<build>/python. python/setup.py drives this same file
# for `pip install ./python`. Built against Debian's own interpreter (/usr/bin/python3)
# unless Python_EXECUTABLE says otherwise (setup.py passes the installing interpreter).
set(PYBIND11_FINDPYTHON ON)
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

set(FLATFLIGHT_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/flatflight CACHE PATH
    "Where the package is assembled (the extension and the pure-Python files)")

file(GLOB FLATFLIGHT_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (the hot loops are in the library, built without it;
# LTO of the bindings only slows the link and brings GCC 12 false positives).
pybind11_add_module(flatflight_python NO_EXTRAS ${FLATFLIGHT_PYTHON_SOURCES})
set_target_properties(flatflight_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${FLATFLIGHT_PYTHON_PACKAGE_DIR})
target_compile_definitions(flatflight_python PRIVATE FLATFLIGHT_VERSION="${PROJECT_VERSION}")
target_link_libraries(flatflight_python PRIVATE flatflight)
target_compile_options(flatflight_python PRIVATE ${FLATFLIGHT_WARNINGS} -Wno-shadow)

# The pure-Python files beside the extension, refreshed on every build.
file(GLOB FLATFLIGHT_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flatflight/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/flatflight/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/flatflight/py.typed)
add_custom_target(flatflight_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FLATFLIGHT_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${FLATFLIGHT_PYTHON_FILES} ${FLATFLIGHT_PYTHON_PACKAGE_DIR}
  COMMENT "Python package files -> ${FLATFLIGHT_PYTHON_PACKAGE_DIR}" VERBATIM)
add_dependencies(flatflight_python flatflight_python_files)

if(FLATFLIGHT_BUILD_TESTS)
  # pytest (Debian's python3-pytest). python_module: everything but the install test, which
  # builds the package with pip into a temporary venv (slow: a full library build through
  # ccache) and runs once, as python_install.
  set(FLATFLIGHT_PYTEST ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(FLATFLIGHT_PYTEST_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "FLATFLIGHT_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg")
  if(FLATFLIGHT_BUILD_APPS)
    list(APPEND FLATFLIGHT_PYTEST_ENV "FLATFLIGHT_CLI=$<TARGET_FILE:flatflight_cli>")
  endif()
  add_test(NAME python_module COMMAND ${FLATFLIGHT_PYTEST} -m "not install")
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "${FLATFLIGHT_PYTEST_ENV}" TIMEOUT 600)
  add_test(NAME python_install COMMAND ${FLATFLIGHT_PYTEST} -m install)
  set_tests_properties(python_install PROPERTIES ENVIRONMENT "${FLATFLIGHT_PYTEST_ENV}"
    TIMEOUT 1800 RUN_SERIAL ON)
endif()
