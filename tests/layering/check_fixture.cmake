# Runs scripts/check_layering.cmake on a fixture tree and checks both its exit
# status and its output, which CTest's own properties cannot do together
# (PASS_REGULAR_EXPRESSION ignores the exit code, and WILL_FAIL inverts the
# regex result).
#
#   cmake -DCHECKER=<check_layering.cmake> -DFIXTURE=<dir> -DEXPECT=fail|pass
#         -P check_fixture.cmake
#
# Every line of <dir>/expected_output.txt must appear verbatim in the
# checker's output; EXPECT says whether it must exit non-zero or zero.
cmake_minimum_required(VERSION 3.18)

foreach(var CHECKER FIXTURE EXPECT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "check_fixture: -D${var}=... is required")
  endif()
endforeach()
if(NOT EXPECT MATCHES "^(fail|pass)$")
  message(FATAL_ERROR "check_fixture: EXPECT must be fail or pass, not ${EXPECT}")
endif()
set(expected_file "${FIXTURE}/expected_output.txt")
if(NOT EXISTS "${expected_file}")
  message(FATAL_ERROR "check_fixture: missing ${expected_file}")
endif()
file(STRINGS "${expected_file}" expected_lines)
if(NOT expected_lines)
  message(FATAL_ERROR "check_fixture: ${expected_file} is empty")
endif()

execute_process(
  COMMAND "${CMAKE_COMMAND}" "-DROOT=${FIXTURE}" -P "${CHECKER}"
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE out)
message(NOTICE "--- checker output (exit ${rc}) ---\n${out}--- end ---")

set(problems "")
if(NOT rc MATCHES "^[0-9]+$")
  list(APPEND problems "checker did not run: ${rc}")
elseif(EXPECT STREQUAL "fail" AND rc EQUAL 0)
  list(APPEND problems "checker exited 0, expected a failure")
elseif(EXPECT STREQUAL "pass" AND NOT rc EQUAL 0)
  list(APPEND problems "checker exited ${rc}, expected 0")
endif()
foreach(line IN LISTS expected_lines)
  string(FIND "${out}" "${line}" at)
  if(at EQUAL -1)
    list(APPEND problems "missing from the output: ${line}")
  endif()
endforeach()

if(problems)
  list(JOIN problems "\n" text)
  message(FATAL_ERROR "${text}")
endif()
list(LENGTH expected_lines n)
message(NOTICE "check_fixture: exit status and all ${n} expected lines as required (${EXPECT})")
