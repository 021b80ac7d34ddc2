# cmake -DCOMMAND="prog;args" -DEXPECT=regex -P expect_failure.cmake
# Passes when the command exits non-zero AND its output matches EXPECT.
# (tests/CMakeLists.txt includes every tests/demo/*.cmake: do nothing when included.)
if(NOT CMAKE_SCRIPT_MODE_FILE)
  return()
endif()
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(result EQUAL 0)
  message(FATAL_ERROR "expected a non-zero exit, got 0")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT}")
  message(FATAL_ERROR "output does not match '${EXPECT}'")
endif()
