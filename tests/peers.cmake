# CI cannot pass without the bench's peers (issue 15): .ci/run installs GSL and SUNDIALS and sets
# CHETAYEV_REQUIRE_PEERS=1; then bench_peers fails unless the program holding the bench
# (whichever target compiles apps/bench/peers.c: found by its sources, not by its name, so the
# bench may move to an executable of its own) was compiled with CH_HAVE_GSL and
# CH_HAVE_SUNDIALS. Without the variable it reports what was built and passes.
get_property(ch_targets DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY BUILDSYSTEM_TARGETS)
set(ch_bench_target "")
foreach(t IN LISTS ch_targets)
  get_target_property(ch_type ${t} TYPE)
  if(ch_type STREQUAL "EXECUTABLE")
    get_target_property(ch_srcs ${t} SOURCES)
    if(ch_srcs MATCHES "apps/bench/peers\\.c" AND NOT t MATCHES "_shared$")
      set(ch_bench_target ${t})
      break()
    endif()
  endif()
endforeach()
if(ch_bench_target)
  add_test(NAME bench_peers
           COMMAND ${CMAKE_COMMAND} -DTARGET=${ch_bench_target}
                   "-DDEFS=$<TARGET_PROPERTY:${ch_bench_target},COMPILE_DEFINITIONS>"
                   -P ${CMAKE_CURRENT_LIST_DIR}/check_peers.cmake)
else()
  # no program compiles the peers: an error when they are required, reported otherwise
  add_test(NAME bench_peers COMMAND ${CMAKE_COMMAND} -DTARGET=none -DDEFS=
           -P ${CMAKE_CURRENT_LIST_DIR}/check_peers.cmake)
endif()
set_tests_properties(bench_peers PROPERTIES LABELS unit)
