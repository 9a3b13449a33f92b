# libFuzzer targets (issue 8), built only with -DCHETAYEV_FUZZ=ON and clang:
#     cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCHETAYEV_FUZZ=ON
#     cmake --build build-fuzz --target fuzz_scene fuzz_api
# The library is compiled again here with coverage instrumentation and ASan + UBSan; .ci/fuzz
# runs each target for a short time on the corpus in corpus/NAME.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CHETAYEV_FUZZ needs clang: configure with -DCMAKE_C_COMPILER=clang")
endif()

set(CH_FUZZ_FLAGS -g -O1 -fno-omit-frame-pointer -fsanitize=address,undefined
    -fno-sanitize-recover=all -ffp-contract=off)

add_library(ch_fuzz_lib STATIC ${CH_LIB_SOURCES})
target_include_directories(ch_fuzz_lib
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${CH_PRIVATE_INCLUDE_DIRS})
target_compile_options(ch_fuzz_lib PRIVATE ${CH_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_link_libraries(ch_fuzz_lib PUBLIC PkgConfig::INIH m)

foreach(t scene api)
  add_executable(fuzz_${t} fuzz_${t}.c)
  target_compile_options(fuzz_${t} PRIVATE ${CH_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${t} PRIVATE ch_fuzz_lib)
endforeach()
