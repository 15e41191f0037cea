# Run by ctest (tests/CMakeLists.txt) on the SIMD backends' object files:
# every weak (COMDAT) function such a file defines must be in its own
# isa_<name> namespace or be a template at its own lane width (<4>, <8>,
# <16>). Anything else is an inline function the linker may merge with the
# copy another translation unit compiled for a lower ISA, so that code built
# with -mavx512f would run on the scalar path. Weak objects (nm's V: inline
# constants, clang's typeinfo of function types for -fsanitize=function,
# exception tables' DW.ref.* pointers) hold data, the same in every
# translation unit, and no instructions. Arguments: -DNM=<nm>
# -DOBJECTS=<object files separated by |>.
string(REPLACE "|" ";" objects "${OBJECTS}")
set(checked 0)
foreach(object IN LISTS objects)
  if(object MATCHES "isa/(sse4|avx2|avx512)\\.cpp\\.o$")
    set(isa ${CMAKE_MATCH_1})
    set(width_sse4 4)
    set(width_avx2 8)
    set(width_avx512 16)
    set(width ${width_${isa}})
    execute_process(COMMAND ${NM} -C --defined-only ${object} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${NM} failed on ${object}")
    endif()
    string(REPLACE "\n" ";" lines "${symbols}")
    foreach(line IN LISTS lines)
      if(line MATCHES "^[0-9a-f]+ W (.*)$")
        set(symbol "${CMAKE_MATCH_1}")
        string(FIND "${symbol}" "isa_${isa}::" in_namespace)
        string(FIND "${symbol}" "<${width}>" at_width)
        if(in_namespace EQUAL -1 AND at_width EQUAL -1)
          message(SEND_ERROR "${object}: weak symbol shared with other ISAs: ${symbol}")
        endif()
      endif()
    endforeach()
    math(EXPR checked "${checked} + 1")
  endif()
endforeach()
if(NOT checked EQUAL 3)
  message(FATAL_ERROR "expected the 3 SIMD backend objects, found ${checked}")
endif()
message(STATUS "${checked} SIMD backend objects define no weak symbol shared across ISAs")
