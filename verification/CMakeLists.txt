# verification/: independent reference solutions (reference/), study drivers (studies/,
# one file per `./magchain verify NAME`), and benchmarks (bench/).
file(GLOB MAGCHAIN_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
list(FILTER MAGCHAIN_REFERENCE_SOURCES EXCLUDE REGEX "/stokes_[^/]*\\.cpp$")
add_library(magchain_reference STATIC ${MAGCHAIN_REFERENCE_SOURCES})
target_include_directories(magchain_reference PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(magchain_reference PUBLIC Eigen3::Eigen)
target_compile_options(magchain_reference PRIVATE -O2)
# The Stokes-flow references (reference/stokes_*.cpp) are a deal.II program of their own (no
# SPH; of fem/ only the fitted mesh generator, for the chain's geometry);
# deal_ii_setup_target uses the plain target_link_libraries signature, hence its own target.
file(GLOB MAGCHAIN_STOKES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/stokes_*.cpp)
add_library(magchain_stokes_reference STATIC ${MAGCHAIN_STOKES_SOURCES})
target_include_directories(magchain_stokes_reference PUBLIC ${CMAKE_SOURCE_DIR})
deal_ii_setup_target(magchain_stokes_reference)
target_link_libraries(magchain_stokes_reference magchain_fem)

file(GLOB MAGCHAIN_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/studies/*.cpp)
add_executable(magchain-verify main.cpp results_table.cpp case_runner.cpp case_checkpoint.cpp
                               ${MAGCHAIN_STUDY_SOURCES})
target_link_libraries(magchain-verify magchain_core magchain_reference magchain_stokes_reference)
# verify saos runs its cases as `magchain run` child processes.
target_compile_definitions(magchain-verify PRIVATE MAGCHAIN_BINARY="$<TARGET_FILE:magchain>")
add_dependencies(magchain-verify magchain)
deal_ii_setup_target(magchain-verify)

if(benchmark_FOUND)
  file(GLOB MAGCHAIN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(MAGCHAIN_BENCH_SOURCES)
    add_executable(magchain-bench ${MAGCHAIN_BENCH_SOURCES})
    target_link_libraries(magchain-bench magchain_core magchain_reference benchmark::benchmark)
    deal_ii_setup_target(magchain-bench)
  endif()
endif()
