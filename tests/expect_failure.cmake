# cmake -DPROGRAM=prog "-DARGS=a;b" -DEXIT=n "-DMATCH=re1;re2" -P expect_failure.cmake
# A negative control (a `_fail` twin, docs/design.md sec. 6.4) passes only when PROGRAM fails
# for the reason it is there for: it exits with exactly EXIT (a cmocka program: the number of
# failed tests; a crash or a signal never gives it) and its output matches every regular
# expression in MATCH. Under WILL_FAIL, with or without FAIL_REGULAR_EXPRESSION, CTest passes
# any non-zero exit, e.g. a setup error printing nothing expected (checked with CTest 3.25).
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${PROGRAM} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE out)
message("${out}")
if(NOT rc STREQUAL "${EXIT}")
  message(FATAL_ERROR "expected exit status ${EXIT} (the failure this control is for), got ${rc}")
endif()
foreach(re IN LISTS MATCH)
  if(NOT out MATCHES "${re}")
    message(FATAL_ERROR "the expected failure did not happen: no output matches '${re}'")
  endif()
endforeach()
message("negative control failed as expected (exit ${rc})")
