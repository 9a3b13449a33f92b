# The benchmark program chetayev-bench (apps/bench/), which `chetayev bench` runs. It is the only
# program linking the peers (GSL, SUNDIALS), so `chetayev run` needs neither at run time. The
# rest of its code is a static library, so that tests/test_bench.c can reach its parts (with
# peers.c compiled without the peers). Included by the top CMakeLists.txt after chetayev_cli.
file(GLOB CH_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/bench/*.c)
list(REMOVE_ITEM CH_BENCH_SOURCES ${PROJECT_SOURCE_DIR}/apps/bench/main.c
     ${PROJECT_SOURCE_DIR}/apps/bench/peers.c)
add_library(chetayev_bench_lib STATIC ${CH_BENCH_SOURCES})
target_include_directories(chetayev_bench_lib PUBLIC ${PROJECT_SOURCE_DIR}/apps/bench)
target_compile_options(chetayev_bench_lib PRIVATE ${CH_WARNINGS})
target_link_libraries(chetayev_bench_lib PUBLIC chetayev::chetayev)

add_executable(chetayev_bench ${PROJECT_SOURCE_DIR}/apps/bench/main.c
               ${PROJECT_SOURCE_DIR}/apps/bench/peers.c)
set_target_properties(chetayev_bench PROPERTIES OUTPUT_NAME chetayev-bench)
target_compile_options(chetayev_bench PRIVATE ${CH_WARNINGS})
target_link_libraries(chetayev_bench PRIVATE chetayev_bench_lib)
install(TARGETS chetayev_bench RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/chetayev)

# `chetayev bench` looks beside itself (the build tree), then here: the libexec folder relative
# to the program's, so that an installed tree still works after it is moved.
file(RELATIVE_PATH CH_BENCH_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBEXECDIR}/chetayev)
target_compile_definitions(chetayev_cli PRIVATE CH_BENCH_FROM_BINDIR="${CH_BENCH_FROM_BINDIR}")

include(${CMAKE_CURRENT_LIST_DIR}/peers.cmake)
