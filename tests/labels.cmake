# Per-test properties: labels (`long` for the slow ones) and the checkers' _fail twins.
set_tests_properties(test_checker_fail PROPERTIES WILL_FAIL TRUE)
set_tests_properties(test_splitting_long_axes test_splitting_long_exact PROPERTIES LABELS "long")
set_tests_properties(test_brouwer PROPERTIES LABELS "long" TIMEOUT 900)
# The bench's error measures are unit-tested from their sources (apps/bench/*.c is otherwise
# compiled into the program only).
if(TARGET test_bench)
  target_sources(test_bench PRIVATE ${PROJECT_SOURCE_DIR}/apps/bench/metrics.c
                 ${PROJECT_SOURCE_DIR}/apps/bench/fused.c)
  target_include_directories(test_bench PRIVATE ${PROJECT_SOURCE_DIR}/apps/bench)
endif()
# `chetayev bench --smoke`: every method gives finite figures and its order's slope.
add_test(NAME bench_smoke COMMAND $<TARGET_FILE:chetayev_cli> bench --smoke
         --out ${CMAKE_CURRENT_BINARY_DIR}/bench-smoke)
set_tests_properties(bench_smoke PROPERTIES LABELS "bench")
include(${CMAKE_CURRENT_LIST_DIR}/hard/hard.cmake)
# Exported names carry the ch_ prefix.
add_test(NAME exported_names COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/exported_names.sh
         $<TARGET_FILE:chetayev_static>)
set_tests_properties(exported_names PROPERTIES LABELS unit)
# ... and the check can fail: a test program exports main.
add_test(NAME exported_names_fail COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/exported_names.sh
         $<TARGET_FILE:test_quaternion>)
set_tests_properties(exported_names_fail PROPERTIES WILL_FAIL TRUE LABELS unit)
