# src/: the top layer: scene, coupling loop, rheology, output, CLI, magnetic-solver interface.
file(GLOB MAGCHAIN_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM MAGCHAIN_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(magchain_core STATIC ${MAGCHAIN_CORE_SOURCES})
target_include_directories(magchain_core PUBLIC ${CMAKE_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(magchain_core magchain_sph magchain_fem ${HDF5_LIBRARIES} OpenMP::OpenMP_CXX)
deal_ii_setup_target(magchain_core)

add_executable(magchain main.cpp)
target_link_libraries(magchain magchain_core)
deal_ii_setup_target(magchain)
