# Builds one layer probe (tests/layers/CMakeLists.txt) and checks the outcome:
#   EXPECT=allowed   the build succeeds;
#   EXPECT=forbidden the build fails, and the compiler says that HEADER is not found (a failure
#                    for any other reason fails the test too).
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${TARGET}
  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(log "${out}${err}")
string(REPLACE "." "\\." header_regex "${HEADER}")
if(EXPECT STREQUAL "allowed")
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${TARGET} should compile (its layer may include ${HEADER}):\n${log}")
  endif()
  message(STATUS "${TARGET}: compiles, as it should")
elseif(EXPECT STREQUAL "forbidden")
  if(result EQUAL 0)
    message(FATAL_ERROR "${TARGET} compiled, but its layer must not see ${HEADER}")
  endif()
  if(NOT log MATCHES "${header_regex}(: No such file or directory|' file not found)")
    message(FATAL_ERROR "${TARGET} failed, but not for want of ${HEADER}:\n${log}")
  endif()
  message(STATUS "${TARGET}: ${HEADER} not found, as it should be")
else()
  message(FATAL_ERROR "EXPECT must be allowed or forbidden, not '${EXPECT}'")
endif()
