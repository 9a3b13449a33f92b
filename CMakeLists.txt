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
# Hidden by default: the shared library exports what the public headers open with
# chetayev/api_begin.h (tests/public_surface.sh compares the two lists).
set_target_properties(chetayev_objects PROPERTIES C_VISIBILITY_PRESET hidden)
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
# The installed program finds scenes by name under share/chetayev/scenes, from its own place.
file(RELATIVE_PATH CH_BIN_TO_SCENES ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/chetayev/scenes)
target_compile_definitions(chetayev_cli PRIVATE CH_BIN_TO_SCENES="${CH_BIN_TO_SCENES}")
include(apps/bench/bench.cmake)

# Sweeps and sections (apps/cli/sweep*.c, section.c): OpenMP threads over the cells, and MPI
# ranks when Open MPI is found (CHETAYEV_MPI=OFF leaves it out). Only the program links them:
# the library's ensembles are thread-safe and need neither.
option(CHETAYEV_MPI "Build `chetayev sweep` and `section` with MPI where found" ON)
find_package(OpenMP COMPONENTS C)
if(OpenMP_C_FOUND)
  target_link_libraries(chetayev_cli PRIVATE OpenMP::OpenMP_C)
endif()
if(CHETAYEV_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    target_link_libraries(chetayev_cli PRIVATE MPI::MPI_C)
    target_compile_definitions(chetayev_cli PRIVATE CH_HAVE_MPI)
  endif()
endif()

# The README's example programs, compiled so that they cannot go stale.
foreach(ex heavy_top user_system)
  add_executable(example_${ex} examples/${ex}.c)
  target_compile_options(example_${ex} PRIVATE ${CH_WARNINGS})
  target_link_libraries(example_${ex} PRIVATE chetayev::chetayev)
endforeach()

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
# The .pc file is written at install time for the prefix the install uses (`cmake --install
# --prefix P`), with absolute paths: right for /usr and for a two-level libdir (lib/<multiarch>).
configure_file(cmake/chetayev_pc.cmake.in ${PROJECT_BINARY_DIR}/chetayev_pc.cmake @ONLY)
install(SCRIPT ${PROJECT_BINARY_DIR}/chetayev_pc.cmake)
install(FILES ${PROJECT_BINARY_DIR}/chetayev.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/chetayev/scenes
        FILES_MATCHING PATTERN "*.ini")

if(CHETAYEV_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The main job of `cmake --workflow --preset run`: the program on its built-in default.
add_custom_target(main-job COMMAND chetayev_cli bench --out ${CMAKE_BINARY_DIR}/bench-out
                  DEPENDS chetayev_cli chetayev_bench USES_TERMINAL
                  COMMENT "chetayev bench (built-in scenes)")

# The sweep end to end (tests/sweep.sh), with mpirun when MPI is built in; test_ensemble runs
# its members on OpenMP threads.
if(CHETAYEV_TESTS)
  if(OpenMP_C_FOUND AND TARGET test_ensemble)
    target_link_libraries(test_ensemble PRIVATE OpenMP::OpenMP_C)
  endif()
  find_program(CH_MPIEXEC NAMES mpirun mpiexec)
  add_test(NAME sweep COMMAND bash ${PROJECT_SOURCE_DIR}/tests/sweep.sh
           $<TARGET_FILE:chetayev_cli> ${PROJECT_SOURCE_DIR}
           $<$<BOOL:${MPI_C_FOUND}>:${CH_MPIEXEC}>)
  set_tests_properties(sweep PROPERTIES LABELS unit)
endif()
