cmake_minimum_required(VERSION 3.25)
project(chetayev VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CHETAYEV_TESTS "Build the cmocka tests" ON)
option(CHETAYEV_BENCH "Build the benchmark peers (GSL, SUNDIALS) where found" ON)
option(CHETAYEV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)

# Results must not depend on the compiler's choice to fuse multiply-adds.
# Structs are zero-initialised by design (fill what a system has), so partial initialisers
# are idiomatic here and not warned about.
set(CH_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wno-missing-field-initializers
    -ffp-contract=off)
if(CHETAYEV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library, in layers (docs/design.md): the core (src/core/), the methods (src/methods/, one
# file per family) and the models (src/models/NAME/). No layer includes one above it.
file(GLOB CH_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.c)
file(GLOB CH_METHOD_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/methods/*.c)
file(GLOB CH_MODEL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/models/*.c
     ${PROJECT_SOURCE_DIR}/src/models/*/*.c)
set(CH_LIB_SOURCES ${CH_CORE_SOURCES} ${CH_METHOD_SOURCES} ${CH_MODEL_SOURCES})
set(CH_PRIVATE_INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/src/core ${PROJECT_SOURCE_DIR}/src/methods
    ${PROJECT_SOURCE_DIR}/src/models ${PROJECT_SOURCE_DIR}/src/models/rigid_body)

add_library(chetayev_objects OBJECT ${CH_LIB_SOURCES})
target_include_directories(chetayev_objects
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${CH_PRIVATE_INCLUDE_DIRS})
target_compile_options(chetayev_objects PRIVATE ${CH_WARNINGS})
target_link_libraries(chetayev_objects PUBLIC PkgConfig::INIH)

add_library(chetayev_static STATIC $<TARGET_OBJECTS:chetayev_objects>)
add_library(chetayev_shared SHARED $<TARGET_OBJECTS:chetayev_objects>)
foreach(t chetayev_static chetayev_shared)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME chetayev EXPORT_NAME ${t})
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PRIVATE PkgConfig::INIH)
  target_link_libraries(${t} PUBLIC m)
endforeach()
set_target_properties(chetayev_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
                      EXPORT_NAME chetayev_shared)
set_target_properties(chetayev_static PROPERTIES EXPORT_NAME chetayev)
add_library(chetayev::chetayev ALIAS chetayev_static)
add_library(chetayev::chetayev_shared ALIAS chetayev_shared)

# The command-line program.
file(GLOB CH_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/cli/*.c)
add_executable(chetayev_cli ${CH_CLI_SOURCES})
set_target_properties(chetayev_cli PROPERTIES OUTPUT_NAME chetayev)
target_include_directories(chetayev_cli PRIVATE ${CH_PRIVATE_INCLUDE_DIRS}
                           ${PROJECT_SOURCE_DIR}/apps/cli)
target_compile_options(chetayev_cli PRIVATE ${CH_WARNINGS})
target_link_libraries(chetayev_cli PRIVATE chetayev::chetayev)
include(apps/bench/bench.cmake)

# The README's example program, compiled so that it cannot go stale.
add_executable(example_heavy_top examples/heavy_top.c)
target_compile_options(example_heavy_top PRIVATE ${CH_WARNINGS})
target_link_libraries(example_heavy_top PRIVATE chetayev::chetayev)

# Install: library, headers, program, CMake package config and pkg-config file.
install(TARGETS chetayev_static chetayev_shared chetayev_cli EXPORT chetayevTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/chetayev DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT chetayevTargets NAMESPACE chetayev::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chetayev)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/chetayevConfig.cmake.in
  ${PROJECT_BINARY_DIR}/chetayevConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chetayev)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/chetayevConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/chetayevConfig.cmake
        ${PROJECT_BINARY_DIR}/chetayevConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chetayev)
configure_file(cmake/chetayev.pc.in ${PROJECT_BINARY_DIR}/chetayev.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/chetayev.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(CHETAYEV_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The main job of `cmake --workflow --preset run`: the program on its built-in default.
add_custom_target(main-job COMMAND chetayev_cli bench --out ${CMAKE_BINARY_DIR}/bench-out
                  DEPENDS chetayev_cli chetayev_bench USES_TERMINAL
                  COMMENT "chetayev bench (built-in scenes)")
