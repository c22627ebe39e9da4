# A downstream project that uses an installed mortonplan through its exported CMake package.
cmake_minimum_required(VERSION 3.25)
project(mortonplan_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mortonplan REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mortonplan::mortonplan)
