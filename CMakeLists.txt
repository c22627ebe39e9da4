cmake_minimum_required(VERSION 3.25)
project(mortonplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MORTONPLAN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MORTONPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
set(MORTONPLAN_MORTON_IMPL "auto" CACHE STRING "Default Morton encoder of rrt-morton: auto (CPU detection), bmi2 or portable")
set_property(CACHE MORTONPLAN_MORTON_IMPL PROPERTY STRINGS auto bmi2 portable)
option(MORTONPLAN_WITH_OMPL "Build the OMPL peer planner (ompl-rrt) when OMPL is found" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Threads REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 REQUIRED)

set(MORTONPLAN_WARNINGS -Wall -Wextra -Wpedantic)

# One static library per area; `mortonplan` links them all. Areas:
#   core -> io, collision, nn, morton, memo -> planner -> eval -> apps
function(mortonplan_area name)
  cmake_parse_arguments(A "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT srcs)  # header-only area (or not written yet)
    add_library(mortonplan_${name} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(mortonplan_${name} STATIC ${srcs})
    target_compile_options(mortonplan_${name} PRIVATE ${MORTONPLAN_WARNINGS})
    set(scope PUBLIC)
  endif()
  add_library(mortonplan::${name} ALIAS mortonplan_${name})
  target_include_directories(mortonplan_${name} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(mortonplan_${name} ${scope} ${A_DEPS})
  set_target_properties(mortonplan_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  list(APPEND MORTONPLAN_AREA_TARGETS mortonplan_${name})
  set(MORTONPLAN_AREA_TARGETS ${MORTONPLAN_AREA_TARGETS} PARENT_SCOPE)
endfunction()

mortonplan_area(core)
mortonplan_area(io DEPS mortonplan_core pugixml::pugixml nlohmann_json::nlohmann_json)
mortonplan_area(collision DEPS mortonplan_core)
mortonplan_area(nn DEPS mortonplan_core nanoflann::nanoflann)
mortonplan_area(morton DEPS mortonplan_core)
mortonplan_area(memo DEPS mortonplan_core)
mortonplan_area(planner DEPS mortonplan_collision mortonplan_nn mortonplan_morton mortonplan_memo
  nlohmann_json::nlohmann_json)
mortonplan_area(eval DEPS mortonplan_planner mortonplan_io Threads::Threads)

target_compile_definitions(mortonplan_planner PRIVATE MORTONPLAN_MORTON_DEFAULT="${MORTONPLAN_MORTON_IMPL}")

# The OMPL peer planner lives in its own library so the core never depends on OMPL.
set(MORTONPLAN_HAVE_OMPL OFF)
if(MORTONPLAN_WITH_OMPL)
  find_package(ompl QUIET)
  if(ompl_FOUND OR OMPL_FOUND)
    set(MORTONPLAN_HAVE_OMPL ON)
  endif()
endif()
if(MORTONPLAN_HAVE_OMPL)
  add_library(mortonplan_ompl STATIC ${PROJECT_SOURCE_DIR}/src/peers/ompl_rrt.cpp)
  target_include_directories(mortonplan_ompl PRIVATE ${OMPL_INCLUDE_DIRS})
  # Debian's omplConfig lists boost/ode dev links that are not installed; libompl itself pulls
  # in its runtime dependencies, so link only it (the first entry).
  list(GET OMPL_LIBRARIES 0 MORTONPLAN_OMPL_LIBRARY)
  target_link_libraries(mortonplan_ompl PUBLIC mortonplan_planner PRIVATE ${MORTONPLAN_OMPL_LIBRARY})
  target_compile_definitions(mortonplan_planner PUBLIC MORTONPLAN_HAVE_OMPL=1)
  message(STATUS "mortonplan: OMPL ${OMPL_VERSION} found, building ompl-rrt")
endif()

add_library(mortonplan INTERFACE)
add_library(mortonplan::mortonplan ALIAS mortonplan)
target_link_libraries(mortonplan INTERFACE ${MORTONPLAN_AREA_TARGETS})

file(GLOB app_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/apps/*.cpp)
if(NOT app_srcs)
  set(app_srcs ${PROJECT_SOURCE_DIR}/src/apps/main.cpp)
endif()
add_executable(mortonplan_cli ${app_srcs})
target_link_libraries(mortonplan_cli PRIVATE mortonplan CLI11::CLI11)
if(MORTONPLAN_HAVE_OMPL)
  target_link_libraries(mortonplan_cli PRIVATE mortonplan_ompl)
endif()
target_compile_definitions(mortonplan_cli PRIVATE MORTONPLAN_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
  MORTONPLAN_INSTALLED_TOOLS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/mortonplan/tools")
target_compile_options(mortonplan_cli PRIVATE ${MORTONPLAN_WARNINGS})
set_target_properties(mortonplan_cli PROPERTIES OUTPUT_NAME mortonplan)

# ---- install + exported package -------------------------------------------------------------
install(DIRECTORY include/mortonplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${MORTONPLAN_AREA_TARGETS} mortonplan EXPORT mortonplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mortonplan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY tools/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mortonplan/tools)
install(EXPORT mortonplanTargets NAMESPACE mortonplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mortonplan)
configure_package_config_file(cmake/mortonplanConfig.cmake.in ${PROJECT_BINARY_DIR}/mortonplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mortonplan)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mortonplanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mortonplanConfig.cmake ${PROJECT_BINARY_DIR}/mortonplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mortonplan)

# ---- tests ------------------------------------------------------------------------------------
if(MORTONPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MORTONPLAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
