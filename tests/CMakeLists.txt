# One GoogleTest executable per room of the sources (sph/, fem/, src/input, src/run, src/cli,
# the SPH magnetics, the references); each test file asserts physics or a contract.
include(GoogleTest)

function(magchain_test_executable name directory)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${directory}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MAGCHAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                            MAGCHAIN_BINARY="$<TARGET_FILE:magchain>")
  if(NOT "${directory}" STREQUAL "sph")
    deal_ii_setup_target(${name})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

magchain_test_executable(test_sph sph magchain_sph)
magchain_test_executable(test_input input magchain_core magchain_reference)
magchain_test_executable(test_run run magchain_core magchain_reference)
magchain_test_executable(test_cli cli magchain_core magchain_reference)
magchain_test_executable(test_fem fem magchain_core magchain_reference)
magchain_test_executable(test_reference reference magchain_reference magchain_stokes_reference
                         magchain_sph)
magchain_test_executable(test_sph_magnetics sph_magnetics magchain_core magchain_reference)
# The results-table merging rules and the case runner of the verification drivers.
target_sources(test_reference PRIVATE ${CMAKE_SOURCE_DIR}/verification/results_table.cpp
                                      ${CMAKE_SOURCE_DIR}/verification/case_runner.cpp)
target_include_directories(test_reference PRIVATE ${CMAKE_SOURCE_DIR})

# The plot script (Debian's python3 + matplotlib): PNGs of the sph-vs-fe tables from a tiny
# CSV, and bad input as one line with exit 2; skipped (77) where matplotlib is missing.
add_test(NAME plot.sph_vs_fe
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/plot/test_sph_vs_fe_plots.sh
                 ${CMAKE_SOURCE_DIR}/plot/magchain_plot.py)
set_tests_properties(plot.sph_vs_fe PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# The documentation figures' plot kinds (geometry, table1, newtonian, fields) from tiny
# inputs, the geometry's centres against the C++ scene, bad input as one line with exit 2.
add_test(NAME plot.docs
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/plot/test_docs_plots.sh
                 ${CMAKE_SOURCE_DIR}/plot/magchain_plot.py $<TARGET_FILE:magchain>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(plot.docs PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# docs/parameters.md is generated from `magchain parameters`; this fails when it is stale
# and names the command that regenerates it (docs/generate_parameters.sh).
add_test(NAME docs.parameters
         COMMAND sh ${CMAKE_SOURCE_DIR}/docs/generate_parameters.sh --check
                 $<TARGET_FILE:magchain>)
set_tests_properties(docs.parameters PROPERTIES TIMEOUT 60)

# `magchain plot sweep-forces`: the FE-SPH force differences of a forces sweep.
add_test(NAME plot.sweep_forces
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/plot/test_sweep_forces_plot.sh
                 ${CMAKE_SOURCE_DIR}/plot/magchain_plot.py)
set_tests_properties(plot.sweep_forces PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# verification/chain_mode.py: the chain's mean vertical velocity over the wall speed, per
# half-strain window, from a tiny cylinders.csv (a turning pair has none).
add_test(NAME scripts.chain_mode
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_chain_mode.sh
                 ${CMAKE_SOURCE_DIR}/verification/chain_mode.py)
set_tests_properties(scripts.chain_mode PROPERTIES TIMEOUT 60)
