find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per area: tests/<area>/*.cpp -> test_<area>.
set(MORTONPLAN_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "shared CommonRoad data (optional)")
function(mortonplan_area_tests area)
  cmake_parse_arguments(A "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${area} ${srcs})
  target_link_libraries(test_${area} PRIVATE ${A_DEPS} GTest::gmock GTest::gtest GTest::gtest_main)
  target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${area} PRIVATE
    MORTONPLAN_SHARED_DATA="${MORTONPLAN_SHARED_DATA}"
    MORTONPLAN_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
    MORTONPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MORTONPLAN_CLI="$<TARGET_FILE:mortonplan_cli>")
  target_compile_options(test_${area} PRIVATE ${MORTONPLAN_WARNINGS})
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

mortonplan_area_tests(core DEPS mortonplan_core)
mortonplan_area_tests(io DEPS mortonplan_io)
mortonplan_area_tests(collision DEPS mortonplan_collision mortonplan_io)
mortonplan_area_tests(nn DEPS mortonplan_nn)
mortonplan_area_tests(morton DEPS mortonplan_morton)
mortonplan_area_tests(memo DEPS mortonplan_memo)
mortonplan_area_tests(planner DEPS mortonplan_planner mortonplan_io)
mortonplan_area_tests(eval DEPS mortonplan_eval)
mortonplan_area_tests(apps DEPS mortonplan_io nlohmann_json::nlohmann_json)
if(MORTONPLAN_HAVE_OMPL)
  mortonplan_area_tests(peers DEPS mortonplan_ompl mortonplan_io)
endif()
foreach(t test_apps test_eval)  # these run the CLI binary
  if(TARGET ${t})
    add_dependencies(${t} mortonplan_cli)
  endif()
endforeach()

# The installed package works for a downstream CMake project.
add_test(NAME install_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)
