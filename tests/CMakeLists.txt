find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module: tests/<module>/*.cpp -> test_<module>.
file(GLOB FLATFLIGHT_TEST_MODULES LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(module ${FLATFLIGHT_TEST_MODULES})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${module} AND NOT module STREQUAL "install"
     AND NOT module STREQUAL "data")
    file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
    if(module_sources)
      add_executable(test_${module} ${module_sources})
      target_link_libraries(test_${module} PRIVATE flatflight GTest::gtest GTest::gtest_main
        yaml-cpp nlohmann_json::nlohmann_json)
      target_compile_options(test_${module} PRIVATE ${FLATFLIGHT_WARNINGS})
      target_compile_definitions(test_${module} PRIVATE
        FLATFLIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        FLATFLIGHT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
        FLATFLIGHT_CLI="$<$<TARGET_EXISTS:flatflight_cli>:$<TARGET_FILE:flatflight_cli>>")
      if(TARGET flatflight_cli)
        add_dependencies(test_${module} flatflight_cli)
      endif()
      gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

include(${CMAKE_CURRENT_SOURCE_DIR}/report/browser_tests.cmake)  # the report in Chromium

# A downstream project built against the installed tree (find_package(flatflight CONFIG)).
add_test(NAME install_downstream
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/install_test
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install_downstream PROPERTIES TIMEOUT 900)
