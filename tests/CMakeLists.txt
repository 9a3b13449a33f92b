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
# The shared library exports exactly the functions the public headers declare ...
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  add_test(NAME public_surface COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/public_surface.sh
           $<TARGET_FILE:chetayev_shared> ${PROJECT_SOURCE_DIR}/include ${CMAKE_C_COMPILER})
  set_tests_properties(public_surface PROPERTIES LABELS unit)
  # ... and the check can fail: the static archive keeps every non-static symbol.
  add_test(NAME public_surface_fail COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/public_surface.sh
           $<TARGET_FILE:chetayev_static> ${PROJECT_SOURCE_DIR}/include ${CMAKE_C_COMPILER})
  set_tests_properties(public_surface_fail PROPERTIES WILL_FAIL TRUE LABELS unit)
endif()
# The README's install step into a temporary prefix, and the examples built against it (not
# in the sanitizer build: a program outside it cannot link the instrumented static library).
if(NOT CHETAYEV_SANITIZE)
  add_test(NAME install COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/install.sh ${PROJECT_BINARY_DIR}
           ${PROJECT_SOURCE_DIR} ${CMAKE_C_COMPILER})
  set_tests_properties(install PROPERTIES LABELS unit)
endif()

# Every shipped scene's CSV is bit-identical to the one recorded before the model descriptor.
add_test(NAME scene_csv COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene_csv.sh
         $<TARGET_FILE:chetayev_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(scene_csv PROPERTIES LABELS unit)

# Bad input to `chetayev run`: refused before it starts, no partial file, overrides.
add_test(NAME cli_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_input.sh
         $<TARGET_FILE:chetayev_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_input PROPERTIES LABELS unit)

# test_model steps one shared system from two threads.
find_package(Threads REQUIRED)
target_link_libraries(test_model PRIVATE Threads::Threads)
include(${CMAKE_CURRENT_LIST_DIR}/peers.cmake)

# `chetayev models NAME` prints every key's documentation in one column.
add_test(NAME cli_models_columns COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_models_columns.sh
         $<TARGET_FILE:chetayev_cli>)
set_tests_properties(cli_models_columns PROPERTIES LABELS unit)
