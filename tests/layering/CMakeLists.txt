# Layering tests (CTest label `layering`): each compiles, syntax only, a file with the include
# directories that the build gives a target (its own include root plus those of what it links)
# and checks that a forbidden include is not found and a permitted one is.
#   mortonplan_include_check(NAME TARGET <target> EXPECT pass|fail HEADERS <header>...)
function(mortonplan_include_check name)
  cmake_parse_arguments(A "" "TARGET;EXPECT" "HEADERS" ${ARGN})
  if(NOT TARGET ${A_TARGET})
    return()
  endif()
  list(JOIN A_HEADERS "|" headers)
  list(JOIN CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES "|" implicit)
  add_test(NAME layering.${name}
    COMMAND ${CMAKE_COMMAND}
      -DCXX=${CMAKE_CXX_COMPILER}
      "-DIMPLICIT=${implicit}"
      "-DINCLUDES=$<JOIN:$<TARGET_PROPERTY:${A_TARGET},INCLUDE_DIRECTORIES>,|>"
      "-DHEADERS=${headers}" -DEXPECT=${A_EXPECT} -DNAME=${name}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_include.cmake)
  set_tests_properties(layering.${name} PROPERTIES LABELS layering TIMEOUT 120)
endfunction()

# Forbidden: each against an arrow of ../../CMakeLists.txt.
mortonplan_include_check(morton_cannot_include_core TARGET mortonplan_morton EXPECT fail
  HEADERS mortonplan/core/state.hpp)
mortonplan_include_check(core_cannot_include_io TARGET mortonplan_core EXPECT fail
  HEADERS mortonplan/io/synthetic.hpp)
mortonplan_include_check(memo_cannot_include_planner TARGET mortonplan_memo EXPECT fail
  HEADERS mortonplan/planner/planner.hpp)
mortonplan_include_check(nn_cannot_include_memo TARGET mortonplan_nn EXPECT fail
  HEADERS mortonplan/memo/memo_store.hpp)
mortonplan_include_check(collision_cannot_include_planner TARGET mortonplan_collision EXPECT fail
  HEADERS mortonplan/planner/planner.hpp)
mortonplan_include_check(io_cannot_include_collision TARGET mortonplan_io EXPECT fail
  HEADERS mortonplan/collision/collision_world.hpp)
mortonplan_include_check(planner_cannot_include_io TARGET mortonplan_planner EXPECT fail
  HEADERS mortonplan/io/synthetic.hpp)
mortonplan_include_check(planner_cannot_include_eval TARGET mortonplan_planner EXPECT fail
  HEADERS mortonplan/eval/bench_runner.hpp)
mortonplan_include_check(eval_cannot_include_peers TARGET mortonplan_eval EXPECT fail
  HEADERS mortonplan/peers/ompl_rrt.hpp)
mortonplan_include_check(service_cannot_include_eval TARGET mortonplan_service EXPECT fail
  HEADERS mortonplan/eval/bench_runner.hpp)
mortonplan_include_check(planner_cannot_include_service TARGET mortonplan_planner EXPECT fail
  HEADERS mortonplan/service/run_config.hpp)
mortonplan_include_check(test_memo_cannot_include_planner TARGET test_memo EXPECT fail
  HEADERS mortonplan/planner/planner.hpp)

# Permitted: along the arrows, and the generated version header from core.
mortonplan_include_check(memo_can_include_morton TARGET mortonplan_memo EXPECT pass
  HEADERS mortonplan/morton/morton_code.hpp mortonplan/core/error.hpp)
mortonplan_include_check(core_can_include_version TARGET mortonplan_core EXPECT pass
  HEADERS mortonplan/version.hpp)
mortonplan_include_check(cli_can_include_eval TARGET mortonplan_cli EXPECT pass
  HEADERS mortonplan/service/run_config.hpp mortonplan/io/synthetic.hpp mortonplan/memo/memo_store.hpp)
if(TARGET mortonplan_ompl)
  mortonplan_include_check(cli_can_include_peers TARGET mortonplan_cli EXPECT pass
    HEADERS mortonplan/peers/ompl_rrt.hpp)
endif()

# Every header of an area compiles with that area's include directories: no header reaches
# outside what its area links.
foreach(area core morton io collision nn memo planner service eval)
  mortonplan_include_check(${area}_headers_stay_in_layer TARGET mortonplan_${area} EXPECT pass
    HEADERS mortonplan/${area}/*.hpp)
endforeach()
if(TARGET mortonplan_ompl)
  mortonplan_include_check(peers_headers_stay_in_layer TARGET mortonplan_ompl EXPECT pass
    HEADERS mortonplan/peers/*.hpp)
endif()
