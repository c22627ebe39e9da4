find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per area: tests/<area>/*.cpp -> test_<area>, linking the area it tests and
# what the test itself needs (the include roots follow the links, see ../CMakeLists.txt).
#   VALGRIND <gtest patterns>  tests that run the CLI under valgrind: CTest label `valgrind` (by
#                              convention their names contain "UnderValgrind")
#   LONG <gtest patterns>      tests too slow for the sanitizer build: CTest label `long`
#   EXCLUDE <files>            sources of tests/<area>/ left out (what this build lacks)
#   PCH <headers>              precompiled beside GoogleTest's (MORTONPLAN_PCH): headers most of
#                              the area's test files include
# The sanitizer test preset (CMakePresets.json) leaves both labels out; docs/testing.md says why.
set(MORTONPLAN_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "shared CommonRoad data (optional)")
function(mortonplan_area_tests area)
  cmake_parse_arguments(A "" "" "DEPS;VALGRIND;LONG;EXCLUDE;PCH" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  foreach(f ${A_EXCLUDE})
    list(REMOVE_ITEM srcs ${CMAKE_CURRENT_SOURCE_DIR}/${area}/${f})
  endforeach()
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
  if(MORTONPLAN_PCH)
    target_precompile_headers(test_${area} PRIVATE <gtest/gtest.h> <gmock/gmock.h> ${A_PCH})
  endif()
  # Labelled tests are discovered apart (gtest filters) so that each group gets its label.
  set(labelled ${A_VALGRIND} ${A_LONG})
  set(rest)
  if(labelled)
    list(JOIN labelled ":" rest)
    set(rest TEST_FILTER "-${rest}")
  endif()
  gtest_discover_tests(test_${area} ${rest} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  foreach(label valgrind long)
    string(TOUPPER ${label} key)
    if(A_${key})
      list(JOIN A_${key} ":" filter)
      gtest_discover_tests(test_${area} TEST_FILTER ${filter} DISCOVERY_TIMEOUT 60
        PROPERTIES TIMEOUT 600 LABELS ${label})
    endif()
  endforeach()
endfunction()

mortonplan_area_tests(core DEPS mortonplan_core)
mortonplan_area_tests(io DEPS mortonplan_io)
mortonplan_area_tests(collision DEPS mortonplan_collision mortonplan_io)
mortonplan_area_tests(nn DEPS mortonplan_nn)
mortonplan_area_tests(morton DEPS mortonplan_morton)
mortonplan_area_tests(memo DEPS mortonplan_memo)
mortonplan_area_tests(planner DEPS mortonplan_planner mortonplan_io mortonplan_eval
  LONG MemoRobustness.NarrowTimeWindowGates)
mortonplan_area_tests(service DEPS mortonplan_service PCH <nlohmann/json.hpp>)
mortonplan_area_tests(eval DEPS mortonplan_eval PCH <nlohmann/json.hpp>
  VALGRIND *UnderValgrind*)
mortonplan_area_tests(apps DEPS mortonplan_io nlohmann_json::nlohmann_json PCH <nlohmann/json.hpp>)
if(MORTONPLAN_HAVE_OMPL)
  # test_ompl_strrt.cpp only where ompl-strrt is built (OMPL >= 1.6; Debian's 1.5.2 lacks it).
  set(peers_exclude)
  if(NOT MORTONPLAN_HAVE_OMPL_STRRT)
    set(peers_exclude test_ompl_strrt.cpp)
  endif()
  mortonplan_area_tests(peers DEPS mortonplan_ompl mortonplan_io EXCLUDE ${peers_exclude})
endif()
foreach(t test_apps test_eval)  # these run the CLI binary
  if(TARGET ${t})
    add_dependencies(${t} mortonplan_cli)
  endif()
endforeach()
if(TARGET test_apps)
  target_compile_definitions(test_apps PRIVATE MORTONPLAN_EXPECTED_VERSION="${PROJECT_VERSION}")
  if(MORTONPLAN_HAVE_OMPL)  # the CLI then has ompl-sst
    target_compile_definitions(test_apps PRIVATE MORTONPLAN_HAVE_OMPL_SST=1)
  endif()
endif()

# The stress sample (docs/reliability.md, "Stress"): `mortonplan stress` on a fixed seed, every
# planner and store; fails on an invalid or rejected path or an error. Its summary reports the
# deadline overruns, but no test asserts on them: they are wall-clock figures of a shared machine
# (docs/planners.md, "Time limits", says how they are measured). The sanitizer build runs fewer.
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(stress_runs 300)
else()
  set(stress_runs 2000)
endif()
set(stress_summary ${CMAKE_CURRENT_BINARY_DIR}/stress_sample.json)
add_test(NAME stress_sample COMMAND mortonplan_cli stress --runs ${stress_runs} --seed 1 --threads 2
  --summary ${stress_summary} --json ${CMAKE_CURRENT_BINARY_DIR}/stress_sample.jsonl
  --out ${CMAKE_CURRENT_BINARY_DIR}/stress_sample_scenarios)
set_tests_properties(stress_sample PROPERTIES LABELS stress TIMEOUT 600 FIXTURES_SETUP stress_sample)
# The installed package works for a downstream CMake project (built with this build's flags).
add_test(NAME install_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
  "${CMAKE_CXX_FLAGS}")
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)

# The Python module (docs/python.md): pytest on tests/python, against the module of this build and
# its CLI. Not in the sanitizer build (MORTONPLAN_PYTHON is off there: the interpreter is not
# instrumented).
if(MORTONPLAN_HAVE_PYTHON)
  add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -o console_output_style=classic
    ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MORTONPLAN_CLI=$<TARGET_FILE:mortonplan_cli>;MORTONPLAN_SHARED_DATA=${MORTONPLAN_SHARED_DATA};MORTONPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The Debian package (docs/packaging.md): cpack -G DEB, unpacked with dpkg -x into a scratch root,
# whose CLI runs `demo` and whose Python module imports and plans. Not in the sanitizer build.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME debian_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/packaging/run.sh ${PROJECT_BINARY_DIR}
    "${Python_EXECUTABLE}")
  set_tests_properties(debian_package PROPERTIES LABELS package TIMEOUT 900 RUN_SERIAL ON SKIP_RETURN_CODE 77)
endif()

# The layering: an include against the area arrows fails to compile, a permitted one compiles.
add_subdirectory(layering)

# scripts/check-format.sh fails on an unformatted file and passes on a formatted one.
add_test(NAME format_check_selftest COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format/selftest.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format_check_selftest PROPERTIES LABELS format SKIP_RETURN_CODE 77 TIMEOUT 120)
