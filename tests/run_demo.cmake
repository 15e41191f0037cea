# Runs one demo into a fresh folder and checks the pictures it must write.
#   cmake -DDEMO=exe -DCHECK=check_png -DOUT=dir -DARGS=a,b -DEXPECT=f1,f2
#         -DMIN_COLORS=N -P run_demo.cmake
# ARGS and EXPECT are comma-separated (a semicolon would split the test's
# command line); EXPECT paths are relative to OUT.
foreach(var DEMO CHECK OUT EXPECT MIN_COLORS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_demo.cmake: -D${var}=... is required")
  endif()
endforeach()
string(REPLACE "," ";" args "${ARGS}")
string(REPLACE "," ";" expect "${EXPECT}")

file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${DEMO}" "${OUT}" ${args} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${DEMO} ${OUT} ${args}: exit status ${status}")
endif()

set(files)
foreach(name IN LISTS expect)
  list(APPEND files "${OUT}/${name}")
endforeach()
execute_process(COMMAND "${CHECK}" --min-colors ${MIN_COLORS} ${files} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the pictures of ${DEMO} failed the check (above)")
endif()
