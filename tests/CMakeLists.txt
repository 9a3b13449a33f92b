pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# One test program per file tests/test_*.c; files may set labels via tests/labels.cmake.
file(GLOB CH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
add_library(ch_testutil STATIC testutil.c)
target_include_directories(ch_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CH_PRIVATE_INCLUDE_DIRS})
target_compile_options(ch_testutil PRIVATE ${CH_WARNINGS})
target_link_libraries(ch_testutil PUBLIC chetayev::chetayev PkgConfig::CMOCKA)
foreach(src ${CH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${CH_WARNINGS})
  target_link_libraries(${name} PRIVATE ch_testutil)
  # test_*_fail.c are negative controls, registered in labels.cmake through expect_failure.cmake
  if(NOT name MATCHES "_fail$")
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "CH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                         LABELS unit)
  endif()
endforeach()
include(${CMAKE_CURRENT_SOURCE_DIR}/labels.cmake OPTIONAL)

option(CHETAYEV_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(CHETAYEV_FUZZ)
  add_subdirectory(fuzz)
endif()

# The program end to end.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:chetayev_cli>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS unit)
include(${CMAKE_CURRENT_LIST_DIR}/peers.cmake)
