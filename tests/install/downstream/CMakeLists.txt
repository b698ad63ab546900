# A downstream project built against the installed tree: the README's C++ example,
# examples/cpp/main_job.cpp, compiled as it stands.
cmake_minimum_required(VERSION 3.20)
project(flatflight_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(flatflight CONFIG REQUIRED)
add_executable(downstream ${FLATFLIGHT_EXAMPLE})
target_link_libraries(downstream PRIVATE flatflight::flatflight)
