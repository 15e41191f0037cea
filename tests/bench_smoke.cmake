# Runs every raster_bench benchmark once (no benchmark is otherwise run by
# a test, so one that throws or reports an error would go unnoticed).
#   cmake -DBENCH=raster_bench -DOUT=file.json -P bench_smoke.cmake
# Fails on a non-zero exit (a throw aborts the process) and on any error a
# benchmark reports, but "ISA not available": a machine without AVX-512
# skips those.
foreach(var BENCH OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "bench_smoke.cmake: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE "${OUT}")
# min_time 0: one iteration each (google benchmark 1.7).
execute_process(COMMAND "${BENCH}" --benchmark_min_time=0 --benchmark_out=${OUT} --benchmark_out_format=json
  OUTPUT_QUIET RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${BENCH}: exit status ${status}")
endif()
file(READ "${OUT}" report)
string(JSON count LENGTH "${report}" benchmarks)
if(count EQUAL 0)
  message(FATAL_ERROR "${BENCH} ran no benchmark")
endif()
set(failed "")
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON error ERROR_VARIABLE missing GET "${report}" benchmarks ${i} error_message)
  if(NOT missing AND NOT error STREQUAL "ISA not available")
    string(JSON name GET "${report}" benchmarks ${i} name)
    string(APPEND failed "\n  ${name}: ${error}")
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "benchmarks that reported an error:${failed}")
endif()
message(STATUS "${count} benchmarks ran")
