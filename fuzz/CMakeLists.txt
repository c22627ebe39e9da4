# libFuzzer targets (docs/reliability.md, "Fuzzing"). Added by the top-level CMakeLists only when
# MORTONPLAN_FUZZ is on and the compiler is clang (the asan preset, CI's sanitizer build: clang-15
# with ASan + UBSan, the libraries instrumented for coverage, see ../CMakeLists.txt). Each fuzz_<name> is linked with
# -fsanitize=fuzzer (libFuzzer's main).
#
# CTest: fuzz_corpus (fixture) writes the seed corpus into <build>/fuzz/seeds with make-corpus.sh;
# each fuzz_<name>_run then runs its target for MORTONPLAN_FUZZ_SECONDS (label `fuzz`), its corpus
# and any crash inputs in <build>/fuzz/ctest/<name>/ (run.sh). A finding fails the test.
set(MORTONPLAN_FUZZ_SECONDS 40 CACHE STRING "seconds each fuzz target runs as a CTest test (label fuzz)")

set(fuzz_targets commonroad result_json params plan solution solution_trip)
foreach(name ${fuzz_targets})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE mortonplan_eval)
  if(MORTONPLAN_HAVE_OMPL AND name MATCHES "^(params|plan|solution_trip)$")
    target_link_libraries(fuzz_${name} PRIVATE mortonplan_ompl)
  endif()
  target_compile_options(fuzz_${name} PRIVATE ${MORTONPLAN_WARNINGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_all DEPENDS fuzz_commonroad fuzz_result_json fuzz_params fuzz_plan fuzz_solution fuzz_solution_trip
  mortonplan_cli)

# The dictionary of each target (run.sh's DICT): CommonRoad's element and attribute names for the
# XML readers, the result file's keys for the JSON reader; the parameter seeds carry the names.
set(dict_commonroad ${CMAKE_CURRENT_SOURCE_DIR}/commonroad.dict)
set(dict_plan ${CMAKE_CURRENT_SOURCE_DIR}/commonroad.dict)
set(dict_result_json ${CMAKE_CURRENT_SOURCE_DIR}/result_json.dict)
set(dict_params "")
set(dict_solution ${CMAKE_CURRENT_SOURCE_DIR}/solution.dict)
set(dict_solution_trip ${CMAKE_CURRENT_SOURCE_DIR}/commonroad.dict)

if(MORTONPLAN_BUILD_TESTS)
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
  add_test(NAME fuzz_corpus COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make-corpus.sh $<TARGET_FILE:mortonplan_cli>
    $<TARGET_FILE:fuzz_params> ${PROJECT_SOURCE_DIR} ${seeds} ${MORTONPLAN_SHARED_DATA})
  set_tests_properties(fuzz_corpus PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz TIMEOUT 300)
  foreach(name ${fuzz_targets})
    add_test(NAME fuzz_${name}_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:fuzz_${name}>
      ${seeds}/${name} ${CMAKE_CURRENT_BINARY_DIR}/ctest/${name} ${MORTONPLAN_FUZZ_SECONDS} "${dict_${name}}")
    math(EXPR limit "${MORTONPLAN_FUZZ_SECONDS} + 180")
    # COST: started before the short tests (CTest runs costly tests first), so that on a clean build
    # directory they share the job slots with the rest instead of running last, two at a time.
    set_tests_properties(fuzz_${name}_run PROPERTIES FIXTURES_REQUIRED fuzz_seeds LABELS fuzz TIMEOUT ${limit}
      COST ${MORTONPLAN_FUZZ_SECONDS})
  endforeach()
endif()
