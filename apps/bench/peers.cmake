# Peers of `chetayev bench`, each compiled in only when found (Debian: libgsl-dev,
# libsundials-dev). Included by bench.cmake after chetayev_bench exists.
if(NOT CHETAYEV_BENCH)
  message(STATUS "chetayev bench: peers disabled (CHETAYEV_BENCH=OFF)")
  return()
endif()

pkg_check_modules(GSL QUIET IMPORTED_TARGET gsl)
if(GSL_FOUND)
  target_compile_definitions(chetayev_bench PRIVATE CH_HAVE_GSL)
  target_link_libraries(chetayev_bench PRIVATE PkgConfig::GSL)
  message(STATUS "chetayev bench: GSL ${GSL_VERSION} peers (rk4, rk8pd)")
else()
  message(STATUS "chetayev bench: GSL not found, its peers are left out")
endif()

# SUNDIALS >= 6 (the SUNContext API): ARKODE ERKStep and CVODE with the serial vector.
find_path(CH_SUNDIALS_INCLUDE_DIR arkode/arkode_erkstep.h)
find_library(CH_SUNDIALS_ARKODE sundials_arkode)
find_library(CH_SUNDIALS_CVODE sundials_cvode)
find_library(CH_SUNDIALS_NVECSERIAL sundials_nvecserial)
set(CH_SUNDIALS_VERSION "")
if(CH_SUNDIALS_INCLUDE_DIR AND EXISTS ${CH_SUNDIALS_INCLUDE_DIR}/sundials/sundials_config.h)
  file(STRINGS ${CH_SUNDIALS_INCLUDE_DIR}/sundials/sundials_config.h CH_SUNDIALS_VERSION_LINE
       REGEX "^#define SUNDIALS_VERSION \"")
  string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" CH_SUNDIALS_VERSION "${CH_SUNDIALS_VERSION_LINE}")
endif()
if(CH_SUNDIALS_ARKODE AND CH_SUNDIALS_CVODE AND CH_SUNDIALS_NVECSERIAL AND CH_SUNDIALS_VERSION
   AND CH_SUNDIALS_VERSION VERSION_GREATER_EQUAL 6.0)
  target_compile_definitions(chetayev_bench PRIVATE CH_HAVE_SUNDIALS)
  target_include_directories(chetayev_bench SYSTEM PRIVATE ${CH_SUNDIALS_INCLUDE_DIR})
  target_link_libraries(chetayev_bench PRIVATE ${CH_SUNDIALS_ARKODE} ${CH_SUNDIALS_CVODE}
                        ${CH_SUNDIALS_NVECSERIAL})
  message(STATUS "chetayev bench: SUNDIALS ${CH_SUNDIALS_VERSION} peers (ARKODE ERK, CVODE)")
else()
  message(STATUS "chetayev bench: SUNDIALS >= 6 not found, its peers are left out")
endif()
