# libFuzzer targets (clang only): configured by the top level with -DFLATFLIGHT_FUZZ=ON, which
# also compiles the library with -fsanitize=fuzzer-no-link,address,undefined.
# scripts/fuzz-smoke builds and runs all of them over fuzz/corpus/<target>/ (docs/fuzzing.md).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FLATFLIGHT_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
endif()

set(FLATFLIGHT_FUZZ_TARGETS
  fuzz_waypoints_yaml
  fuzz_waypoints_csv
  fuzz_trajectory_json
  fuzz_crazyflie_csv
  fuzz_samples_csv
  fuzz_min_derivative
  fuzz_vehicle
  fuzz_scenario_file
  fuzz_fly
  fuzz_args)

foreach(target ${FLATFLIGHT_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE flatflight)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${FLATFLIGHT_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
target_link_libraries(fuzz_scenario_file PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(fuzz_fly PRIVATE nlohmann_json::nlohmann_json)
# The CLI's argument parser is not part of the library: compile it in directly.
target_sources(fuzz_args PRIVATE ${PROJECT_SOURCE_DIR}/apps/flatflight/args.cpp)
target_include_directories(fuzz_args PRIVATE ${PROJECT_SOURCE_DIR}/apps/flatflight)
target_link_libraries(fuzz_args PRIVATE CLI11::CLI11)

add_custom_target(fuzz_all DEPENDS ${FLATFLIGHT_FUZZ_TARGETS})
