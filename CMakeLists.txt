cmake_minimum_required(VERSION 3.20)
project(flatflight VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLATFLIGHT_WERROR "Treat warnings as errors" OFF)
option(FLATFLIGHT_BUILD_TESTS "Build the tests" ON)
option(FLATFLIGHT_BUILD_BENCH "Build the benchmarks" ON)
option(FLATFLIGHT_BUILD_APPS "Build the command-line tool" ON)
option(FLATFLIGHT_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(FLATFLIGHT_BUILD_PYTHON "Build the Python module (pybind11, /usr/bin/python3)" ON)
option(FLATFLIGHT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
find_program(FLATFLIGHT_CCACHE ccache)
if(FLATFLIGHT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FLATFLIGHT_CCACHE})
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

set(FLATFLIGHT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 false positives on std::string concatenation (GCC PR105329).
  list(APPEND FLATFLIGHT_WARNINGS -Wno-restrict)
endif()
if(FLATFLIGHT_WERROR)
  list(APPEND FLATFLIGHT_WARNINGS -Werror)
endif()
if(FLATFLIGHT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(FLATFLIGHT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# One library; each module is a folder under src/ and include/flatflight/.
file(GLOB_RECURSE FLATFLIGHT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(flatflight ${FLATFLIGHT_SOURCES})
add_library(flatflight::flatflight ALIAS flatflight)
target_include_directories(flatflight PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(flatflight PUBLIC cxx_std_20)
target_link_libraries(flatflight PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_options(flatflight PRIVATE ${FLATFLIGHT_WARNINGS})
set_target_properties(flatflight PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME flatflight)
# The batched kernels (src/sim/batch_kernel.cpp): sqrt without errno and arithmetic that
# may be evaluated speculatively (no trapping), or GCC does not vectorise their loops; no
# floating-point contraction, so that every instruction set the kernels are dispatched to
# gives the same bits; with GCC, scheduling before register allocation, which spills less
# (docs/performance.md).
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/sim/batch_kernel.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off;\
$<$<CXX_COMPILER_ID:GNU>:-fschedule-insns>;$<$<CXX_COMPILER_ID:GNU>:-fsched-pressure>")
# The minimum-snap kernel's vector helpers are always inlined, so GCC's note that the ABI for
# passing 32-byte vectors changed in GCC 4.6 (-Wpsabi) concerns no call that exists.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/trajectory/min_derivative_standard.cpp
  PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>")

# Optional MPI component: sim::ShardSession splits a Monte Carlo study across ranks
# (mpirun -n K flatflight basin ...). On when MPI is found; the build works without it.
find_package(MPI COMPONENTS CXX QUIET)
include(CMakeDependentOption)
cmake_dependent_option(FLATFLIGHT_MPI "Shard Monte Carlo studies across MPI ranks" ON
  "MPI_CXX_FOUND" OFF)
if(FLATFLIGHT_MPI)
  target_link_libraries(flatflight PRIVATE MPI::MPI_CXX)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/sim/batch_shard.cpp PROPERTIES
    COMPILE_DEFINITIONS FLATFLIGHT_HAVE_MPI=1)
endif()

include(cmake/report.cmake)  # the report's bundle, embedded into the library

if(FLATFLIGHT_BUILD_APPS OR FLATFLIGHT_FUZZ)
  # The command line's parser (header-only; Debian's libcli11-dev).
  find_package(CLI11 2.1 CONFIG REQUIRED)
endif()
if(FLATFLIGHT_BUILD_APPS)
  file(GLOB FLATFLIGHT_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/flatflight/*.cpp)
  add_executable(flatflight_cli ${FLATFLIGHT_APP_SOURCES})
  set_target_properties(flatflight_cli PROPERTIES OUTPUT_NAME flatflight)
  target_link_libraries(flatflight_cli PRIVATE flatflight yaml-cpp nlohmann_json::nlohmann_json
    CLI11::CLI11)
  target_compile_options(flatflight_cli PRIVATE ${FLATFLIGHT_WARNINGS})
  target_compile_definitions(flatflight_cli PRIVATE FLATFLIGHT_VERSION="${PROJECT_VERSION}")
  install(TARGETS flatflight_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Install and package config: find_package(flatflight CONFIG REQUIRED) downstream.
include(CMakePackageConfigHelpers)
install(TARGETS flatflight EXPORT flatflightTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flatflight DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT flatflightTargets NAMESPACE flatflight:: FILE flatflightTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flatflight)
configure_package_config_file(cmake/flatflightConfig.cmake.in
  ${PROJECT_BINARY_DIR}/flatflightConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flatflight)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/flatflightConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/flatflightConfig.cmake
  ${PROJECT_BINARY_DIR}/flatflightConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flatflight)

if(FLATFLIGHT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLATFLIGHT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FLATFLIGHT_BUILD_PYTHON AND NOT FLATFLIGHT_SANITIZE AND NOT FLATFLIGHT_FUZZ)
  add_subdirectory(python)
endif()
if(FLATFLIGHT_FUZZ AND EXISTS ${PROJECT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
