# The deadline check of the stress sample: reads the sample's --summary JSON and fails when a run
# that ran to its time limit overran it by more than MAX_OVERRUN_MS. Run as
#   cmake -DSUMMARY=FILE -DMAX_OVERRUN_MS=5 [-DSKIP=reason] -P check_stress_deadline.cmake
# SKIP (the sanitizer build, whose timings say nothing about the Release planners) prints a line
# the test's SKIP_REGULAR_EXPRESSION matches.
if(SKIP)
  message("SKIPPED: ${SKIP}")
  return()
endif()
if(NOT EXISTS "${SUMMARY}")
  message(FATAL_ERROR "stress deadline check: ${SUMMARY} not found (the stress_sample test writes it)")
endif()
file(READ "${SUMMARY}" doc)
string(JSON runs ERROR_VARIABLE err GET "${doc}" total runs)
if(err)
  message(FATAL_ERROR "stress deadline check: ${SUMMARY}: no total.runs (${err}); did stress_sample finish?")
endif()
string(JSON at_limit GET "${doc}" total at_limit)
string(JSON worst GET "${doc}" total worst_overrun_ms)
message("stress sample: ${runs} runs, ${at_limit} ran to their time limit, worst overrun ${worst} ms "
  "(allowed ${MAX_OVERRUN_MS} ms)")
string(JSON planners GET "${doc}" planners)
string(JSON count LENGTH "${planners}")
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON name MEMBER "${planners}" ${i})
  string(JSON n GET "${planners}" ${name} at_limit)
  string(JSON w GET "${planners}" ${name} worst_overrun_ms)
  message("  ${name}: ${n} at the limit, worst overrun ${w} ms")
endforeach()
if(worst GREATER MAX_OVERRUN_MS)
  message(FATAL_ERROR "stress deadline check FAILED: worst overrun ${worst} ms > ${MAX_OVERRUN_MS} ms")
endif()
message("stress deadline check passed")
