# The Morton store as RTL (docs/hardware.md, "RTL"): hw/rtl/morton_store.sv, verified by a Verilator
# testbench (hw/tb) against the C++ model CamStore, one binary per configuration (Verilator fixes the
# parameters when it translates the design). Added by the top-level CMakeLists when Verilator >= 5 is
# found (Debian's verilator; scripts/setup.sh installs it) and MORTONPLAN_HW is on.
#
# Configurations (name: lines, entries per line, mask bits, collision mask bits, latency):
#   small   4 lines x 5 entries (a ring that is not a power of two), k = 18, shared collision cells,
#           latency 2 (evictions and full lines
#           every few instructions)
#   sep     8 x 8, k = 12, separate collision cells (k = 9), latency 3
#   l16     16 x 8 (a 1-KB store), k = 18, collision cells k = 6 (rrt-morton's default), latency 2
#   paper   512 x 8 (32 KB), k = 18, shared collision cells, latency 2: the paper's store and rules
#   ours    512 x 8 (32 KB), k = 18, collision cells k = 6, latency 2: the paper's store, our rules
# paper and ours are not built by default (a long compile); hw/scripts/nightly.sh builds and runs them.
set(MORTONPLAN_HW_CONFIGS
  "small 4 5 18 -1 2"
  "sep 8 8 12 9 3"
  "l16 16 8 18 6 2"
  "paper 512 8 18 -1 2"
  "ours 512 8 18 6 2")

# Sets name, lines, entries, mask, colmask and latency from one entry of MORTONPLAN_HW_CONFIGS.
macro(mortonplan_hw_config cfg)
  separate_arguments(_hw_fields UNIX_COMMAND "${cfg}")
  list(GET _hw_fields 0 name)
  list(GET _hw_fields 1 lines)
  list(GET _hw_fields 2 entries)
  list(GET _hw_fields 3 mask)
  list(GET _hw_fields 4 colmask)
  list(GET _hw_fields 5 latency)
endmacro()

foreach(cfg ${MORTONPLAN_HW_CONFIGS})
  mortonplan_hw_config("${cfg}")
  set(tb tb_morton_store_${name})
  if(name MATCHES "^(paper|ours)$")
    add_executable(${tb} EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/tb/tb_morton_store.cpp)
  else()
    add_executable(${tb} ${CMAKE_CURRENT_SOURCE_DIR}/tb/tb_morton_store.cpp)
  endif()
  target_compile_definitions(${tb} PRIVATE TB_LINES=${lines} TB_ENTRIES=${entries} TB_MASK_BITS=${mask}
    TB_COL_MASK_BITS=${colmask} TB_LATENCY=${latency})
  target_link_libraries(${tb} PRIVATE mortonplan_memo)
  verilate(${tb} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/rtl/morton_store.sv PREFIX Vmorton_store
    VERILATOR_ARGS -Wall --assert -GLINES=${lines} -GENTRIES=${entries} -GMASK_BITS=${mask}
    -GCOL_MASK_BITS=${colmask} -GLATENCY=${latency})
endforeach()

if(MORTONPLAN_BUILD_TESTS)
  # verilator --lint-only -Wall over the design, in every configuration.
  foreach(cfg ${MORTONPLAN_HW_CONFIGS})
    mortonplan_hw_config("${cfg}")
    add_test(NAME hw_lint_${name} COMMAND ${MORTONPLAN_VERILATOR} --lint-only -Wall -GLINES=${lines} -GENTRIES=${entries}
      -GMASK_BITS=${mask} -GCOL_MASK_BITS=${colmask} -GLATENCY=${latency} ${CMAKE_CURRENT_SOURCE_DIR}/rtl/morton_store.sv)
    set_tests_properties(hw_lint_${name} PROPERTIES LABELS hw TIMEOUT 120)
  endforeach()
  # Random co-simulation against the model: back to back, serial (the model's cycle count) and with
  # the response side stalling.
  foreach(name small sep l16)
    add_test(NAME hw_random_${name} COMMAND tb_morton_store_${name} --random 300000 --seed 1)
    add_test(NAME hw_random_${name}_serial COMMAND tb_morton_store_${name} --random 100000 --seed 2 --serial)
    add_test(NAME hw_random_${name}_stall COMMAND tb_morton_store_${name} --random 100000 --seed 3 --stall 0.3)
    set_tests_properties(hw_random_${name} hw_random_${name}_serial hw_random_${name}_stall PROPERTIES
      LABELS hw TIMEOUT 300)
  endforeach()
  # Traces of real planner runs (rrt-morton --store cam with the configuration's store), replayed.
  # Each spec: "TB|rrt-morton flags that give the testbench's configuration".
  add_test(NAME hw_planner_traces COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/replay-traces.sh
    $<TARGET_FILE:mortonplan_cli> ${CMAKE_CURRENT_BINARY_DIR}/traces 3
    "$<TARGET_FILE:tb_morton_store_small>|--store-capacity 160 --store-entries 5 --mask-bits 18 --col-mask-bits -1 --cam-latency 2"
    "$<TARGET_FILE:tb_morton_store_sep>|--store-capacity 512 --store-entries 8 --mask-bits 12 --col-mask-bits 9 --cam-latency 3"
    "$<TARGET_FILE:tb_morton_store_l16>|--store-capacity 1024 --store-entries 8 --mask-bits 18 --col-mask-bits 6 --cam-latency 2")
  set_tests_properties(hw_planner_traces PROPERTIES LABELS hw TIMEOUT 600)
  # ... and the comparison can fail: a trace with one changed answer is refused.
  add_test(NAME hw_mutant_traces COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/mutant-trace.sh
    $<TARGET_FILE:mortonplan_cli> $<TARGET_FILE:tb_morton_store_l16> ${CMAKE_CURRENT_BINARY_DIR}/mutant
    "--store-capacity 1024 --store-entries 8 --mask-bits 18 --col-mask-bits 6 --cam-latency 2")
  set_tests_properties(hw_mutant_traces PROPERTIES LABELS hw TIMEOUT 120)
endif()
