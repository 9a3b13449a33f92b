# Per-test properties: labels (`long` for the slow ones) and the checkers' _fail twins.
# Negative controls pass only when they fail for their reason (expect_failure.cmake): an exit
# status and the messages of that failure, never a crash or a setup error.
add_test(NAME test_checker_fail COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:test_checker_fail>
         -DEXIT=1 "-DMATCH=order fit observed_order\\(&ch_method_rk4\\) = [0-9.]+, claimed 4;\
observed order observed_order\\(&impostor\\) = [0-9.]+ is outside \\[4 - 0.3, 4 \\+ 0.5\\];\
FAILED  \\] third_order_tableau_claimed_fourth"
         -P ${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake)
set_tests_properties(test_checker_fail PROPERTIES LABELS unit)
set_tests_properties(test_splitting_long_axes test_splitting_long_exact PROPERTIES LABELS "long")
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
add_test(NAME exported_names_fail COMMAND ${CMAKE_COMMAND} -DPROGRAM=bash
         "-DARGS=${CMAKE_CURRENT_LIST_DIR}/exported_names.sh;$<TARGET_FILE:test_quaternion>"
         -DEXIT=1 "-DMATCH=exported without the ch_ prefix:;\n  main\n"
         -P ${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake)
set_tests_properties(exported_names_fail PROPERTIES LABELS unit)
# Mutation testing (tests/mutate, docs/mutation.md): every mutation of tests/mutations.json must
# be caught; it builds a copy of the tree, so it runs with the long tests (10-20 min on 2 cores).
find_program(CH_PYTHON3 python3)
if(CH_PYTHON3)
  add_test(NAME mutation COMMAND ${CH_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/mutate
           --work ${CMAKE_CURRENT_BINARY_DIR}/mutate)
  set_tests_properties(mutation PROPERTIES LABELS long TIMEOUT 3600)
endif()
